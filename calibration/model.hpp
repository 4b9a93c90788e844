#pragma once
// The model side of a calibration: a point of the unit box -> the base manifest with those parameters ->
// the ordinary cases the observations need (content-hash ids, run by the study's case function and kept
// in one result store) -> the model's value of every observation -> residuals and objective.
//
// A case already in the store is read back, never solved again, and a freshly solved case is also read
// back from its stored part, so a replayed evaluation sees exactly the numbers of the first one. Cases of
// one evaluation, and the evaluations of one batch (a finite-difference stencil, the starts), run in
// parallel under one limit of `jobs` concurrent cases.
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <semaphore>
#include <string>
#include <vector>

#include "analysis/case_result.hpp"
#include "calibration/parameter_space.hpp"
#include "calibration/spec.hpp"
#include "campaign/result_store.hpp"
#include "core/exec.hpp"

namespace toughness::calibration {

struct Evaluation {
  std::vector<double> unit;       ///< the point in the unit box
  std::vector<double> values;     ///< the parameters, each in its unit
  std::string status = "done";    ///< "done" or "failed"
  std::string message;            ///< why it failed (the first failing case, or a missing quantity)
  std::vector<double> model;      ///< the model's value of each observation (SI; NaN when failed)
  std::vector<double> residuals;  ///< weighted residual of each observation
  double chi2 = 0.0;              ///< sum of squared residuals
  double objective = 0.0;         ///< sum of the loss of each residual (chi2 for the linear loss); NaN when failed
  std::vector<std::string> case_ids;
  int solved = 0;  ///< cases solved for this evaluation (not read from the store)
};

/// Solves one case (the study's run_case, or a test double).
using SolveCase = std::function<studies::CaseResult(const studies::CaseSpec&, const core::Exec&)>;

class Model {
 public:
  /// Expands the base manifest at the start and matches every observation to exactly one case (moduli:
  /// to a material); throws studies::InputError naming the observation otherwise.
  Model(const CalibrationSpec& spec, const std::string& store_path, int jobs, SolveCase solve);

  const CalibrationSpec& spec() const { return spec_; }
  const ParameterSpace& space() const { return space_; }
  std::size_t cases_per_evaluation() const { return needed_.size(); }
  /// The manifest index of the case each observation reads (-1 for moduli).
  const std::vector<int>& observation_case() const { return observation_case_; }
  /// A label per observation ("P_init of SENT-20um").
  std::vector<std::string> observation_labels() const;

  /// Thread-safe; identical points are evaluated once.
  Evaluation evaluate(const std::vector<double>& unit);
  /// Evaluates the points concurrently; the results in the order of the points.
  std::vector<Evaluation> evaluate_batch(const std::vector<std::vector<double>>& units);

  std::size_t cases_solved() const { return solved_.load(); }
  std::size_t cases_reused() const { return reused_.load(); }
  studies::ResultStore& store() { return store_; }
  /// The expanded manifest at a point of the unit box.
  studies::Manifest manifest_at_unit(const std::vector<double>& unit) const;

 private:
  struct Pending;
  std::shared_ptr<Pending> case_result(const studies::CaseSpec& c, bool& solved_now);
  double modulus(Quantity q, const nlohmann::json& material);
  void score(Evaluation& e) const;

  CalibrationSpec spec_;
  ParameterSpace space_;
  SolveCase solve_;
  studies::ResultStore store_;
  int jobs_ = 1;
  std::counting_semaphore<1024> slots_;
  std::vector<int> observation_case_;
  std::vector<std::size_t> needed_;  ///< manifest indices of the cases the observations read
  std::size_t n_cases_ = 0;          ///< cases of the expanded manifest (the same at every point)
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Pending>> cases_;
  std::map<std::vector<double>, std::shared_ptr<Evaluation>> evaluations_;
  std::map<std::string, std::shared_ptr<double>> moduli_;
  std::atomic<std::size_t> solved_{0}, reused_{0};
};

/// The model's value of observation `o` from a stored case (NaN with a reason when it is missing).
double observed_value(const Observation& o, const studies::CaseResult& r, std::string& why);

}  // namespace toughness::calibration

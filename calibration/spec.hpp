#pragma once
// A calibration file, read and validated into typed values (docs/calibration.md, key by key): the base
// campaign manifest, the free parameters (each written into one or more JSON pointers of the manifest),
// the reference observations, the objective and the optimiser. Every problem is reported at once, with
// the file and the JSON path, before any model is evaluated.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaign/manifest.hpp"

namespace toughness::calibration {

using nlohmann::json;

struct ParameterSpec {
  std::string name;
  std::vector<std::string> pointers;             ///< JSON pointers into the base manifest
  std::string unit;                              ///< the unit of lower, upper, start as written ("" = SI)
  double si_factor = 1.0;                        ///< value in `unit` x si_factor = SI value
  double lower = 0.0, upper = 1.0, start = 0.5;  ///< in `unit`
  bool log_scale = false;
};

/// What an observation compares: a summary scalar of a case, a homogenised modulus of a material, or a
/// point of a case's load path at a given load-point displacement.
enum class Quantity {
  G_init,
  K_init,
  P_init,
  peak_load,
  lambda_init,
  compliance,
  G_energy,
  E1,
  E2,
  G12,
  nu12,
  load_displacement,
  r_curve
};

const char* quantity_name(Quantity q);
/// SI unit of the quantity ("N", "J/m^2", "m/N", ...).
const char* quantity_unit(Quantity q);
bool is_modulus(Quantity q);  ///< E1, E2, G12, nu12: evaluated by homogenisation, no case run
bool is_curve(Quantity q);    ///< load_displacement, r_curve: need `at`

/// Which case (or, for moduli, which material) an observation belongs to.
struct Selector {
  std::string specimen;                                ///< specimen name ("" = any)
  std::string material;                                ///< material name ("" = any)
  std::vector<std::pair<std::string, double>> values;  ///< case pointer -> SI value the case must have
  std::string text() const;                            ///< "specimen S, material M, /specimen/width = 2e-05"
};

struct Observation {
  std::string pointer;  ///< where it is written ("/reference/3", or "data.csv: row 4")
  Selector select;
  Quantity quantity = Quantity::P_init;
  double value = 0.0;  ///< SI
  double sigma = 0.0;  ///< SI (absolute) or a fraction of |value| (relative)
  bool sigma_relative = false;
  bool has_sigma = false;
  double at = 0.0;   ///< load-point displacement [m] for curve quantities
  std::string unit;  ///< the unit the value was written in, for reports
};

enum class Residual { absolute, relative, log };
enum class Loss { linear, huber, soft_l1 };

struct ObjectiveSpec {
  Residual residual = Residual::absolute;
  Loss loss = Loss::linear;
  double loss_scale = 1.0;  ///< residuals beyond this are down-weighted by the robust losses
};

struct OptimizerSpec {
  std::string algorithm = "LN_BOBYQA";
  std::string local_algorithm = "LN_BOBYQA";  ///< for GN_MLSL*, GD_MLSL* and AUGLAG
  int max_evaluations = 150;                  ///< objective evaluations over all starts (gradient evaluations included)
  double xtol_rel = 1e-4, ftol_rel = 1e-8, max_time = 0.0;
  int multistart = 1;
  unsigned seed = 1;
  double gradient_step = 1e-3;    ///< forward-difference step in the unit box (gradient-based algorithms)
  double failure_penalty = 10.0;  ///< a failed evaluation scores this times the worst objective of its start
  bool gradient_based() const { return algorithm.size() > 1 && algorithm[1] == 'D'; }
};

struct UncertaintySpec {
  bool enabled = true;
  double step = 0.01;  ///< central-difference step of the Jacobian in the unit box
  bool profiles = false;
  int profile_points = 9;
};

struct CalibrationSpec {
  std::string file;
  std::string name, description;
  std::string base_file;  ///< "" when inline
  json base;              ///< the base manifest as written
  std::vector<ParameterSpec> parameters;
  std::vector<Observation> observations;
  std::string reference_source;  ///< "inline" or the data file's path
  std::string reference_hash;    ///< hash of the observations as read (SI)
  ObjectiveSpec objective;
  OptimizerSpec optimizer;
  UncertaintySpec uncertainty;
  json canonical;  ///< the calibration file as given, keys sorted
  std::string hash;
};

/// True when the JSON document looks like a calibration file (it has "base" and "parameters").
bool is_calibration(const json& doc);

/// Reads and validates `path`; throws studies::InputError listing every problem.
CalibrationSpec load_calibration(const std::string& path);
CalibrationSpec parse_calibration(const json& doc, const std::string& file, const std::string& dir);

/// The base manifest with the parameters set to `values` (in each parameter's unit).
json manifest_at(const CalibrationSpec& spec, const std::vector<double>& values);

}  // namespace toughness::calibration

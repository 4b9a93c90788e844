#include "calibration/model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <thread>

#include "analysis/brick_case.hpp"
#include "brick_mortar/homogenize.hpp"
#include "campaign/case_memory.hpp"
#include "campaign/runner.hpp"
#include "input/diagnostics.hpp"

namespace toughness::calibration {

using studies::CaseResult;
using studies::CaseSpec;
using studies::InputError;

struct Model::Pending {
  std::shared_future<CaseResult> result;
};

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<FreeParameter> free_parameters(const CalibrationSpec& spec) {
  std::vector<FreeParameter> out;
  for (const auto& p : spec.parameters) out.push_back({p.name, p.lower, p.upper, p.log_scale});
  return out;
}

bool selects(const Selector& s, const CaseSpec& c) {
  const auto& p = c.parameters;
  if (!s.specimen.empty() && p["specimen"].value("name", "") != s.specimen) return false;
  if (!s.material.empty() && p["material"].value("name", "") != s.material) return false;
  for (const auto& [ptr, v] : s.values) {
    const json::json_pointer jp(ptr);
    if (!p.contains(jp) || !p[jp].is_number()) return false;
    const double have = p[jp].get<double>();
    if (!(std::fabs(have - v) <= 1e-9 * std::max(std::fabs(v), std::fabs(have)))) return false;
  }
  return true;
}

/// Which quantities a case of this solver reports.
std::string unavailable(Quantity q, const CaseSpec& c) {
  const json& solver = c.parameters.contains("solver") ? c.parameters["solver"] : json::object();
  studies::SolverType type = studies::SolverSpec{}.type;
  studies::parse_enum(solver.value("type", studies::name_of(type)), type);
  const bool ramp = type != studies::SolverType::linear;
  const bool linear_only = q == Quantity::compliance || q == Quantity::G_energy;
  const bool ramp_only = q == Quantity::peak_load || is_curve(q);
  if (ramp && linear_only)
    return std::string(quantity_name(q)) + " comes from the linear solver, and the case is a load ramp";
  if (!ramp && ramp_only)
    return std::string(quantity_name(q)) + " needs a load ramp (solver newton, fire or monte_carlo)";
  return "";
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at, std::string& why) {
  if (x.size() < 2 || x.size() != y.size()) {
    why = "the load path has fewer than two points";
    return kNaN;
  }
  if (at > x.back()) {
    why = "the load path ends at displacement " + std::to_string(x.back()) + " m, before " + std::to_string(at) + " m";
    return kNaN;
  }
  const auto it = std::upper_bound(x.begin(), x.end(), at);
  const std::size_t k = std::clamp<std::size_t>(static_cast<std::size_t>(it - x.begin()), 1, x.size() - 1);
  const double t = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + t * (y[k] - y[k - 1]);
}

const std::vector<double>* curve(const CaseResult& r, const std::string& name) {
  for (const auto& c : r.curves)
    if (c.name == name) return &c.values;
  return nullptr;
}

}  // namespace

double observed_value(const Observation& o, const CaseResult& r, std::string& why) {
  if (is_curve(o.quantity)) {
    const auto* x = curve(r, "load_point_displacement");
    const auto* y = curve(r, o.quantity == Quantity::r_curve ? "crack_length" : "reaction");
    if (!x || !y) {
      why = "the case stored no load path";
      return kNaN;
    }
    return interpolate(*x, *y, o.at, why);
  }
  std::string column = quantity_name(o.quantity);
  if (o.quantity == Quantity::lambda_init && !r.summary.contains("lambda_init")) column = "lambda_first_failure";
  const auto it = r.summary.find(column);
  if (it == r.summary.end() || !it->is_number() || !std::isfinite(it->get<double>())) {
    why = "the case has no finite " + column;
    return kNaN;
  }
  return it->get<double>();
}

Model::Model(const CalibrationSpec& spec, const std::string& store_path, int jobs, SolveCase solve)
    : spec_(spec),
      space_(free_parameters(spec)),
      solve_(std::move(solve)),
      store_(store_path),
      jobs_(std::max(1, std::min(jobs, 1024))),
      slots_(std::max(1, std::min(jobs, 1024))) {
  std::vector<double> start;
  for (const auto& p : spec_.parameters) start.push_back(p.start);
  const studies::Manifest m = manifest_at_unit(space_.to_unit(start));
  n_cases_ = m.cases.size();
  std::vector<studies::Diagnostic> problems;
  for (const auto& o : spec_.observations) {
    std::vector<int> hits;
    for (const auto& c : m.cases)
      if (selects(o.select, c)) hits.push_back(static_cast<int>(c.index));
    if (is_modulus(o.quantity) && !hits.empty()) hits.resize(1);  // any case of the material will do
    if (hits.size() != 1) {
      problems.push_back({spec_.file, o.pointer, "an observation that selects exactly one case of the base manifest",
                          std::to_string(hits.size()) + " cases match " + o.select.text()});
      observation_case_.push_back(-1);
      continue;
    }
    const auto& c = m.cases[static_cast<std::size_t>(hits[0])];
    if (const auto why = unavailable(o.quantity, c); !why.empty() && !is_modulus(o.quantity))
      problems.push_back({spec_.file, o.pointer + "/quantity", "a quantity the selected case reports", why});
    observation_case_.push_back(hits[0]);
    if (!is_modulus(o.quantity) &&
        std::find(needed_.begin(), needed_.end(), static_cast<std::size_t>(hits[0])) == needed_.end())
      needed_.push_back(static_cast<std::size_t>(hits[0]));
  }
  std::sort(needed_.begin(), needed_.end());
  if (!problems.empty()) throw InputError(problems);
}

studies::Manifest Model::manifest_at_unit(const std::vector<double>& unit) const {
  const std::string name = spec_.base_file.empty() ? spec_.file + " (inline base)" : spec_.base_file;
  return studies::parse_manifest(manifest_at(spec_, space_.from_unit(unit)).dump(), name);
}

std::vector<std::string> Model::observation_labels() const {
  std::vector<std::string> out;
  for (const auto& o : spec_.observations) {
    std::string s = quantity_name(o.quantity);
    if (is_curve(o.quantity)) s += "@" + std::to_string(o.at);
    out.push_back(s + " (" + o.select.text() + ")");
  }
  return out;
}

std::shared_ptr<Model::Pending> Model::case_result(const CaseSpec& c, bool& solved_now) {
  std::promise<CaseResult> promise;
  std::shared_ptr<Pending> pending;
  {
    std::lock_guard lock(mutex_);
    if (const auto it = cases_.find(c.id); it != cases_.end()) return it->second;
    pending = std::make_shared<Pending>();
    pending->result = promise.get_future().share();
    cases_[c.id] = pending;
  }
  if (auto stored = store_.read_part(c.id)) {
    ++reused_;
    promise.set_value(std::move(*stored));
    return pending;
  }
  slots_.acquire();
  const auto t0 = std::chrono::steady_clock::now();
  const studies::CaseMemory memory;
  CaseResult r;
  try {
    const int threads = std::max(1, core::available_threads() / jobs_);
    studies::apply_test_hooks(c.index);
    r = solve_(c, core::Exec{core::Backend::host, threads});
  } catch (const std::exception& e) {
    r = CaseResult{};
    r.status = "failed";
    r.message = e.what();
  }
  slots_.release();
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!(r.peak_memory > 0.0)) r.peak_memory = memory.peak_bytes();  // a case solved on another rank brings its own
  r.id = c.id;
  r.index = c.index;
  r.parameters = c.parameters;
  r.fields.clear();
  store_.write(r);
  ++solved_;
  solved_now = true;
  auto back = store_.read_part(c.id);  // the stored numbers, so that a replay sees the same
  if (!back) back = r;
  promise.set_value(std::move(*back));
  return pending;
}

double Model::modulus(Quantity q, const json& material) {
  const std::string key = std::string(quantity_name(q)) + material.dump();
  std::lock_guard lock(mutex_);
  if (const auto it = moduli_.find(key); it != moduli_.end()) return *it->second;
  studies::BrickCase c;
  studies::read_material(material, c);
  const auto h = brick_mortar::homogenize(c.arch, c.bed_elastic(), c.head_elastic(), c.brick_elasticity(), 2);
  const double v = q == Quantity::E1 ? h.E1 : q == Quantity::E2 ? h.E2 : q == Quantity::G12 ? h.G12 : h.nu12;
  moduli_[key] = std::make_shared<double>(v);
  return v;
}

Evaluation Model::evaluate(const std::vector<double>& unit) {
  std::vector<double> u(unit.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = std::clamp(unit[i], 0.0, 1.0);
  {
    std::lock_guard lock(mutex_);
    if (const auto it = evaluations_.find(u); it != evaluations_.end()) {
      Evaluation e = *it->second;
      e.solved = 0;
      return e;
    }
  }
  Evaluation e;
  e.unit = u;
  e.values = space_.from_unit(u);
  e.model.assign(spec_.observations.size(), kNaN);
  try {
    const studies::Manifest m = manifest_at_unit(u);
    if (m.cases.size() != n_cases_)
      throw std::runtime_error("the base manifest expands to another number of cases at this point");
    std::vector<std::future<std::shared_ptr<Pending>>> runs;
    std::vector<char> fresh(needed_.size(), 0);
    for (std::size_t k = 0; k < needed_.size(); ++k) {
      const CaseSpec& c = m.cases[needed_[k]];
      e.case_ids.push_back(c.id);
      runs.push_back(std::async(std::launch::async, [this, &c, &fresh, k] {
        bool now = false;
        auto p = case_result(c, now);
        fresh[k] = now;
        return p;
      }));
    }
    std::map<std::size_t, CaseResult> results;
    for (std::size_t k = 0; k < needed_.size(); ++k) results[needed_[k]] = runs[k].get()->result.get();
    for (char f : fresh) e.solved += f;
    for (std::size_t i = 0; i < spec_.observations.size() && e.status == "done"; ++i) {
      const auto& o = spec_.observations[i];
      const auto& c = m.cases[static_cast<std::size_t>(observation_case_[i])];
      if (is_modulus(o.quantity)) {
        e.model[i] = modulus(o.quantity, c.parameters["material"]);
        continue;
      }
      const CaseResult& r = results.at(c.index);
      std::string why;
      if (r.status != "done") {
        e.status = "failed";
        e.message = "case " + r.id + " (" + c.label() + ") failed: " + r.message;
      } else if (e.model[i] = observed_value(o, r, why); !std::isfinite(e.model[i])) {
        e.status = "failed";
        e.message = std::string(quantity_name(o.quantity)) + " of case " + r.id + " (" + c.label() + "): " + why;
      }
    }
  } catch (const std::exception& ex) {
    e.status = "failed";
    e.message = ex.what();
  }
  score(e);
  std::lock_guard lock(mutex_);
  evaluations_.emplace(u, std::make_shared<Evaluation>(e));
  return e;
}

std::vector<Evaluation> Model::evaluate_batch(const std::vector<std::vector<double>>& units) {
  std::vector<std::future<Evaluation>> f;
  for (const auto& u : units) f.push_back(std::async(std::launch::async, [this, u] { return evaluate(u); }));
  std::vector<Evaluation> out;
  for (auto& x : f) out.push_back(x.get());
  return out;
}

void Model::score(Evaluation& e) const {
  const auto& obj = spec_.objective;
  e.residuals.assign(spec_.observations.size(), kNaN);
  e.chi2 = e.objective = kNaN;
  if (e.status != "done") return;
  double chi2 = 0.0, f = 0.0;
  for (std::size_t i = 0; i < spec_.observations.size(); ++i) {
    const auto& o = spec_.observations[i];
    const double d = o.value, m = e.model[i];
    // relative uncertainty of the datum (for relative and log residuals), absolute (for absolute ones)
    const double s_rel = !o.has_sigma ? 1.0 : (o.sigma_relative ? o.sigma : o.sigma / std::fabs(d));
    const double s_abs = o.sigma_relative ? o.sigma * std::fabs(d) : o.sigma;
    double r = 0.0;
    switch (obj.residual) {
      case Residual::absolute:
        r = (m - d) / s_abs;
        break;
      case Residual::relative:
        r = (m - d) / (std::fabs(d) * s_rel);
        break;
      case Residual::log:
        if (!(m > 0.0)) {
          e.status = "failed";
          e.message = std::string("the model's ") + quantity_name(o.quantity) +
                      " is not positive, and the residuals are logarithmic";
          return;
        }
        r = std::log(m / d) / s_rel;
        break;
    }
    e.residuals[i] = r;
    chi2 += r * r;
    const double c = obj.loss_scale, z = (r / c) * (r / c);
    const double rho = obj.loss == Loss::linear  ? z
                       : obj.loss == Loss::huber ? (z <= 1.0 ? z : 2.0 * std::sqrt(z) - 1.0)
                                                 : 2.0 * (std::sqrt(1.0 + z) - 1.0);
    f += c * c * rho;
  }
  e.chi2 = chi2;
  e.objective = f;
}

}  // namespace toughness::calibration

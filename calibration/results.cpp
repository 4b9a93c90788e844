#include "calibration/results.hpp"

#include <cmath>
#include <ctime>
#include <filesystem>

#include "campaign/h5.hpp"
#include "campaign/provenance.hpp"
#include "toughness/build_info.hpp"

namespace toughness::calibration {

namespace fs = std::filesystem;
namespace h5 = studies::h5;
using nlohmann::json;

namespace {

std::vector<double> flat(const Eigen::MatrixXd& m) {
  std::vector<double> v;
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) v.push_back(m(i, j));
  return v;
}

std::vector<double> vec(const Eigen::VectorXd& x) { return std::vector<double>(x.data(), x.data() + x.size()); }

json parameters_json(const CalibrationSpec& spec) {
  json a = json::array();
  for (const auto& p : spec.parameters)
    a.push_back({{"name", p.name},
                 {"pointers", p.pointers},
                 {"unit", p.unit},
                 {"si_factor", p.si_factor},
                 {"lower", p.lower},
                 {"upper", p.upper},
                 {"start", p.start},
                 {"scale", p.log_scale ? "log" : "linear"}});
  return a;
}

void write_evaluations(hid_t cal, const Model& model, const CalibrationResult& r) {
  const auto& spec = model.spec();
  h5::Handle g = h5::create_group(cal, "evaluations");
  const std::size_t n = spec.parameters.size(), m = spec.observations.size();
  std::vector<double> start, kind, status, objective, seen, chi2, solved;
  std::vector<double> unit, values, model_v, residuals;
  json messages = json::array(), ids = json::array();
  for (const auto& rec : r.records) {
    start.push_back(rec.start);
    kind.push_back(static_cast<double>(static_cast<int>(rec.kind)));
    status.push_back(rec.eval.status == "done" ? 1.0 : 0.0);
    objective.push_back(rec.eval.objective);
    seen.push_back(rec.seen);
    chi2.push_back(rec.eval.chi2);
    solved.push_back(rec.eval.solved);
    for (std::size_t i = 0; i < n; ++i) {
      unit.push_back(rec.eval.unit[i]);
      values.push_back(rec.eval.values[i]);
    }
    for (std::size_t k = 0; k < m; ++k) {
      model_v.push_back(rec.eval.model[k]);
      residuals.push_back(rec.eval.residuals[k]);
    }
    messages.push_back(rec.eval.message);
    ids.push_back(rec.eval.case_ids);
  }
  const std::size_t rows = r.records.size();
  h5::write_doubles(g, "start", start, "");
  h5::write_doubles(g, "kind", kind, "");
  h5::write_doubles(g, "status", status, "");
  h5::write_doubles(g, "objective", objective, "1");
  h5::write_doubles(g, "objective_seen", seen, "1");
  h5::write_doubles(g, "chi2", chi2, "1");
  h5::write_doubles(g, "cases_solved", solved, "");
  h5::write_matrix(g, "unit", unit, rows, n, "1");
  h5::write_matrix(g, "parameters", values, rows, n, "");
  h5::write_matrix(g, "model", model_v, rows, m, "SI");
  h5::write_matrix(g, "residuals", residuals, rows, m, "1");
  h5::write_attr(g, "messages", messages.dump());
  h5::write_attr(g, "case_ids", ids.dump());
  h5::write_attr(g, "kinds", std::string(R"({"0": "optimizer", "1": "gradient", "2": "jacobian", "3": "slice"})"));
}

void write_observations(hid_t cal, const Model& model, const CalibrationResult& r) {
  const auto& spec = model.spec();
  h5::Handle g = h5::create_group(cal, "observations");
  std::vector<double> value, sigma, rel, at, best_model, best_res, ncase;
  json quantity = json::array(), unit = json::array(), select = json::array(), where = json::array();
  for (std::size_t k = 0; k < spec.observations.size(); ++k) {
    const auto& o = spec.observations[k];
    value.push_back(o.value);
    const double s = !o.has_sigma ? std::nan("") : (o.sigma_relative ? o.sigma * std::fabs(o.value) : o.sigma);
    sigma.push_back(s);
    rel.push_back(o.sigma_relative ? 1.0 : 0.0);
    at.push_back(is_curve(o.quantity) ? o.at : std::nan(""));
    best_model.push_back(r.best_start >= 0 ? r.best.model[k] : std::nan(""));
    best_res.push_back(r.best_start >= 0 ? r.best.residuals[k] : std::nan(""));
    ncase.push_back(model.observation_case()[k]);
    quantity.push_back(quantity_name(o.quantity));
    unit.push_back(quantity_unit(o.quantity));
    select.push_back(o.select.text());
    where.push_back(o.pointer);
  }
  h5::write_doubles(g, "value", value, "SI");
  h5::write_doubles(g, "sigma", sigma, "SI");
  h5::write_doubles(g, "sigma_is_relative", rel, "");
  h5::write_doubles(g, "at", at, "m");
  h5::write_doubles(g, "model_best", best_model, "SI");
  h5::write_doubles(g, "residual_best", best_res, "1");
  h5::write_doubles(g, "case_index", ncase, "");
  h5::write_attr(g, "quantity", quantity.dump());
  h5::write_attr(g, "unit", unit.dump());
  h5::write_attr(g, "select", select.dump());
  h5::write_attr(g, "source", where.dump());
  h5::write_attr(g, "labels", json(model.observation_labels()).dump());
}

void write_uncertainty(hid_t cal, const CalibrationResult& r) {
  const auto& u = r.uncertainty;
  h5::Handle g = h5::create_group(cal, "uncertainty");
  h5::write_attr(g, "computed", u.computed ? 1.0 : 0.0);
  h5::write_attr(g, "note", u.note);
  h5::write_attr(g, "warnings", json(u.warnings).dump());
  if (!u.computed) return;
  const auto m = static_cast<std::size_t>(u.jacobian.rows()), n = static_cast<std::size_t>(u.jacobian.cols());
  h5::write_attr(g, "scale", u.scale);
  h5::write_attr(g, "dof", static_cast<long long>(u.dof));
  h5::write_matrix(g, "jacobian", flat(u.jacobian), m, n, "1");
  h5::write_matrix(g, "sensitivity", flat(u.sensitivity), m, n, "1");
  h5::write_matrix(g, "covariance", flat(u.covariance), n, n, "");
  h5::write_matrix(g, "correlation", flat(u.correlation), n, n, "1");
  h5::write_doubles(g, "standard_error", vec(u.standard_error), "");
  h5::write_doubles(g, "relative_standard_error", vec(u.relative_standard_error), "1");
  h5::write_doubles(g, "singular_values", vec(u.singular_values), "1");
  h5::write_matrix(g, "singular_vectors", flat(u.singular_vectors), n, n, "1");
}

void write_calibration_group(hid_t file, const Model& model, const CalibrationResult& r) {
  const auto& spec = model.spec();
  h5::Handle cal = h5::create_group(file, "calibration");
  const std::time_t t = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  h5::write_attr(cal, "name", spec.name);
  h5::write_attr(cal, "description", spec.description);
  h5::write_attr(cal, "calibration_file", spec.file);
  h5::write_attr(cal, "calibration", spec.canonical.dump());
  h5::write_attr(cal, "calibration_hash", spec.hash);
  h5::write_attr(cal, "base_file", spec.base_file);
  h5::write_attr(cal, "reference_source", spec.reference_source);
  h5::write_attr(cal, "reference_hash", spec.reference_hash);
  h5::write_attr(cal, "nlopt_version", nlopt_version_text());
  h5::write_attr(cal, "algorithm", spec.optimizer.algorithm);
  h5::write_attr(cal, "local_algorithm", spec.optimizer.local_algorithm);
  h5::write_attr(cal, "toolkit_version", std::string(toolkit_version));
  h5::write_attr(cal, "git_sha", std::string(git_sha()));
  h5::write_attr(cal, "model_version", std::string(studies::kModelVersion));
  h5::write_attr(cal, "created", std::string(when));
  studies::write_run_provenance(cal);
  h5::write_attr(cal, "parameters", parameters_json(spec).dump());
  h5::write_attr(cal, "result", result_json(model, r).dump());
  write_evaluations(cal, model, r);
  write_observations(cal, model, r);
  write_uncertainty(cal, r);
  h5::Handle best = h5::create_group(cal, "best");
  if (r.best_start >= 0) {
    h5::write_doubles(best, "values", r.best.values, "");
    h5::write_doubles(best, "unit", r.best.unit, "1");
    h5::write_attr(best, "objective", r.best.objective);
    h5::write_attr(best, "chi2", r.best.chi2);
    h5::write_attr(best, "start", static_cast<long long>(r.best_start));
  }
  if (!r.slices.empty()) {
    h5::Handle sl = h5::create_group(cal, "slices");
    for (const auto& s : r.slices) {
      h5::Handle one = h5::create_group(sl, s.parameter);
      h5::write_doubles(one, "values", s.values, "");
      h5::write_doubles(one, "objective", s.objective, "1");
    }
  }
}

}  // namespace

json result_json(const Model& model, const CalibrationResult& r) {
  const auto& spec = model.spec();
  json params = json::array();
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const auto& p = spec.parameters[i];
    json e{{"name", p.name}, {"unit", p.unit.empty() ? "SI" : p.unit}};
    if (r.best_start >= 0) e["value"] = r.best.values[i];
    if (r.uncertainty.computed) {
      e["standard_error"] = r.uncertainty.standard_error(static_cast<int>(i));
      e["relative_standard_error"] = r.uncertainty.relative_standard_error(static_cast<int>(i));
    }
    params.push_back(e);
  }
  json starts = json::array();
  for (const auto& s : r.starts)
    starts.push_back({{"stop_reason", s.stop_reason}, {"evaluations", s.evaluations}, {"best", s.best}});
  json out{{"calibration", spec.name},
           {"algorithm", spec.optimizer.algorithm},
           {"parameters", params},
           {"objective", r.best_start >= 0 ? json(r.best.objective) : json(nullptr)},
           {"chi2", r.best_start >= 0 ? json(r.best.chi2) : json(nullptr)},
           {"best_start", r.best_start},
           {"starts", starts},
           {"evaluations", r.records.size()},
           {"cases_solved", r.cases_solved},
           {"cases_reused", r.cases_reused},
           {"interrupted", r.interrupted},
           {"elapsed_s", r.elapsed},
           {"warnings", r.uncertainty.warnings}};
  if (!r.failure.empty()) out["failure"] = r.failure;
  if (r.uncertainty.computed) {
    json corr = json::array();
    for (int i = 0; i < r.uncertainty.correlation.rows(); ++i) {
      json row = json::array();
      for (int j = 0; j < r.uncertainty.correlation.cols(); ++j) {
        const double c = r.uncertainty.correlation(i, j);
        row.push_back(std::isfinite(c) ? json(c) : json(nullptr));
      }
      corr.push_back(row);
    }
    out["correlation"] = corr;
    out["singular_values"] = vec(r.uncertainty.singular_values);
    out["covariance_scale"] = r.uncertainty.scale;
  }
  return out;
}

void write_results(Model& model, const CalibrationResult& r) {
  const std::string path = model.store().path();
  if (r.best_start >= 0) model.store().assemble(model.manifest_at_unit(r.best.unit));
  const std::string tmp = path + ".calibrating.tmp";
  // the assembled file of the best evaluation's cases, with /calibration added; without a best, /calibration alone
  const bool assembled = r.best_start >= 0 && fs::exists(path);
  studies::write_file_atomically(
      path, tmp, [&](hid_t f) { write_calibration_group(f, model, r); }, assembled ? path : "");
}

}  // namespace toughness::calibration

#include "pd/pd_run.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "campaign/h5.hpp"
#include "campaign/provenance.hpp"
#include "campaign/result_store.hpp"
#include "input/diagnostics.hpp"
#include "output/field_export.hpp"
#include "pd/sph_point_forces.hpp"
#include "specimens/sph_grid.hpp"
#if TOUGHNESS_HAVE_CUDA
#include "cuda/pd_device.hpp"
#endif
#include "specimens/kfield.hpp"
#include "toughness/build_info.hpp"

namespace toughness::studies {

namespace pd = toughness::peridynamics;

namespace {

std::vector<std::int32_t> region_points(const PdInput& in, const pd::PdModel& m, const std::string& name) {
  if (name.empty() || name == "all") {
    std::vector<std::int32_t> all(m.size());
    for (std::size_t i = 0; i < m.size(); ++i) all[i] = static_cast<std::int32_t>(i);
    return all;
  }
  const PdRegion& r = *in.region(name);
  std::vector<std::int32_t> out;
  for (std::size_t i = 0; i < m.size(); ++i)
    if (r.contains(m.x[i], m.y[i], m.z[i])) out.push_back(static_cast<std::int32_t>(i));
  return out;
}

std::string fmt_seconds(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4g s", t);
  return buf;
}

std::string now_iso() {
  const auto t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

/// What run_pd measures on the way, for the summary.
/// The fields at one recorded step, kept for the results file's /snapshots.
struct Snapshot {
  std::size_t step = 0;
  double time = 0.0;                 ///< Verlet: the time [s]; ADR: the load step
  std::vector<double> displacement;  ///< n x 3, row-major
  std::vector<double> damage;
};

/// A Field3 as an n x 3 row-major matrix (zeros for the components a 2D grid lacks).
std::vector<double> interleaved(const pd::Field3& f, int dim) {
  const std::size_t n = f[0].size();
  std::vector<double> out(3 * n, 0.0);
  for (int c = 0; c < dim; ++c)
    for (std::size_t i = 0; i < n; ++i) out[3 * i + static_cast<std::size_t>(c)] = f[static_cast<std::size_t>(c)][i];
  return out;
}

struct PdRunStats {
  std::size_t precut = 0;            ///< bonds cut by the pre-cracks
  double s0 = 0.0;                   ///< critical stretch
  double dt_stable = 0.0, dt = 0.0;  ///< stable and used time step (0: ADR)
  std::size_t force_evaluations = 0;
  double run_seconds = 0.0;
  int threads = 1;
};

/// The grid with its holes, no-fail regions and pre-cracks; `precut` gets the bonds the pre-cracks cut.
pd::PdModel build_model(const PdInput& in, std::size_t& precut) {
  std::vector<const PdRegion*> holes;
  for (const auto& name : in.remove) holes.push_back(in.region(name));
  pd::PdModel model;
  try {
    model = pd::build_grid(in.grid, [&](double x, double y, double z) {
      for (const auto* h : holes)
        if (h->contains(x, y, z)) return false;
      return true;
    });
  } catch (const std::invalid_argument& e) {
    throw InputError({{in.file, "/grid", "a grid with points", e.what()}});
  }
  if (in.surface_correction) {
    if (in.model != "pmb")
      throw InputError({{in.file, "/grid/surface_correction",
                         in.model == "lps" ? "false for LPS (its weighted volume already is the discrete one)"
                                           : "false for SPH (its corrected gradients already hold at surfaces)",
                         "true"}});
    pd::apply_pmb_surface_correction(model);
  }
  for (const auto& name : in.no_fail)
    for (auto i : region_points(in, model, name)) model.no_fail[static_cast<std::size_t>(i)] = 1;
  precut = 0;
  for (const auto& c : in.precracks)
    precut += c.plane ? pd::cut_parallelogram(model, c.a, c.b, c.c)
                      : pd::cut_segment(model, {c.a[0], c.a[1]}, {c.b[0], c.b[1]});

  return model;
}

/// The material law of the input, and its critical stretch s0.
pd::PdLaw make_law(const PdInput& in, const pd::PdModel& model, double& s0) {
  pd::PdLaw law;
  if (in.model == "pmb") {
    auto p = pd::PmbLaw::from_moduli(in.grid.dim, in.youngs_modulus, model.delta, model.thickness, in.fracture_energy);
    if (in.critical_stretch) p.s0 = *in.critical_stretch;
    s0 = p.s0;
    law = p;
  } else {
    auto l = pd::LpsLaw::from_moduli(in.grid.dim, in.youngs_modulus, in.poisson_ratio, model.delta, in.fracture_energy,
                                     in.influence);
    if (in.critical_stretch) l.s0 = *in.critical_stretch;
    s0 = l.s0;
    law = l;
  }
  return law;
}

/// Whether every displacement and velocity is finite (a run with absurd moduli or time step is not).
bool finite_state(const pd::Simulation& sim, int dim) {
  for (int c = 0; c < dim; ++c)
    for (const auto* f : {&sim.u[c], &sim.v[c]})
      for (double x : *f)
        if (!std::isfinite(x)) return false;
  return true;
}

/// The force field of the input's model on the grid: a peridynamic law, or the SPH solid (no failure:
/// s0 is infinite).
std::unique_ptr<pd::PointForces> make_forces(const PdInput& in, pd::PdModel& model, double& s0) {
  if (in.model != "sph") return std::make_unique<pd::ForceModel>(model, make_law(in, model, s0));
  s0 = INFINITY;
  specimens::SphOptions o = in.sph;
  o.poisson_ratio = in.poisson_ratio;
  std::optional<SphCohesive> cohesive;
  if (!in.cohesive_lines.empty()) cohesive = SphCohesive{in.cohesive_lines, in.fracture_energy, in.cohesive_strength};
  const auto law = o.law(in.youngs_modulus, in.grid.dim);
  if (cohesive) {
    try {
      (void)specimens::cohesive_pair_law(law, model.dx, model.thickness, cohesive->strength, cohesive->G0);
    } catch (const std::invalid_argument& e) {
      throw InputError({{in.file, "/material/cohesive_strength",
                         "a strength at which a pair softens before it separates (2 M G0 / sigma_c^2 > dx, M = "
                         "lambda + 2 mu)",
                         e.what()}});
    }
  }
  try {
    return std::make_unique<SphPointForces>(model, law, in.sph.smoothing_factor * model.dx, cohesive);
  } catch (const std::invalid_argument& e) {  // a particle without a gradient, or lines that hold no pair
    const bool lines = std::string(e.what()).find("cohesive") != std::string::npos;
    throw InputError(
        {{in.file, lines ? "/cohesive_lines" : "/material/smoothing_factor",
          lines ? "lines that cross pairs of neighbouring particles" : "a support that gives every particle a gradient",
          e.what()}});
  }
}

/// The boundary conditions on the grid; a region that holds no point is a problem in `late`.
std::vector<pd::PrescribedMotion> prescribed_motions(const PdInput& in, const pd::PdModel& model,
                                                     std::vector<Diagnostic>& late) {
  std::vector<pd::PrescribedMotion> prescribed;
  for (std::size_t k = 0; k < in.conditions.size(); ++k) {
    const auto& c = in.conditions[k];
    pd::PrescribedMotion p;
    p.name = c.region;
    p.points = region_points(in, model, c.region);
    if (p.points.empty())
      late.push_back({in.file, "/boundary_conditions/" + std::to_string(k) + "/region", "a region holding grid points",
                      "region \"" + c.region + "\" holds none"});
    p.kind = c.kind;
    p.active = c.active;
    p.value = c.value;
    p.ramp_time = c.ramp_time;
    if (c.k_field) {
      // The material's isotropic crack-tip field in the crack's frame, turned back to the grid's axes.
      const bool strain = in.grid.dim == pd::Dimension::plane_strain;
      const double ca = std::cos(c.crack_angle), sa = std::sin(c.crack_angle);
      for (auto i32 : p.points) {
        const auto i = static_cast<std::size_t>(i32);
        const double X = model.x[i] - c.tip[0], Y = model.y[i] - c.tip[1];
        const double xl = ca * X + sa * Y, yl = -sa * X + ca * Y;
        double ul = 0.0, vl = 0.0;
        specimens::williams_displacement(in.youngs_modulus, in.poisson_ratio, strain, c.KI, c.KII, std::hypot(xl, yl),
                                         std::atan2(yl, xl), ul, vl);
        p.point_values.push_back({ca * ul - sa * vl, sa * ul + ca * vl, 0.0});
      }
    }
    prescribed.push_back(p);
  }
  return prescribed;
}

/// The observed regions and the crack observer; a region that holds no point is a problem in `late`.
pd::Observers observers(const PdInput& in, const pd::PdModel& model, std::vector<Diagnostic>& late) {
  pd::Observers obs;
  for (std::size_t k = 0; k < in.observe.size(); ++k) {
    pd::ObservedRegion r{in.observe[k], region_points(in, model, in.observe[k])};
    if (r.points.empty())
      late.push_back({in.file, "/observe/regions/" + std::to_string(k), "a region holding grid points",
                      "region \"" + r.name + "\" holds none"});
    obs.regions.push_back(r);
  }
  obs.crack_direction = in.crack_direction;
  obs.crack_damage_threshold = in.crack_damage_threshold;

  return obs;
}

/// The Verlet time step (0 for ADR), after the stable step's checks (problems to `late`).
double time_step(const PdInput& in, double dt_stable, std::vector<Diagnostic>& late) {
  // a modulus near the largest double (or a density near the smallest) overflows the bond stiffness:
  // no stable step exists, and the energies would be NaN
  if (!(dt_stable > 0.0 && std::isfinite(dt_stable)))
    late.push_back({in.file, "/material", "moduli and density with a positive, finite stable time step",
                    "a stable time step of " + fmt_seconds(dt_stable) + " (the bond stiffness overflows)"});
  double dt = 0.0;
  if (in.integrator == "verlet") {
    dt = in.time_step ? *in.time_step : in.safety_factor * dt_stable;
    if (in.time_step && *in.time_step > dt_stable && !in.allow_unstable_time_step)
      late.push_back(
          {in.file, "/run/time_step",
           "a step at most the stable one, " + fmt_seconds(dt_stable) + " (or \"allow_unstable_time_step\": true)",
           fmt_seconds(*in.time_step)});
  }

  return dt;
}

/// The initial velocities: uniform, or linear in the position about an origin.
void set_initial_velocities(const PdInput& in, const pd::PdModel& model, pd::Simulation& sim) {
  for (const auto& iv : in.initial_velocities) {
    const auto pts = region_points(in, model, iv.region);
    for (auto i32 : pts) {
      const auto i = static_cast<std::size_t>(i32);
      const double X[3] = {model.x[i] - iv.origin[0], model.y[i] - iv.origin[1], model.z[i] - iv.origin[2]};
      for (int a = 0; a < model.spatial_dim(); ++a) {
        double v = iv.value[a];
        if (iv.linear)
          for (int b = 0; b < model.spatial_dim(); ++b) v += iv.gradient[a][b] * X[b];
        sim.v[a][i] = v;
      }
    }
  }
}

/// The run's summary: model and grid, the integrator's work, the final energies, damage and peak reactions.
json pd_summary(const PdInput& in, const PdRunOptions& opt, const pd::PdModel& model, const pd::History& h,
                const pd::Observers& obs, const PdRunStats& st) {
  const std::size_t slots = model.bond_slots();
  json summary = {{"name", in.name},
                  {"model", in.model},
                  {"dimension", pd::dimension_name(in.grid.dim)},
                  {"points", model.size()},
                  {"bonds", model.bond_slots() / 2},
                  {"bonds_cut_by_precracks", st.precut},
                  {"horizon", model.delta},
                  {"critical_stretch", std::isfinite(st.s0) ? json(st.s0) : json(nullptr)},
                  {"stable_time_step", st.dt_stable},
                  {"integrator", in.integrator},
                  {"force_evaluations", st.force_evaluations},
                  {"broken_bonds", pd::broken_bonds(model)},
                  {"final_kinetic_energy", h.column("kinetic_energy").back()},
                  {"final_strain_energy", h.column("strain_energy").back()},
                  {"max_damage", h.column("max_damage").back()},
                  {"run_seconds", st.run_seconds},
                  {"ns_per_bond_visit",
                   slots > 0 && st.force_evaluations > 0
                       ? 1e9 * st.run_seconds / (static_cast<double>(slots) * static_cast<double>(st.force_evaluations))
                       : 0.0},
                  {"threads", st.threads},
                  {"output", opt.output}};
  if (in.integrator == "verlet") {
    summary["time_step"] = st.dt;
    summary["steps"] = in.verlet.steps;
    summary["end_time"] = h.column("time").back();
  } else {
    double conv = 1.0;
    for (double c : h.column("converged")) conv = std::min(conv, c);
    summary["all_steps_converged"] = conv == 1.0;
  }
  for (const auto& r : obs.regions)
    for (const char* ax : {"x", "y", "z"}) {
      const std::string col = r.name + "/reaction_" + ax;
      if (!h.has(col)) continue;
      double peak = 0.0;
      for (double v : h.column(col)) peak = std::abs(v) > std::abs(peak) ? v : peak;
      summary["peak_reaction"][r.name][ax] = peak;
    }

  return summary;
}

/// The results file, written beside the output and renamed into place complete.
/// The grid's points (n x 3) and vertex cells beside the per-component fields, for XDMF readers.
void write_point_grid(hid_t g, const pd::PdModel& model) {
  const std::size_t n = model.size();
  std::vector<double> xyz(3 * n, 0.0);
  std::vector<std::int64_t> vertex(n);
  for (std::size_t i = 0; i < n; ++i) {
    xyz[3 * i] = model.x[i];
    xyz[3 * i + 1] = model.y[i];
    if (model.spatial_dim() == 3) xyz[3 * i + 2] = model.z[i];
    vertex[i] = static_cast<std::int64_t>(i);
  }
  h5::write_matrix(g, "points", xyz, n, 3, "m");
  h5::write_index_matrix(g, "vertex", vertex, n, 1);
}

void write_snapshots(hid_t f, const std::vector<Snapshot>& snaps) {
  auto g = h5::create_group(f, "snapshots");
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    auto s = h5::create_group(g, std::to_string(k));
    h5::write_attr(s, "step", static_cast<long long>(snaps[k].step));
    h5::write_attr(s, "time", snaps[k].time);
    h5::write_matrix(s, "displacement", snaps[k].displacement, snaps[k].damage.size(), 3, "m");
    h5::write_doubles(s, "damage", snaps[k].damage, "");
  }
}

void write_pd_results(const PdInput& in, const PdRunOptions& opt, const json& summary, const pd::History& h,
                      const pd::PdModel& model, const pd::Simulation& sim, pd::PointForces& forces,
                      const core::Exec& exec, const std::vector<Snapshot>& snaps) {
  const std::vector<double> phi = pd::damage(model);
  write_file_atomically(opt.output, opt.output + ".writing." + std::to_string(::getpid()), [&](hid_t f) {
    h5::write_attr(f, "toolkit_version", std::string(toolkit_version));
    h5::write_attr(f, "git_sha", std::string(git_sha()));
    h5::write_attr(f, "created", now_iso());
    h5::write_attr(f, "kind", std::string("peridynamics"));
    write_run_provenance(f);
    h5::write_attr(f, "input", in.resolved.dump(2));
    {
      auto s = h5::create_group(f, "summary");
      h5::write_attr(s, "json", summary.dump());
      for (const auto& [k, v] : summary.items()) {
        if (v.is_number())
          h5::write_attr(s, k, v.get<double>());
        else if (v.is_string())
          h5::write_attr(s, k, v.get<std::string>());
      }
    }
    {
      auto g = h5::create_group(f, "history");
      for (const auto& name : h.names()) {
        const auto slash = name.find('/');
        if (slash == std::string::npos) {
          h5::write_doubles(g, name, h.column(name), h.unit(name));
          continue;
        }
        const std::string grp = name.substr(0, slash);
        if (!h5::exists(g, grp)) h5::create_group(g, grp);
        auto sub = h5::open_group(g, grp);
        h5::write_doubles(sub, name.substr(slash + 1), h.column(name), h.unit(name));
      }
    }
    if (in.write_fields) {
      auto g = h5::create_group(f, "fields");
      h5::write_doubles(g, "x", model.x, "m");
      h5::write_doubles(g, "y", model.y, "m");
      if (model.spatial_dim() == 3) h5::write_doubles(g, "z", model.z, "m");
      const char* ax[3] = {"x", "y", "z"};
      for (int c = 0; c < model.spatial_dim(); ++c) {
        h5::write_doubles(g, std::string("u") + ax[c], sim.u[c], "m");
        h5::write_doubles(g, std::string("v") + ax[c], sim.v[c], "m/s");
      }
      h5::write_doubles(g, "damage", phi, "");
      h5::write_doubles(g, "energy_density", forces.energy_density(exec, sim.u), "J/m^3");
      write_point_grid(g, model);
      h5::write_matrix(g, "displacement", interleaved(sim.u, model.spatial_dim()), model.size(), 3, "m");
      h5::write_matrix(g, "velocity", interleaved(sim.v, model.spatial_dim()), model.size(), 3, "m/s");
      h5::write_attr(g, "time", h.column("time").back());
      h5::write_attr(g, "step", h.column("step").back());
      write_snapshots(f, snaps);
    }
  });
  if (in.write_fields) write_pd_xdmf(opt.output, xdmf_path_for(opt.output));
}

}  // namespace

json run_pd(const PdInput& in, const PdRunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Diagnostic> late;  // problems only the built model reveals
  PdRunStats st;
  pd::PdModel model = build_model(in, st.precut);
  const std::unique_ptr<pd::PointForces> owned = make_forces(in, model, st.s0);
  pd::PointForces& forces = *owned;
  const std::vector<pd::PrescribedMotion> prescribed = prescribed_motions(in, model, late);
  std::vector<pd::BodyForce> body;
  for (const auto& b : in.body_forces)
    body.push_back(
        {b.region.empty() || b.region == "all" ? std::vector<std::int32_t>{} : region_points(in, model, b.region),
         b.value});
  const pd::Observers obs = observers(in, model, late);
  st.dt_stable = forces.stable_time_step(in.density);
  st.dt = time_step(in, st.dt_stable, late);
  if (!late.empty()) throw InputError(late);

  pd::Simulation sim(forces, in.density, prescribed, body, obs);
  set_initial_velocities(in, model, sim);
  const core::Exec exec{core::Backend::host, opt.threads};
  st.threads = core::host_threads(exec);
  if (opt.progress)
    std::cerr << in.name << ": " << model.size() << " points, " << model.bond_slots() / 2 << " bonds (" << st.precut
              << " cut by pre-cracks), "
              << (in.integrator == "verlet" ? "Verlet dt = " + fmt_seconds(st.dt) : std::string("ADR")) << ", "
              << st.threads << " thread(s)\n";
  auto last = std::chrono::steady_clock::now();
  std::vector<Snapshot> snaps;
  pd::Progress progress = [&](std::size_t done, std::size_t total, const std::string& msg) {
    if (in.snapshots_every > 0 && done % in.snapshots_every == 0)
      snaps.push_back({done, in.integrator == "verlet" ? static_cast<double>(done) * st.dt : static_cast<double>(done),
                       interleaved(sim.u, model.spatial_dim()), pd::damage(model)});
    if (!opt.progress) return;
    const auto now = std::chrono::steady_clock::now();
    if (done != total && std::chrono::duration<double>(now - last).count() < 2.0 && in.integrator == "verlet") return;
    last = now;
    std::cerr << "  " << (in.integrator == "verlet" ? "step " : "load step ") << done << "/" << total
              << (msg.empty() ? "" : ": " + msg) << ", broken bonds " << pd::broken_bonds(model) << "\n";
  };
  const auto t_run = std::chrono::steady_clock::now();
  pd::History h;
  if (in.integrator == "verlet") {
    pd::VerletOptions vo = in.verlet;
    vo.dt = st.dt;
#if TOUGHNESS_HAVE_CUDA
    h = in.device == "cuda" ? pd::cuda::run_verlet(sim, vo, progress) : sim.run_verlet(exec, vo, progress);
#else
    h = sim.run_verlet(exec, vo, progress);
#endif
    st.force_evaluations = vo.steps + 1;
  } else {
#if TOUGHNESS_HAVE_CUDA
    h = in.device == "cuda" ? pd::cuda::run_adr(sim, in.adr, progress) : sim.run_adr(exec, in.adr, progress);
#else
    h = sim.run_adr(exec, in.adr, progress);
#endif
    for (double it : h.column("iterations")) st.force_evaluations += static_cast<std::size_t>(it) + 1;
  }
  st.run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_run).count();
  if (!finite_state(sim, model.spatial_dim()))
    throw InputError(
        {{in.file, "/material",
          in.integrator == "verlet"
              ? "moduli, density and a time step (" + fmt_seconds(st.dt) + ") whose run stays finite: check their units"
              : std::string("moduli whose relaxation stays finite: check their units"),
          "non-finite displacements or velocities at the end of the run; no results were written"}});
  json summary = pd_summary(in, opt, model, h, obs, st);
  write_pd_results(in, opt, summary, h, model, sim, forces, exec, snaps);
  summary["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

bool is_pd_results(const std::string& path) {
  h5::QuietErrors quiet;
  h5::Handle f = h5::try_open_file_read(path);
  return f.valid() && h5::read_attr_string(f, "kind").value_or("") == "peridynamics";
}

json read_pd_results(const std::string& path) {
  h5::QuietErrors quiet;
  h5::Handle f = h5::open_file_read(path);
  json out;
  for (const char* k : {"toolkit_version", "git_sha", "created"})
    out["provenance"][k] = h5::read_attr_string(f, k).value_or("");
  out["summary"] = json::parse(h5::read_attr_string(h5::open_group(f, "summary"), "json").value_or("{}"));
  h5::Handle history = h5::open_group(f, "history");
  for (const auto& name : h5::member_names(history)) {
    h5::Handle sub(H5Gopen2(history, name.c_str(), H5P_DEFAULT));  // a group of histories, or one history
    if (!sub.valid()) {
      out["history"][""][name] = h5::read_doubles(history, name).size();
      continue;
    }
    for (const auto& leaf : h5::member_names(sub)) out["history"][name][leaf] = h5::read_doubles(sub, leaf).size();
  }
  return out;
}

}  // namespace toughness::studies

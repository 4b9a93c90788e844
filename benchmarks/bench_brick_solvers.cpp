// Brick-and-mortar solver benchmarks (results in BENCHMARKS.md). Prints tables; ratios are measured in
// one run on one machine.
//   elastic  N...   Newton on an elastic SENT of N bricks: time per iteration (assembly, factorisation)
//                   and total, Eigen SimplicialLLT vs CHOLMOD supernodal
//   compare  N      one equilibrium of a cohesive SENT just before initiation (damaged joints ahead of the
//                   crack): Newton, FIRE and Monte Carlo from the same start to the same energy (Newton's
//                   minimum + 1e-6 relative), each capped in time
//   ramp     N...   a cohesive SENT loaded to first failure ahead of the pre-crack with Newton
// Run: ./build/benchmarks/bench_brick_solvers elastic 10000 100000 300000
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "brick_mortar/assembly.hpp"
#include "brick_mortar/laws/bilinear_cohesive.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "brick_mortar/load_ramp.hpp"
#include "brick_mortar/monte_carlo.hpp"
#include "core/minimize.hpp"
#include "specimens/sent.hpp"

using namespace toughness;
using namespace toughness::brick_mortar;

namespace {

const Architecture kArch{5e-6, 0.5e-6, 25e-9, 25e-9, 0.5};
const LinearElasticMortar kElastic = LinearElasticMortar::from_moduli(4e9, 0.35, 25e-9);
constexpr double kStrength = 100e6, kGamma = 0.2;

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

/// SENT with about `bricks` bricks, W = 2.5 H, a/W = 0.3.
specimens::BrickSpecimen specimen(int bricks) {
  // bricks ~ (W / P) (H / pitch) with W = 2.5 H
  const double H = std::sqrt(bricks * kArch.period() * kArch.row_pitch() / 2.5);
  return specimens::build_sent(kArch, {2.5 * H, H, 1e-6, 0.3 * 2.5 * H});
}

LoadPattern load_of(const specimens::BrickSpecimen& s, double opening) { return specimens::sent_load_pattern(s, opening); }

core::Exec exec_all() { return {core::Backend::host, core::available_threads()}; }

void elastic(int bricks) {
  const auto s = specimen(bricks);
  for (auto backend : {core::CholeskyBackend::eigen, core::CholeskyBackend::cholmod}) {
    if (backend == core::CholeskyBackend::cholmod && !core::cholmod_available()) continue;
    if (const char* only = std::getenv("BENCH_CHOLESKY"))  // "eigen" or "cholmod": only that backend
      if (std::string(only) != (backend == core::CholeskyBackend::eigen ? "eigen" : "cholmod")) continue;
    BrickSystem<LinearElasticMortar> sys(s.lattice, {kElastic, kElastic}, 2, 1e-6, exec_all());
    // an opening that gives mortar strains of ~1e-3: the rotations make the problem (mildly) nonlinear
    const auto load = load_of(s, 1e-3 * s.lattice.height * kArch.bed_thickness / kArch.row_pitch());
    std::vector<double> q(sys.num_dofs(), 0.0);
    for (std::size_t i = 0; i < load.dofs.size(); ++i) q[static_cast<std::size_t>(load.dofs[i])] = load.unit_values[i];
    const auto fx = core::FixedDofs::from_list(q.size(), load.dofs);
    core::MinimizeOptions o;
    o.force_tolerance = 1e-8;
    o.cholesky = backend;
    const double t0 = now();
    Eigen::SparseMatrix<double> K = sys.hessian(q.data());
    const double t1 = now();
    sys.hessian_values(q.data(), K);
    const double t_assemble = now() - t1;
    (void)t0;
    const auto st = core::newton(sys, fx, q, o);
    std::printf("elastic  %8zu bricks %9zu dofs  %-18s  %2d iterations  assembly %7.3f s  factorise %7.3f s/it  "
                "per iteration %7.3f s  total %7.3f s  converged %d\n",
                sys.num_bricks(), sys.num_dofs(), backend == core::CholeskyBackend::eigen ? "eigen-simplicial" : "cholmod-supernodal",
                st.iterations, t_assemble, st.seconds_factorizing / std::max(1, st.factorizations),
                st.seconds / std::max(1, st.iterations), st.seconds, st.converged);
    std::fflush(stdout);
  }
}

template <class Sys>
void damage_ahead(Sys& sys, const specimens::BrickSpecimen& s, const BilinearCohesiveMortar& law) {
  // joints of the crack line within 5 bricks ahead of the tip: partly damaged (kappa = 0.2 d_f)
  auto st = sys.state();
  const auto& F = s.lattice.interfaces;
  for (std::size_t k = 0; k < sys.num_interfaces(); ++k) {
    const auto li = static_cast<std::size_t>(sys.lattice_interface(k));
    const double xm = 0.5 * (F.x0[li] + F.x1[li]);
    if (F.kind[li] == JointKind::bed && s.lattice.bricks.row[static_cast<std::size_t>(F.a[li])] == s.crack_line_row &&
        xm > s.crack_length && xm < s.crack_length + 5 * kArch.period())
      for (int p = 0; p < sys.gauss_points(); ++p) st[static_cast<std::size_t>(sys.gauss_points()) * k + static_cast<std::size_t>(p)].a = 0.2 * law.env.df;
  }
  sys.set_state(st);
}

void compare(int bricks, double cap) {
  const auto s = specimen(bricks);
  const auto law = make_bilinear(kElastic, kStrength, kGamma);
  BrickSystem<BilinearCohesiveMortar> sys(s.lattice, {law, law}, 2, 1e-6, exec_all());
  damage_ahead(sys, s, law);
  // the opening where the tip joint reaches about half its strength in the linear solution, scaled
  const auto load = load_of(s, 0.1 * law.env.d0 * s.lattice.rows);  // below the peak: a stable equilibrium
  // common start: the linearised (elastic) solution for the grip opening, as the load ramp predicts it
  const std::vector<double> zero(sys.num_dofs(), 0.0);
  std::vector<double> dc(sys.num_dofs(), 0.0), q0;
  for (std::size_t i = 0; i < load.dofs.size(); ++i) dc[static_cast<std::size_t>(load.dofs[i])] = load.unit_values[i];
  const auto fx = core::FixedDofs::from_list(zero.size(), load.dofs);
  core::NewtonWorkspace ws;
  core::tangent_predictor(sys, fx, zero, dc, ws, q0);
  {
    std::vector<double> g0(q0.size());
    const double e0 = sys.gradient(q0.data(), g0.data());
    double gm = 0;
    for (double v : g0) gm = std::max(gm, std::fabs(v));
    std::printf("compare  opening %.3e m, start energy %.3e J (gradient: %.3e J, max |g| %.3e)\n", load.unit_displacement,
                sys.energy(q0.data()), e0, gm);
  }
  core::MinimizeOptions tight;
  tight.force_tolerance = 1e-11;
  std::vector<double> qn = q0;
  const auto ref = core::newton(sys, fx, qn, tight);
  std::printf("compare  reference Newton: %d iterations, converged %d, residual %.3e of reaction %.3e %s\n", ref.iterations,
              ref.converged, ref.residual, ref.reaction, ref.message.c_str());
  const double target = ref.energy * (1.0 + 1e-6);
  core::MinimizeOptions o;
  o.target_energy = target;
  o.force_tolerance = 0.0;
  o.max_iterations = 1 << 30;
  o.max_seconds = cap;
  std::vector<double> q1 = q0, q2 = q0, q3 = q0;
  const auto sn = core::newton(sys, fx, q1, o);
  const auto sf = core::fire(sys, fx, q2, o);
  const auto sm = monte_carlo(sys, fx, q3, o);
  auto row = [&](const char* name, const core::MinimizeStats& st, double E) {
    std::printf("compare  %8zu bricks  %-12s reached %d  %9d iterations  %10lld energy evals  %9.3f s  "
                "(E - E*)/E* = %.2e  time / Newton = %s%.0f\n",
                sys.num_bricks(), name, st.energy <= target, st.iterations, st.energy_evaluations, st.seconds,
                (E - ref.energy) / ref.energy, st.energy <= target ? "" : "> ", st.seconds / sn.seconds);
  };
  row("newton", sn, sn.energy);
  row("fire", sf, sf.energy);
  row("monte_carlo", sm, sm.energy);
  std::fflush(stdout);
}

void ramp(int bricks) {
  const double t0 = now();
  const auto s = specimen(bricks);
  const auto law = make_bilinear(kElastic, kStrength, kGamma);
  BrickSystem<BilinearCohesiveMortar> sys(s.lattice, {law, law}, 2, 1e-6, exec_all());
  const double t_build = now() - t0;
  RampOptions o;
  o.stop = StopAt::first_failure;
  o.lambda_max = 1.0;
  if (const char* dp = std::getenv("BENCH_PROGRESS_STEP")) o.max_progress_increment = std::atof(dp);
  if (const char* tol = std::getenv("BENCH_FORCE_TOL")) o.minimize.force_tolerance = std::atof(tol);
  // the default is the condensed region; BENCH_LOW_RANK=1 for the low-rank tangent, BENCH_FULL_NEWTON=1
  // to factorise the exact tangent at every iteration
  if (std::getenv("BENCH_LOW_RANK") || std::getenv("BENCH_FULL_NEWTON")) o.condensed = false;
  if (std::getenv("BENCH_FULL_NEWTON")) o.low_rank = false;
  if (const char* f = std::getenv("BENCH_REGION_FRACTION")) o.condensed_options.region_fraction = std::atof(f);
  if (const char* t = std::getenv("BENCH_LR_THRESHOLD")) o.low_rank_options.threshold = std::atof(t);
  if (const char* r = std::getenv("BENCH_LR_RANK")) o.low_rank_options.max_rank = std::atoi(r);
  if (std::getenv("BENCH_FIRE")) {
    o.minimizer = Minimizer::fire;
    o.minimize.max_iterations = 2000000;
  }
  if (const char* it = std::getenv("BENCH_INVERSE_ITERATIONS")) core::kInverseIterations = std::atoi(it);
  const auto load = load_of(s, 3.0 * law.env.df * std::sqrt(static_cast<double>(s.lattice.rows)));
  const auto r = run_load_ramp(sys, load, o);
  std::printf("ramp     %8zu bricks  build %6.2f s  ramp %7.2f s  steps %3zu  iterations %5lld  factorisations %5lld "
              "(%.2f s)  first failure at lambda %.4f (P %.4g N; peak %.4g N at lambda %.4f)  completed %d %s\n",
              sys.num_bricks(), t_build, r.seconds, r.steps.size() - 1, r.iterations, r.factorizations,
              r.seconds_factorizing, r.failures.empty() ? -1.0 : r.failures.front().lambda,
              r.first_failure_step > 0 ? r.steps[static_cast<std::size_t>(r.first_failure_step - 1)].reaction : 0.0,
              r.steps[static_cast<std::size_t>(r.peak_step)].reaction, r.steps[static_cast<std::size_t>(r.peak_step)].lambda,
              r.completed, r.message.c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s elastic|compare|ramp N... [--cap seconds]\n", argv[0]);
    return 2;
  }
  const std::string what = argv[1];
  double cap = 600.0;
  std::vector<int> sizes;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--cap" && i + 1 < argc) cap = std::atof(argv[++i]);
    else sizes.push_back(std::atoi(argv[i]));
  }
  std::printf("threads %d, CHOLMOD %s\n", core::available_threads(), core::cholmod_available() ? "yes" : "no");
  for (int n : sizes) {
    if (what == "elastic") elastic(n);
    else if (what == "compare") compare(n, cap);
    else if (what == "ramp") ramp(n);
  }
  return 0;
}

// Brick-and-mortar solver benchmarks (results in BENCHMARKS.md). Prints tables; ratios are measured in
// one run on one machine.
//   elastic  N...   Newton on an elastic SENT of N bricks: time per iteration (assembly, factorisation)
//                   and total, Eigen SimplicialLLT vs CHOLMOD supernodal
//   compare  N      one equilibrium of a cohesive SENT just before initiation (damaged joints ahead of the
//                   crack): Newton, FIRE and Monte Carlo from the same start to the same energy (Newton's
//                   minimum + 1e-6 relative), each capped in time; in a CUDA build with a device, also
//                   FIRE and Monte Carlo on the GPU (the seed's GPU Monte Carlo against Newton)
//   ramp     N...   a cohesive SENT loaded to first failure ahead of the pre-crack with Newton
//                   (BENCH_GAMMA for another work of fracture, BENCH_TANGENT for another method)
//   gamma-sweep N...  that ramp for Gamma = 0.2, 1, 5 J/m^2 (BENCH_GAMMAS to change) with each method
//                   (BENCH_TANGENTS, default "condensed,dense,sparse,full"; also low_rank), each run in a
//                   child process stopped at --cap seconds; a table of times and the ratio of condensed
//                   (its region dense or sparse by cost) to the fastest other
// Run: ./build/benchmarks/bench_brick_solvers elastic 10000 100000 300000
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "brick_mortar/assembly.hpp"
#include "brick_mortar/laws/bilinear_cohesive.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "brick_mortar/load_ramp.hpp"
#include "brick_mortar/monte_carlo.hpp"
#include "core/fire.hpp"
#include "core/minimize.hpp"
#include "core/trace.hpp"
#include "specimens/sent.hpp"
#if TOUGHNESS_BENCH_CUDA
#include "cuda/brick_device.hpp"
#endif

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

core::LoadPattern load_of(const specimens::BrickSpecimen& s, double opening) {
  return specimens::sent_load_pattern(s, opening);
}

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
    std::printf(
        "elastic  %8zu bricks %9zu dofs  %-18s  %2d iterations  assembly %7.3f s  factorise %7.3f s/it  "
        "per iteration %7.3f s  total %7.3f s  converged %d\n",
        sys.num_bricks(), sys.num_dofs(),
        backend == core::CholeskyBackend::eigen ? "eigen-simplicial" : "cholmod-supernodal", st.iterations, t_assemble,
        st.seconds_factorizing / std::max(1, st.factorizations), st.seconds / std::max(1, st.iterations), st.seconds,
        st.converged);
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
    if (F.kind[li] == JointKind::bed &&
        s.lattice.particles.row[static_cast<std::size_t>(F.a[li])] == s.crack_line_row && xm > s.crack_length &&
        xm < s.crack_length + 5 * kArch.period())
      for (int p = 0; p < sys.gauss_points(); ++p)
        st[static_cast<std::size_t>(sys.gauss_points()) * k + static_cast<std::size_t>(p)].a = 0.2 * law.env.df;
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
    std::printf("compare  opening %.3e m, start energy %.3e J (gradient: %.3e J, max |g| %.3e)\n",
                load.unit_displacement, sys.energy(q0.data()), e0, gm);
  }
  core::MinimizeOptions tight;
  tight.force_tolerance = 1e-11;
  std::vector<double> qn = q0;
  const auto ref = core::newton(sys, fx, qn, tight);
  std::printf("compare  reference Newton: %d iterations, converged %d, residual %.3e of reaction %.3e %s\n",
              ref.iterations, ref.converged, ref.residual, ref.reaction, ref.message.c_str());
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
    std::printf(
        "compare  %8zu bricks  %-12s reached %d  %9d iterations  %10lld energy evals  %9.3f s  "
        "(E - E*)/E* = %.2e  time / Newton = %s%.0f\n",
        sys.num_bricks(), name, st.energy <= target, st.iterations, st.energy_evaluations, st.seconds,
        (E - ref.energy) / ref.energy, st.energy <= target ? "" : "> ", st.seconds / sn.seconds);
  };
  row("newton", sn, sn.energy);
  row("fire", sf, sf.energy);
  row("monte_carlo", sm, sm.energy);
#if TOUGHNESS_BENCH_CUDA
  if (cuda::device_available()) {
    std::vector<double> q4 = q0, q5 = q0;
    const auto gf = cuda::fire(sys, fx, q4, o);
    row("fire-gpu", gf, gf.energy);
    const auto gm = cuda::monte_carlo(sys, fx, q5, o);
    row("mc-gpu", gm, gm.energy);
  }
#endif
  std::fflush(stdout);
}

/// A ramp method by name: condensed (the default: its region dense or sparse by cost), dense and sparse
/// (the condensed region held to one region solver), low_rank, full.
struct Method {
  Tangent tangent = Tangent::condensed;
  core::RegionSolver region = core::RegionSolver::automatic;
};
Method method_of(const std::string& name) {
  if (name == "dense") return {Tangent::condensed, core::RegionSolver::dense};
  if (name == "sparse") return {Tangent::condensed, core::RegionSolver::sparse};
  if (name == "low_rank") return {Tangent::low_rank};
  if (name == "full") return {Tangent::full};
  return {};
}

/// The cohesive SENT of about `bricks` bricks (work of fracture gamma) ramped to first failure with the
/// method `method`; t_build: the seconds to build the system.
RampResult ramp_run(int bricks, double gamma, Method method, double& t_build, std::size_t& n_bricks) {
  const double t0 = now();
  const auto s = specimen(bricks);
  const auto law = make_bilinear(kElastic, kStrength, gamma);
  BrickSystem<BilinearCohesiveMortar> sys(s.lattice, {law, law}, 2, 1e-6, exec_all());
  t_build = now() - t0;
  n_bricks = sys.num_bricks();
  RampOptions o;
  o.stop = StopAt::first_failure;
  o.lambda_max = 1.0;
  o.tangent = method.tangent;
  o.condensed_options.region_solver = method.region;
  if (const char* dp = std::getenv("BENCH_PROGRESS_STEP")) o.max_progress_increment = std::atof(dp);
  if (const char* tol = std::getenv("BENCH_FORCE_TOL")) o.minimize.force_tolerance = std::atof(tol);
  if (const char* f = std::getenv("BENCH_REGION_FRACTION")) o.condensed_options.region_fraction = std::atof(f);
  if (const char* t = std::getenv("BENCH_LR_THRESHOLD")) o.low_rank_options.threshold = std::atof(t);
  if (const char* r = std::getenv("BENCH_LR_RANK")) o.low_rank_options.max_rank = std::atoi(r);
  if (std::getenv("BENCH_FIRE")) {
    o.minimizer = Minimizer::fire;
    o.minimize.max_iterations = 2000000;
  }
  if (const char* it = std::getenv("BENCH_INVERSE_ITERATIONS")) o.minimize.inverse_iterations = std::atoi(it);
  const auto load = load_of(s, 3.0 * law.env.df * std::sqrt(static_cast<double>(s.lattice.rows)));
  return run_load_ramp(sys, load, o);
}

/// The load (reaction) of the last equilibrium before the first failure.
double initiation_load(const RampResult& r) {
  return r.first_failure_step > 0 ? r.steps[static_cast<std::size_t>(r.first_failure_step - 1)].reaction : 0.0;
}

void ramp(int bricks) {
  // the default method (condensed); BENCH_TANGENT=dense|sparse|low_rank|full for another
  const char* t = std::getenv("BENCH_TANGENT");
  double t_build = 0.0;
  std::size_t nb = 0;
  const char* gs = std::getenv("BENCH_GAMMA");  // J/m^2
  const auto r = ramp_run(bricks, gs ? std::atof(gs) : kGamma, method_of(t ? t : "condensed"), t_build, nb);
  std::printf(
      "ramp     %8zu bricks  build %6.2f s  ramp %7.2f s  steps %3zu  iterations %5lld  factorisations %5lld "
      "(%.2f s)  first failure at lambda %.4f (P %.4g N; peak %.4g N at lambda %.4f)  completed %d %s\n",
      nb, t_build, r.seconds, r.steps.size() - 1, r.iterations, r.factorizations, r.seconds_factorizing,
      r.failures.empty() ? -1.0 : r.failures.front().lambda, initiation_load(r),
      r.steps[static_cast<std::size_t>(r.peak_step)].reaction, r.steps[static_cast<std::size_t>(r.peak_step)].lambda,
      r.completed, r.message.c_str());
  std::fflush(stdout);
}

/// One gamma-sweep run in a child process (a run past the cap is killed): its result line, or empty.
struct SweepRun {
  bool finished = false;
  double seconds = 0.0, lambda = 0.0, P = 0.0;
  std::size_t bricks = 0;
  std::string message;
};

SweepRun sweep_run(int bricks, double gamma, const std::string& tangent, double cap) {
  int fd[2];
  SweepRun out;
  if (pipe(fd) != 0) return out;
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    double t_build = 0.0;
    std::size_t nb = 0;
    const auto r = ramp_run(bricks, gamma, method_of(tangent), t_build, nb);
    char line[512];
    const int len =
        std::snprintf(line, sizeof line, "%zu %.6f %.9g %.9g %d\n", nb, r.seconds,
                      r.failures.empty() ? -1.0 : r.failures.front().lambda, initiation_load(r), r.completed ? 1 : 0);
    if (write(fd[1], line, static_cast<std::size_t>(len)) != len) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  const double t0 = now();
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (now() - t0 > cap) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      out.message = "> cap";
      close(fd[0]);
      return out;
    }
    usleep(20000);
  }
  char buf[512] = {};
  const ssize_t got = read(fd[0], buf, sizeof buf - 1);
  close(fd[0]);
  int completed = 0;
  if (got > 0 &&
      std::sscanf(buf, "%zu %lf %lf %lf %d", &out.bricks, &out.seconds, &out.lambda, &out.P, &completed) == 5)
    out.finished = completed == 1;
  if (!out.finished) out.message = "did not reach the first failure";
  return out;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) v.push_back(item);
  return v;
}

void gamma_sweep(const std::vector<int>& sizes, double cap) {
  const char* g = std::getenv("BENCH_GAMMAS");
  const char* t = std::getenv("BENCH_TANGENTS");
  const auto gammas = split(g ? g : "0.2,1,5");
  const auto tangents = split(t ? t : "condensed,dense,sparse,full");
  std::printf("| bricks | Gamma (J/m^2) |");
  for (const auto& name : tangents) std::printf(" %s |", name.c_str());
  std::printf(" condensed / fastest other | first failure lambda (P, mN) |\n|---|---|");
  for (std::size_t i = 0; i < tangents.size() + 2; ++i) std::printf("---|");
  std::printf("\n");
  std::fflush(stdout);
  for (int n : sizes)
    for (const auto& gs : gammas) {
      std::vector<SweepRun> runs;
      for (const auto& name : tangents) runs.push_back(sweep_run(n, std::atof(gs.c_str()), name, cap));
      std::size_t nb = 0;
      double best_other = -1.0, t_cond = -1.0;
      std::string lambdas;
      for (std::size_t i = 0; i < runs.size(); ++i) {
        const auto& r = runs[i];
        if (r.bricks) nb = r.bricks;
        if (tangents[i] == "condensed") {
          if (r.finished) t_cond = r.seconds;
          continue;
        }
        if (r.finished && (best_other < 0.0 || r.seconds < best_other)) best_other = r.seconds;
      }
      std::printf("| %zu%s | %s |", nb ? nb : static_cast<std::size_t>(n), nb ? "" : " (requested)", gs.c_str());
      for (std::size_t i = 0; i < runs.size(); ++i) {
        const auto& r = runs[i];
        if (r.finished) {
          std::printf(" %.2f s |", r.seconds);
          char l[96];
          std::snprintf(l, sizeof l, "%s%s %.4f (%.3f)", lambdas.empty() ? "" : ", ", tangents[i].c_str(), r.lambda,
                        1e3 * r.P);
          lambdas += l;
        } else if (r.message == "> cap") {
          std::printf(" > %.0f s |", cap);
        } else {
          std::printf(" failed |");
        }
      }
      if (t_cond >= 0.0 && best_other > 0.0)
        std::printf(" %.2f |", t_cond / best_other);
      else if (t_cond >= 0.0)
        std::printf(" < %.2f (every other > cap) |", t_cond / cap);
      else
        std::printf(" - |");
      std::printf(" %s |\n", lambdas.c_str());
      std::fflush(stdout);
    }
}

}  // namespace

int main(int argc, char** argv) {
  if (const char* topics = std::getenv("TOUGHNESS_TRACE"))  // the solvers' trace, as for the CLI
    toughness::core::set_trace(toughness::core::parse_trace_topics(topics));
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s elastic|compare|ramp|gamma-sweep N... [--cap seconds]\n", argv[0]);
    return 2;
  }
  const std::string what = argv[1];
  double cap = 600.0;
  std::vector<int> sizes;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--cap" && i + 1 < argc)
      cap = std::atof(argv[++i]);
    else
      sizes.push_back(std::atoi(argv[i]));
  }
  std::printf("threads %d, CHOLMOD %s\n", core::available_threads(), core::cholmod_available() ? "yes" : "no");
  if (what == "gamma-sweep") {
    gamma_sweep(sizes, cap);
    return 0;
  }
  for (int n : sizes) {
    if (what == "elastic")
      elastic(n);
    else if (what == "compare")
      compare(n, cap);
    else if (what == "ramp")
      ramp(n);
  }
  return 0;
}

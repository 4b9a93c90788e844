// Minimisers and the load ramp of the brick-and-mortar model: a single interface pulled apart dissipates
// exactly Gamma per unit area (and the external work balances stored + dissipated energy); Newton, FIRE
// and Monte Carlo reach the same equilibrium energy; the ramp locates the first failure at the crack tip;
// results do not depend on the thread count; a Monte Carlo move sees the whole system's energy change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <latch>
#include <thread>
#include <vector>

#include "brick_mortar/assembly.hpp"
#include "brick_mortar/laws/bilinear_cohesive.hpp"
#include "brick_mortar/laws/exponential_cohesive.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "brick_mortar/load_ramp.hpp"
#include "brick_mortar/monte_carlo.hpp"
#include "core/condensed_region.hpp"
#include "core/linear_solve.hpp"
#include "core/low_rank_tangent.hpp"
#include "core/minimize.hpp"
#include "specimens/sent.hpp"

using namespace toughness;
using namespace toughness::brick_mortar;

namespace {

const LinearElasticMortar kBed = LinearElasticMortar::from_moduli(4e9, 0.35, 25e-9);
const LinearElasticMortar kHead = LinearElasticMortar::from_moduli(4e9, 0.35, 25e-9);
constexpr double kStrength = 40e6, kGamma = 2.0;

/// Two bricks of length L, one above the other, joined by one bed interface of length l.
BrickLattice two_bricks(double L, double t, double h, double l) {
  BrickLattice lat;
  lat.arch = {L, t, h, h, 0.5};
  lat.rows = 2;
  lat.num_bricks = 2;
  lat.particles.cx = {0.5 * L, 0.5 * L};
  lat.particles.cy = {0.5 * t, 1.5 * t + h};
  lat.particles.length = {L, L};
  lat.particles.thickness = {t, t};
  lat.particles.row = {0, 1};
  lat.particles.parent = {0, 1};
  auto& F = lat.interfaces;
  const double x0 = 0.5 * (L - l), x1 = 0.5 * (L + l);
  F.a = {0};
  F.b = {1};
  F.kind = {JointKind::bed};
  F.length = {l};
  F.ra0x = {x0 - 0.5 * L};
  F.ra0y = {0.5 * t};
  F.ra1x = {x1 - 0.5 * L};
  F.ra1y = {0.5 * t};
  F.rb0x = {x0 - 0.5 * L};
  F.rb0y = {-0.5 * t};
  F.rb1x = {x1 - 0.5 * L};
  F.rb1y = {-0.5 * t};
  F.nx = {0.0};
  F.ny = {1.0};
  F.x0 = {x0};
  F.y0 = {t + 0.5 * h};
  F.x1 = {x1};
  F.y1 = {t + 0.5 * h};
  F.intact = {1};
  F.law = {kBedLaw};
  return lat;
}

template <class Law>
void pull_apart(const Law& law, double du, double dv, double final_separation, double expected_gamma,
                bool exact_dissipation = true) {
  const double L = 5e-6, l = 3e-6, B = 2e-6;
  const BrickLattice lat = two_bricks(L, 0.5e-6, 25e-9, l);
  BrickSystem<Law> sys(lat, MortarLaws<Law>{law, law}, 2, B);
  const double norm = std::hypot(du, dv);
  core::LoadPattern load;
  load.dofs = {0, 1, 2, 3, 4, 5};
  load.unit_values = {0, 0, 0, final_separation * du / norm, final_separation * dv / norm, 0};
  load.reaction_weights = {0, 0, 0, du / norm, dv / norm, 0};
  load.unit_displacement = final_separation;
  RampOptions o;
  o.d_lambda = 1e-4;
  o.d_lambda_max = 5e-4;
  o.event_resolution = 1e-4;
  const RampResult r = run_load_ramp(sys, load, o);
  ASSERT_TRUE(r.completed) << r.message;
  ASSERT_EQ(r.failures.size(), 1u);
  const double area = l * B;
  const double end_total = (r.steps.back().dissipated + r.steps.back().stored) / area;
  EXPECT_NEAR(end_total, expected_gamma, 1e-9 * expected_gamma);
  if (exact_dissipation)
    EXPECT_NEAR(r.steps.back().stored / area, 0.0, 1e-9 * expected_gamma);
  else
    EXPECT_NEAR(r.steps.back().stored / area, 0.5 * law.env.sigma(final_separation) * final_separation,
                1e-9 * expected_gamma);
  // external work (trapezoid on the recorded P(delta)) equals stored + dissipated at every step; the
  // trapezoid rule is exact on the linear pieces and errs by at most P_max * d_delta at each of the two kinks
  double work = 0.0, pmax = 0.0, max_gap = 0.0;
  for (std::size_t i = 1; i < r.steps.size(); ++i) {
    const auto &s0 = r.steps[i - 1], &s1 = r.steps[i];
    work += 0.5 * (s0.reaction + s1.reaction) * (s1.displacement - s0.displacement);
    pmax = std::max(pmax, std::fabs(s1.reaction));
    max_gap = std::max(max_gap, std::fabs(work - (s1.stored + s1.dissipated)));
  }
  EXPECT_LT(max_gap, 2.0 * pmax * o.d_lambda_max * final_separation);
  EXPECT_NEAR(work / area, expected_gamma, 1e-3 * expected_gamma);
}

}  // namespace

TEST(WorkOfFracture, BilinearModeIDissipatesGamma) {
  const auto law = make_bilinear(kBed, kStrength, kGamma);
  pull_apart(law, 0.0, 1.0, 1.2 * law.env.df, kGamma);
}

TEST(WorkOfFracture, BilinearMixedModeDissipatesGamma) {
  // proportional mixed-mode opening: the effective separation reaches d_f with the same work
  const auto law = make_bilinear(kBed, kStrength, kGamma);
  const double beta = std::sqrt(law.beta2);
  pull_apart(law, 1.0, 1.0, 1.2 * law.env.df * std::sqrt(2.0) / std::min(1.0, beta), kGamma);
}

TEST(WorkOfFracture, ExponentialDissipatesGammaToItsFailureSeparation) {
  // at the failure separation 10 delta, W = Gamma (1 - 11 e^-10): 99.95 % of Gamma; the ramp stops at
  // 11 delta where the work done is W(11 delta) (a 1.1e-4 Gamma remainder is still stored)
  const auto law = make_exponential(kBed, kStrength, kGamma);
  const double d_end = 1.1 * law.env.failure_separation();
  pull_apart(law, 0.0, 1.0, d_end, law.env.work(d_end), /*exact_dissipation=*/false);
  EXPECT_NEAR(law.env.work(law.env.failure_separation()) / kGamma, 1.0 - 11.0 * std::exp(-10.0), 1e-12);
}

namespace {

struct SmallSpecimen {
  specimens::BrickSpecimen s;
  core::LoadPattern load;
};

SmallSpecimen small_sent(double width, double height, double a_over_w, double opening) {
  const Architecture arch{5e-6, 0.5e-6, 25e-9, 25e-9, 0.5};
  SmallSpecimen out;
  out.s = specimens::build_sent(arch, {width, height, 1e-6, a_over_w * width});
  out.load = specimens::sent_load_pattern(out.s, opening);
  return out;
}

core::FixedDofs fixed_of(const SmallSpecimen& sp, std::size_t n, std::vector<double>& q, double lambda) {
  for (std::size_t i = 0; i < sp.load.dofs.size(); ++i)
    q[static_cast<std::size_t>(sp.load.dofs[i])] = lambda * sp.load.unit_values[i];
  return core::FixedDofs::from_list(n, sp.load.dofs);
}

}  // namespace

TEST(Minimisers, NewtonFireAndMonteCarloReachTheSameEnergy) {
  // a SENT whose bed joints are partly damaged (frozen history, secant branch) and otherwise elastic
  // (the opening keeps every joint below the damage onset): a convex problem with one minimum
  const auto sp = small_sent(30e-6, 4e-6, 0.4, 0.5e-9);
  const auto law = make_bilinear(kBed, kStrength, kGamma);
  BrickSystem<BilinearCohesiveMortar> sys(sp.s.lattice, {law, make_bilinear(kHead, kStrength, kGamma)}, 2, 1e-6);
  auto st = sys.state();
  for (std::size_t k = 0; k < sys.num_interfaces(); ++k)
    if (sys.kind(k) == JointKind::bed && k % 3 == 0)
      for (int p = 0; p < 2; ++p) st[2 * k + static_cast<std::size_t>(p)].a = 0.3 * law.env.df;
  sys.set_state(st);
  const std::size_t n = sys.num_dofs();
  std::vector<double> qn(n, 0.0);
  const auto fx = fixed_of(sp, n, qn, 1.0);
  std::vector<double> qf = qn, qm = qn;
  core::MinimizeOptions tight;
  tight.force_tolerance = 1e-12;
  const auto sn = core::newton(sys, fx, qn, tight);
  ASSERT_TRUE(sn.converged) << sn.message;
  EXPECT_LE(sn.iterations, 15);
  core::MinimizeOptions fo;
  fo.force_tolerance = 1e-9;
  fo.max_iterations = 200000;
  const auto sf = core::fire(sys, fx, qf, fo);
  ASSERT_TRUE(sf.converged) << sf.message;
  core::MinimizeOptions mo;
  mo.target_energy = sn.energy * (1.0 + 1e-4);
  mo.max_iterations = 200000;
  const auto sm = monte_carlo(sys, fx, qm, mo);
  std::printf("E: Newton %.12g (%d it), FIRE %.12g (%d steps), MC %.12g (%d sweeps)\n", sn.energy, sn.iterations,
              sf.energy, sf.iterations, sm.energy, sm.iterations);
  EXPECT_NEAR(sf.energy / sn.energy, 1.0, 1e-9);
  ASSERT_TRUE(sm.converged) << sm.message;
  EXPECT_NEAR(sm.energy / sn.energy, 1.0, 1e-4);
  EXPECT_GE(sm.energy, sn.energy * (1.0 - 1e-12));  // nothing goes below the minimum
  EXPECT_GE(sf.energy, sn.energy * (1.0 - 1e-12));
}

// The quantity a Monte Carlo move decides on (the energy of the interfaces incident to one particle, the
// same body on the host and the device) against the brute-force change of the whole system's energy, for
// a bed-joint particle, one at the free edge, and moves of each DOF on a damaged cohesive lattice with
// elastic bricks (links between segments). Tolerance: both are differences of sums of positive energies;
// the whole-system one loses the digits of E relative to the local change (E / dE eps, checked as
// 1e-12 E).
TEST(MonteCarlo, LocalEnergyChangeEqualsTheWholeSystemsEnergyChange) {
  const Architecture arch{5e-6, 0.5e-6, 25e-9, 25e-9, 0.5, 3};
  const auto sp = specimens::build_sent(arch, {30e-6, 4e-6, 1e-6, 12e-6});
  const auto law = make_bilinear(kBed, kStrength, kGamma);
  BrickSystem<BilinearCohesiveMortar> sys(sp.lattice, {law, law}, 3, 1e-6, {},
                                          BrickElasticity::from_moduli(80e9, 0.25, false));
  auto st = sys.state();
  for (std::size_t p = 0; p < st.size(); p += 5) st[p].a = 0.4 * law.env.df;
  sys.set_state(st);
  std::vector<double> q(sys.num_dofs());
  for (std::size_t i = 0; i < q.size(); ++i)
    q[i] = (i % 3 == 2 ? 2e-4 : 3e-10) * std::sin(0.7 * static_cast<double>(i) + 0.3);
  const double E = sys.energy(q.data());
  for (const std::size_t i : {std::size_t{0}, sys.num_bricks() / 2 + 1, sys.num_bricks() - 1}) {
    for (int d = 0; d < 3; ++d) {
      double qi[3] = {q[3 * i], q[3 * i + 1], q[3 * i + 2]};
      qi[d] += d == 2 ? 1e-4 : 2e-10;
      const double local = sys.local_energy(i, q.data(), qi) - sys.local_energy(i, q.data(), q.data() + 3 * i);
      std::vector<double> moved = q;
      for (int c = 0; c < 3; ++c) moved[3 * i + static_cast<std::size_t>(c)] = qi[c];
      const double whole = sys.energy(moved.data()) - E;
      EXPECT_NE(local, 0.0);
      EXPECT_NEAR(local, whole, 1e-12 * E) << "particle " << i << ", DOF " << d;
    }
  }
}

// The particles of one colour move in parallel: a run is bitwise the same on one thread and on two (the
// property the device's Monte Carlo, one thread per particle, rests on). The specimen's colours have
// several hundred particles each, so the host loop does run on two threads.
TEST(MonteCarlo, SweepsAreBitwiseIndependentOfTheThreadCount) {
  const auto sp = small_sent(150e-6, 40e-6, 0.4, 5e-9);
  const auto law = make_bilinear(kBed, kStrength, kGamma);
  std::vector<double> q1, q2;
  core::MinimizeStats s1, s2;
  for (const int threads : {1, 2}) {
    BrickSystem<BilinearCohesiveMortar> sys(sp.s.lattice, {law, law}, 2, 1e-6, {core::Backend::host, threads});
    std::vector<double> q(sys.num_dofs(), 0.0);
    const auto fx = fixed_of(sp, q.size(), q, 1.0);
    core::MinimizeOptions o;
    o.force_tolerance = 0.0;
    o.max_iterations = 40;
    MonteCarloOptions mo;
    mo.temperature = 1e-20;  // annealing over the first 20 sweeps: the Metropolis branch too
    mo.anneal_sweeps = 20;
    if (threads == 2) {
      const auto colour = colour_particles(sys);
      ASSERT_GT(std::count(colour.begin(), colour.end(), 0), 256);  // core::forall runs 256 or more in parallel
    }
    const auto s = monte_carlo(sys, fx, q, o, mo);
    (threads == 1 ? q1 : q2) = q;
    (threads == 1 ? s1 : s2) = s;
  }
  EXPECT_EQ(s1.iterations, 40);
  EXPECT_EQ(s1.energy, s2.energy);
  ASSERT_EQ(q1.size(), q2.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < q1.size(); ++i) differ += q1[i] != q2[i];
  EXPECT_EQ(differ, 0u);
}

namespace {
/// The softening SENT of the two tests below (30 x 4 um, a/W = 0.4, opening 0.9 nm: the joints ahead of
/// the tip have passed their onset, loading branch, no history yet), its linear elastic start (the ramp's
/// first predictor) and the equilibrium Newton with the full tangent reaches from there.
struct SofteningSent {
  SmallSpecimen sp = small_sent(30e-6, 4e-6, 0.4, 0.9e-9);
  BrickSystem<BilinearCohesiveMortar> sys{
      sp.s.lattice, {make_bilinear(kBed, kStrength, kGamma), make_bilinear(kHead, kStrength, kGamma)}, 2, 1e-6};
  std::size_t n = sys.num_dofs();
  std::vector<double> dc = std::vector<double>(n, 0.0);  ///< the prescribed move
  core::FixedDofs fx = fixed_of(sp, n, dc, 1.0);
  core::MinimizeOptions tight;
  std::vector<double> q0, qf;  ///< start, full-Newton equilibrium
  core::MinimizeStats sf;
  bool started = false;
  SofteningSent() {
    tight.force_tolerance = 1e-11;
    tight.max_iterations = 200;
    core::NewtonWorkspace ws0;
    started = core::tangent_predictor(sys, fx, std::vector<double>(n, 0.0), dc, ws0, q0);
    qf = q0;
    if (started) sf = core::newton(sys, fx, qf, tight);
  }
  /// Largest difference of the translations from qf, relative to qf's largest.
  double mismatch(const std::vector<double>& q) const {
    double dq = 0.0, qmax = 0.0;
    for (std::size_t i = 0; i < n; i += 3) {
      dq = std::max(dq, std::fabs(q[i] - qf[i]));
      qmax = std::max(qmax, std::fabs(qf[i]));
    }
    return dq / qmax;
  }
};
}  // namespace

// The low-rank Newton (one reference factorisation, the softening joints' change as a low-rank
// correction; core/low_rank_tangent.hpp) against Newton with the tangent factorised at every iteration,
// on the softening SENT (at 0.9 nm the model's smallest eigenvalue ratio is about 0.1, at 1.1 nm there is
// no stable equilibrium left near the elastic solution). Both minimise the same energy from the same
// start, so they must reach the same equilibrium to the tolerance; the low-rank one must report it stable
// (the smallest eigenvalue ratio of its model is positive) and factorise once.
TEST(Minimisers, LowRankNewtonReachesTheFullNewtonEquilibriumInTheSofteningRange) {
  SofteningSent t;
  ASSERT_TRUE(t.started);
  ASSERT_TRUE(t.sf.converged) << t.sf.message;
  const double progress = t.sys.max_failure_progress(t.qf.data());
  ASSERT_GT(progress, 0.0) << "the joints ahead of the tip must soften for this test";
  std::printf("failure progress %.3g\n", progress);
  ASSERT_LT(progress, 1.0);
  std::vector<double> ql = t.q0;
  core::NewtonWorkspace ws;
  core::prepare(ws, t.sys, t.fx, ql);
  core::LowRankTangent lr(ws);
  core::MinimizeOptions lo = t.tight;
  lo.require_stable = true;
  const auto sl = core::newton_with(t.sys, t.fx, ql, lo, lr);
  ASSERT_TRUE(sl.converged) << sl.message;
  std::printf("full Newton %d it, %d factorisations; low-rank %d it, %d factorisations, rank %d, min ratio %.3g\n",
              t.sf.iterations, t.sf.factorizations, sl.iterations, sl.factorizations, lr.rank(),
              sl.min_eigenvalue_ratio);
  EXPECT_NEAR(sl.energy / t.sf.energy, 1.0, 1e-10);
  EXPECT_LT(t.mismatch(ql), 1e-6);
  EXPECT_GT(lr.rank(), 0);
  EXPECT_GT(sl.min_eigenvalue_ratio, 0.0);
  EXPECT_LT(sl.min_eigenvalue_ratio, 1.0);
  EXPECT_LE(sl.factorizations, 2);
}

// The condensed-region Newton (core/condensed_region.hpp) on the same softening SENT: it starts with an
// empty region, finds the joints that soften outside it, grows the region around them and must then reach
// the full Newton equilibrium: same energy, same state, reported stable, with every softening joint
// inside the region. The grown region's condensed stiffness comes from the first factorisation (sparse
// columns of L^-1); with max_columns = 0 it comes from a refactorisation with the region last instead;
// and the same with Eigen's simplicial factor (builds without CHOLMOD).
TEST(Minimisers, CondensedNewtonReachesTheFullNewtonEquilibriumInTheSofteningRange) {
  SofteningSent t;
  ASSERT_TRUE(t.started);
  ASSERT_TRUE(t.sf.converged) << t.sf.message;
  ASSERT_GT(t.sys.max_failure_progress(t.qf.data()), 0.0) << "the joints ahead of the tip must soften for this test";
  const auto& sys = t.sys;
  const auto& fx = t.fx;
  struct Variant {
    const char* name;
    core::CholeskyBackend backend;
    bool refactor;
  };
  for (const Variant v :
       {Variant{"region from the first factor", core::CholeskyBackend::automatic, false},
        Variant{"region refactorised last", core::CholeskyBackend::automatic, true},
        Variant{"Eigen backend, region from the first factor", core::CholeskyBackend::eigen, false}}) {
    SCOPED_TRACE(v.name);
    const bool refactor = v.refactor;
    core::CondensedOptions o;
    if (refactor) o.max_columns = 0.0;
    core::CondensedRegion cr(v.backend, o);
    core::MinimizeStats st;
    std::vector<double> qc;
    ASSERT_TRUE(cr.predict(sys, fx, std::vector<double>(t.n, 0.0), t.dc, qc, st));  // linear elastic predictor
    EXPECT_EQ(cr.region_size(), 0u);
    auto sc = cr.solve(sys, fx, qc, t.tight);
    ASSERT_FALSE(cr.outside_softening().empty()) << "an empty region cannot hold the softening joints";
    EXPECT_FALSE(sc.converged);
    ASSERT_TRUE(cr.grow(sys, fx, cr.outside_softening(), st, qc.data()));
    ASSERT_GT(cr.region_size(), 0u);
    sc = cr.solve(sys, fx, qc, t.tight);
    ASSERT_TRUE(sc.converged) << sc.message;
    EXPECT_TRUE(cr.outside_softening().empty());
    std::printf("full Newton %d it, %d factorisations; condensed %d it, region %zu DOFs, %lld factorisations\n",
                t.sf.iterations, t.sf.factorizations, sc.iterations, cr.region_size(), cr.factorizations());
    EXPECT_NEAR(sc.energy / t.sf.energy, 1.0, 1e-10);
    EXPECT_LT(t.mismatch(qc), 1e-6);
    EXPECT_EQ(cr.factorizations(), refactor ? 2 : 1);
    // the condensed tangent's inertia is the full tangent's: both positive definite here
    core::NewtonWorkspace ws;
    core::prepare(ws, sys, fx, qc);
    sys.hessian_values(qc.data(), ws.K);
    core::constrain(ws, fx);
    core::SparseCholesky chol;
    EXPECT_TRUE(chol.factorize(ws.K));
  }
}

// With a linear mortar the only nonlinearity is the exact rotation (geometric, of the order of the
// rotations, ~1e-5 here). Every ramp step must equal an independent Newton solve from zero at its load
// factor, and the initial slope must equal the linear (small-rotation) solve.
TEST(LoadRamp, LinearMortarStepsMatchDirectSolves) {
  const auto sp = small_sent(40e-6, 6e-6, 0.4, 20e-9);
  BrickSystem<LinearElasticMortar> sys(sp.s.lattice, {kBed, kHead}, 2, 1e-6);
  RampOptions o;
  o.d_lambda = 0.1;
  o.minimize.force_tolerance = 1e-10;
  const auto r = run_load_ramp(sys, sp.load, o);
  ASSERT_TRUE(r.completed) << r.message;
  EXPECT_TRUE(r.failures.empty());
  const std::size_t n = sys.num_dofs();
  std::vector<double> g(n);
  for (std::size_t i = 1; i < r.steps.size(); i += 3) {
    std::vector<double> q(n, 0.0);
    const auto fx = fixed_of(sp, n, q, r.steps[i].lambda);
    core::MinimizeOptions mo;
    mo.force_tolerance = 1e-10;
    const auto ns = core::newton(sys, fx, q, mo);
    ASSERT_TRUE(ns.converged) << ns.message << " residual " << ns.residual << " reaction " << ns.reaction;
    sys.gradient(q.data(), g.data());
    double P = 0.0;
    for (std::size_t m = 0; m < sp.load.dofs.size(); ++m)
      P += sp.load.reaction_weights[m] * g[static_cast<std::size_t>(sp.load.dofs[m])];
    EXPECT_NEAR(r.steps[i].reaction / P, 1.0, 1e-8);
  }
  // linear solve
  const std::vector<double> zero(n, 0.0);
  const auto lin = core::solve_linear(sys.hessian(zero.data()), core::Constraints{sp.load.dofs, sp.load.unit_values});
  const double P_lin = specimens::sent_reaction(sp.s, lin.reactions);
  EXPECT_NEAR(r.steps[1].reaction / (r.steps[1].lambda * P_lin), 1.0, 1e-4);
}

namespace {
// A SENT whose grip-adjacent bed joints are a strong mortar (a no-fail zone in law slot 2), so that the
// stress concentration at the clamped corners does not compete with the crack tip.
constexpr double kTipStrength = 100e6, kTipGamma = 0.2;  // d0 = 0.39 nm, df = 4 nm

BrickSystem<BilinearCohesiveMortar> tip_system(SmallSpecimen& sp, core::Exec exec = {}, double gamma = kTipGamma) {
  const double pitch = sp.s.lattice.arch.row_pitch();
  assign_law_in_box(sp.s.lattice, -1, 0, 1, pitch, 2);
  assign_law_in_box(sp.s.lattice, -1, sp.s.lattice.height - pitch, 1, sp.s.lattice.height, 2);
  MortarLaws<BilinearCohesiveMortar> laws{make_bilinear(kBed, kTipStrength, gamma),
                                          make_bilinear(kHead, kTipStrength, gamma)};
  laws.set(2, make_bilinear(kBed, 10 * kTipStrength, 100 * gamma));
  return BrickSystem<BilinearCohesiveMortar>(sp.s.lattice, laws, 2, 1e-6, exec);
}
}  // namespace

// The whole ramp to first failure with the condensed Newton (its sparse columns, dense region, the
// softening checks and reductions over the interfaces) gives the same bits on one thread and on two.
TEST(LoadRamp, CondensedRampIsIndependentOfTheThreadCount) {
  std::vector<RampResult> runs;
  for (int threads : {1, 2}) {
    auto sp = small_sent(160e-6, 40e-6, 0.5, 60e-9);
    auto sys = tip_system(sp, core::Exec{core::Backend::host, threads});
    ASSERT_GT(sys.num_interfaces(), 2 * core::kReduceChunk) << "too small to split the reductions";
    RampOptions o;
    o.stop = StopAt::first_failure;
    o.d_lambda = 0.01;
    o.d_lambda_max = 0.02;
    runs.push_back(run_load_ramp(sys, sp.load, o));
    ASSERT_TRUE(runs.back().completed) << runs.back().message;
  }
  const auto &a = runs[0], &b = runs[1];
  EXPECT_GT(a.steps.back().dissipated, 0.0) << "the joints must soften (a region must form)";
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].lambda, b.steps[i].lambda) << "step " << i;
    EXPECT_EQ(a.steps[i].reaction, b.steps[i].reaction) << "step " << i;
    EXPECT_EQ(a.steps[i].stored, b.steps[i].stored) << "step " << i;
    EXPECT_EQ(a.steps[i].dissipated, b.steps[i].dissipated) << "step " << i;
  }
  ASSERT_EQ(a.failures.size(), b.failures.size());
  EXPECT_EQ(a.failures.front().interface, b.failures.front().interface);
  EXPECT_EQ(a.q, b.q);
}

// Ramps at once in one process (the concurrent cases of a campaign run, here more of them than cores)
// each give the bits of the same ramp run alone: the cases share no state, METIS's orderings included
// (core::metis_mutex).
TEST(LoadRamp, ConcurrentCondensedRampsAreThoseOfASerialRun) {
  auto setup = [] {
    RampOptions o;
    o.stop = StopAt::first_failure;
    o.d_lambda = 0.01;
    o.d_lambda_max = 0.02;
    return o;
  };
  auto serial_sp = small_sent(160e-6, 40e-6, 0.5, 60e-9);
  auto serial_sys = tip_system(serial_sp);
  const RampResult serial = run_load_ramp(serial_sys, serial_sp.load, setup());
  ASSERT_TRUE(serial.completed) << serial.message;
  ASSERT_GT(serial.steps.back().dissipated, 0.0) << "the joints must soften (a region must form)";
  constexpr int kConcurrent = 4;
  std::vector<SmallSpecimen> sps;
  for (int t = 0; t < kConcurrent; ++t) sps.push_back(small_sent(160e-6, 40e-6, 0.5, 60e-9));
  std::vector<BrickSystem<BilinearCohesiveMortar>> systems;
  for (auto& sp : sps) systems.push_back(tip_system(sp));
  std::vector<RampResult> runs(kConcurrent);
  std::latch start(kConcurrent);
  std::vector<std::thread> pool;
  for (int t = 0; t < kConcurrent; ++t)
    pool.emplace_back([&, t] {
      const auto k = static_cast<std::size_t>(t);
      start.arrive_and_wait();  // so that the ramps' orderings and factorisations overlap
      runs[k] = run_load_ramp(systems[k], sps[k].load, setup());
    });
  for (auto& th : pool) th.join();
  for (int t = 0; t < kConcurrent; ++t) {
    const RampResult& r = runs[static_cast<std::size_t>(t)];
    ASSERT_TRUE(r.completed) << r.message;
    ASSERT_EQ(r.steps.size(), serial.steps.size()) << "ramp " << t;
    for (std::size_t i = 0; i < r.steps.size(); ++i) {
      EXPECT_EQ(r.steps[i].lambda, serial.steps[i].lambda) << "ramp " << t << " step " << i;
      EXPECT_EQ(r.steps[i].reaction, serial.steps[i].reaction) << "ramp " << t << " step " << i;
      EXPECT_EQ(r.steps[i].stored, serial.steps[i].stored) << "ramp " << t << " step " << i;
      EXPECT_EQ(r.steps[i].dissipated, serial.steps[i].dissipated) << "ramp " << t << " step " << i;
    }
    EXPECT_EQ(r.q, serial.q) << "ramp " << t;
  }
}

// The condensed region's two solvers compute the region's Newton systems independently: dense from
// the Schur complement S = (W^T W)^-1 of the reference's sparse inverse-factor columns, sparse from a
// factorisation of the whole tangent with the region's exact elements. With a long process zone
// (Gamma = 1 J/m^2, the region grows to hundreds of DOFs, unstable jumps included) the ramps must agree
// step by step to round-off amplified by the Newton tolerance (1e-9 of the peak reaction, a thousandth
// of the force tolerance's share), fail the same interface at the same load factor, and the automatic
// choice (by operation counts: the 447-DOF region costs 3e7 dense operations per factorisation, more than
// 8 times the sparse tangent's) must start dense, go sparse when the region grows and give the same ramp.
TEST(LoadRamp, SparseAndDenseRegionSolversFollowTheSameRamp) {
  auto run = [](core::RegionSolver solver) {
    auto sp = small_sent(48e-6, 12e-6, 0.5, 60e-9);
    auto sys = tip_system(sp, {}, 1.0);
    RampOptions o;
    o.stop = StopAt::first_failure;
    o.d_lambda = 0.01;
    o.d_lambda_max = 0.02;
    o.condensed_options.region_solver = solver;
    auto r = run_load_ramp(sys, sp.load, o);
    EXPECT_TRUE(r.completed) << r.message;
    return r;
  };
  const auto dense = run(core::RegionSolver::dense), sparse = run(core::RegionSolver::sparse),
             automatic = run(core::RegionSolver::automatic);
  EXPECT_EQ(dense.sparse_region_from, -1);
  EXPECT_EQ(sparse.sparse_region_from, 1);
  EXPECT_GT(automatic.sparse_region_from, 1);
  ASSERT_FALSE(dense.failures.empty());
  ASSERT_FALSE(sparse.failures.empty());
  double peak = 0.0;
  for (const auto& s : dense.steps) peak = std::max(peak, std::fabs(s.reaction));
  ASSERT_GT(dense.steps[static_cast<std::size_t>(dense.peak_step)].dissipated, 0.0) << "a process zone must form";
  for (const auto* other : {&sparse, &automatic}) {
    ASSERT_EQ(other->steps.size(), dense.steps.size());
    for (std::size_t i = 0; i < dense.steps.size(); ++i) {
      EXPECT_NEAR(other->steps[i].lambda, dense.steps[i].lambda, 1e-9) << "step " << i;
      EXPECT_NEAR(other->steps[i].reaction, dense.steps[i].reaction, 1e-9 * peak) << "step " << i;
    }
    EXPECT_EQ(other->failures.front().interface, dense.failures.front().interface);
    EXPECT_NEAR(other->failures.front().lambda, dense.failures.front().lambda, 1e-9);
  }
}

// Until the first failure a step may raise the failure progress p to max(p_last, p_onset) + 0.1 (1 -
// p_onset), p_onset = d0 / df of the bilinear laws. A brittle mortar (Gamma = 0.0244 J/m^2: p_onset = 0.8)
// takes free steps below its onset, rises of more than 0.1 that a fixed limit from p = 0.05 on forbade;
// a tough one (Gamma = 5 J/m^2: p_onset = 0.0039) is limited from its onset on, far below p = 0.05.
TEST(LoadRamp, DamageGrowthIsLimitedFromTheLawsOnsetOfSoftening) {
  for (const double gamma : {0.0244, 5.0}) {
    auto sp = small_sent(40e-6, 10e-6, 0.5, gamma > 1.0 ? 400e-9 : 60e-9);
    auto sys = tip_system(sp, {}, gamma);
    const auto law = make_bilinear(kBed, kTipStrength, gamma);
    const double onset = law.env.d0 / law.env.df;
    // the grip joints' law (10 sigma, 100 Gamma) has the same onset; the head joints' too
    ASSERT_NEAR(sys.onset_progress(), onset, 1e-12 * onset) << "gamma " << gamma;
    RampOptions o;
    o.stop = StopAt::first_failure;
    const auto r = run_load_ramp(sys, sp.load, o);
    ASSERT_TRUE(r.completed) << r.message;
    ASSERT_GT(r.first_failure_step, 1);
    double largest_rise = 0.0;
    bool passed_onset = false;
    for (int i = 1; i < r.first_failure_step; ++i) {
      const double lo = r.steps[static_cast<std::size_t>(i - 1)].progress,
                   p = r.steps[static_cast<std::size_t>(i)].progress;
      EXPECT_LE(p, std::max(lo, onset) + o.max_progress_increment * (1.0 - onset) + 1e-12)
          << "gamma " << gamma << " step " << i;
      largest_rise = std::max(largest_rise, p - lo);
      passed_onset = passed_onset || p > onset;
    }
    if (gamma < 1.0) {
      EXPECT_GT(largest_rise, o.max_progress_increment) << "steps below the onset are free";
    } else {
      EXPECT_TRUE(passed_onset) << "the tough joints must soften before the first failure";
    }
  }
}

TEST(LoadRamp, FirstFailureIsAtTheCrackTipAndEnergyBalances) {
  auto sp = small_sent(40e-6, 10e-6, 0.5, 60e-9);
  auto sys = tip_system(sp);
  RampOptions o;
  o.stop = StopAt::first_failure;
  o.d_lambda = 0.01;
  o.d_lambda_max = 0.02;
  const auto r = run_load_ramp(sys, sp.load, o);
  ASSERT_TRUE(r.completed) << r.message;
  ASSERT_FALSE(r.failures.empty());
  const auto& F = sp.s.lattice.interfaces;
  const auto first = static_cast<std::size_t>(r.failures.front().interface);
  // the first failure may come inside the unstable jump after the peak (the condensed Newton stops there,
  // not following the jump to its end): then it must be reported as an instability at that step
  if (r.initiation_unconverged) {
    ASSERT_FALSE(r.instabilities.empty()) << r.message;
    EXPECT_EQ(r.instabilities.back().step, r.first_failure_step);
  }
  EXPECT_EQ(F.kind[first], JointKind::bed);
  // In this small clamped SENT (20 rows) the tip competes with the free-edge concentration at the ends
  // of the bed joints; the first failure is a bed joint of the ligament ahead of the crack (not behind
  // the tip, not in the strong grip joints). Which one depends on the path through the unstable peak.
  EXPECT_GT(F.x1[first], sp.s.crack_length - 1e-12) << "in the ligament";
  EXPECT_NE(sys.laws().of(F.law[first]).env.strength, 10 * kTipStrength) << "not a grip joint";
  EXPECT_GT(r.peak_step, 0);
  EXPECT_LE(r.peak_step, r.first_failure_step);
  // Energy balance up to the peak (the stable part; after it, unstable jumps release energy that a
  // quasi-static model does not store): external work (trapezoid) = stored + dissipated.
  double work = 0.0;
  for (int i = 1; i <= r.peak_step; ++i) {
    const auto &a = r.steps[static_cast<std::size_t>(i - 1)], &b = r.steps[static_cast<std::size_t>(i)];
    work += 0.5 * (a.reaction + b.reaction) * (b.displacement - a.displacement);
  }
  const auto& at_peak = r.steps[static_cast<std::size_t>(r.peak_step)];
  EXPECT_GT(at_peak.dissipated, 0.0);
  EXPECT_NEAR(work / (at_peak.stored + at_peak.dissipated), 1.0, 0.01);
}

// Before the peak the softening is stable: a FIRE ramp over the same load factors gives the reactions and
// energies of the Newton ramp. Both meet the force tolerance at every step, but joints on the softening
// branch make the energy very flat along some directions, so the two states differ by up to ~5e-5 in
// load at some steps (and agree to 1e-6 at others): the tolerance below is 2e-4.
TEST(LoadRamp, NewtonAndFireAgreeOnTheStablePartOfTheRamp) {
  auto sp = small_sent(40e-6, 6e-6, 0.4, 40e-9);
  auto sn = tip_system(sp);
  auto sf = tip_system(sp);
  RampOptions o;
  o.d_lambda = o.d_lambda_max = 0.015;
  o.lambda_max = 0.075;  // damage has started (dissipation > 0), the peak is at ~0.095
  o.minimize.force_tolerance = 1e-8;
  const auto rn = run_load_ramp(sn, sp.load, o);
  RampOptions of = o;
  of.minimizer = Minimizer::fire;
  of.minimize.max_iterations = 400000;
  const auto rf = run_load_ramp(sf, sp.load, of);
  ASSERT_TRUE(rn.completed) << rn.message;
  ASSERT_TRUE(rf.completed) << rf.message;
  ASSERT_EQ(rn.steps.size(), rf.steps.size());
  EXPECT_GT(rn.steps.back().dissipated, 0.0);
  for (std::size_t i = 1; i < rn.steps.size(); ++i) {
    EXPECT_NEAR(rf.steps[i].reaction / rn.steps[i].reaction, 1.0, 2e-4);
    EXPECT_NEAR(rf.steps[i].stored / rn.steps[i].stored, 1.0, 2e-4);
  }
}

TEST(Minimisers, NewtonIsIndependentOfTheThreadCount) {
  const auto sp = small_sent(400e-6, 20e-6, 0.3, 0.5e-9);
  const auto law = make_bilinear(kBed, kStrength, kGamma);
  std::vector<std::vector<double>> q;
  for (int threads : {1, 2}) {
    BrickSystem<BilinearCohesiveMortar> sys(sp.s.lattice, {law, make_bilinear(kHead, kStrength, kGamma)}, 2, 1e-6,
                                            core::Exec{core::Backend::host, threads});
    ASSERT_GT(sys.num_interfaces(), 2 * core::kReduceChunk);
    std::vector<double> x(sys.num_dofs(), 0.0);
    const auto fx = fixed_of(sp, sys.num_dofs(), x, 1.0);
    const auto s = core::newton(sys, fx, x, {});
    ASSERT_TRUE(s.converged) << s.message << " after " << s.iterations;
    q.push_back(x);
  }
  EXPECT_EQ(q[0], q[1]);
}

// Cohesive pairs (core/cohesive_pairs.hpp): the bilinear law's dissipation against a brute-force integral
// of its traction; the condensed ramp on a chain whose answer is known in closed form (a spring in series
// with one pair, followed through its snap-back); and the condensed state of a 2D body with several pairs
// against a full sparse solve with each pair's secant stiffness.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/cohesive_pairs.hpp"
#include "core/linear_solve.hpp"

using namespace toughness;

namespace {

core::CohesiveLaw glass_law() {  // sigma_c 400 MPa, G0 10 J/m^2, A = 1 um x 1 m, k = 75 GPa x 1 m
  return core::CohesiveLaw::from_strength(400e6, 10.0, 1e-6, 75e9, 30e9);
}

/// The normal traction on the envelope, and the secant's stored energy at kappa.
double envelope(const core::CohesiveLaw& l, double w) { return l.normal_stiffness * w * (1.0 - l.damage(w)); }

}  // namespace

TEST(CohesivePairs, DissipationIsTheWorkOfTheTractionLessTheSecantEnergy) {
  const auto l = glass_law();
  EXPECT_NEAR(l.normal_stiffness * l.peak_opening, 400e6 * 1e-6, 1e-6);  // the strength over the area
  for (double f : {0.3, 1.0, 1.7, 0.5 * (1.0 + l.final_opening / l.peak_opening), l.final_opening / l.peak_opening,
                   1.5 * l.final_opening / l.peak_opening}) {
    const double kappa = f * l.peak_opening;
    const int n = 200000;  // midpoint rule: the traction is piecewise linear, exact but for the kink
    double work = 0.0;
    for (int i = 0; i < n; ++i) work += envelope(l, (i + 0.5) * kappa / n) * kappa / n;
    const double stored = 0.5 * envelope(l, kappa) * kappa;
    EXPECT_NEAR(l.dissipated(kappa), work - stored, 1e-6 * l.dissipated(l.final_opening)) << "kappa/w0 " << f;
  }
  EXPECT_DOUBLE_EQ(l.dissipated(l.final_opening), 10.0 * 1e-6);  // G0 A
}

TEST(CohesivePairs, RefusesALawThatCannotSoften) {
  EXPECT_THROW(core::CohesiveLaw::from_strength(400e6, 1e-3, 1e-6, 75e9, 30e9), std::invalid_argument);
  EXPECT_THROW(core::CohesiveLaw::from_strength(-1.0, 10.0, 1e-6, 75e9, 30e9), std::invalid_argument);
  EXPECT_THROW(core::CohesiveLaw::from_strength(NAN, 10.0, 1e-6, 75e9, 30e9), std::invalid_argument);
}

// Particles 0, 1, 2 on the y axis: the pair joins 0 (held) to 1, an elastic spring k_e joins 1 to 2,
// whose y is the load. Then P = t(w) and Delta = w + P / k_e, so the peak is k_n w0 at
// Delta = w0 + k_n w0 / k_e and the pair separates at Delta = wc with P = 0; with k_e below the softening
// slope the load-point displacement falls after the peak (snap-back), which opening control follows. The
// path is piecewise linear, so the trapezoid of P dDelta is exact: G0 A, all dissipated.
TEST(CohesivePairs, ChainFollowsTheClosedFormThroughSnapBack) {
  const auto l = glass_law();
  const double softening = l.normal_stiffness * l.peak_opening / (l.final_opening - l.peak_opening);
  for (double ke : {0.3 * softening, 3.0 * softening, 100.0 * l.normal_stiffness}) {
    SCOPED_TRACE(ke);
    Eigen::SparseMatrix<double> K(6, 6);
    K.insert(3, 3) = ke;
    K.insert(5, 5) = ke;
    K.insert(3, 5) = -ke;
    K.insert(5, 3) = -ke;
    const std::vector<core::CohesivePair> pairs{{0, 1, 0.0, 1.0}};
    const auto K0 = core::add_pair_stiffness(K, pairs, l);
    core::LoadPattern load;
    load.dofs = {0, 1, 2, 4, 5};
    load.unit_values = {0, 0, 0, 0, 1};
    load.reaction_weights = {0, 0, 0, 0, 1};
    const core::ConstrainedSystem sys(K0, load.dofs);
    const auto r = core::cohesive_initiation(sys, load, pairs, l);
    const double t0 = l.normal_stiffness * l.peak_opening;
    EXPECT_NEAR(r.lambda, l.final_opening, 1e-9 * l.final_opening);
    EXPECT_NEAR(r.reaction, 0.0, 1e-9 * t0);
    EXPECT_NEAR(r.peak_reaction, t0, 1e-9 * t0);
    EXPECT_NEAR(r.peak_lambda, l.peak_opening + t0 / ke, 1e-9 * l.final_opening);
    EXPECT_NEAR(r.external_work, 10.0 * 1e-6, 1e-9 * 10e-6);
    EXPECT_NEAR(r.dissipated, 10.0 * 1e-6, 1e-12 * 10e-6);
    EXPECT_NEAR(r.stored_energy, 0.0, 1e-9 * 10e-6);
    EXPECT_DOUBLE_EQ(r.damage[0], 1.0);
    if (ke < softening) {  // snap-back: the displacement fell after the peak
      EXPECT_LT(r.history_lambda.back(), r.peak_lambda);
    }
  }
}

// A 2D square block of springs (a crude elastic body, enough for the condensation): two rows of 12
// particles held apart by 12 cohesive pairs, the top row pulled at one end more than the other, so that
// the pairs open unevenly and soften in turn, some with shear. At the ramp's end, the damage is frozen
// and each pair given its secant stiffness (1 - d) k: one sparse solve at lambda_init must give the
// condensed openings and reaction.
TEST(CohesivePairs, CondensedStateEqualsTheFullSolveWithSecantPairs) {
  const int n = 12;
  auto id = [&](int row, int col) { return row * n + col; };  // rows 0, 1 below the line, 2, 3 above
  std::vector<Eigen::Triplet<double>> t;
  auto spring = [&](int a, int b, double ex, double ey, double k) {
    const int d[4] = {2 * a, 2 * a + 1, 2 * b, 2 * b + 1};
    const double c[4] = {-ex, -ey, ex, ey};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) t.emplace_back(d[i], d[j], k * c[i] * c[j]);
  };
  const double k = 40e9, s = 1.0 / std::sqrt(2.0);
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < n; ++col) {
      if (col + 1 < n) spring(id(row, col), id(row, col + 1), 1.0, 0.0, k);
      if (row != 1 && row + 1 < 4) spring(id(row, col), id(row + 1, col), 0.0, 1.0, k);
      if (row != 1 && row + 1 < 4 && col + 1 < n) {
        spring(id(row, col), id(row + 1, col + 1), s, s, 0.5 * k);
        spring(id(row, col + 1), id(row + 1, col), -s, s, 0.5 * k);
      }
    }
  Eigen::SparseMatrix<double> K(8 * n, 8 * n);
  K.setFromTriplets(t.begin(), t.end());
  std::vector<core::CohesivePair> pairs;
  for (int col = 0; col < n; ++col) pairs.push_back({id(1, col), id(2, col), 0.0, 1.0});
  const auto law = core::CohesiveLaw::from_strength(400e6, 10.0, 1e-6, 75e9, 30e9);
  core::LoadPattern load;
  for (int col = 0; col < n; ++col) {  // bottom row held; top row pulled up, more at col 0, and sideways
    load.dofs.insert(load.dofs.end(), {2 * id(0, col), 2 * id(0, col) + 1, 2 * id(3, col), 2 * id(3, col) + 1});
    const double v = 1.0 - 0.06 * col;
    load.unit_values.insert(load.unit_values.end(), {0.0, 0.0, 0.2 * v, v});
    load.reaction_weights.insert(load.reaction_weights.end(), {0.0, 0.0, 0.2 * v, v});
  }
  const Eigen::SparseMatrix<double> K0 = core::add_pair_stiffness(K, pairs, law);
  const core::ConstrainedSystem sys(K0, load.dofs);
  const auto r = core::cohesive_initiation(sys, load, pairs, law);
  int softening = 0;
  for (double d : r.damage) softening += d > 0.0 && d < 1.0;
  ASSERT_GE(softening, 3) << "the check needs pairs in the softening branch";

  core::CohesiveLaw secant = law;  // pair by pair: (1 - d) k
  Eigen::SparseMatrix<double> Ks = K;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    secant.normal_stiffness = (1.0 - r.damage[p]) * law.normal_stiffness;
    secant.shear_stiffness = (1.0 - r.damage[p]) * law.shear_stiffness;
    Ks = core::add_pair_stiffness(Ks, {pairs[p]}, secant);
  }
  std::vector<double> values;
  for (double v : load.unit_values) values.push_back(r.lambda * v);
  const auto full = core::solve_linear(Ks, {load.dofs, values});
  double P = 0.0;
  for (std::size_t c = 0; c < load.dofs.size(); ++c) P += load.reaction_weights[c] * full.reactions[c];
  EXPECT_NEAR(r.reaction, P, 1e-9 * std::fabs(P));
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const double wn =
        full.q[2 * static_cast<std::size_t>(pairs[p].j) + 1] - full.q[2 * static_cast<std::size_t>(pairs[p].i) + 1];
    EXPECT_NEAR(r.opening[p], wn, 1e-9 * law.final_opening) << "pair " << p;
  }
  // The energy balance: the trapezoid of P over Delta against the state's stored and dissipated energies;
  // each pair that starts to soften inside a step puts a kink in P, so the trapezoid's error is second
  // order in the step.
  auto residual = [&](int steps) {
    core::CohesiveRampOptions o;
    o.steps = steps;
    o.steps_after = steps / 4;
    const auto e = core::cohesive_initiation(sys, load, pairs, law, o);
    std::printf("steps %d: energy residual %.3g\n", steps,
                std::fabs(e.external_work - e.stored_energy - e.dissipated) / e.external_work);
    return std::fabs(e.external_work - e.stored_energy - e.dissipated) / e.external_work;
  };
  const double r64 = residual(64), r256 = residual(256), r1024 = residual(1024);
  EXPECT_LT(r256, r64 / 8.0);
  EXPECT_LT(r1024, r256 / 8.0);

  // On past initiation, the crack grows pair by pair, the most opened pair still holding controlled: six
  // pairs separate, each having dissipated its G0 A, and the energy still balances at second order.
  core::CohesiveRampOptions o;
  o.separations = 6;
  const auto g = core::cohesive_initiation(sys, load, pairs, law, o);
  EXPECT_TRUE(g.growth_stopped.empty()) << g.growth_stopped;
  EXPECT_EQ(g.history_separated.back(), 6);
  EXPECT_DOUBLE_EQ(g.lambda, r.lambda);  // initiation is the same ramp's
  EXPECT_GE(g.dissipated, 6.0 * 10.0 * 1e-6);
  for (std::size_t i = 1; i < g.history_dissipated.size(); ++i)
    EXPECT_GE(g.history_dissipated[i], g.history_dissipated[i - 1]);
  auto grown = [&](int steps) {
    core::CohesiveRampOptions q = o;
    q.steps = steps;
    q.steps_after = steps / 4;
    const auto e = core::cohesive_initiation(sys, load, pairs, law, q);
    return std::fabs(e.external_work - e.stored_energy - e.dissipated) / e.external_work;
  };
  EXPECT_LT(grown(256), grown(64) / 8.0);
}

// Mortar laws with history: traction and tangent are the derivatives of the incremental potential (finite
// differences on every branch), the potential is continuous across the loading/unloading switch, and the
// lattice's gradient and Hessian stay consistent with partially and fully damaged Gauss points.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "brick_mortar/assembly.hpp"
#include "brick_mortar/lattice.hpp"
#include "brick_mortar/laws/bilinear_cohesive.hpp"
#include "brick_mortar/laws/epp_shear.hpp"
#include "brick_mortar/laws/exponential_cohesive.hpp"

using namespace toughness;
using namespace toughness::brick_mortar;

namespace {

const LinearElasticMortar kElastic = LinearElasticMortar::from_moduli(4e9, 0.3, 50e-9);
constexpr double kStrength = 50e6, kGamma = 5.0;  // d0 = 0.46 nm, df = 200 nm

template <class Law>
void expect_consistent(const Law& law, double dn, double dt, const LawState& s, double scale) {
  const double h = 1e-6 * scale;
  double tn, tt, cnn, cnt, ctt;
  law.traction(dn, dt, s, tn, tt);
  law.tangent(dn, dt, s, cnn, cnt, ctt);
  const double fn = (law.energy(dn + h, dt, s) - law.energy(dn - h, dt, s)) / (2 * h);
  const double ft = (law.energy(dn, dt + h, s) - law.energy(dn, dt - h, s)) / (2 * h);
  const double tscale = std::fabs(tn) + std::fabs(tt) + law.energy(scale, 0, LawState{}) / scale;
  EXPECT_NEAR(fn, tn, 1e-6 * tscale) << "dn " << dn << " dt " << dt << " kappa " << s.a;
  EXPECT_NEAR(ft, tt, 1e-6 * tscale) << "dn " << dn << " dt " << dt << " kappa " << s.a;
  double tnp, ttp, tnm, ttm;
  law.traction(dn + h, dt, s, tnp, ttp);
  law.traction(dn - h, dt, s, tnm, ttm);
  const double kscale = std::fabs(cnn) + std::fabs(ctt) + 1e-3 * kElastic.k_n;
  EXPECT_NEAR((tnp - tnm) / (2 * h), cnn, 1e-5 * kscale);
  EXPECT_NEAR((ttp - ttm) / (2 * h), cnt, 1e-5 * kscale);
  law.traction(dn, dt + h, s, tnp, ttp);
  law.traction(dn, dt - h, s, tnm, ttm);
  EXPECT_NEAR((tnp - tnm) / (2 * h), cnt, 1e-5 * kscale);
  EXPECT_NEAR((ttp - ttm) / (2 * h), ctt, 1e-5 * kscale);
}

}  // namespace

TEST(CohesiveLaws, BilinearDerivativesOnEveryBranch) {
  const auto law = make_bilinear(kElastic, kStrength, kGamma);
  const double d0 = law.env.d0, df = law.env.df;
  ASSERT_GT(df, 10 * d0);
  // (dn, dt, kappa): elastic, compression, loading-softening, unloading, mixed mode, fully failed
  const double cases[][3] = {{0.3 * d0, 0.2 * d0, 0.0},       {-0.5 * d0, 0.3 * d0, 0.0},
                             {0.3 * df, 0.0, 0.1 * df},       {0.2 * df, 0.1 * df, 0.5 * df},
                             {0.1 * df, 0.3 * df, 0.05 * df}, {1.2 * df, 0.2 * df, 1.1 * df},
                             {-0.1 * df, 0.2 * df, 0.4 * df}, {0.6 * df, -0.2 * df, 0.2 * df}};
  for (const auto& c : cases) expect_consistent(law, c[0], c[1], LawState{c[2], 0, 0}, d0);
}

TEST(CohesiveLaws, ExponentialDerivativesAndWork) {
  const auto law = make_exponential(kElastic, kStrength, kGamma);
  const double d = law.env.delta;
  const double cases[][3] = {
      {0.3 * d, 0.1 * d, 0.0}, {2.0 * d, 0.5 * d, 0.5 * d}, {0.5 * d, 0.2 * d, 3.0 * d}, {-0.2 * d, 0.1 * d, 0.0}};
  for (const auto& c : cases) expect_consistent(law, c[0], c[1], LawState{c[2], 0, 0}, d);
  EXPECT_NEAR(law.env.work(1e3 * d), kGamma, 1e-9 * kGamma);
  double tn, tt;
  law.traction(d, 0.0, LawState{}, tn, tt);
  EXPECT_NEAR(tn, kStrength, 1e-9 * kStrength);  // peak traction at d = delta
}

TEST(CohesiveLaws, EppShearDerivativesAndYield) {
  const auto law = make_epp_shear(kElastic, 20e6, 0.5, 50e-9);
  const double ey = law.tau_y / law.k_t;
  const double cases[][3] = {{0.1 * ey, 0.5 * ey, 0.0},
                             {0.1 * ey, 3.0 * ey, 0.0},
                             {-0.2 * ey, -4.0 * ey, -1.0 * ey},
                             {0.0, 2.5 * ey, 2.0 * ey}};
  for (const auto& c : cases) expect_consistent(law, c[0], c[1], LawState{c[2], 0, 0}, ey);
  double tn, tt;
  law.traction(0.0, 10 * ey, LawState{}, tn, tt);
  EXPECT_DOUBLE_EQ(tt, law.tau_y);
  // plastic flow: after a step to 5 e_y the slip is 4 e_y and the plastic work tau_y * 4 e_y
  const LawState s = law.updated(0.0, 5 * ey, LawState{});
  EXPECT_NEAR(s.a, 4 * ey, 1e-12 * ey);
  EXPECT_NEAR(s.b, law.tau_y * 4 * ey, 1e-9 * law.tau_y * ey);
  // failure at the failure strain: everything stored is released
  const LawState f = law.updated(0.0, 1.01 * law.slip_f, s);
  EXPECT_EQ(law.damage(f), 1.0);
  law.traction(0.1 * ey, 0.0, f, tn, tt);
  EXPECT_EQ(tn, 0.0);
  law.traction(-0.1 * ey, 0.0, f, tn, tt);
  EXPECT_LT(tn, 0.0);  // contact remains
}

// The incremental potential is continuous at d = kappa and the secant branch starts where loading stops:
// pulling to d, committing, and evaluating at the same d gives the same energy and traction.
TEST(CohesiveLaws, CommitLeavesTheEnergyAndTractionUnchanged) {
  const auto law = make_bilinear(kElastic, kStrength, kGamma);
  for (double f : {0.5, 2.0, 30.0, 200.0, 450.0}) {
    const double dn = f * law.env.d0 * 0.8, dt = f * law.env.d0 * 0.4;
    const LawState s0{};
    const LawState s1 = law.updated(dn, dt, s0);
    EXPECT_NEAR(law.energy(dn, dt, s0), law.energy(dn, dt, s1), 1e-12 * law.energy(dn, dt, s0));
    double a, b, c, d;
    law.traction(dn, dt, s0, a, b);
    law.traction(dn, dt, s1, c, d);
    EXPECT_NEAR(a, c, 1e-9 * (std::fabs(a) + 1.0));
    EXPECT_NEAR(b, d, 1e-9 * (std::fabs(b) + 1.0));
    // dissipated + stored = potential, stored = S d^2 / 2 >= 0
    EXPECT_GE(law.energy(dn, dt, s1) - law.dissipated(s1), -1e-12);
  }
  EXPECT_EQ(law.damage(LawState{0.5 * law.env.d0, 0, 0}), 0.0);
  EXPECT_EQ(law.damage(LawState{law.env.df, 0, 0}), 1.0);
  EXPECT_NEAR(law.dissipated(LawState{2 * law.env.df, 0, 0}), kGamma, 1e-12 * kGamma);
}

TEST(CohesiveLaws, ParameterChecks) {
  EXPECT_FALSE(check_bilinear(kElastic, 0.0, 1.0).empty());
  EXPECT_FALSE(check_bilinear(kElastic, 1e6, -1.0).empty());
  EXPECT_FALSE(check_bilinear(kElastic, 1e9, 1e-6).empty());  // elastic energy at the strength exceeds Gamma
  EXPECT_TRUE(check_bilinear(kElastic, kStrength, kGamma).empty());
  EXPECT_FALSE(check_epp_shear(0.0, 0.1).empty());
  EXPECT_FALSE(check_exponential(1e6, 0.0).empty());
}

// Lattice-level patch tests with damage: the assembled gradient is the FD of the energy and the Hessian
// the FD of the gradient, with a history in which some Gauss points are softened, some unloading and some
// fully failed.
TEST(CohesiveLaws, LatticeGradientAndHessianWithDamage) {
  const Architecture arch{5e-6, 0.5e-6, 50e-9, 40e-9, 0.4};
  const BrickLattice lat = build_running_bond(arch, 4.1 * arch.period(), 3 * arch.row_pitch());
  const auto law = make_bilinear(kElastic, kStrength, kGamma);
  const MortarLaws<BilinearCohesiveMortar> laws{
      law, make_bilinear(LinearElasticMortar::from_moduli(4e9, 0.3, 40e-9), kStrength, kGamma)};
  BrickSystem<BilinearCohesiveMortar> sys(lat, laws, 2, 1.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<LawState> st(sys.state().size());
  for (auto& s : st) s.a = U(rng) < 0.2 ? 1.5 * law.env.df : U(rng) * 0.6 * law.env.df;
  sys.set_state(st);
  const double du = 0.3 * law.env.df;
  std::vector<double> q(sys.num_dofs());
  for (std::size_t i = 0; i < sys.num_bricks(); ++i) {
    q[3 * i] = du * (U(rng) - 0.5);
    q[3 * i + 1] = du * (U(rng) - 0.5);
    q[3 * i + 2] = du / arch.brick_length * (U(rng) - 0.5);
  }
  std::vector<double> g(q.size()), gp(q.size()), gm(q.size());
  sys.gradient(q.data(), g.data());
  const auto K = sys.hessian(q.data());
  const Eigen::MatrixXd Kd = Eigen::MatrixXd(K);
  double gmax = 0, kmax = 0;
  for (double v : g) gmax = std::max(gmax, std::fabs(v));
  for (Eigen::Index i = 0; i < Kd.size(); ++i) kmax = std::max(kmax, std::fabs(Kd.data()[i]));
  for (std::size_t j = 0; j < q.size(); ++j) {
    const double h = (j % 3 == 2 ? 1e-7 * du / arch.brick_length : 1e-7 * du);
    auto qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    const double fd = (sys.energy(qp.data()) - sys.energy(qm.data())) / (2 * h);
    const double sc = j % 3 == 2 ? arch.brick_length : 1.0;
    EXPECT_NEAR(fd, g[j], 1e-5 * gmax * sc) << "dof " << j;
    sys.gradient(qp.data(), gp.data());
    sys.gradient(qm.data(), gm.data());
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double sci = (i % 3 == 2 ? arch.brick_length : 1.0) * sc;
      EXPECT_NEAR((gp[i] - gm[i]) / (2 * h), Kd(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)),
                  1e-4 * kmax * sci)
          << "entry " << i << "," << j;
    }
  }
}

// Defects: removing bricks drops them with all their interfaces and renumbers the rest consistently;
// weak interfaces go to their own law slot.
TEST(Defects, RemoveBricksAndWeakenInterfaces) {
  const Architecture arch{5e-6, 0.5e-6, 50e-9, 40e-9, 0.5};
  BrickLattice lat = build_running_bond(arch, 6.1 * arch.period(), 4 * arch.row_pitch());
  const int bricks = lat.num_bricks;
  const std::size_t interfaces = lat.interfaces.size();
  // count the interfaces touching brick 7
  std::size_t touching = 0;
  for (std::size_t k = 0; k < interfaces; ++k)
    touching += (lat.interfaces.a[k] == 7 || lat.interfaces.b[k] == 7) ? 1 : 0;
  ASSERT_GT(touching, 0u);
  const double cx8 = lat.particles.cx[8], cy8 = lat.particles.cy[8];
  remove_bricks(lat, {7});
  EXPECT_EQ(lat.num_bricks, bricks - 1);
  EXPECT_EQ(lat.particles.size(), static_cast<std::size_t>(bricks - 1));
  EXPECT_EQ(lat.interfaces.size(), interfaces - touching);
  EXPECT_EQ(lat.particles.cx[7], cx8);  // old brick 8 is now brick 7
  EXPECT_EQ(lat.particles.cy[7], cy8);
  for (std::size_t k = 0; k < lat.interfaces.size(); ++k) {
    ASSERT_LT(lat.interfaces.a[k], lat.num_bricks);
    ASSERT_LT(lat.interfaces.b[k], lat.num_bricks);
    // arms still end where the two bricks face each other: reference gap equals the joint thickness
    const double ax = lat.particles.cx[static_cast<std::size_t>(lat.interfaces.a[k])] + lat.interfaces.ra0x[k];
    const double bx = lat.particles.cx[static_cast<std::size_t>(lat.interfaces.b[k])] + lat.interfaces.rb0x[k];
    const double ay = lat.particles.cy[static_cast<std::size_t>(lat.interfaces.a[k])] + lat.interfaces.ra0y[k];
    const double by = lat.particles.cy[static_cast<std::size_t>(lat.interfaces.b[k])] + lat.interfaces.rb0y[k];
    const double gap = std::hypot(bx - ax, by - ay);
    EXPECT_NEAR(gap, lat.interfaces.kind[k] == JointKind::bed ? arch.bed_thickness : arch.head_thickness, 1e-15);
  }
  EXPECT_THROW(remove_bricks(lat, {lat.num_bricks}), std::invalid_argument);
  const int changed = assign_law_in_box(lat, 0, 0, 1, 1.2 * arch.row_pitch(), 3);
  EXPECT_GT(changed, 0);
  for (std::size_t k = 0; k < lat.interfaces.size(); ++k) {
    const double ym = 0.5 * (lat.interfaces.y0[k] + lat.interfaces.y1[k]);
    EXPECT_EQ(lat.interfaces.law[k] == 3, ym <= 1.2 * arch.row_pitch());
  }
  EXPECT_THROW(assign_law_in_box(lat, 0, 0, 1, 1, 1), std::invalid_argument);
}

// Elastic bricks: every segment keeps its parent brick and the segments of a brick form one chain of
// links; the links of a whole brick stand for its whole length (link_span); bed interfaces join segments
// of equal extent in both rows (the brick is split where the neighbouring rows' head joints meet it), for
// n_s given and for graded segments, at an overlap other than 1/2.
TEST(Defects, ElasticBrickSegmentsAndLinks) {
  Architecture arch{5e-6, 0.5e-6, 50e-9, 40e-9, 0.3};
  arch.decay_length = arch.brick_length / 17.3;
  for (int segments : {4, 7, kAutoSegments}) {
    SCOPED_TRACE(segments);
    arch.segments = segments;
    const double width = 6.1 * arch.period(), L = arch.brick_length, tol = 1e-9 * L;
    const BrickLattice lat = build_running_bond(arch, width, 4 * arch.row_pitch());
    const auto& B = lat.particles;
    const auto& F = lat.interfaces;
    std::vector<double> length(static_cast<std::size_t>(lat.num_bricks), 0.0), span(length);
    std::vector<int> count(length.size(), 0);
    for (std::size_t i = 0; i < B.size(); ++i) {
      length[static_cast<std::size_t>(B.parent[i])] += B.length[i];
      ++count[static_cast<std::size_t>(B.parent[i])];
    }
    std::size_t links = 0;
    for (std::size_t k = 0; k < F.size(); ++k) {
      const auto a = static_cast<std::size_t>(F.a[k]), b = static_cast<std::size_t>(F.b[k]);
      if (F.kind[k] == JointKind::link) {
        ++links;
        EXPECT_EQ(B.parent[a], B.parent[b]);
        span[static_cast<std::size_t>(B.parent[a])] += F.span[k];
      } else if (F.kind[k] == JointKind::bed && B.cx[a] - 0.5 * B.length[a] > tol &&
                 B.cx[a] + 0.5 * B.length[a] < width - tol && B.cx[b] - 0.5 * B.length[b] > tol &&
                 B.cx[b] + 0.5 * B.length[b] < width - tol) {
        EXPECT_NEAR(F.length[k], B.length[a], tol);
        EXPECT_NEAR(F.length[k], B.length[b], tol);
      }
    }
    EXPECT_EQ(links, B.size() - static_cast<std::size_t>(lat.num_bricks));
    const auto edges = segment_edges(arch, false);
    for (std::size_t p = 0; p < length.size(); ++p) {
      if (std::fabs(length[p] - L) > tol) continue;  // partial brick at the outline
      EXPECT_NEAR(span[p], L, 1e-12 * L);
      EXPECT_EQ(count[p], static_cast<int>(edges.size()) - 1);
      if (segments != kAutoSegments) {
        EXPECT_EQ(count[p], segments);
      }
    }
  }
  // a system with links needs the brick moduli
  const BrickLattice lat = build_running_bond(arch, 6.1 * arch.period(), 4 * arch.row_pitch());
  const MortarLaws<LinearElasticMortar> laws{kElastic, kElastic};
  EXPECT_THROW(BrickSystem<LinearElasticMortar>(lat, laws, 2, 1.0), std::invalid_argument);
  for (int bad : {0, 2, kMaxSegments + 1, -3}) {
    arch.segments = bad;
    arch.decay_length = 0.0;
    EXPECT_FALSE(arch.check().empty()) << bad;
  }
}

// Segment edges of graded bricks increase from 0 to L with no sliver, and the brick's end segment is at
// most a tenth of the decay length (shorter where the neighbouring rows' head gap meets the brick end),
// for overlaps near 0 and 1 too.
TEST(Defects, SegmentEdgesAreOrderedAndGraded) {
  for (double s : {1e-3, 0.2, 0.5, 0.77, 1.0 - 1e-3})
    for (bool odd : {false, true}) {
      Architecture arch{5e-6, 0.5e-6, 25e-9, 25e-9, s};
      arch.segments = kAutoSegments;
      arch.decay_length = arch.brick_length / 30.0;
      const auto e = segment_edges(arch, odd);
      ASSERT_GE(e.size(), 3u);
      EXPECT_EQ(e.front(), 0.0);
      EXPECT_EQ(e.back(), arch.brick_length);
      for (std::size_t i = 0; i + 1 < e.size(); ++i) EXPECT_GT(e[i + 1] - e[i], 1e-6 * arch.brick_length);
      EXPECT_LE(e[1], 0.1 * arch.decay_length * (1.0 + 1e-9));
    }
}

namespace {
/// The smallest separation on a grid of `n` points up to `d_max` (pure opening, or pure sliding when
/// `shear`) at which `softened(tangent or traction there)` holds: a brute-force onset of softening.
template <class Law, class Pred>
double first_softened(const Law& law, double d_max, bool shear, Pred softened, int n = 200000) {
  for (int i = 1; i <= n; ++i) {
    const double d = d_max * i / n;
    if (softened(law, shear ? 0.0 : d, shear ? d : 0.0)) return d;
  }
  return -1.0;
}
}  // namespace

// onset_progress() is the failure progress where the law starts to soften: checked against a scan of
// the tangent (bilinear: the normal stiffness leaves k; EPP: the shear stiffness leaves k_t) or of the
// traction (exponential: past its peak) to the grid spacing of the scan.
TEST(CohesiveLaws, OnsetProgressIsWhereTheLawStartsToSoften) {
  const auto bilinear = make_bilinear(kElastic, kStrength, kGamma);
  const double df = bilinear.env.failure_separation();
  const double d_bi = first_softened(bilinear, df, false, [](const auto& l, double dn, double dt) {
    double cnn, cnt, ctt;
    l.tangent(dn, dt, LawState{}, cnn, cnt, ctt);
    return cnn < 0.999 * l.env.k;
  });
  EXPECT_NEAR(bilinear.onset_progress(), d_bi / df, 2.0 / 200000);

  const auto expo = make_exponential(kElastic, kStrength, kGamma);
  const double dfe = expo.env.failure_separation();
  const double d_ex = first_softened(expo, dfe, false, [](const auto& l, double dn, double) {
    double tn0, tt0, tn1, tt1;
    l.traction(dn, 0.0, LawState{}, tn0, tt0);
    l.traction(dn * (1.0 + 1e-6), 0.0, LawState{}, tn1, tt1);
    return tn1 < tn0;
  });
  EXPECT_NEAR(expo.onset_progress(), d_ex / dfe, 2.0 / 200000);

  const auto epp = make_epp_shear(kElastic, 20e6, 0.5, 50e-9);
  const double d_ep = first_softened(epp, epp.slip_f, true, [](const auto& l, double dn, double dt) {
    double cnn, cnt, ctt;
    l.tangent(dn, dt, LawState{}, cnn, cnt, ctt);
    return ctt < 0.999 * l.k_t;
  });
  EXPECT_NEAR(epp.onset_progress(), d_ep / epp.slip_f, 2.0 / 200000);
  EXPECT_EQ(kElastic.onset_progress(), 1.0);  // never softens
}

#include "sph/linear_stiffness.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace toughness::sph {
namespace {

/// The elasticity matrix of the strain components (xx, yy[, zz], xy[, yz, xz]) with the shear components
/// taken as tensor components, so that eps^T D eps / 2 = lambda tr(eps)^2 / 2 + mu eps : eps.
Eigen::MatrixXd elasticity(int d, const SolidLaw& law) {
  const int nn = d, ns = d == 2 ? 1 : 3;
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(nn + ns, nn + ns);
  for (int r = 0; r < nn; ++r)
    for (int c = 0; c < nn; ++c) D(r, c) = law.lambda + (r == c ? 2.0 * law.mu : 0.0);
  for (int s = 0; s < ns; ++s) D(nn + s, nn + s) = 4.0 * law.mu;
  return D;
}

/// The (row, column) of the tensor behind each shear strain component.
constexpr int kShear[3][2] = {{0, 1}, {1, 2}, {0, 2}};

/// Particle i's dense block over its local particles (i first, then its family) into Kl.
void particle_block(const Body& b, const SolidLaw& law, const Eigen::MatrixXd& D, std::size_t i, Eigen::MatrixXd& Kl) {
  const int d = b.dim;
  const auto r0 = static_cast<std::size_t>(b.row[i]);
  const int m = static_cast<int>(b.row[i + 1] - b.row[i]), nl = m + 1;
  Eigen::MatrixXd a(nl, 3);  // a_p for p >= 1; a_0 = -sum (the coefficient of u_i)
  a.setZero();
  const auto& L = b.L[i];
  for (int p = 1; p < nl; ++p) {
    const std::size_t s = r0 + static_cast<std::size_t>(p - 1);
    const auto j = static_cast<std::size_t>(b.neighbor[s]);
    const double w[3] = {b.wx[s], b.wy[s], b.wz[s]};
    for (int c = 0; c < 3; ++c)
      a(p, c) =
          b.volume[j] * (L[static_cast<std::size_t>(3 * c)] * w[0] + L[static_cast<std::size_t>(3 * c + 1)] * w[1] +
                         L[static_cast<std::size_t>(3 * c + 2)] * w[2]);
    a.row(0) -= a.row(p);
  }
  // strain part: eps = B q over the local DOFs
  const int ns = d == 2 ? 1 : 3;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(d + ns, d * nl);
  for (int p = 0; p < nl; ++p) {
    for (int r = 0; r < d; ++r) B(r, d * p + r) = a(p, r);
    for (int s = 0; s < ns; ++s) {
      const int r = kShear[s][0], c = kShear[s][1];
      B(d + s, d * p + r) += 0.5 * a(p, c);
      B(d + s, d * p + c) += 0.5 * a(p, r);
    }
  }
  Kl.noalias() = b.volume[i] * B.transpose() * D * B;
  if (law.hourglass == 0.0) return;
  // hourglass part: e_ij[r] = g^T q_r with g over the local particles, the same for every component
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nl, nl);
  Eigen::VectorXd g(nl);
  for (int p = 1; p < nl; ++p) {
    const std::size_t s = r0 + static_cast<std::size_t>(p - 1);
    const auto j = static_cast<std::size_t>(b.neighbor[s]);
    const double X[3] = {b.x[j] - b.x[i], b.y[j] - b.y[i], b.z[j] - b.z[i]};
    for (int l = 0; l < nl; ++l) g(l) = -(a(l, 0) * X[0] + a(l, 1) * X[1] + a(l, 2) * X[2]);
    g(p) += 1.0;
    g(0) -= 1.0;
    M.noalias() += law.hourglass * law.mu * b.pair_weight[s] * g * g.transpose();
  }
  for (int p = 0; p < nl; ++p)
    for (int q = 0; q < nl; ++q)
      for (int r = 0; r < d; ++r) Kl(d * p + r, d * q + r) += M(p, q);
}

/// The particles each particle's DOFs couple to: itself, its family and their families (sorted).
std::vector<std::vector<std::int32_t>> coupling(const Body& b) {
  const std::size_t n = b.size();
  std::vector<std::vector<std::int32_t>> out(n);
  std::vector<std::size_t> mark(n, n);
  for (std::size_t p = 0; p < n; ++p) {
    auto& c = out[p];
    auto add_family = [&](std::size_t j) {
      if (mark[j] != p) mark[j] = p, c.push_back(static_cast<std::int32_t>(j));
      for (auto k = b.row[j]; k < b.row[j + 1]; ++k) {
        const auto q = static_cast<std::size_t>(b.neighbor[static_cast<std::size_t>(k)]);
        if (mark[q] != p) mark[q] = p, c.push_back(static_cast<std::int32_t>(q));
      }
    };
    add_family(p);
    for (auto k = b.row[p]; k < b.row[p + 1]; ++k)
      add_family(static_cast<std::size_t>(b.neighbor[static_cast<std::size_t>(k)]));
    std::sort(c.begin(), c.end());
  }
  return out;
}

}  // namespace

Eigen::SparseMatrix<double> solid_stiffness(const Body& b, const SolidLaw& law) {
  if (law.kind != SolidLaw::Kind::linear) throw std::invalid_argument("SPH stiffness: the linear law only");
  const int d = b.dim;
  const std::size_t n = b.size();
  const auto ndof = static_cast<Eigen::Index>(n) * d;
  // The pattern first (each column's rows in order), then every particle's block added in place.
  const auto pattern = coupling(b);
  Eigen::SparseMatrix<double> K(ndof, ndof);
  Eigen::VectorXi per_column(ndof);
  for (std::size_t p = 0; p < n; ++p)
    for (int r = 0; r < d; ++r)
      per_column[static_cast<Eigen::Index>(p) * d + r] = static_cast<int>(pattern[p].size()) * d;
  K.reserve(per_column);
  for (std::size_t p = 0; p < n; ++p)
    for (int r = 0; r < d; ++r)
      for (std::int32_t q : pattern[p])
        for (int c = 0; c < d; ++c)
          K.insert(static_cast<Eigen::Index>(q) * d + c, static_cast<Eigen::Index>(p) * d + r) = 0.0;
  const Eigen::MatrixXd D = elasticity(d, law);
  Eigen::MatrixXd Kl;
  std::vector<Eigen::Index> dof;
  for (std::size_t i = 0; i < n; ++i) {
    particle_block(b, law, D, i, Kl);
    const int nl = static_cast<int>(b.row[i + 1] - b.row[i]) + 1;
    dof.assign(static_cast<std::size_t>(d * nl), 0);
    for (int p = 0; p < nl; ++p) {
      const auto particle = p == 0
                                ? static_cast<Eigen::Index>(i)
                                : static_cast<Eigen::Index>(
                                      b.neighbor[static_cast<std::size_t>(b.row[i]) + static_cast<std::size_t>(p - 1)]);
      for (int r = 0; r < d; ++r) dof[static_cast<std::size_t>(d * p + r)] = particle * d + r;
    }
    for (Eigen::Index c = 0; c < Kl.cols(); ++c)
      for (Eigen::Index r = 0; r < Kl.rows(); ++r)
        if (Kl(r, c) != 0.0) K.coeffRef(dof[static_cast<std::size_t>(r)], dof[static_cast<std::size_t>(c)]) += Kl(r, c);
  }
  K.makeCompressed();
  return K;
}

}  // namespace toughness::sph

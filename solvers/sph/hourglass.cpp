#include "sph/hourglass.hpp"

namespace toughness::sph {
namespace {

struct PairTerms {
  std::vector<Tensor> B;           // R_i L_i, R_i = sum_j c_ij e_ij X_ij^T
  std::vector<double> tx, ty, tz;  // B_i s_i, s_i = sum_j V_j w_ij
  std::vector<double> energy;      // 1/2 sum_j c_ij |e_ij|^2
};

/// e_ij = (u_j - u_i) - (F_i - I) X_ij of slot s in i's row; X gets X_ij.
inline void pair_error(const Body& b, const Tensor& F, std::size_t i, std::size_t s, const std::vector<double>& ux,
                       const std::vector<double>& uy, const std::vector<double>& uz, double e[3], double X[3]) {
  const auto j = static_cast<std::size_t>(b.neighbor[s]);
  X[0] = b.x[j] - b.x[i];
  X[1] = b.y[j] - b.y[i];
  X[2] = b.z[j] - b.z[i];
  const double du[3] = {ux[j] - ux[i], uy[j] - uy[i], uz[j] - uz[i]};
  for (int r = 0; r < 3; ++r) {
    double g = 0.0;
    for (int c = 0; c < 3; ++c) g += (F[static_cast<std::size_t>(3 * r + c)] - (r == c ? 1.0 : 0.0)) * X[c];
    e[r] = du[r] - g;
  }
}

PairTerms pair_terms(const core::Exec& exec, const Body& b, double stiffness, const std::vector<Tensor>& F,
                     const std::vector<double>& ux, const std::vector<double>& uy, const std::vector<double>& uz) {
  const std::size_t N = b.size();
  PairTerms p{std::vector<Tensor>(N), std::vector<double>(N), std::vector<double>(N), std::vector<double>(N),
              std::vector<double>(N)};
  core::forall(exec, N, [&](std::size_t i) {
    Tensor R{};
    double energy = 0.0;
    for (auto k = b.row[i]; k < b.row[i + 1]; ++k) {
      const auto slot = static_cast<std::size_t>(k);
      double e[3], X[3];
      pair_error(b, F[i], i, slot, ux, uy, uz, e, X);
      const double c = stiffness * b.pair_weight[slot];
      energy += 0.5 * c * (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
      for (int r = 0; r < 3; ++r)
        for (int q = 0; q < 3; ++q) R[static_cast<std::size_t>(3 * r + q)] += c * e[r] * X[q];
    }
    Tensor B{};
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q)
        for (int m = 0; m < 3; ++m)
          B[static_cast<std::size_t>(3 * r + q)] +=
              R[static_cast<std::size_t>(3 * r + m)] * b.L[i][static_cast<std::size_t>(3 * m + q)];
    const auto& s = b.gradient_sum[i];
    p.B[i] = B;
    p.tx[i] = B[0] * s[0] + B[1] * s[1] + B[2] * s[2];
    p.ty[i] = B[3] * s[0] + B[4] * s[1] + B[5] * s[2];
    p.tz[i] = B[6] * s[0] + B[7] * s[1] + B[8] * s[2];
    p.energy[i] = energy;
  });
  return p;
}

}  // namespace

double add_hourglass_forces(const core::Exec& exec, const Body& b, double stiffness, const std::vector<Tensor>& F,
                            const std::vector<double>& ux, const std::vector<double>& uy, const std::vector<double>& uz,
                            std::vector<double>& fx, std::vector<double>& fy, std::vector<double>& fz) {
  if (stiffness == 0.0) return 0.0;
  const PairTerms p = pair_terms(exec, b, stiffness, F, ux, uy, uz);
  // f_k = sum_j (c_kj e_kj - c_jk e_jk) - V_k sum_j B_j w_kj - B_k s_k  (families are symmetric)
  core::forall(exec, b.size(), [&](std::size_t k) {
    double f[3] = {-p.tx[k], -p.ty[k], -p.tz[k]};
    for (auto q = b.row[k]; q < b.row[k + 1]; ++q) {
      const auto slot = static_cast<std::size_t>(q);
      const auto j = static_cast<std::size_t>(b.neighbor[slot]);
      double e[3], X[3];
      pair_error(b, F[k], k, slot, ux, uy, uz, e, X);
      const double c = stiffness * b.pair_weight[slot];
      // e_jk and c_jk from j's side: X_jk = -X, e_jk = (u_k - u_j) + (F_j - I) X, c_jk = c_kj n_k / n_j
      const double du[3] = {ux[k] - ux[j], uy[k] - uy[j], uz[k] - uz[j]};
      const double cjk = c * b.kernel_sum[k] / b.kernel_sum[j];
      const double w[3] = {b.wx[slot], b.wy[slot], b.wz[slot]};
      for (int r = 0; r < 3; ++r) {
        double g = 0.0, Bw = 0.0;
        for (int m = 0; m < 3; ++m) {
          g += (F[j][static_cast<std::size_t>(3 * r + m)] - (r == m ? 1.0 : 0.0)) * X[m];
          Bw += p.B[j][static_cast<std::size_t>(3 * r + m)] * w[m];
        }
        f[r] += c * e[r] - cjk * (du[r] + g) - b.volume[k] * Bw;
      }
    }
    fx[k] += f[0];
    fy[k] += f[1];
    fz[k] += f[2];
  });
  return core::reduce_sum(exec, b.size(), [&](std::size_t i) { return p.energy[i]; });
}

}  // namespace toughness::sph

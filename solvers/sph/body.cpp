#include "sph/body.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace toughness::sph {
namespace {

/// Neighbours within the support radius, by a grid of cells of that size; each family in index order.
void find_families(Body& b) {
  const double R = 2.0 * b.h, R2 = R * R;
  const std::size_t n = b.size();
  auto cell = [&](double v) { return static_cast<std::int64_t>(std::floor(v / R)); };
  auto key = [](std::int64_t i, std::int64_t j, std::int64_t k) {
    return (i * 73856093) ^ (j * 19349663) ^ (k * 83492791);
  };
  std::unordered_map<std::int64_t, std::vector<std::int32_t>> cells;
  for (std::size_t p = 0; p < n; ++p)
    cells[key(cell(b.x[p]), cell(b.y[p]), cell(b.z[p]))].push_back(static_cast<std::int32_t>(p));
  b.row.assign(1, 0);
  std::vector<std::int32_t> mine;
  for (std::size_t p = 0; p < n; ++p) {
    mine.clear();
    const std::int64_t ci = cell(b.x[p]), cj = cell(b.y[p]), ck = cell(b.z[p]);
    const int dz = b.dim == 3 ? 1 : 0;
    for (std::int64_t a = -1; a <= 1; ++a)
      for (std::int64_t c = -1; c <= 1; ++c)
        for (std::int64_t e = -dz; e <= dz; ++e) {
          const auto it = cells.find(key(ci + a, cj + c, ck + e));
          if (it == cells.end()) continue;
          for (std::int32_t q : it->second) {
            if (static_cast<std::size_t>(q) == p) continue;
            const double dx = b.x[q] - b.x[p], dy = b.y[q] - b.y[p], dzz = b.z[q] - b.z[p];
            const double r2 = dx * dx + dy * dy + dzz * dzz;
            // the hashed cell may hold far particles: the distance decides
            if (r2 < R2 && std::find(mine.begin(), mine.end(), q) == mine.end()) mine.push_back(q);
          }
        }
    std::sort(mine.begin(), mine.end());
    b.neighbor.insert(b.neighbor.end(), mine.begin(), mine.end());
    b.row.push_back(static_cast<std::int64_t>(b.neighbor.size()));
  }
}

/// Pair kernel values and gradients, and each particle's correction matrix.
void pair_gradients(Body& b) {
  const WendlandC2 W{b.dim, b.h};
  const std::size_t m = b.neighbor.size();
  b.wx.assign(m, 0.0);
  b.wy.assign(m, 0.0);
  b.wz.assign(m, 0.0);
  b.w.assign(m, 0.0);
  b.pair_weight.assign(m, 0.0);
  b.L.assign(b.size(), {});
  b.kernel_sum.assign(b.size(), 0.0);
  b.gradient_sum.assign(b.size(), {});
  for (std::size_t i = 0; i < b.size(); ++i) {
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    for (auto k = b.row[i]; k < b.row[i + 1]; ++k) {
      const auto s = static_cast<std::size_t>(k);
      const auto j = static_cast<std::size_t>(b.neighbor[s]);
      const Eigen::Vector3d d(b.x[j] - b.x[i], b.y[j] - b.y[i], b.z[j] - b.z[i]);
      const double r = d.norm();
      const Eigen::Vector3d g = W.derivative(r) / r * d;
      b.wx[s] = g[0];
      b.wy[s] = g[1];
      b.wz[s] = g[2];
      b.w[s] = W.value(r);
      M += b.volume[j] * g * d.transpose();
      b.kernel_sum[i] += b.volume[j] * b.w[s];
      for (int c = 0; c < 3; ++c) b.gradient_sum[i][static_cast<std::size_t>(c)] += b.volume[j] * g[c];
    }
    for (auto k = b.row[i]; k < b.row[i + 1]; ++k) {
      const auto s = static_cast<std::size_t>(k);
      const auto j = static_cast<std::size_t>(b.neighbor[s]);
      const double dx = b.x[j] - b.x[i], dy = b.y[j] - b.y[i], dz = b.z[j] - b.z[i];
      b.pair_weight[s] = b.volume[i] * b.volume[j] * b.w[s] / (b.kernel_sum[i] * (dx * dx + dy * dy + dz * dz));
    }
    if (b.dim == 2) M(2, 2) = 1.0;  // no z gradient in 2D
    Eigen::FullPivLU<Eigen::Matrix3d> lu(M);
    if (!lu.isInvertible())
      throw std::invalid_argument("SPH: particle " + std::to_string(i) +
                                  " has too few neighbours in a plane for a gradient (h too small?)");
    const Eigen::Matrix3d Li = lu.inverse();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) b.L[i][static_cast<std::size_t>(3 * r + c)] = Li(r, c);
  }
}

}  // namespace

namespace {

Body particles(int dim, double h, std::vector<double> x, std::vector<double> y, std::vector<double> z,
               std::vector<double> volume) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("SPH: dimension must be 2 or 3");
  if (!(h > 0.0)) throw std::invalid_argument("SPH: the smoothing length must be positive");
  if (x.size() != y.size() || x.size() != z.size() || x.size() != volume.size())
    throw std::invalid_argument("SPH: positions and volumes differ in length");
  Body b;
  b.dim = dim;
  b.h = h;
  b.x = std::move(x);
  b.y = std::move(y);
  b.z = std::move(z);
  b.volume = std::move(volume);
  return b;
}

/// Sorted rows, indices in range, and j in i's row exactly when i is in j's.
void check_families(const Body& b) {
  const std::size_t n = b.size();
  if (b.row.size() != n + 1 || b.row.front() != 0 || b.row.back() != static_cast<std::int64_t>(b.neighbor.size()))
    throw std::invalid_argument("SPH: the family offsets do not match the particles and neighbours");
  auto has = [&](std::size_t i, std::int32_t j) {
    const auto* first = b.neighbor.data() + b.row[i];
    const auto* last = b.neighbor.data() + b.row[i + 1];
    return std::binary_search(first, last, j);
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (b.row[i + 1] < b.row[i]) throw std::invalid_argument("SPH: family offsets must not decrease");
    for (auto k = b.row[i]; k < b.row[i + 1]; ++k) {
      const std::int32_t j = b.neighbor[static_cast<std::size_t>(k)];
      if (j < 0 || static_cast<std::size_t>(j) >= n || static_cast<std::size_t>(j) == i ||
          (k > b.row[i] && b.neighbor[static_cast<std::size_t>(k) - 1] >= j))
        throw std::invalid_argument("SPH: particle " + std::to_string(i) +
                                    "'s family is not sorted, distinct and in range");
      if (!has(static_cast<std::size_t>(j), static_cast<std::int32_t>(i)))
        throw std::invalid_argument("SPH: the families are not symmetric (" + std::to_string(i) + " and " +
                                    std::to_string(j) + ")");
    }
  }
}

}  // namespace

Body build_body(int dim, double h, std::vector<double> x, std::vector<double> y, std::vector<double> z,
                std::vector<double> volume) {
  Body b = particles(dim, h, std::move(x), std::move(y), std::move(z), std::move(volume));
  find_families(b);
  pair_gradients(b);
  return b;
}

Body build_body(int dim, double h, std::vector<double> x, std::vector<double> y, std::vector<double> z,
                std::vector<double> volume, std::vector<std::int64_t> row, std::vector<std::int32_t> neighbor) {
  Body b = particles(dim, h, std::move(x), std::move(y), std::move(z), std::move(volume));
  b.row = std::move(row);
  b.neighbor = std::move(neighbor);
  check_families(b);
  pair_gradients(b);
  return b;
}

Body build_box(int dim, double dx, std::array<double, 3> lo, std::array<double, 3> hi, double h_factor,
               double thickness) {
  if (!(dx > 0.0)) throw std::invalid_argument("SPH: the spacing must be positive");
  std::array<long, 3> cells{};
  for (int c = 0; c < 3; ++c) cells[static_cast<std::size_t>(c)] = std::lround((hi[c] - lo[c]) / dx);
  if (dim == 2) cells[2] = 1;
  std::vector<double> x, y, z, v;
  const double vol = dim == 3 ? dx * dx * dx : dx * dx * thickness;
  for (long k = 0; k < cells[2]; ++k)
    for (long j = 0; j < cells[1]; ++j)
      for (long i = 0; i < cells[0]; ++i) {
        x.push_back(lo[0] + (static_cast<double>(i) + 0.5) * dx);
        y.push_back(lo[1] + (static_cast<double>(j) + 0.5) * dx);
        z.push_back(dim == 3 ? lo[2] + (static_cast<double>(k) + 0.5) * dx : 0.0);
        v.push_back(vol);
      }
  return build_body(dim, h_factor * dx, std::move(x), std::move(y), std::move(z), std::move(v));
}

}  // namespace toughness::sph

#include "sph/fluid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "sph/kernel.hpp"

namespace toughness::sph {
namespace {

/// Particles binned into cells at least h wide, rebuilt from the current positions. A periodic axis has
/// a whole number (at least 3) of cells over its period, indices wrap and distances take the nearest image.
class Cells {
 public:
  Cells(const Fluid& f, const FluidParameters& p) : f_(f), h_(p.h), period_(p.period) {
    for (int c = 0; c < 3; ++c) {
      const double L = period_[static_cast<std::size_t>(c)];
      if (L > 0.0) {
        count_[static_cast<std::size_t>(c)] = static_cast<std::int64_t>(std::floor(L / h_));
        if (count_[static_cast<std::size_t>(c)] < 3)
          throw std::invalid_argument("SPH fluid: a periodic length must hold at least three supports");
        size_[static_cast<std::size_t>(c)] = L / static_cast<double>(count_[static_cast<std::size_t>(c)]);
      } else {
        size_[static_cast<std::size_t>(c)] = h_;
      }
    }
    for (std::size_t i = 0; i < f.size(); ++i) bins_[key(cell_of(i))].push_back(i);
  }
  /// Calls visit(j, dx, dy, dz, r) for every j != i within h of particle i (dx = x_i - x_j, nearest image).
  template <class Visit>
  void neighbours(std::size_t i, Visit&& visit) const {
    const Index ci = cell_of(i);
    for (std::int64_t a = -1; a <= 1; ++a)
      for (std::int64_t b = -1; b <= 1; ++b)
        for (std::int64_t c = -1; c <= 1; ++c) {
          const Index cj = wrap({ci[0] + a, ci[1] + b, ci[2] + c});
          const auto it = bins_.find(key(cj));
          if (it == bins_.end()) continue;
          for (std::size_t j : it->second) {
            if (j == i || cell_of(j) != cj) continue;  // a hashed bin may hold particles of another cell
            const double dx = image(f_.x[i] - f_.x[j], 0), dy = image(f_.y[i] - f_.y[j], 1),
                         dz = image(f_.z[i] - f_.z[j], 2);
            const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
            if (r < h_) visit(j, dx, dy, dz, r);
          }
        }
  }

 private:
  using Index = std::array<std::int64_t, 3>;
  Index wrap(Index c) const {
    for (std::size_t k = 0; k < 3; ++k)
      if (count_[k] > 0) c[k] = ((c[k] % count_[k]) + count_[k]) % count_[k];
    return c;
  }
  Index cell_of(std::size_t i) const {
    const double v[3] = {f_.x[i], f_.y[i], f_.z[i]};
    Index c{};
    for (std::size_t k = 0; k < 3; ++k) c[k] = static_cast<std::int64_t>(std::floor(v[k] / size_[k]));
    return wrap(c);
  }
  double image(double d, std::size_t k) const {
    const double L = period_[k];
    return L > 0.0 ? d - L * std::round(d / L) : d;
  }
  static std::int64_t key(const Index& c) { return (c[0] * 73856093) ^ (c[1] * 19349663) ^ (c[2] * 83492791); }
  const Fluid& f_;
  double h_;
  std::array<double, 3> period_;
  std::array<double, 3> size_{};
  std::array<std::int64_t, 3> count_{0, 0, 0};
  std::unordered_map<std::int64_t, std::vector<std::size_t>> bins_;
};

}  // namespace

Fluid fluid_block(double dx, const FluidParameters& p, std::array<double, 3> lo, std::array<double, 3> hi,
                  std::array<double, 3> wall_lo, std::array<double, 3> wall_hi, bool lid) {
  if (!(dx > 0.0)) throw std::invalid_argument("SPH fluid: the spacing must be positive");
  Fluid f;
  // the summation density of a full family on the lattice, per unit mass
  const Poly6 W{3, p.h};
  double lattice = 0.0;
  const auto reach = static_cast<long>(std::ceil(p.h / dx));
  for (long i = -reach; i <= reach; ++i)
    for (long j = -reach; j <= reach; ++j)
      for (long k = -reach; k <= reach; ++k)
        lattice += W.value(dx * std::sqrt(static_cast<double>(i * i + j * j + k * k)));
  const double m = p.rho0 / lattice;
  std::array<long, 3> n{};
  for (int c = 0; c < 3; ++c) n[static_cast<std::size_t>(c)] = std::lround((wall_hi[c] - wall_lo[c]) / dx);
  for (long k = 0; k < n[2]; ++k)
    for (long j = 0; j < n[1]; ++j)
      for (long i = 0; i < n[0]; ++i) {
        const double q[3] = {wall_lo[0] + (static_cast<double>(i) + 0.5) * dx,
                             wall_lo[1] + (static_cast<double>(j) + 0.5) * dx,
                             wall_lo[2] + (static_cast<double>(k) + 0.5) * dx};
        const bool inside = q[0] > lo[0] && q[0] < hi[0] && q[1] > lo[1] && q[1] < hi[1] && q[2] > lo[2];
        const bool fluid = inside && q[2] < hi[2];
        if (!fluid && inside && !lid) continue;  // above the fluid, inside the walls: empty
        f.x.push_back(q[0]);
        f.y.push_back(q[1]);
        f.z.push_back(q[2]);
        f.wall.push_back(fluid ? 0 : 1);
      }
  const std::size_t N = f.x.size();
  f.vx.assign(N, 0.0);
  f.vy.assign(N, 0.0);
  f.vz.assign(N, 0.0);
  f.mass.assign(N, m);
  f.density.assign(N, p.rho0);
  f.pressure.assign(N, 0.0);
  return f;
}

namespace {

void density_with(const core::Exec& exec, const Cells& cells, Fluid& f, const FluidParameters& p) {
  const Poly6 W{3, p.h};
  core::forall(exec, f.size(), [&](std::size_t i) {
    double rho = f.mass[i] * W.value(0.0);
    cells.neighbours(i, [&](std::size_t j, double, double, double, double r) { rho += f.mass[j] * W.value(r); });
    f.density[i] = rho;
    f.pressure[i] = std::max(0.0, p.kappa * (rho - p.rho0));
  });
}

void accelerations_with(const core::Exec& exec, const Cells& cells, const Fluid& f, const FluidParameters& p,
                        std::vector<double>& ax, std::vector<double>& ay, std::vector<double>& az) {
  const Spiky S{3, p.h};
  const Viscosity3 V{p.h};
  ax.assign(f.size(), 0.0);
  ay.assign(f.size(), 0.0);
  az.assign(f.size(), 0.0);
  core::forall(exec, f.size(), [&](std::size_t i) {
    if (f.wall[i]) return;
    const double pi = f.pressure[i] / (f.density[i] * f.density[i]);
    double a[3] = {p.gravity[0], p.gravity[1], p.gravity[2]};
    cells.neighbours(i, [&](std::size_t j, double dx, double dy, double dz, double r) {
      // pressure: -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad W, grad W = W'(r) (x_i - x_j)/r
      const double c = -f.mass[j] * (pi + f.pressure[j] / (f.density[j] * f.density[j])) * S.derivative(r) / r;
      // viscosity: (mu / rho_i) sum_j (m_j / rho_j) (v_j - v_i) lap W_mu
      const double v = p.mu / f.density[i] * f.mass[j] / f.density[j] * V.laplacian(r);
      a[0] += c * dx + v * (f.vx[j] - f.vx[i]);
      a[1] += c * dy + v * (f.vy[j] - f.vy[i]);
      a[2] += c * dz + v * (f.vz[j] - f.vz[i]);
    });
    ax[i] = a[0];
    ay[i] = a[1];
    az[i] = a[2];
  });
}

}  // namespace

void update_density(const core::Exec& exec, Fluid& f, const FluidParameters& p) {
  if (!(p.h > 0.0)) throw std::invalid_argument("SPH fluid: the kernel support must be positive");
  density_with(exec, Cells(f, p), f, p);
}

void accelerations(const core::Exec& exec, const Fluid& f, const FluidParameters& p, std::vector<double>& ax,
                   std::vector<double>& ay, std::vector<double>& az) {
  accelerations_with(exec, Cells(f, p), f, p, ax, ay, az);
}

void run(const core::Exec& exec, Fluid& f, const FluidParameters& p, double dt, std::size_t steps) {
  if (!(p.h > 0.0)) throw std::invalid_argument("SPH fluid: the kernel support must be positive");
  std::vector<double> ax, ay, az;
  for (std::size_t s = 0; s < steps; ++s) {
    const Cells cells(f, p);  // the positions of this step serve the density and the forces
    density_with(exec, cells, f, p);
    accelerations_with(exec, cells, f, p, ax, ay, az);
    core::forall(exec, f.size(), [&](std::size_t i) {
      if (f.wall[i]) return;
      f.vx[i] += dt * ax[i];
      f.vy[i] += dt * ay[i];
      f.vz[i] += dt * az[i];
      f.x[i] += dt * f.vx[i];
      f.y[i] += dt * f.vy[i];
      f.z[i] += dt * f.vz[i];
      double* q[3] = {&f.x[i], &f.y[i], &f.z[i]};
      for (std::size_t c = 0; c < 3; ++c)
        if (p.period[c] > 0.0) *q[c] -= p.period[c] * std::floor(*q[c] / p.period[c]);
    });
  }
  update_density(exec, f, p);
}

}  // namespace toughness::sph

#include "sph/fluid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "sph/kernel.hpp"

namespace toughness::sph {
namespace {

/// Particles binned into cubic cells of side h, rebuilt from the current positions.
class Cells {
 public:
  Cells(const Fluid& f, double h) : f_(f), h_(h) {
    for (std::size_t i = 0; i < f.size(); ++i) bins_[key(cell(f.x[i]), cell(f.y[i]), cell(f.z[i]))].push_back(i);
  }
  /// Calls visit(j, dx, dy, dz, r) for every j != i within h of particle i (dx = x_i - x_j).
  template <class Visit>
  void neighbours(std::size_t i, Visit&& visit) const {
    const auto ci = cell(f_.x[i]), cj = cell(f_.y[i]), ck = cell(f_.z[i]);
    for (std::int64_t a = -1; a <= 1; ++a)
      for (std::int64_t b = -1; b <= 1; ++b)
        for (std::int64_t c = -1; c <= 1; ++c) {
          const auto it = bins_.find(key(ci + a, cj + b, ck + c));
          if (it == bins_.end()) continue;
          for (std::size_t j : it->second) {
            if (j == i) continue;
            const double dx = f_.x[i] - f_.x[j], dy = f_.y[i] - f_.y[j], dz = f_.z[i] - f_.z[j];
            const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
            if (r < h_ && cell_of(j, ci + a, cj + b, ck + c)) visit(j, dx, dy, dz, r);
          }
        }
  }

 private:
  std::int64_t cell(double v) const { return static_cast<std::int64_t>(std::floor(v / h_)); }
  static std::int64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {
    return (i * 73856093) ^ (j * 19349663) ^ (k * 83492791);
  }
  /// A hashed bin may hold particles of another cell: each j is visited from its own cell only.
  bool cell_of(std::size_t j, std::int64_t i, std::int64_t k, std::int64_t l) const {
    return cell(f_.x[j]) == i && cell(f_.y[j]) == k && cell(f_.z[j]) == l;
  }
  const Fluid& f_;
  double h_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> bins_;
};

}  // namespace

Fluid fluid_block(double dx, const FluidParameters& p, std::array<double, 3> lo, std::array<double, 3> hi,
                  std::array<double, 3> wall_lo, std::array<double, 3> wall_hi) {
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
        if (!fluid && inside) continue;  // above the fluid, inside the walls: empty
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
  density_with(exec, Cells(f, p.h), f, p);
}

void accelerations(const core::Exec& exec, const Fluid& f, const FluidParameters& p, std::vector<double>& ax,
                   std::vector<double>& ay, std::vector<double>& az) {
  accelerations_with(exec, Cells(f, p.h), f, p, ax, ay, az);
}

void run(const core::Exec& exec, Fluid& f, const FluidParameters& p, double dt, std::size_t steps) {
  if (!(p.h > 0.0)) throw std::invalid_argument("SPH fluid: the kernel support must be positive");
  std::vector<double> ax, ay, az;
  for (std::size_t s = 0; s < steps; ++s) {
    const Cells cells(f, p.h);  // the positions of this step serve the density and the forces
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
    });
  }
  update_density(exec, f, p);
}

}  // namespace toughness::sph

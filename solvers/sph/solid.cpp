#include "sph/solid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sph/hourglass.hpp"

namespace toughness::sph {
namespace {

/// A = B C for row-major 3 x 3 tensors.
Tensor mul(const Tensor& B, const Tensor& C) {
  Tensor A{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += B[static_cast<std::size_t>(3 * r + k)] * C[static_cast<std::size_t>(3 * k + c)];
      A[static_cast<std::size_t>(3 * r + c)] = s;
    }
  return A;
}

/// The strain measure of the law (small strain, or Green's), symmetric.
Tensor strain(const SolidLaw& law, const Tensor& F) {
  Tensor e{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const auto rc = static_cast<std::size_t>(3 * r + c), cr = static_cast<std::size_t>(3 * c + r);
      if (law.kind == SolidLaw::Kind::linear) {
        e[rc] = 0.5 * (F[rc] + F[cr]) - (r == c ? 1.0 : 0.0);
      } else {
        double s = 0.0;
        for (int k = 0; k < 3; ++k)
          s += F[static_cast<std::size_t>(3 * k + r)] * F[static_cast<std::size_t>(3 * k + c)];
        e[rc] = 0.5 * (s - (r == c ? 1.0 : 0.0));
      }
    }
  return e;
}

/// The stress conjugate to the strain: lambda tr(e) I + 2 mu e.
Tensor stress(const SolidLaw& law, const Tensor& e) {
  const double tr = e[0] + e[4] + e[8];
  Tensor s{};
  for (std::size_t k = 0; k < 9; ++k) s[k] = 2.0 * law.mu * e[k];
  for (std::size_t k : {0u, 4u, 8u}) s[k] += law.lambda * tr;
  return s;
}

}  // namespace

SolidLaw SolidLaw::from_moduli(double E, double nu, Kind kind, int dim, Plane plane) {
  if (!(E > 0.0)) throw std::invalid_argument("SPH solid: Young's modulus must be positive");
  if (!(nu > -1.0 && nu < 0.5)) throw std::invalid_argument("SPH solid: Poisson's ratio must lie in (-1, 0.5)");
  SolidLaw law;
  law.kind = kind;
  law.mu = E / (2.0 * (1.0 + nu));
  law.lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  if (dim == 2 && plane == Plane::stress) {
    if (kind != Kind::linear) throw std::invalid_argument("SPH solid: plane stress needs the linear law");
    law.lambda = 2.0 * law.lambda * law.mu / (law.lambda + 2.0 * law.mu);
  }
  return law;
}

double energy_density(const SolidLaw& law, const Tensor& F) {
  const Tensor e = strain(law, F);
  const double tr = e[0] + e[4] + e[8];
  double ee = 0.0;
  for (double v : e) ee += v * v;
  return 0.5 * law.lambda * tr * tr + law.mu * ee;
}

Tensor first_piola(const SolidLaw& law, const Tensor& F) {
  const Tensor S = stress(law, strain(law, F));
  return law.kind == SolidLaw::Kind::linear ? S : mul(F, S);
}

std::vector<Tensor> deformation_gradients(const core::Exec& exec, const Body& b, const std::vector<double>& ux,
                                          const std::vector<double>& uy, const std::vector<double>& uz) {
  std::vector<Tensor> F(b.size());
  core::forall(exec, b.size(), [&](std::size_t i) {
    Tensor G{};  // sum_j V_j (u_j - u_i) w_ij^T, then times L_i^T
    for (auto k = b.row[i]; k < b.row[i + 1]; ++k) {
      const auto s = static_cast<std::size_t>(k);
      const auto j = static_cast<std::size_t>(b.neighbor[s]);
      const double du[3] = {ux[j] - ux[i], uy[j] - uy[i], uz[j] - uz[i]};
      const double g[3] = {b.wx[s], b.wy[s], b.wz[s]};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) G[static_cast<std::size_t>(3 * r + c)] += b.volume[j] * du[r] * g[c];
    }
    const Tensor& L = b.L[i];
    Tensor Fi{};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        double v = r == c ? 1.0 : 0.0;
        for (int k = 0; k < 3; ++k)
          v += G[static_cast<std::size_t>(3 * r + k)] * L[static_cast<std::size_t>(3 * c + k)];
        Fi[static_cast<std::size_t>(3 * r + c)] = v;
      }
    F[i] = Fi;
  });
  return F;
}

Forces internal_forces(const core::Exec& exec, const Body& b, const SolidLaw& law, const std::vector<double>& ux,
                       const std::vector<double>& uy, const std::vector<double>& uz) {
  const std::size_t n = b.size();
  const std::vector<Tensor> F = deformation_gradients(exec, b, ux, uy, uz);
  std::vector<Tensor> A(n);  // P_i L_i
  std::vector<double> W(n);
  core::forall(exec, n, [&](std::size_t i) {
    A[i] = mul(first_piola(law, F[i]), b.L[i]);
    W[i] = energy_density(law, F[i]) * b.volume[i];
  });
  Forces out{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n), 0.0};
  core::forall(exec, n, [&](std::size_t i) {
    double f[3] = {0.0, 0.0, 0.0};
    for (auto k = b.row[i]; k < b.row[i + 1]; ++k) {
      const auto s = static_cast<std::size_t>(k);
      const auto j = static_cast<std::size_t>(b.neighbor[s]);
      const double g[3] = {b.wx[s], b.wy[s], b.wz[s]};
      for (int r = 0; r < 3; ++r) {
        double t = 0.0;
        for (int c = 0; c < 3; ++c)
          t += (A[i][static_cast<std::size_t>(3 * r + c)] + A[j][static_cast<std::size_t>(3 * r + c)]) * g[c];
        f[r] += b.volume[j] * t;
      }
    }
    out.fx[i] = b.volume[i] * f[0];
    out.fy[i] = b.volume[i] * f[1];
    out.fz[i] = b.volume[i] * f[2];
  });
  out.hourglass_energy = add_hourglass_forces(exec, b, law.hourglass * law.mu, F, ux, uy, uz, out.fx, out.fy, out.fz);
  out.strain_energy = core::reduce_sum(exec, n, [&](std::size_t i) { return W[i]; }) + out.hourglass_energy;
  return out;
}

double stable_time_step(const Body& b, const SolidLaw& law, double rho, double cfl) {
  return cfl * b.h / std::sqrt((law.lambda + 2.0 * law.mu) / rho);
}

EnergyHistory run_verlet(const core::Exec& exec, const Body& b, const SolidLaw& law, double rho, SolidState& s,
                         double dt, std::size_t steps, std::size_t output_every, const std::vector<std::uint8_t>& fixed,
                         const std::function<void(double, const SolidState&)>& observe) {
  if (!(dt > 0.0) || !(rho > 0.0)) throw std::invalid_argument("SPH solid: time step and density must be positive");
  const std::size_t n = b.size();
  const std::size_t every = output_every == 0 ? 1 : output_every;
  auto is_fixed = [&](std::size_t i, int c) { return !fixed.empty() && fixed[3 * i + static_cast<std::size_t>(c)]; };
  EnergyHistory h;
  auto record = [&](double t, double strain_energy) {
    if (observe) observe(t, s);
    h.time.push_back(t);
    h.strain.push_back(strain_energy);
    h.kinetic.push_back(core::reduce_sum(exec, n, [&](std::size_t i) {
      return 0.5 * rho * b.volume[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    }));
  };
  Forces f = internal_forces(exec, b, law, s.ux, s.uy, s.uz);
  record(0.0, f.strain_energy);
  std::vector<double>* u[3] = {&s.ux, &s.uy, &s.uz};
  std::vector<double>* v[3] = {&s.vx, &s.vy, &s.vz};
  auto kick = [&](const Forces& F) {
    const std::vector<double>* fc[3] = {&F.fx, &F.fy, &F.fz};
    for (int c = 0; c < 3; ++c)
      core::forall(exec, n, [&](std::size_t i) {
        if (!is_fixed(i, c)) (*v[c])[i] += 0.5 * dt * (*fc[c])[i] / (rho * b.volume[i]);
      });
  };
  for (std::size_t step = 1; step <= steps; ++step) {
    kick(f);
    for (int c = 0; c < 3; ++c)
      core::forall(exec, n, [&](std::size_t i) {
        if (!is_fixed(i, c)) (*u[c])[i] += dt * (*v[c])[i];
      });
    f = internal_forces(exec, b, law, s.ux, s.uy, s.uz);
    kick(f);
    if (step % every == 0 || step == steps) record(static_cast<double>(step) * dt, f.strain_energy);
  }
  return h;
}

RelaxResult relax(const core::Exec& exec, const Body& b, const SolidLaw& law, SolidState& s,
                  const std::vector<std::uint8_t>& fixed, const std::vector<double>& fext_x,
                  const std::vector<double>& fext_y, const std::vector<double>& fext_z, double tolerance,
                  std::size_t max_steps) {
  const std::size_t n = b.size();
  const double rho = 1.0;  // the density only sets the time scale of a relaxation
  const double dt = stable_time_step(b, law, rho, 0.3);
  const std::vector<double>* fe[3] = {&fext_x, &fext_y, &fext_z};
  std::vector<double>* u[3] = {&s.ux, &s.uy, &s.uz};
  std::vector<double>* v[3] = {&s.vx, &s.vy, &s.vz};
  auto is_free = [&](std::size_t i, int c) {
    return (fixed.empty() || !fixed[3 * i + static_cast<std::size_t>(c)]) && (c < 2 || b.dim == 3);
  };
  double load = 0.0;
  for (int c = 0; c < 3; ++c)
    for (double f : *fe[c]) load = std::max(load, std::abs(f));
  if (!(load > 0.0)) throw std::invalid_argument("SPH relax: no external force");
  RelaxResult r;
  Forces f = internal_forces(exec, b, law, s.ux, s.uy, s.uz);
  double last_kinetic = 0.0;
  auto residual = [&](const Forces& F) {
    const std::vector<double>* fc[3] = {&F.fx, &F.fy, &F.fz};
    double worst = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c)
        if (is_free(i, c)) worst = std::max(worst, std::abs((*fc[c])[i] + (*fe[c])[i]));
    return worst / load;
  };
  for (r.steps = 0; r.steps < max_steps; ++r.steps) {
    r.residual = residual(f);
    if (r.residual <= tolerance) {
      r.converged = true;
      break;
    }
    const std::vector<double>* fc[3] = {&f.fx, &f.fy, &f.fz};
    double kinetic = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        if (!is_free(i, c)) continue;
        const double m = rho * b.volume[i];
        (*v[c])[i] += dt * ((*fc[c])[i] + (*fe[c])[i]) / m;
        kinetic += 0.5 * m * (*v[c])[i] * (*v[c])[i];
      }
    if (kinetic < last_kinetic) {  // past a peak: the energy's minimum along this path is near
      for (int c = 0; c < 3; ++c) std::fill(v[c]->begin(), v[c]->end(), 0.0);
      kinetic = 0.0;
    }
    last_kinetic = kinetic;
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c)
        if (is_free(i, c)) (*u[c])[i] += dt * (*v[c])[i];
    f = internal_forces(exec, b, law, s.ux, s.uy, s.uz);
  }
  return r;
}

}  // namespace toughness::sph

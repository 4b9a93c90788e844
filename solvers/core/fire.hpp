#pragma once
// FIRE 2.0 (Guenole et al. 2020: semi-implicit Euler, a "half step back" on uphill motion) with a diagonal
// mass equal to the tangent's diagonal at the start, so that every DOF (translations and rotations, stiff
// and soft joints) moves on the same time scale. `iterations` counts MD steps.
//
// The step control is fire_loop, a template over a backend that owns x, v and the gradient: the host's
// below (serial sums in index order) and the device's (solvers/cuda/brick_device.cu, block-tree sums). The
// per-DOF updates are the TOUGH_HD functions of FireDof, the same on both.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "core/exec.hpp"
#include "core/minimize_common.hpp"

namespace toughness::core {

struct FireOptions {
  double dt_start = 0.1, dt_max = 1.0, dt_min = 1e-4;  ///< in units where the mass is the tangent diagonal
  int n_delay = 5;
  double f_inc = 1.1, f_dec = 0.5, alpha_start = 0.1, f_alpha = 0.99;
  int check_every = 10;  ///< convergence is tested every this many steps
};

/// The per-DOF updates of one FIRE step. ism: 1 / sqrt(mass), 0 on a fixed DOF.
struct FireDof {
  /// The scaled force -g / sqrt(m).
  TOUGH_HD static double force(double g, double ism) { return -g * ism; }
  /// The half step back on uphill motion (the velocity is zeroed after it).
  TOUGH_HD static void back(double dt, double v, double ism, double& x) { x -= 0.5 * dt * v * ism; }
  /// Semi-implicit Euler's kick.
  TOUGH_HD static void kick(double dt, double g, double ism, double& v) { v += dt * force(g, ism); }
  /// FIRE's mixing of the velocity toward the force: v = (1 - alpha) v + mix f.
  TOUGH_HD static void mix(double alpha, double mix, double g, double ism, double& v) {
    v = (1.0 - alpha) * v + mix * force(g, ism);
  }
  TOUGH_HD static void drift(double dt, double v, double ism, double& x) { x += dt * v * ism; }
};

/// The masses' 1 / sqrt(m) from the diagonal of P's tangent at x (0 on fixed DOFs; a zero diagonal takes
/// 1e-6 of the mean).
template <class Problem>
std::vector<double> fire_inverse_sqrt_masses(const Problem& P, const FixedDofs& fx, const std::vector<double>& x) {
  const std::size_t n = P.size();
  const Eigen::SparseMatrix<double> K = P.hessian(x.data());
  const Eigen::VectorXd d = K.diagonal();
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += std::fabs(d[static_cast<Eigen::Index>(i)]);
  mean /= static_cast<double>(n);
  std::vector<double> ism(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double m = std::max(std::fabs(d[static_cast<Eigen::Index>(i)]), 1e-6 * mean);
    ism[i] = fx.fixed[i] ? 0.0 : 1.0 / std::sqrt(m);
  }
  return ism;
}

/// FIRE's step control over a backend B with
///   void gradient();                         // at the current x
///   double energy();                         // of the last gradient (read at the convergence tests)
///   const std::vector<double>& host_gradient(); // the last gradient, on the host (convergence test)
///   void power(double& p, double& f2);       // f . v and f . f
///   void back(double dt);                    // half step back and v = 0
///   double kick(double dt);                  // v += dt f; returns v . v
///   void mix(double alpha, double mix);
///   void drift(double dt);
template <class B>
MinimizeStats fire_loop(B& be, const FixedDofs& fx, const MinimizeOptions& opt, const FireOptions& fo) {
  const auto t0 = std::chrono::steady_clock::now();
  MinimizeStats st;
  double dt = fo.dt_start, alpha = fo.alpha_start;
  int n_pos = 0;
  be.gradient();
  ++st.energy_evaluations;
  for (;;) {
    if (st.iterations % fo.check_every == 0) {
      double rf, rc;
      if (detail::record_and_test(st, be.host_gradient(), fx, be.energy(), opt, rf, rc)) {
        st.converged = true;
        break;
      }
      if (st.iterations >= opt.max_iterations) {
        st.message = "FIRE reached the step limit";
        break;
      }
      if (detail::seconds_since(t0) > opt.max_seconds) {
        st.message = "FIRE reached the time limit";
        break;
      }
    }
    ++st.iterations;
    double power = 0.0, fnorm2 = 0.0;
    be.power(power, fnorm2);
    if (power > 0.0) {
      if (++n_pos > fo.n_delay) {
        dt = std::min(dt * fo.f_inc, fo.dt_max);
        alpha *= fo.f_alpha;
      }
    } else {
      n_pos = 0;
      dt = std::max(dt * fo.f_dec, fo.dt_min);
      alpha = fo.alpha_start;
      be.back(dt);
    }
    const double vnorm2 = be.kick(dt);
    if (fnorm2 > 0.0) be.mix(alpha, alpha * std::sqrt(vnorm2 / fnorm2));
    be.drift(dt);
    be.gradient();
    ++st.energy_evaluations;
  }
  st.seconds = detail::seconds_since(t0);
  return st;
}

/// FIRE's host backend: P's gradient, x and v in host vectors, sums in index order.
template <class Problem>
class HostFire {
 public:
  HostFire(const Problem& P, std::vector<double>& x, std::vector<double> ism)
      : P_(P), x_(x), ism_(std::move(ism)), g_(x.size()), v_(x.size(), 0.0) {}
  void gradient() { E_ = P_.gradient(x_.data(), g_.data()); }
  double energy() const { return E_; }
  const std::vector<double>& host_gradient() const { return g_; }
  void power(double& p, double& f2) const {
    for (std::size_t i = 0; i < x_.size(); ++i) {
      const double f = FireDof::force(g_[i], ism_[i]);
      p += f * v_[i];
      f2 += f * f;
    }
  }
  void back(double dt) {
    for (std::size_t i = 0; i < x_.size(); ++i) {
      FireDof::back(dt, v_[i], ism_[i], x_[i]);
      v_[i] = 0.0;
    }
  }
  double kick(double dt) {
    double v2 = 0.0;
    for (std::size_t i = 0; i < x_.size(); ++i) {
      FireDof::kick(dt, g_[i], ism_[i], v_[i]);
      v2 += v_[i] * v_[i];
    }
    return v2;
  }
  void mix(double alpha, double m) {
    for (std::size_t i = 0; i < x_.size(); ++i) FireDof::mix(alpha, m, g_[i], ism_[i], v_[i]);
  }
  void drift(double dt) {
    for (std::size_t i = 0; i < x_.size(); ++i) FireDof::drift(dt, v_[i], ism_[i], x_[i]);
  }

 private:
  const Problem& P_;
  std::vector<double>& x_;
  std::vector<double> ism_, g_, v_;
  double E_ = 0.0;
};

/// FIRE on the host: minimises P over the free DOFs of x (see file comment).
template <class Problem>
MinimizeStats fire(const Problem& P, const FixedDofs& fx, std::vector<double>& x, const MinimizeOptions& opt,
                   const FireOptions& fo = {}) {
  HostFire<Problem> be(P, x, fire_inverse_sqrt_masses(P, fx, x));
  return fire_loop(be, fx, opt, fo);
}

}  // namespace toughness::core

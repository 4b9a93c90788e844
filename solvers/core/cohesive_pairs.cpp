#include "core/cohesive_pairs.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace toughness::core {

CohesiveLaw CohesiveLaw::from_strength(double sigma_c, double G0, double area, double k_n, double k_t) {
  for (double v : {sigma_c, G0, area, k_n, k_t})
    if (!(std::isfinite(v) && v > 0.0))
      throw std::invalid_argument("cohesive law: strength, work of separation, area and stiffnesses must be positive");
  CohesiveLaw l;
  l.normal_stiffness = k_n;
  l.shear_stiffness = k_t;
  l.peak_opening = sigma_c * area / k_n;
  l.final_opening = 2.0 * G0 / sigma_c;
  if (!(l.final_opening > l.peak_opening))
    throw std::invalid_argument("cohesive law: the final opening 2 G0 / sigma_c is not beyond the peak opening");
  return l;
}

double CohesiveLaw::damage(double kappa) const {
  if (kappa <= peak_opening) return 0.0;
  if (kappa >= final_opening) return 1.0;
  return final_opening * (kappa - peak_opening) / (kappa * (final_opening - peak_opening));
}

std::array<double, 2> CohesiveLaw::traction(double kappa, double wn, double wt) const {
  const double d = damage(kappa);
  return {(wn > 0.0 ? 1.0 - d : 1.0) * normal_stiffness * wn, (1.0 - d) * shear_stiffness * wt};
}

double CohesiveLaw::stored(double kappa, double wn, double wt) const {
  const auto t = traction(kappa, wn, wt);
  return 0.5 * (t[0] * wn + t[1] * wt);
}

double CohesiveLaw::dissipated(double kappa) const {
  if (kappa <= peak_opening) return 0.0;
  const double t0 = normal_stiffness * peak_opening;
  if (kappa >= final_opening) return 0.5 * t0 * final_opening;
  const double t = t0 * (final_opening - kappa) / (final_opening - peak_opening);
  return 0.5 * (t0 * kappa - t * peak_opening);  // the work in, less the secant's stored t kappa / 2
}

namespace {

/// The DOF coefficients of a pair's normal (c = 0) or tangential (c = 1) opening.
std::array<std::pair<int, double>, 4> opening_row(const CohesivePair& p, int c) {
  const double ex = c == 0 ? p.nx : -p.ny, ey = c == 0 ? p.ny : p.nx;
  return {{{2 * p.j, ex}, {2 * p.j + 1, ey}, {2 * p.i, -ex}, {2 * p.i + 1, -ey}}};
}

/// Pair k's relief r = k w - t(w) and its Jacobian dr/dw (rows n, t; columns wn, wt), given the largest
/// normal opening before this step.
struct Relief {
  double rn = 0.0, rt = 0.0, nn = 0.0, tn = 0.0, tt = 0.0;
};
Relief relief(const CohesiveLaw& L, double kappa_old, double wn, double wt) {
  Relief r;
  const double kn = L.normal_stiffness, kt = L.shear_stiffness, w0 = L.peak_opening, wc = L.final_opening;
  if (wn > kappa_old && wn > w0) {  // loading on the envelope
    if (wn >= wc) {
      r = {kn * wn, kt * wt, kn, 0.0, kt};
    } else {
      const double d = L.damage(wn), dd = wc * w0 / (wn * wn * (wc - w0));
      r = {d * kn * wn, d * kt * wt, kn * wc / (wc - w0), kt * wt * dd, d * kt};
    }
    return r;
  }
  const double d = L.damage(kappa_old);  // unloading, reloading below the envelope, or contact
  r.rn = wn > 0.0 ? d * kn * wn : 0.0;
  r.nn = wn > 0.0 ? d * kn : 0.0;
  r.rt = d * kt * wt;
  r.tt = d * kt;
  return r;
}

struct Condensed {
  Eigen::VectorXd a;  ///< openings at lambda = 1, undamaged (2 k: normal, 2 k + 1: tangential)
  Eigen::MatrixXd G;  ///< openings per unit relief
  Eigen::VectorXd P;  ///< reaction per unit relief
  double P_unit = 0.0, U_unit = 0.0;
};

Condensed condense(const ConstrainedSystem& K0, const LoadPattern& load, const std::vector<CohesivePair>& pairs) {
  const auto m2 = static_cast<Eigen::Index>(2 * pairs.size());
  const auto n = K0.matrix().rows();
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n, m2);
  for (std::size_t k = 0; k < pairs.size(); ++k)
    for (int c = 0; c < 2; ++c)
      for (const auto& [dof, w] : opening_row(pairs[k], c)) F(dof, static_cast<Eigen::Index>(2 * k) + c) += w;
  const LinearSolution unit = K0.solve(load.unit_values);
  const Eigen::MatrixXd Q = K0.solve_forces(F);
  const Eigen::MatrixXd KQ = K0.matrix() * Q;
  Condensed c;
  c.a = Eigen::VectorXd::Zero(m2);
  const Eigen::Map<const Eigen::VectorXd> qu(unit.q.data(), static_cast<Eigen::Index>(unit.q.size()));
  c.a = F.transpose() * qu;
  c.G = F.transpose() * Q;
  c.G = 0.5 * (c.G + c.G.transpose()).eval();  // symmetric by reciprocity, to round-off
  c.P = Eigen::VectorXd::Zero(m2);
  for (std::size_t i = 0; i < load.dofs.size(); ++i) {
    const double w = load.reaction_weights[i];
    c.P_unit += w * unit.reactions[i];
    c.P += w * (KQ.row(load.dofs[i]) - F.row(load.dofs[i])).transpose();
  }
  c.U_unit = unit.energy;
  return c;
}

struct RampState {
  double lambda = 0.0;
  Eigen::VectorXd w, r;
  std::vector<double> kappa;
};

/// Newton on (w, lambda) with the controlled pair's normal opening at `target`; false when it does not
/// converge (the caller halves the step).
bool solve_step(const Condensed& c, const std::vector<double>& kappa, const CohesiveLaw& law, int control,
                double target, const CohesiveRampOptions& o, RampState& s, int& iterations) {
  const auto m2 = c.a.size(), m = m2 / 2, ic = 2 * static_cast<Eigen::Index>(control);
  Eigen::VectorXd w = s.w, r(m2);
  double lambda = s.lambda;
  for (int it = 0; it < o.max_iterations; ++it, ++iterations) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m2 + 1, m2 + 1);
    Eigen::MatrixXd Jr = Eigen::MatrixXd::Zero(m2, m2);
    for (Eigen::Index k = 0; k < m; ++k) {
      const Relief e = relief(law, kappa[static_cast<std::size_t>(k)], w[2 * k], w[2 * k + 1]);
      r[2 * k] = e.rn;
      r[2 * k + 1] = e.rt;
      Jr(2 * k, 2 * k) = e.nn;
      Jr(2 * k + 1, 2 * k) = e.tn;
      Jr(2 * k + 1, 2 * k + 1) = e.tt;
    }
    Eigen::VectorXd R(m2 + 1);
    R.head(m2) = w - lambda * c.a - c.G * r;
    R[m2] = w[ic] - target;
    if (R.lpNorm<Eigen::Infinity>() <= o.tolerance * law.final_opening && it > 0) {
      s.w = w;
      s.r = r;
      s.lambda = lambda;
      return true;
    }
    J.topLeftCorner(m2, m2) = Eigen::MatrixXd::Identity(m2, m2) - c.G * Jr;
    J.block(0, m2, m2, 1) = -c.a;
    J(m2, ic) = 1.0;
    const Eigen::VectorXd dx = J.partialPivLu().solve(-R);
    if (!dx.allFinite()) return false;
    w += dx.head(m2);
    lambda += dx[m2];
  }
  return false;
}

/// q^T K0 q / 2 holds every pair undamaged; each pair's secant energy replaces its undamaged one.
double stored_energy(const Condensed& c, const CohesiveLaw& law, const RampState& s) {
  double U = s.lambda * s.lambda * c.U_unit + 0.5 * s.r.dot(c.G * s.r);
  for (std::size_t k = 0; k < s.kappa.size(); ++k) {
    const double wn = s.w[2 * static_cast<Eigen::Index>(k)], wt = s.w[2 * static_cast<Eigen::Index>(k) + 1];
    U += law.stored(s.kappa[k], wn, wt) - law.stored(0.0, wn, wt);
  }
  return U;
}

}  // namespace

Eigen::SparseMatrix<double> add_pair_stiffness(const Eigen::SparseMatrix<double>& K,
                                               const std::vector<CohesivePair>& pairs, const CohesiveLaw& law) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(pairs.size() * 32);
  for (const auto& p : pairs)
    for (int c = 0; c < 2; ++c) {
      const double k = c == 0 ? law.normal_stiffness : law.shear_stiffness;
      const auto row = opening_row(p, c);
      for (const auto& [a, wa] : row)
        for (const auto& [b, wb] : row) t.emplace_back(a, b, k * wa * wb);
    }
  Eigen::SparseMatrix<double> S(K.rows(), K.cols());
  S.setFromTriplets(t.begin(), t.end());
  return K + S;
}

CohesiveInitiation cohesive_initiation(const ConstrainedSystem& K0, const LoadPattern& load,
                                       const std::vector<CohesivePair>& pairs, const CohesiveLaw& law,
                                       const CohesiveRampOptions& o) {
  if (pairs.empty()) throw std::runtime_error("cohesive ramp: no cohesive pairs");
  const Condensed c = condense(K0, load, pairs);
  const auto m = static_cast<Eigen::Index>(pairs.size());
  CohesiveInitiation out;
  for (Eigen::Index k = 1; k < m; ++k)
    if (c.a[2 * k] > c.a[2 * out.control]) out.control = static_cast<int>(k);
  const double a_ctrl = c.a[2 * out.control];
  if (!(a_ctrl > 0.0)) throw std::runtime_error("cohesive ramp: no cohesive pair opens under the load");
  out.unit_reaction = c.P_unit;
  int control = out.control;

  RampState s;  // the elastic state at which the first pair reaches its strength
  s.lambda = law.peak_opening / a_ctrl;
  s.w = s.lambda * c.a;
  s.r = Eigen::VectorXd::Zero(2 * m);
  s.kappa.assign(pairs.size(), 0.0);
  for (Eigen::Index k = 0; k < m; ++k) s.kappa[static_cast<std::size_t>(k)] = std::max(0.0, s.w[2 * k]);
  double shear_dissipated = 0.0;
  auto reaction = [&](const RampState& st) { return st.lambda * c.P_unit + c.P.dot(st.r); };
  auto record = [&](const RampState& st) {
    double D = shear_dissipated;
    int separated = 0;
    for (double kappa : st.kappa) {
      D += law.dissipated(kappa);
      separated += kappa >= law.final_opening;
    }
    out.history_dissipated.push_back(D);
    out.history_separated.push_back(separated);
    const double P = reaction(st);
    if (!out.history_lambda.empty())
      out.external_work +=
          0.5 * (P + out.history_reaction.back()) * (st.lambda - out.history_lambda.back()) * load.unit_displacement;
    else
      out.external_work = 0.5 * P * st.lambda * load.unit_displacement;
    out.history_lambda.push_back(st.lambda);
    out.history_reaction.push_back(P);
    out.history_control_opening.push_back(st.w[2 * control]);
    if (P > out.peak_reaction) {
      out.peak_reaction = P;
      out.peak_lambda = st.lambda;
    }
  };
  record(s);

  const double w0 = law.peak_opening, wc = law.final_opening;
  const double step = (wc - w0) / o.steps, step_after = (wc - w0) / std::max(1, o.steps_after);
  double at = w0, h = step;
  int halvings = 0;
  bool initiated = false;
  while (true) {
    if (at >= wc) {  // the controlled pair has separated
      if (!initiated) {
        initiated = true;
        out.lambda = s.lambda;
        out.reaction = reaction(s);
        for (Eigen::Index k = 0; k < m; ++k) {
          out.opening.push_back(s.w[2 * k]);
          out.damage.push_back(law.damage(s.kappa[static_cast<std::size_t>(k)]));
        }
      }
      control = -1;  // the next: the most opened pair still holding
      double widest = -std::numeric_limits<double>::infinity();
      for (Eigen::Index k = 0; k < m; ++k)
        if (s.kappa[static_cast<std::size_t>(k)] < wc && s.w[2 * k] > widest) {
          widest = s.w[2 * k];
          control = static_cast<int>(k);
        }
      if (out.history_separated.back() >= o.separations || control < 0) break;
      at = std::max(0.0, widest);
      h = step_after;
      continue;
    }
    const double target = std::min(wc, at + h);
    RampState trial = s;
    if (!solve_step(c, s.kappa, law, control, target, o, trial, out.newton_iterations)) {
      if (++halvings > o.max_halvings) {
        const std::string why =
            "no converged state at the controlled pair's opening " + std::to_string(target / wc) + " wc";
        if (!initiated) throw std::runtime_error("cohesive ramp: " + why);
        out.growth_stopped = why;  // the crack's growth ends there; initiation stands
        break;
      }
      h *= 0.5;
      continue;
    }
    for (Eigen::Index k = 0; k < m; ++k) {
      auto& kappa = trial.kappa[static_cast<std::size_t>(k)];
      const double d0 = law.damage(kappa);
      kappa = std::max(kappa, trial.w[2 * k]);
      // damage also releases the shear spring's energy k_t wt^2 / 2 per unit d (trapezoid over the step)
      const double wt0 = s.w[2 * k + 1], wt1 = trial.w[2 * k + 1];
      shear_dissipated += 0.25 * law.shear_stiffness * (wt0 * wt0 + wt1 * wt1) * (law.damage(kappa) - d0);
    }
    s = trial;
    at = target;
    h = initiated ? step_after : step;
    halvings = 0;
    record(s);
  }
  out.dissipated = out.history_dissipated.back();
  out.stored_energy = stored_energy(c, law, s);
  return out;
}

}  // namespace toughness::core

#pragma once
// Cohesive pairs: a row of particle pairs that joins two faces of a linear elastic body across a
// prescribed crack plane, each pair a spring with a bilinear (linear-softening) traction-separation law
// on its normal opening (docs/physics.md section 6.3). The pair's work of separation over its tributary
// area A is t_c w_c / 2 = G0 A: the law takes G0 and the strength, and G0 is met by construction; what the
// specimen's initiation toughness comes to is the result.
//
// The body is linear, so the quasi-static problem condenses exactly onto the pairs: with K0 the body's
// stiffness plus the undamaged pairs', the displacements are q = lambda q_unit + sum_k r_k q_k, where r_k
// is the force by which damage relieves pair k (r = k w - t(w)) and q_k the response to a unit pair of
// opposite forces on its two particles. The openings w = lambda a + G r and the reaction
// P = lambda P_unit + sum_k r_k P_k then need one factorisation and 2 m substitutions for m pairs; the
// nonlinear problem is dense and of size 2 m + 1. The ramp controls the opening of the most opened pair
// (so a falling load is followed) up to its full separation: the initiation of crack growth.
#include <Eigen/SparseCore>
#include <array>
#include <string>
#include <vector>

#include "core/linear_solve.hpp"
#include "core/load_pattern.hpp"

namespace toughness::core {

/// Bilinear law of one pair: t = k w up to w0, then linear softening to 0 at wc (the normal opening);
/// a damage d in [0, 1] from the largest normal opening kappa reached scales the normal (in opening, not
/// in contact) and the shear stiffness alike, and unloading follows the secant to the origin.
struct CohesiveLaw {
  double normal_stiffness = 0.0;  ///< k_n, force per opening [N/m]
  double shear_stiffness = 0.0;   ///< k_t [N/m]
  double peak_opening = 0.0;      ///< w0: where the normal force reaches the strength
  double final_opening = 0.0;     ///< wc: where the pair carries nothing
  /// The law of a pair of tributary area A [m^2] with strength sigma_c [Pa] and work of separation G0
  /// [J/m^2]: w0 = sigma_c A / k_n, wc = 2 G0 / sigma_c. Throws std::invalid_argument unless every value
  /// is positive and finite and wc > w0.
  static CohesiveLaw from_strength(double sigma_c, double G0, double area, double k_n, double k_t);
  double damage(double kappa) const;
  /// The secant tractions (normal, shear) of a pair that reached kappa, at openings (wn, wt): the normal
  /// spring whole in contact (wn < 0), both scaled by 1 - d(kappa) otherwise.
  std::array<double, 2> traction(double kappa, double wn, double wt) const;
  /// The energy those secant springs hold.
  double stored(double kappa, double wn, double wt) const;
  /// Work the normal law dissipated in a pair that reached kappa (0 up to w0, G0 A at wc and beyond).
  double dissipated(double kappa) const;
};

/// A pair: particles i (on the face the normal leaves) and j, 2D DOFs 2 i + {0, 1}; the unit normal n
/// points from i's face to j's, and the normal opening is (u_j - u_i) . n.
struct CohesivePair {
  int i = 0, j = 0;
  double nx = 0.0, ny = 1.0;
  /// The normal and tangential openings of a relative displacement (u_j - u_i) = (dux, duy).
  std::array<double, 2> opening(double dux, double duy) const { return {dux * nx + duy * ny, -dux * ny + duy * nx}; }
};

/// K with every pair's undamaged springs added (k_n along n, k_t across it).
Eigen::SparseMatrix<double> add_pair_stiffness(const Eigen::SparseMatrix<double>& K,
                                               const std::vector<CohesivePair>& pairs, const CohesiveLaw& law);

struct CohesiveRampOptions {
  int steps = 64;            ///< opening steps of the controlled pair from w0 to wc, up to initiation
  int separations = 1;       ///< pairs separated before the ramp stops (1: at initiation)
  int steps_after = 16;      ///< opening steps of each later controlled pair
  int max_iterations = 50;   ///< Newton iterations per step before the step is halved
  int max_halvings = 8;      ///< halvings of one step before the ramp gives up
  double tolerance = 1e-11;  ///< on the openings, relative to wc
};

struct CohesiveInitiation {
  int control = 0;             ///< the controlled pair (the most opened under the elastic load)
  double unit_reaction = 0.0;  ///< P at lambda = 1 with no damage
  double lambda = 0.0;         ///< at the controlled pair's full separation
  double reaction = 0.0;       ///< P there
  double peak_reaction = 0.0;  ///< the largest P of the ramp, and its lambda
  double peak_lambda = 0.0;
  std::vector<double> opening;  ///< each pair's normal opening at initiation
  std::vector<double> damage;   ///< each pair's damage at initiation
  /// Energy at the ramp's end: the trapezoid of P over the load-point displacement, and the stored and
  /// dissipated energies (the normal law's, plus the shear springs' energy k_t wt^2 / 2 released per unit
  /// of damage, integrated over the steps); they balance to the trapezoids' error.
  double external_work = 0.0, stored_energy = 0.0, dissipated = 0.0;
  /// Per recorded state: lambda, P, the controlled pair's opening, the dissipated energy and the pairs
  /// separated so far.
  std::vector<double> history_lambda, history_reaction, history_control_opening, history_dissipated;
  std::vector<int> history_separated;
  std::string growth_stopped;  ///< why the ramp ended before its separations, after initiation ("": it did not)
  int newton_iterations = 0;
};

/// The ramp to the first pair's full separation, and on (options.separations) with the most opened pair
/// still holding as the controlled one: the crack's growth. K0 is the factorised add_pair_stiffness matrix
/// with the load's DOFs constrained. Throws std::runtime_error when no pair opens under the load or a step
/// does not converge.
CohesiveInitiation cohesive_initiation(const ConstrainedSystem& K0, const LoadPattern& load,
                                       const std::vector<CohesivePair>& pairs, const CohesiveLaw& law,
                                       const CohesiveRampOptions& options = {});

}  // namespace toughness::core

#pragma once
// The linear fracture routes, written once for every particle model (docs/physics.md section 4). A
// model's adapter solves its specimen at two crack lengths a1 < a2 under the same load-point displacement
// delta and hands over what each solve gives (crack length as cut, reaction, strain energy); the routes
// here turn them into G by crack-extension energy and by compliance, G from the handbook or imposed K
// on the homogeneous anisotropic solid, and the elastic-brittle onset, and write the case's summary,
// curves and G-versus-a columns. The brick lattice (fracture.cpp) and the peridynamic grid
// (pd_case.cpp) are the two adapters; a third model plugs in the same way.
#include <array>
#include <vector>

#include "analysis/case_result.hpp"
#include "specimens/kfield.hpp"
#include "specimens/standard.hpp"

namespace toughness::studies {

/// One linear solve of the specimen at a crack length.
struct LinearSolve {
  double crack_length = 0.0;  ///< as cut [m]
  double reaction = 0.0;      ///< P, work conjugate of delta [N]
  double energy = 0.0;        ///< strain energy U [J]
};

/// Both routes estimate G at the midpoint a_mid = a1 + da/2 and load-point displacement delta; the
/// compliance route takes the load at the mean compliance, P_mid = delta / ((C1 + C2)/2).
struct LinearRoutes {
  double B = 0.0, delta = 0.0;
  double a1 = 0.0, a2 = 0.0, da = 0.0, a_mid = 0.0;
  double P1 = 0.0, P2 = 0.0, C1 = 0.0, C2 = 0.0, U1 = 0.0, U2 = 0.0;
  double G_energy = 0.0;  ///< -(U2 - U1) / (B da)
  double P_mid = 0.0;
  double G_compliance = 0.0;  ///< P_mid^2 / (2 B) (C2 - C1) / da
};

/// The routes from two solves at thickness B and load-point displacement delta; throws
/// std::runtime_error when the second crack is not longer than the first.
LinearRoutes linear_routes(double B, double delta, const LinearSolve& s1, const LinearSolve& s2);

/// The summary entries both models share (crack lengths, load, energies, the two G), the G-versus-a
/// columns crack_length, G_energy and G_compliance, and the linear load path.
void record_routes(CaseResult& r, const LinearRoutes& g);

/// The handbook mode-I K of the standard specimen `p` at crack length a under load P (NaN where the
/// handbook has none).
double handbook_ki(const specimens::StandardParameters& p, double a, double P);

/// The route through the homogeneous solid of compliance S: K_applied and G_anisotropic (Sih-Paris-Irwin)
/// with its G-versus-a column, when K_I is finite.
void record_k_route(CaseResult& r, const specimens::PlaneCompliance& S, double KI, double KII);

/// The elastic-brittle onset: the load factor at which the first element near the tip reaches its
/// strength, where it is, and how loaded the most loaded element anywhere is relative to it.
struct LinearOnset {
  double lambda = 0.0;
  double x = 0.0, y = 0.0;  ///< the first element to fail
  double radius = 0.0;      ///< the distance from the tip within which elements were candidates
  double ratio_elsewhere = 0.0;
};

/// lambda_init, P_init, displacement_init, G_init = lambda^2 G_energy, K_init (lambda K of an imposed
/// field `applied_k`, else from G_init on the solid S), the first failure and the onset radius.
void record_onset(CaseResult& r, const LinearRoutes& g, const LinearOnset& o, const specimens::PlaneCompliance& S,
                  double applied_k);

/// The crack tips as cut (one, or two for a crack that does not start at an edge): crack_tip_x/y and
/// crack_tip_left_x/y.
void record_tips(CaseResult& r, const std::vector<std::array<double, 2>>& tips);

/// The linear solve's statistics: type and the Clapeyron residual |2 U - P delta| / 2U, which checks the
/// reactions against the energy.
nlohmann::json linear_stats(const LinearRoutes& g);

}  // namespace toughness::studies

#pragma once
// Fracture analysis of one case: build the specimen, solve, and compute the energy release rate by the
// crack-extension energy route and the compliance route (docs/physics.md section 4).
#include <array>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/brick_case.hpp"
#include "analysis/case_result.hpp"
#include "analysis/case_size.hpp"
#include "core/exec.hpp"
#include "core/load_pattern.hpp"
#include "specimens/kfield.hpp"

namespace toughness::studies {

/// A case whose parameters are individually valid but do not fit together (a crack longer than the
/// specimen, ...). `case_pointer` names the parameter in the case's resolved parameters.
struct CaseProblem {
  std::string case_pointer;
  std::string expected;
  std::string found;
};

/// Cheap consistency checks of resolved case parameters, run at validation for every case, including
/// that the case fits in the machine's memory; `size` (when given and the specimen is valid) gets its
/// estimated size.
std::vector<CaseProblem> check_case(const nlohmann::json& parameters, CaseSize* size = nullptr);

/// A case's expected cost relative to other cases, for scheduling the longest first: particles^1.25 (a
/// sparse factorisation of a 2D lattice grows about so), times 30 for a load ramp (tens of solves of the
/// tangent before the first failure), from the size check_case gave; 0 for a case it could not size (it
/// fails at once).
double expected_cost(const nlohmann::json& parameters, const CaseSize& size);

/// An option the case sets that its solver or material does not use: `case_pointer` in the resolved
/// parameters, `why` it is ignored.
struct IgnoredOption {
  std::string case_pointer;
  std::string why;
};

/// The options among those `given` (case pointers the manifest sets, not defaults) that this case's solver
/// or material ignores: ramp keys with the linear solver, `tangent` without Newton, `crack_advance` when
/// initiation is not defined by it, a brick orientation on a peridynamic solid.
std::vector<IgnoredOption> ignored_options(const nlohmann::json& parameters,
                                           const std::function<bool(const std::string&)>& given);

/// Runs one case; throws on failure (the runner records the message). Solver "linear": linear solves
/// at four crack lengths (a - da .. a + 2 da, da one brick period) and the energy release rate routes;
/// "newton", "fire", "monte_carlo": a displacement-controlled load ramp with the case's mortar law
/// (ramp_case.cpp).
CaseResult run_case(const nlohmann::json& parameters, const core::Exec& exec, bool store_fields);

/// Keeps of r's fields only the particles and interfaces within `radius` of a crack tip (the summary's
/// crack_tip_x/y and, for a centre crack, crack_tip_left_x/y), adding brick_index and interface_index
/// columns with their indices in the whole lattice. Fields of a case without a tip are left whole.
void window_fields(CaseResult& r, double radius);

/// The fields both routes store: particle geometry and displacements (u, v, theta from q), interface
/// mid-planes, kind and intact flag, then `extra` (per-interface arrays indexed like the lattice).
std::vector<Column> lattice_fields(const brick_mortar::BrickLattice& lattice, const std::vector<double>& q,
                                   std::vector<Column> extra);

/// The elastic (linear mortar) compliance of the case's specimen at its crack length a1 and at a1 plus
/// one brick period: G(a, P) = P^2 / (2 B) (C2 - C1) / (a2 - a1) for the initiation toughness of a ramp.
struct ElasticComplianceSlope {
  double a1 = 0.0, a2 = 0.0, C1 = 0.0, C2 = 0.0;
};
/// At crack length a (< 0: the case's own) and a plus one brick period.
ElasticComplianceSlope elastic_compliance_slope(const BrickCase& c, const core::Exec& exec, double a = -1.0);

/// The architecture as a homogeneous anisotropic solid: its homogenised in-plane compliance in the
/// specimen axes (crack along x; the rows at the case's orientation).
specimens::PlaneCompliance specimen_compliance(const BrickCase& c);

/// Energy release rate per unit K_I^2 of that solid (Sih-Paris-Irwin): K_init = sqrt(G_init / this).
double anisotropic_g_per_k2(const BrickCase& c);

/// The case's specimen, whatever its type: lattice and crack, the load points as a load pattern (its
/// values at lambda = 1 are the constraints at the case's opening, its reaction weights read P), and the
/// geometry columns of the summary. Adding a specimen type means adding it here.
struct CaseSpecimen {
  specimens::BrickSpecimen base;
  core::LoadPattern load;
  double thickness = 1.0;
  double arm_height = 0.0;                  ///< DCB only
  double load_line = 0.0;                   ///< DCB only: x of the pins
  std::vector<std::array<double, 2>> tips;  ///< crack tip(s) as cut (two for the centre crack)
  double handbook_k_per_load = std::numeric_limits<double>::quiet_NaN();  ///< K_I / P at the cut crack, or NaN
  double applied_k = 0.0;                                                 ///< K-field: the imposed K at lambda = 1
  std::vector<std::pair<std::string, double>> geometry;  ///< summary columns (SI), e.g. a_over_w, width, height

  core::Constraints constraints() const { return {load.dofs, load.unit_values}; }
  /// P from the reactions of a solution of constraints(), in the same order.
  double reaction(const std::vector<double>& reactions) const;
};

/// Records the specimen's crack tip(s) in the summary: crack_tip_x/y (the right tip) and, for two tips,
/// crack_tip_left_x/y.
void set_tips(CaseResult& r, const CaseSpecimen& s);

/// The crack length the case asks for.
double requested_crack_length(const BrickCase& c);
/// Builds the case's specimen with its crack cut to `crack_length` (throws on unusable parameters).
CaseSpecimen build_case_specimen(const BrickCase& c, double crack_length);

/// The load-ramp route of run_case.
CaseResult run_ramp_case(const BrickCase& c, const core::Exec& exec, bool store_fields);

}  // namespace toughness::studies

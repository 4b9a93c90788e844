#pragma once
// A brick-and-mortar case as the studies see it: the resolved case parameters (manifest.cpp schema) read
// into solver-level objects, the cross-field checks, and the mortar law chosen at run time.
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "analysis/solver_spec.hpp"
#include "analysis/specimen_spec.hpp"
#include "brick_mortar/assembly.hpp"
#include "brick_mortar/lattice.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "input/solver_names.hpp"

namespace toughness::studies {

enum class LawType { linear, bilinear, exponential, epp_shear };
struct LawSpec {
  LawType type = LawType::linear;
  double strength = 0.0, work_of_fracture = 0.0, shear_yield_stress = 0.0, failure_strain = 0.0;
  double tensile_strength = 0.0;  ///< 0: none
  /// The linear law's strength [Pa], 0: none. With it the linear route finds the elastic-brittle onset:
  /// the load at which the effective separation of a mortar Gauss point near the tip reaches sigma_c / k_n.
  bool brittle() const { return type == LawType::linear && strength > 0.0; }
};

template <>
struct EnumTable<LawType> {
  static constexpr std::array<EnumName<LawType>, 4> values{{{LawType::linear, "linear"},
                                                            {LawType::bilinear, "bilinear"},
                                                            {LawType::exponential, "exponential"},
                                                            {LawType::epp_shear, "epp_shear"}}};
};
struct BrickCase {
  brick_mortar::Architecture arch;
  double E = 0.0, nu = 0.0;  ///< mortar
  double brick_E = 0.0, brick_nu = 0.25;
  bool plane_strain = true;
  LawSpec law;
  SpecimenSpec specimen;  ///< a standard specimen or a DCB (analysis/specimen_spec.hpp)
  double opening = 0.0;

  /// The standard specimen, or null for a DCB.
  const StandardSpec* standard() const { return std::get_if<StandardSpec>(&specimen); }
  /// The DCB, or null for a standard specimen.
  const DcbSpec* dcb() const { return std::get_if<DcbSpec>(&specimen); }
  /// A standard specimen of type t.
  bool is(specimens::StandardType t) const { return standard() && standard()->parameters.type == t; }
  /// The angle between the crack plane and the brick rows [rad]; a DCB's crack runs along a bed joint.
  double orientation() const { return standard() ? standard()->parameters.orientation : 0.0; }

  SolverSpec solver;

  brick_mortar::LinearElasticMortar bed_elastic() const {
    return brick_mortar::LinearElasticMortar::from_moduli(E, nu, arch.bed_thickness);
  }
  brick_mortar::LinearElasticMortar head_elastic() const {
    return brick_mortar::LinearElasticMortar::from_moduli(E, nu, arch.head_thickness);
  }
  brick_mortar::BrickElasticity brick_elasticity() const {
    return brick_E > 0.0 ? brick_mortar::BrickElasticity::from_moduli(brick_E, brick_nu, plane_strain)
                         : brick_mortar::BrickElasticity{};
  }
};

/// Reads resolved case parameters (SI). Absent optional parts take their documented defaults.
BrickCase read_brick_case(const nlohmann::json& parameters);

/// Reads a material object of a manifest's resolved case (used by `homogenize` too).
void read_material(const nlohmann::json& material, BrickCase& c);

/// Problems of the material and solver parts: (case pointer, expected, found).
struct FieldProblem {
  std::string pointer, expected, found;
};
std::vector<FieldProblem> check_material_and_solver(const BrickCase& c);

}  // namespace toughness::studies

#pragma once
// A campaign case on a grid of points (a material with "model": "peridynamics" or "sph"): the standard
// specimens of specimens/pd_standard.hpp on a square grid, solved as linear elastic problems (one sparse
// Cholesky solve per crack length) with the energy release rate by the crack-extension energy, the
// compliance and the isotropic solid with the handbook K. Peridynamics: the small-displacement PMB
// stiffness, and the brittle onset where the first bond near the tip reaches the critical stretch s0 of
// G0. SPH: the grid's points are particles whose families are the pairs within the kernel's support 2h
// that do not cross the pre-crack (sph/linear_stiffness.hpp), with the same routes and no onset.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/case_result.hpp"
#include "analysis/fracture.hpp"
#include "core/exec.hpp"

namespace toughness::studies {

/// True when the resolved parameters' material is on a grid of points (peridynamic or SPH).
bool is_pd_case(const nlohmann::json& parameters);

/// Consistency checks of a peridynamic case (specimen fits the grid and the grid the memory, solver
/// linear, no DCB); `size` gets the grid's estimated size.
std::vector<CaseProblem> check_pd_case(const nlohmann::json& parameters, CaseSize* size = nullptr);

CaseResult run_pd_case(const nlohmann::json& parameters, const core::Exec& exec, bool store_fields);

}  // namespace toughness::studies

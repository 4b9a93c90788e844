#pragma once
// The case parameters of a linear PMB glass specimen (E = 70 GPa, plane strain, horizon 3 dx, linear
// partial volumes, opening 50 nm) for studies::run_case, shared by test_pd_standard.cpp and the
// convergence study.
#include <nlohmann/json.hpp>

namespace toughness::test_support {

inline nlohmann::json pd_params(nlohmann::json specimen, double G0 = 8.0, double dx = 1e-6) {
  specimen["name"] = "s";
  specimen["thickness"] = 1.0;
  return {{"material",
           {{"name", "glass"},
            {"model", "peridynamics"},
            {"peridynamics",
             {{"youngs_modulus", 70e9},
              {"critical_energy_release_rate", G0},
              {"grid_spacing", dx},
              {"horizon_factor", 3.0},
              {"plane", "strain"},
              {"partial_volume", "linear"}}}}},
          {"specimen", specimen},
          {"loading", {{"opening", 50e-9}}},
          {"solver", {{"type", "linear"}}}};
}

}  // namespace toughness::test_support

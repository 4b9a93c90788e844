#include "brick_mortar/load_ramp_impl.hpp"

namespace toughness::brick_mortar {

template RampResult run_load_ramp(BrickSystem<LinearElasticMortar>&, const core::LoadPattern&, const RampOptions&,
                                  std::vector<double>);
template RampResult run_load_ramp(BrickSystem<BilinearCohesiveMortar>&, const core::LoadPattern&, const RampOptions&,
                                  std::vector<double>);
template RampResult run_load_ramp(BrickSystem<ExponentialCohesiveMortar>&, const core::LoadPattern&, const RampOptions&,
                                  std::vector<double>);
template RampResult run_load_ramp(BrickSystem<EppShearMortar>&, const core::LoadPattern&, const RampOptions&,
                                  std::vector<double>);

}  // namespace toughness::brick_mortar

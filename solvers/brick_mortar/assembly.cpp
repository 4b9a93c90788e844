#include "brick_mortar/assembly_impl.hpp"
#include "brick_mortar/laws/bilinear_cohesive.hpp"
#include "brick_mortar/laws/epp_shear.hpp"
#include "brick_mortar/laws/exponential_cohesive.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"

namespace toughness::brick_mortar {

template class BrickSystem<LinearElasticMortar>;
template class BrickSystem<BilinearCohesiveMortar>;
template class BrickSystem<ExponentialCohesiveMortar>;
template class BrickSystem<EppShearMortar>;

}  // namespace toughness::brick_mortar

// Instantiations of the interface loops for each mortar law.
#include "brick_mortar/assembly_impl.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"

namespace toughness::brick_mortar {
template class RigidBrickSystem<LinearElasticMortar>;
}  // namespace toughness::brick_mortar

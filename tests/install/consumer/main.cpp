// Calls the installed toolkit: a peridynamic grid, a handbook function and a results-file helper, and
// prints what a test checks against values computed independently.
#include <cstdio>

#include "calibration/parameter_space.hpp"
#include "campaign/h5.hpp"
#include "peridynamics/model.hpp"
#include "specimens/handbook.hpp"
#include "toughness/build_info.hpp"

int main() {
  namespace pd = toughness::peridynamics;
  pd::GridSpec spec;
  spec.dim = pd::Dimension::plane_strain;
  spec.dx = 1.0;
  spec.hi = {10.0, 4.0, 0.0};
  const pd::PdModel model = pd::build_grid(spec);
  // a 10 x 4 box of unit cells, one point at each cell centre
  std::printf("version %s\npoints %zu\nsent_F(0.3) %.12g\n", toughness::toolkit_version, model.size(),
              toughness::specimens::sent_F(0.3));
  toughness::studies::h5::Handle f = toughness::studies::h5::create_file("consumer.h5");
  toughness::studies::h5::write_doubles(f, "x", model.x, "m");
  return 0;
}

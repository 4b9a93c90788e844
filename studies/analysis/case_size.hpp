#pragma once
// How big a case is, estimated from its outline before anything is built: validation reports the largest
// case of a campaign and refuses a case that cannot fit in the machine's memory (a width of 200 mm meant
// as 200 um), which would otherwise die of bad_alloc or swap inside the run.
#include <string>

#include "analysis/brick_case.hpp"
#include "specimens/pd_standard.hpp"

namespace toughness::studies {

struct CaseSize {
  double particles = 0.0;       ///< bricks, brick segments or grid points
  double bytes = 0.0;           ///< peak memory of the case's solve, about
  std::string unit = "bricks";  ///< what a particle is: "bricks", "segments" or "points"
};

/// Measured peak memory per particle (BENCHMARKS.md, "Case size"): a brick lattice's linear solve takes
/// 10.9 kB per brick at 30k and 120k bricks, a Newton ramp less; a peridynamic linear solve 14.6-15.4 kB
/// per point at 40k-160k points with horizon factor 3, growing with the bonds per point (m^2).
inline constexpr double kBytesPerBrickParticle = 12e3, kBytesPerPdPoint = 16e3;

/// Particles and memory of a brick case: outline area over the area of one brick period, times the
/// segments of an elastic brick.
CaseSize brick_case_size(const BrickCase& c);
/// Grid points and memory of a peridynamic case on a standard specimen.
CaseSize pd_case_size(const specimens::StandardParameters& p, const specimens::PdGridOptions& grid);
/// An SPH solid on the same grid (grid.horizon_factor: the support 2h over dx): its stiffness couples
/// each particle to its neighbours' neighbours, about three times the nonzeros of a PMB grid with that
/// horizon, which the estimate scales by.
CaseSize sph_case_size(const specimens::StandardParameters& p, const specimens::PdGridOptions& grid);

/// The machine's physical memory in bytes (0 when unknown).
double physical_memory();

/// A check of the size: "" when the case fits (at most 2^31 - 1 particles, memory below the machine's),
/// else what is wrong, e.g. "about 7.3e+09 bricks, about 8.1e+04 GiB; this machine has 23.4 GiB".
std::string size_problem(const CaseSize& s);

/// "30670 bricks, about 351 MB".
std::string describe(const CaseSize& s);

}  // namespace toughness::studies

#pragma once
// Displacement-controlled load ramp with adaptive steps (docs/physics.md section 1, "Loading and solution").
// The prescribed DOFs move as lambda * unit_values; at every converged step the history is committed and
// the ramp records load factor, reaction, load-point displacement, stored and dissipated energy, and
// every interface that failed completely (with the load factor). Step control:
//  - a step whose minimiser does not converge is retried with half the increment;
//  - until the first failure, a step may raise the failure progress (1 at failure) by at most
//    max_progress_increment of the softening range (from the laws' onset of softening to 1), measured
//    from the larger of the last equilibrium's progress and the onset; the predictor is checked before
//    the minimiser runs (a step that would soften a long process zone at once is cut before Newton
//    starts far outside its basin) and the equilibrium after it;
//  - the step in which the first interface fails is bisected until its increment is below
//    event_resolution * lambda, so the initiation load is located to that relative accuracy; until the
//    first failure is accepted, a trial that failed (or did not converge) bounds the next ones: an
//    increment after an accepted step grows at most to half the distance to that bound (bisection
//    instead of overshooting it again);
//  - a step whose reaction falls by more than jump_tolerance of the peak is bisected; if it still falls
//    at the smallest increment the equilibrium path has no continuation under displacement control (a
//    snap-back or snap-through): the ramp records an instability event with the reactions before and
//    after the jump and goes on, instead of hiding the jump.
// After a commit that changes the potential (a discrete failure), the step is re-equilibrated at the same
// load factor until no new interface fails.
//
// The ramp's implementation (load_ramp_impl.hpp) is compiled once, in load_ramp.cpp, for the mortar laws
// the toolkit ships; other code includes this header and links to those instantiations.
#include <string>
#include <vector>

#include "brick_mortar/assembly.hpp"
#include "brick_mortar/device_minimizers.hpp"
#include "brick_mortar/laws/bilinear_cohesive.hpp"
#include "brick_mortar/laws/epp_shear.hpp"
#include "brick_mortar/laws/exponential_cohesive.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "brick_mortar/monte_carlo.hpp"
#include "core/condensed_region.hpp"
#include "core/fire.hpp"
#include "core/load_pattern.hpp"
#include "core/low_rank_tangent.hpp"
#include "core/minimize.hpp"

namespace toughness::brick_mortar {

enum class Minimizer { newton, fire, monte_carlo };

enum class StopAt { lambda_max, first_failure, load_drop };

/// Newton's tangent in the ramp. condensed: onto the softening region (core/condensed_region.hpp: one
/// factorisation of the undamaged stiffness, the region's condensed stiffness from sparse columns of its
/// inverse factor, the region solved with its exact elements, densely while it is small and by sparse
/// factorisations of the tangent once that is cheaper, the rest through one substitution per outer
/// iteration). low_rank: one reference factorisation and a low-rank correction for the softening joints
/// (core/low_rank_tangent.hpp). full: the exact tangent factorised at every iteration. Every variant
/// refuses saddles: an accepted equilibrium has a positive definite tangent (the condensed and low-rank
/// ones know their inertia; the full one checks it with an unshifted factorisation).
enum class Tangent { condensed, low_rank, full };

struct RampOptions {
  double lambda_max = 1.0;
  double d_lambda = 0.02, d_lambda_min = 1e-5, d_lambda_max = 0.1;
  StopAt stop = StopAt::lambda_max;
  double drop_fraction = 0.5;      ///< load_drop: stop once P < drop_fraction * peak after the peak
  double event_resolution = 1e-3;  ///< relative accuracy of the first failure's load factor
  double jump_tolerance = 0.2;     ///< relative reaction drop in one step that triggers bisection
  /// largest rise of the failure progress in one step, as a fraction of the softening range (from the
  /// laws' onset of softening to failure); below the onset steps are not limited
  double max_progress_increment = 0.1;
  int max_steps = 100000;
  Minimizer minimizer = Minimizer::newton;
  core::MinimizeOptions minimize{1e-5, 40};
  int fire_fallback_steps = 20000;  ///< FIRE steps per rescue of a stalled Newton solve
  Tangent tangent = Tangent::condensed;
  core::LowRankOptions low_rank_options{};
  core::CondensedOptions condensed_options{};
  core::FireOptions fire{};
  MonteCarloOptions monte_carlo{};
  DeviceMinimizers device{};  ///< where FIRE and Monte Carlo run (inactive: the host)
};

struct RampStep {
  double lambda = 0.0, displacement = 0.0, reaction = 0.0, stored = 0.0, dissipated = 0.0;
  int iterations = 0;     ///< minimiser iterations of this step
  int failed_total = 0;   ///< interfaces failed completely so far
  double progress = 0.0;  ///< the largest failure progress of the interfaces not failed (1 at failure)
};

struct FailureEvent {
  int interface = -1;  ///< lattice interface index
  int step = -1;       ///< index into RampResult::steps
  double lambda = 0.0;
};

struct InstabilityEvent {
  int step = -1;
  double lambda = 0.0, reaction_before = 0.0, reaction_after = 0.0;
};

struct RampResult {
  std::vector<RampStep> steps;
  std::vector<FailureEvent> failures;
  std::vector<InstabilityEvent> instabilities;
  int first_failure_step = -1;
  bool initiation_unconverged = false;  ///< the first failure was found in a jump not followed to equilibrium
  int peak_step = 0;
  int sparse_region_from = -1;  ///< the first step whose condensed region was solved sparse (-1: none)
  bool completed = false;       ///< reached the stop condition
  std::string message;
  long long iterations = 0, factorizations = 0, energy_evaluations = 0;
  double seconds = 0.0, seconds_factorizing = 0.0;
  std::vector<double> q;  ///< final configuration
};

/// Runs the ramp on sys (whose history it advances). `start` is the initial configuration (zeros if empty).
template <class Law>
RampResult run_load_ramp(BrickSystem<Law>& sys, const core::LoadPattern& load, const RampOptions& o,
                         std::vector<double> start = {});

extern template RampResult run_load_ramp(BrickSystem<LinearElasticMortar>&, const core::LoadPattern&,
                                         const RampOptions&, std::vector<double>);
extern template RampResult run_load_ramp(BrickSystem<BilinearCohesiveMortar>&, const core::LoadPattern&,
                                         const RampOptions&, std::vector<double>);
extern template RampResult run_load_ramp(BrickSystem<ExponentialCohesiveMortar>&, const core::LoadPattern&,
                                         const RampOptions&, std::vector<double>);
extern template RampResult run_load_ramp(BrickSystem<EppShearMortar>&, const core::LoadPattern&, const RampOptions&,
                                         std::vector<double>);

}  // namespace toughness::brick_mortar

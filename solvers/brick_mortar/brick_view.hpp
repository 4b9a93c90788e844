#pragma once
// A brick system's arrays as a kernel sees them: plain pointers and the laws by value, so one TOUGH_HD body
// per interface and per brick serves the host loops (assembly.hpp) and the device (solvers/cuda/), which
// builds the same view over device copies of the arrays. Energy, gradient and the local energy of one
// brick (what a Monte Carlo move changes) live here; the Hessians, which only the host assembles, stay in
// BrickSystem.
#include <array>
#include <cstdint>

#include "brick_mortar/interface_kernel.hpp"
#include "brick_mortar/lattice.hpp"
#include "brick_mortar/laws/law_state.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "core/exec.hpp"
#include "core/gauss.hpp"

namespace toughness::brick_mortar {

/// Mortar laws by slot (lattice.hpp: kBedLaw, kHeadLaw, then defects). Unused slots stay default.
template <class Law>
struct MortarLaws {
  Law bed;
  Law head;
  std::array<Law, kMaxLaws - 2> extra{};
  TOUGH_HD const Law& of(int slot) const { return slot == kBedLaw ? bed : slot == kHeadLaw ? head : extra[slot - 2]; }
  /// Sets slot 2 .. kMaxLaws - 1.
  void set(int slot, const Law& law) { extra[static_cast<std::size_t>(slot - 2)] = law; }
};

/// Calls f(law, rule, history) with the law of one joint: the brick's section law (its own Gauss rule, no
/// history) for a link, else the mortar law. The one place that tells links and mortar apart.
template <class Law, class F>
TOUGH_HD decltype(auto) with_joint_law(bool link, const Law& mortar, const core::GaussRule& rule,
                                       const LawState* history, const LinearElasticMortar& link_law,
                                       const core::GaussRule& link_rule, F&& f) {
  if (link) return f(link_law, link_rule, static_cast<const LawState*>(nullptr));
  return f(mortar, rule, history);
}

/// The arrays of a BrickSystem (assembly.hpp documents them) and its laws.
template <class Law>
struct BrickView {
  int num_bricks = 0;
  int num_interfaces = 0;
  const int* a = nullptr;
  const int* b = nullptr;
  const JointKind* kind = nullptr;
  const std::uint8_t* law = nullptr;
  const InterfaceGeometry* geometry = nullptr;
  const LawState* state = nullptr;  ///< rule.n per interface
  const int* incident_offset = nullptr;
  const int* incident_interface = nullptr;
  const std::uint8_t* incident_side = nullptr;  ///< 0: the brick is the interface's a, 1: its b
  MortarLaws<Law> laws{};
  LinearElasticMortar link_law{};
  core::GaussRule rule{}, link_rule{};

  template <class F>
  TOUGH_HD decltype(auto) with_law(int k, F&& f) const {
    return with_joint_law(kind[k] == JointKind::link, laws.of(law[k]), rule, state + rule.n * k, link_law, link_rule,
                          f);
  }

  /// Energy of interface k with brick DOFs qa (its a) and qb (its b).
  TOUGH_HD double energy_of(int k, const double* qa, const double* qb) const {
    const InterfaceGeometry& ig = geometry[k];
    return with_law(k, [&](const auto& lw, const core::GaussRule& r, const LawState* st) {
      return interface_energy(lw, ig, r, qa, qb, st);
    });
  }

  /// Energy of interface k at q; its gradient (6 values: brick a's DOFs, then b's) into g.
  TOUGH_HD double gradient_of(int k, const double* q, double* g) const {
    const InterfaceGeometry& ig = geometry[k];
    const double* qa = q + 3 * a[k];
    const double* qb = q + 3 * b[k];
    return with_law(k, [&](const auto& lw, const core::GaussRule& r, const LawState* st) {
      return interface_gradient(lw, ig, r, qa, qb, g, st);
    });
  }

  /// Brick i's gradient: the sum, in incidence order, of its share of each incident interface's gradient
  /// (per_interface: 6 values per interface, from gradient_of).
  TOUGH_HD void gather(int i, const double* per_interface, double* grad) const {
    double g0 = 0.0, g1 = 0.0, g2 = 0.0;
    for (int s = incident_offset[i]; s < incident_offset[i + 1]; ++s) {
      const double* f = per_interface + 6 * incident_interface[s] + 3 * incident_side[s];
      g0 += f[0];
      g1 += f[1];
      g2 += f[2];
    }
    grad[3 * i] = g0;
    grad[3 * i + 1] = g1;
    grad[3 * i + 2] = g2;
  }

  /// Energy of the interfaces incident to brick i, with brick i's DOFs replaced by qi[3].
  TOUGH_HD double local_energy(int i, const double* q, const double* qi) const {
    double e = 0.0;
    for (int s = incident_offset[i]; s < incident_offset[i + 1]; ++s) {
      const int k = incident_interface[s];
      const bool side_a = incident_side[s] == 0;
      e += energy_of(k, side_a ? qi : q + 3 * a[k], side_a ? q + 3 * b[k] : qi);
    }
    return e;
  }
};

}  // namespace toughness::brick_mortar

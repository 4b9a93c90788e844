#pragma once
// The input names of the solvers' options (input/enum_names.hpp): one table per enum, used by the schemas,
// the case readers and the `toughness pd` reader alike.
#include <array>

#include "brick_mortar/load_ramp.hpp"
#include "input/enum_names.hpp"
#include "peridynamics/laws/lps.hpp"
#include "peridynamics/model.hpp"

namespace toughness::studies {

template <>
struct EnumTable<brick_mortar::Tangent> {
  static constexpr std::array<EnumName<brick_mortar::Tangent>, 3> values{
      {{brick_mortar::Tangent::condensed, "condensed"},
       {brick_mortar::Tangent::low_rank, "low_rank"},
       {brick_mortar::Tangent::full, "full"}}};
};

template <>
struct EnumTable<peridynamics::PartialVolume> {
  static constexpr std::array<EnumName<peridynamics::PartialVolume>, 3> values{
      {{peridynamics::PartialVolume::linear, "linear"},
       {peridynamics::PartialVolume::none, "none"},
       {peridynamics::PartialVolume::lammps, "lammps"}}};
};

template <>
struct EnumTable<peridynamics::Dimension> {
  static constexpr std::array<EnumName<peridynamics::Dimension>, 3> values{
      {{peridynamics::Dimension::three, "3d"},
       {peridynamics::Dimension::plane_stress, "plane_stress"},
       {peridynamics::Dimension::plane_strain, "plane_strain"}}};
};

template <>
struct EnumTable<peridynamics::Influence> {
  static constexpr std::array<EnumName<peridynamics::Influence>, 2> values{
      {{peridynamics::Influence::constant, "constant"}, {peridynamics::Influence::inverse_length, "inverse_length"}}};
};

}  // namespace toughness::studies

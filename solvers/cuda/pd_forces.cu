// GPU instantiation of the peridynamic point kernels: pmb_point_force, lps_point_dilatation and
// lps_point_force from kernels.hpp, one CUDA thread per point. The bodies are the host's.
#include <cuda_runtime.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "cuda/cuda_util.hpp"
#include "cuda/pd_forces.hpp"
#include "cuda/pd_point_kernels.cuh"
#include "peridynamics/kernels.hpp"

namespace toughness::peridynamics::cuda {

namespace {

using cuda_util::check;
using cuda_util::download;
using cuda_util::upload;

}  // namespace

bool device_available() { return cuda_util::device_available(); }

Field3 forces(const PdModel& m, const PdLaw& law, const Field3& u) {
  const int n = static_cast<int>(m.size());
  std::vector<void*> owned;
  auto up = [&](const auto& v) {
    auto* d = upload(v);
    owned.push_back(d);
    return d;
  };
  std::vector<std::uint8_t> broken = m.broken;
  FamilyView fam{up(m.row),     up(m.neighbor), up(m.bond),  up(broken),
                 up(m.stencil), up(m.volume),   up(m.scale), up(m.no_fail)};
  DisplacementView uv{up(u.x), up(u.y), up(u.z)};
  std::vector<double> zero(m.size(), 0.0);
  double* fx = up(zero);
  double* fy = up(zero);
  double* fz = up(zero);
  const int threads = 128, blocks = (n + threads - 1) / threads;
  const bool three = m.spatial_dim() == 3;
  if (const auto* pmb = std::get_if<PmbLaw>(&law)) {
    const double* lim2 = up(stretch_limits(m.stencil, pmb->s0));
    if (three)
      pmb_forces<3><<<blocks, threads>>>(n, *pmb, fam, uv, lim2, false, fx, fy, fz);
    else
      pmb_forces<2><<<blocks, threads>>>(n, *pmb, fam, uv, lim2, false, fx, fy, fz);
  } else {
    const LpsLaw& lps = std::get<LpsLaw>(law);
    std::vector<double> mm(m.size()), bm(m.size());
    for (int i = 0; i < n; ++i) {
      mm[static_cast<std::size_t>(i)] = lps_weighted_volume(lps, view_of(const_cast<PdModel&>(m)), i, false);
      bm[static_cast<std::size_t>(i)] =
          mm[static_cast<std::size_t>(i)] > 0.0 ? lps.B / mm[static_cast<std::size_t>(i)] : 0.0;
    }
    LpsPointView p{up(mm), up(bm), up(zero), up(zero)};
    const double* lim2 = up(stretch_limits(m.stencil, lps.s0));
    if (three) {
      lps_dilatation<3><<<blocks, threads>>>(n, lps, fam, uv, p, lim2, false);
      lps_forces<3><<<blocks, threads>>>(n, lps, fam, uv, p, fx, fy, fz);
    } else {
      lps_dilatation<2><<<blocks, threads>>>(n, lps, fam, uv, p, lim2, false);
      lps_forces<2><<<blocks, threads>>>(n, lps, fam, uv, p, fx, fy, fz);
    }
  }
  check(cudaGetLastError(), "kernel launch");
  Field3 f;
  f.x = download(fx, m.size());
  f.y = download(fy, m.size());
  f.z = download(fz, m.size());
  for (void* d : owned) cudaFree(d);
  return f;
}

}  // namespace toughness::peridynamics::cuda

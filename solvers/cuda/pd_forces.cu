// GPU instantiation of the peridynamic point kernels: pmb_point_force, lps_point_dilatation and
// lps_point_force from kernels.hpp, one CUDA thread per point. The bodies are the host's.
#include <cuda_runtime.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "cuda/cuda_util.hpp"
#include "cuda/pd_forces.hpp"
#include "peridynamics/kernels.hpp"

namespace toughness::peridynamics::cuda {

namespace {

using cuda_util::check;
using cuda_util::download;
using cuda_util::upload;

template <int D>
__global__ void pmb_kernel(int n, PmbLaw law, FamilyView fam, DisplacementView u, const double* lim2, double* fx,
                           double* fy, double* fz) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) pmb_point_force<D>(law, fam, u, lim2, i, false, fx[i], fy[i], fz[i]);
}

template <int D>
__global__ void lps_dilatation_kernel(int n, LpsLaw law, FamilyView fam, DisplacementView u, LpsPointView p,
                                      const double* lim2) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) lps_point_dilatation<D>(law, fam, u, p, lim2, i, false);
}

template <int D>
__global__ void lps_force_kernel(int n, LpsLaw law, FamilyView fam, DisplacementView u, LpsPointView p, double* fx,
                                 double* fy, double* fz) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) lps_point_force<D>(law, fam, u, p, i, fx[i], fy[i], fz[i]);
}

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
      pmb_kernel<3><<<blocks, threads>>>(n, *pmb, fam, uv, lim2, fx, fy, fz);
    else
      pmb_kernel<2><<<blocks, threads>>>(n, *pmb, fam, uv, lim2, fx, fy, fz);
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
      lps_dilatation_kernel<3><<<blocks, threads>>>(n, lps, fam, uv, p, lim2);
      lps_force_kernel<3><<<blocks, threads>>>(n, lps, fam, uv, p, fx, fy, fz);
    } else {
      lps_dilatation_kernel<2><<<blocks, threads>>>(n, lps, fam, uv, p, lim2);
      lps_force_kernel<2><<<blocks, threads>>>(n, lps, fam, uv, p, fx, fy, fz);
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

#pragma once
// The peridynamic point kernels of kernels.hpp as CUDA kernels, one thread per point: the bodies are the
// host's. Shared by the force evaluation (pd_forces.cu) and the device-resident loops (pd_device.cu). The
// breaking kernels add the bond slots they break to *broke when it is not null.
#include "peridynamics/kernels.hpp"

namespace toughness::peridynamics::cuda {

template <int D>
__global__ void pmb_forces(int n, PmbLaw law, FamilyView fam, DisplacementView u, const double* lim2, bool fracture,
                           double* fx, double* fy, double* fz, int* broke = nullptr) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const int k = pmb_point_force<D>(law, fam, u, lim2, i, fracture, fx[i], fy[i], fz[i]);
  if (k > 0 && broke) atomicAdd(broke, k);
}

template <int D>
__global__ void lps_dilatation(int n, LpsLaw law, FamilyView fam, DisplacementView u, LpsPointView p,
                               const double* lim2, bool fracture, int* broke = nullptr) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const int k = lps_point_dilatation<D>(law, fam, u, p, lim2, i, fracture);
  if (k > 0 && broke) atomicAdd(broke, k);
}

template <int D>
__global__ void lps_forces(int n, LpsLaw law, FamilyView fam, DisplacementView u, LpsPointView p, double* fx,
                           double* fy, double* fz) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) lps_point_force<D>(law, fam, u, p, i, fx[i], fy[i], fz[i]);
}

}  // namespace toughness::peridynamics::cuda

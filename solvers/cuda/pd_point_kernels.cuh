#pragma once
// The peridynamic point kernels of kernels.hpp as CUDA kernels, one thread per point: the bodies are the
// host's. Shared by the force evaluation (pd_forces.cu) and the device-resident Verlet (pd_verlet.cu).
#include "peridynamics/kernels.hpp"

namespace toughness::peridynamics::cuda {

template <int D>
__global__ void pmb_forces(int n, PmbLaw law, FamilyView fam, DisplacementView u, const double* lim2, bool fracture,
                           double* fx, double* fy, double* fz) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) pmb_point_force<D>(law, fam, u, lim2, i, fracture, fx[i], fy[i], fz[i]);
}

template <int D>
__global__ void lps_dilatation(int n, LpsLaw law, FamilyView fam, DisplacementView u, LpsPointView p,
                               const double* lim2, bool fracture) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) lps_point_dilatation<D>(law, fam, u, p, lim2, i, fracture);
}

template <int D>
__global__ void lps_forces(int n, LpsLaw law, FamilyView fam, DisplacementView u, LpsPointView p, double* fx,
                           double* fy, double* fz) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) lps_point_force<D>(law, fam, u, p, i, fx[i], fy[i], fz[i]);
}

}  // namespace toughness::peridynamics::cuda

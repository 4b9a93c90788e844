// GPU instantiation of the brick-mortar interface energy kernel: the same TOUGH_HD law and kernel
// (interface_kernel.hpp) that the host loops call, run as one CUDA thread per interface.
#include <cuda_runtime.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "brick_mortar/interface_kernel.hpp"
#include "brick_mortar/laws/linear_elastic.hpp"
#include "cuda/brick_mortar_energy.hpp"
#include "cuda/cuda_util.hpp"

namespace toughness::brick_mortar::cuda {

namespace {

using cuda_util::check;
using cuda_util::upload;

__global__ void energies_kernel(int n, const InterfaceGeometry* geometry, const int* a, const int* b,
                                const LinearElasticMortar* law, core::GaussRule rule, const double* q, double* e) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k < n) e[k] = interface_energy(law[k], geometry[k], rule, q + 3 * a[k], q + 3 * b[k]);
}

}  // namespace

bool device_available() { return cuda_util::device_available(); }

std::vector<double> interface_energies(const BrickSystem<LinearElasticMortar>& system,
                                       const MortarLaws<LinearElasticMortar>& laws, int gauss_points,
                                       const BrickLattice& lattice, const std::vector<double>& q) {
  const std::size_t n = system.num_interfaces();
  std::vector<InterfaceGeometry> geometry(n);
  std::vector<int> a(n), b(n);
  std::vector<LinearElasticMortar> law(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto li = static_cast<std::size_t>(system.lattice_interface(k));
    geometry[k] = system.geometry(k);
    a[k] = lattice.interfaces.a[li];
    b[k] = lattice.interfaces.b[li];
    law[k] = laws.of(lattice.interfaces.law[li]);
  }
  auto* dg = upload(geometry);
  auto* da = upload(a);
  auto* db = upload(b);
  auto* dl = upload(law);
  auto* dq = upload(q);
  double* de = nullptr;
  check(cudaMalloc(&de, sizeof(double) * (n ? n : 1)), "cudaMalloc");
  const int threads = 128, blocks = static_cast<int>((n + threads - 1) / threads);
  if (n)
    energies_kernel<<<blocks, threads>>>(static_cast<int>(n), dg, da, db, dl, core::gauss_legendre(gauss_points), dq,
                                         de);
  check(cudaGetLastError(), "kernel launch");
  std::vector<double> e(n);
  if (n) check(cudaMemcpy(e.data(), de, sizeof(double) * n, cudaMemcpyDeviceToHost), "cudaMemcpy");
  for (void* p : {static_cast<void*>(dg), static_cast<void*>(da), static_cast<void*>(db), static_cast<void*>(dl),
                  static_cast<void*>(dq), static_cast<void*>(de)})
    cudaFree(p);
  return e;
}

}  // namespace toughness::brick_mortar::cuda

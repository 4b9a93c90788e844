#pragma once
// Sparse Cholesky factorisation of a symmetric positive definite matrix with a fixed pattern: the
// symbolic analysis (fill-reducing ordering) runs once, each factorize() after that is numeric only.
// Backends: Eigen's SimplicialLLT (AMD ordering; always there) and CHOLMOD's supernodal LLT (METIS/AMD,
// BLAS level 3; used when the build found CHOLMOD). `automatic` picks CHOLMOD when available and the
// matrix has at least 30,000 rows (below that the simplicial factorisation is faster, BENCHMARKS.md).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <mutex>
#include <string>

namespace toughness::core {

enum class CholeskyBackend { automatic, eigen, cholmod };

/// True when this build links CHOLMOD.
bool cholmod_available();

/// The CHOLMOD version this build was compiled against ("" without CHOLMOD).
std::string cholmod_version();

/// The BLAS this process runs: OpenBLAS's configuration line where it is OpenBLAS, otherwise a note.
std::string blas_version();

/// Runs a multithreaded OpenBLAS (the BLAS under CHOLMOD) on one thread, once per process, unless
/// OPENBLAS_NUM_THREADS is set; any other BLAS is left alone. Measured on the two-core machine
/// (BENCHMARKS.md): the supernodes of these 2D lattices are too small for BLAS threads to pay, and
/// OpenBLAS's idle threads spin, taking the core the OpenMP kernels need (a 300k-brick ramp: 10.5 s
/// numeric factorisation either way, 13.2 s instead of 16.8 s of substitutions). It also keeps the
/// study driver's concurrent cases from sharing one BLAS thread pool. Called by the Cholesky classes.
void single_threaded_blas();

/// Held by every call that may run METIS (CHOLMOD's nested-dissection orderings). METIS draws its random
/// numbers from libc's rand(), one stream for the whole process, which it reseeds at the start of each
/// ordering: two orderings at once (concurrent cases of a campaign) would interleave that stream, each
/// get an order that depends on the threads' timing, and with it factors that differ in round-off. Under
/// this lock each ordering is the one a serial run computes.
std::mutex& metis_mutex();

class SparseCholesky {
 public:
  explicit SparseCholesky(CholeskyBackend backend = CholeskyBackend::automatic);
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;

  /// Factorises K (full or lower storage; the lower triangle is read). Returns false when K is not
  /// positive definite. The pattern is analysed on the first call and whenever its size changes.
  bool factorize(const Eigen::SparseMatrix<double>& K);
  /// Solves K x = b with the last successful factorisation.
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  /// Solves K X = B for several right-hand sides at once (blocked triangular solves).
  Eigen::MatrixXd solve_many(const Eigen::MatrixXd& B) const;
  std::string name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace toughness::core

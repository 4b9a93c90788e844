#include "core/sparse_cholesky.hpp"

#include <dlfcn.h>

#include <Eigen/SparseCholesky>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>

#if defined(TOUGHNESS_HAVE_CHOLMOD)
#include <Eigen/CholmodSupport>
#endif

namespace toughness::core {

bool cholmod_available() {
#if defined(TOUGHNESS_HAVE_CHOLMOD)
  return true;
#else
  return false;
#endif
}

std::string cholmod_version() {
#if defined(TOUGHNESS_HAVE_CHOLMOD)
  return std::to_string(CHOLMOD_MAIN_VERSION) + "." + std::to_string(CHOLMOD_SUB_VERSION) + "." +
         std::to_string(CHOLMOD_SUBSUB_VERSION);
#else
  return "";
#endif
}

std::string blas_version() {
  void* sym = dlsym(RTLD_DEFAULT, "openblas_get_config");
  if (!sym) return "a BLAS other than OpenBLAS (libblas.so.3)";
  const char* (*config)() = nullptr;
  std::memcpy(&config, &sym, sizeof config);
  return config();  // "OpenBLAS 0.3.21 DYNAMIC_ARCH ..."
}

void single_threaded_blas() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (std::getenv("OPENBLAS_NUM_THREADS")) return;  // the user's choice
    void* sym = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    if (!sym) return;  // not OpenBLAS
    void (*set)(int) = nullptr;
    std::memcpy(&set, &sym, sizeof set);
    set(1);
  });
}

std::mutex& metis_mutex() {
  static std::mutex m;
  return m;
}

constexpr Eigen::Index kCholmodFromSize = 30000;

struct SparseCholesky::Impl {
  bool use_cholmod = false;
  bool automatic = false;  ///< decide at the first factorisation from the matrix size
  Eigen::Index analysed_size = -1;
  Eigen::Index analysed_nnz = -1;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> eigen;
#if defined(TOUGHNESS_HAVE_CHOLMOD)
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholmod;
#endif
};

SparseCholesky::SparseCholesky(CholeskyBackend backend) : impl_(std::make_unique<Impl>()) {
  if (backend == CholeskyBackend::cholmod && !cholmod_available())
    throw std::invalid_argument("this build has no CHOLMOD (install libsuitesparse-dev and reconfigure)");
  impl_->use_cholmod = backend == CholeskyBackend::cholmod;
  impl_->automatic = backend == CholeskyBackend::automatic && cholmod_available();
  single_threaded_blas();
#if defined(TOUGHNESS_HAVE_CHOLMOD)
  impl_->cholmod.cholmod().print = 0;  // an indefinite tangent is an expected outcome, reported by info()
#endif
}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

bool SparseCholesky::factorize(const Eigen::SparseMatrix<double>& K) {
  Impl& m = *impl_;
  const bool fresh = K.rows() != m.analysed_size || K.nonZeros() != m.analysed_nnz;
  // measured (BENCHMARKS.md): the supernodal factorisation wins from a few ten thousand unknowns on
  if (fresh && m.automatic) m.use_cholmod = K.rows() >= kCholmodFromSize;
#if defined(TOUGHNESS_HAVE_CHOLMOD)
  if (m.use_cholmod) {
    if (fresh) {
      // CHOLMOD's default analysis tries METIS besides AMD
      const std::lock_guard lock(metis_mutex());
      m.cholmod.analyzePattern(K);
    }
    m.cholmod.factorize(K);
    m.analysed_size = K.rows();
    m.analysed_nnz = K.nonZeros();
    return m.cholmod.info() == Eigen::Success;
  }
#endif
  if (fresh) m.eigen.analyzePattern(K);
  m.eigen.factorize(K);
  m.analysed_size = K.rows();
  m.analysed_nnz = K.nonZeros();
  return m.eigen.info() == Eigen::Success;
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const {
#if defined(TOUGHNESS_HAVE_CHOLMOD)
  if (impl_->use_cholmod) return impl_->cholmod.solve(b);
#endif
  return impl_->eigen.solve(b);
}

Eigen::MatrixXd SparseCholesky::solve_many(const Eigen::MatrixXd& B) const {
#if defined(TOUGHNESS_HAVE_CHOLMOD)
  if (impl_->use_cholmod) return impl_->cholmod.solve(B);
#endif
  return impl_->eigen.solve(B);
}

std::string SparseCholesky::name() const { return impl_->use_cholmod ? "cholmod-supernodal" : "eigen-simplicial"; }

}  // namespace toughness::core

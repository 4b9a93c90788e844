#include "core/block_cholesky.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "core/trace.hpp"

#if defined(TOUGHNESS_HAVE_CHOLMOD)
#include <cholmod.h>
#endif

namespace toughness::core {

struct BlockCholesky::Impl {
  bool use_cholmod = false;
  Eigen::Index n = 0, n_first = 0;
  std::vector<int> perm;   ///< perm[k]: the unknown at factor position k
  std::vector<int> iperm;  ///< iperm[u]: the factor position of unknown u
  /// elimination tree: CHOLMOD, of the supernodes; Eigen, of the columns. node_start: the first column
  /// of each node (and n at the end); a column's node is found in it by bisection
  std::vector<int> parent, node_start;
  double nnz = 0.0, flops = 0.0, numeric_seconds = 0.0;
  std::vector<int> base_perm;  ///< fill-reducing order of the whole pattern (CHOLMOD backend)
  Eigen::Index base_n = -1, base_nnz = -1;
  // Eigen backend: the matrix permuted by perm, factorised in natural order
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> eigen;
#if defined(TOUGHNESS_HAVE_CHOLMOD)
  cholmod_common c{};
  cholmod_factor* L = nullptr;
  Impl() {
    cholmod_start(&c);
    c.print = 0;
  }
  ~Impl() {
    if (L) cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
#endif
};

BlockCholesky::BlockCholesky(CholeskyBackend backend) : impl_(std::make_unique<Impl>()) {
  if (backend == CholeskyBackend::cholmod && !cholmod_available())
    throw std::invalid_argument("this build has no CHOLMOD (install libsuitesparse-dev and reconfigure)");
  impl_->use_cholmod = backend != CholeskyBackend::eigen && cholmod_available();
  single_threaded_blas();
}
BlockCholesky::~BlockCholesky() = default;
BlockCholesky::BlockCholesky(BlockCholesky&&) noexcept = default;
BlockCholesky& BlockCholesky::operator=(BlockCholesky&&) noexcept = default;

Eigen::Index BlockCholesky::size() const { return impl_->n; }
std::vector<int> BlockCholesky::trailing() const { return {impl_->perm.begin() + impl_->n_first, impl_->perm.end()}; }
double BlockCholesky::factor_nonzeros() const { return impl_->nnz; }
double BlockCholesky::numeric_seconds() const { return impl_->numeric_seconds; }
double BlockCholesky::factor_flops() const { return impl_->flops; }
std::string BlockCholesky::name() const {
  return impl_->use_cholmod ? "cholmod-supernodal-metis" : "eigen-simplicial-block";
}

namespace {

/// The elimination-tree node holding factor column k (node_start: each node's first column, then n).
int node_of(const std::vector<int>& node_start, int k) {
  return static_cast<int>(std::upper_bound(node_start.begin(), node_start.end(), k) - node_start.begin()) - 1;
}

/// AMD order of K restricted to `idx` (a list of unknowns), as positions into idx.
std::vector<int> amd_of_subset(const Eigen::SparseMatrix<double>& K, const std::vector<int>& idx) {
  const auto m = static_cast<Eigen::Index>(idx.size());
  std::vector<int> local(static_cast<std::size_t>(K.rows()), -1);
  for (std::size_t i = 0; i < idx.size(); ++i) local[static_cast<std::size_t>(idx[i])] = static_cast<int>(i);
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t jj = 0; jj < idx.size(); ++jj) {
    const int j = idx[jj];
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, j); it; ++it) {
      const int i = local[static_cast<std::size_t>(it.row())];
      if (i >= 0) t.emplace_back(i, static_cast<int>(jj), 1.0);
    }
  }
  Eigen::SparseMatrix<double> sub(m, m);
  sub.setFromTriplets(t.begin(), t.end());
  // symmetric pattern (K may be stored as its lower triangle only)
  Eigen::SparseMatrix<double> sym = sub + Eigen::SparseMatrix<double>(sub.transpose());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> P;
  Eigen::AMDOrdering<int> amd;
  amd(sym, P);
  // Eigen's ordering P maps old -> new; we want new -> old
  std::vector<int> order(idx.size());
  for (Eigen::Index i = 0; i < m; ++i) order[static_cast<std::size_t>(P.indices()[i])] = static_cast<int>(i);
  return order;
}

#if defined(TOUGHNESS_HAVE_CHOLMOD)
/// The arrays of a supernodal CHOLMOD factor: supernode s holds columns super[s] .. super[s + 1] - 1,
/// its row indices s[pi[s]] .. and its values x[px[s]] .. (column-major, pi[s + 1] - pi[s] rows).
struct Supernodes {
  const int *super, *pi, *px, *s;
  const double* x;
  explicit Supernodes(const cholmod_factor* L)
      : super(static_cast<const int*>(L->super)),
        pi(static_cast<const int*>(L->pi)),
        px(static_cast<const int*>(L->px)),
        s(static_cast<const int*>(L->s)),
        x(static_cast<const double*>(L->x)) {}
};

/// CHOLMOD's view of a compressed Eigen matrix, symmetric with its lower triangle read (no copy).
cholmod_sparse lower_view(const Eigen::SparseMatrix<double>& K) {
  cholmod_sparse A{};
  A.nrow = static_cast<std::size_t>(K.rows());
  A.ncol = static_cast<std::size_t>(K.cols());
  A.nzmax = static_cast<std::size_t>(K.nonZeros());
  A.p = const_cast<int*>(K.outerIndexPtr());
  A.i = const_cast<int*>(K.innerIndexPtr());
  A.x = const_cast<double*>(K.valuePtr());
  A.stype = -1;
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_REAL;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  return A;
}
#endif

}  // namespace

bool BlockCholesky::factorize(const Eigen::SparseMatrix<double>& K, const std::vector<int>& last,
                              [[maybe_unused]] int block) {
  Impl& m = *impl_;
  const Eigen::Index n = K.rows();
  if (K.cols() != n) throw std::invalid_argument("BlockCholesky: the matrix is not square");
  std::vector<std::uint8_t> is_last(static_cast<std::size_t>(n), 0);
  for (int i : last) {
    if (i < 0 || i >= n) throw std::invalid_argument("BlockCholesky: an unknown of the trailing block is out of range");
    is_last[static_cast<std::size_t>(i)] = 1;
  }
  m.n = n;
  const auto nt = static_cast<Eigen::Index>(std::count(is_last.begin(), is_last.end(), 1));
  m.n_first = n - nt;
  m.perm.assign(static_cast<std::size_t>(n), 0);
#if defined(TOUGHNESS_HAVE_CHOLMOD)
  if (m.use_cholmod) {
    if (m.L) cholmod_free_factor(&m.L, &m.c);
    cholmod_sparse A = lower_view(K);
    // The fill-reducing order of the whole matrix (nested dissection by METIS, computed once per
    // pattern), with the trailing unknowns moved to the end: T is small, so it acts as one more top
    // separator, and a new T costs no new ordering.
    const auto to = std::chrono::steady_clock::now();
    if (m.base_n != n || m.base_nnz != K.nonZeros()) {
      m.base_perm.assign(static_cast<std::size_t>(n), 0);
      const int b = block > 1 && n % block == 0 ? block : 1;
      // order the graph of the nodes (blocks of b unknowns coupled alike): b^2 fewer edges for METIS
      const Eigen::Index nb = n / b;
      // (lower triangle, CSC, from the first column of each block: its rows are sorted, so one block
      // row's entries are adjacent)
      Eigen::SparseMatrix<double> C(nb, nb);
      {
        std::vector<int> outer(static_cast<std::size_t>(nb) + 1, 0), inner;
        inner.reserve(static_cast<std::size_t>(K.nonZeros() / (b * b) + nb));
        for (Eigen::Index jb = 0; jb < nb; ++jb) {
          int last_row = -1;
          for (Eigen::SparseMatrix<double>::InnerIterator it(K, jb * b); it; ++it) {
            const auto rb = static_cast<int>(it.row() / b);
            if (rb >= jb && rb != last_row) inner.push_back(rb);
            last_row = rb;
          }
          outer[static_cast<std::size_t>(jb) + 1] = static_cast<int>(inner.size());
        }
        C = Eigen::Map<const Eigen::SparseMatrix<double>>(nb, nb, static_cast<Eigen::Index>(inner.size()), outer.data(),
                                                          inner.data(), std::vector<double>(inner.size(), 1.0).data());
      }
      const double t_graph = std::chrono::duration<double>(std::chrono::steady_clock::now() - to).count();
      cholmod_sparse Cs = lower_view(C);
      std::vector<int> node_perm(static_cast<std::size_t>(nb));
      bool ordered = false;
      {
        const std::lock_guard lock(metis_mutex());
        ordered = cholmod_metis(&Cs, nullptr, 0, 1, node_perm.data(), &m.c) != 0;
      }
      if (!ordered && !cholmod_amd(&Cs, nullptr, 0, node_perm.data(), &m.c))
        throw std::runtime_error("BlockCholesky: no fill-reducing ordering (METIS and AMD failed)");
      if (tracing(TraceTopic::cholmod))
        std::fprintf(stderr, "BlockCholesky: node graph %ld nodes %.2f s, METIS %.2f s\n", static_cast<long>(nb),
                     t_graph, std::chrono::duration<double>(std::chrono::steady_clock::now() - to).count() - t_graph);
      for (Eigen::Index k = 0; k < nb; ++k)
        for (int jj = 0; jj < b; ++jj)
          m.base_perm[static_cast<std::size_t>(k * b + jj)] = node_perm[static_cast<std::size_t>(k)] * b + jj;
      m.base_n = n;
      m.base_nnz = K.nonZeros();
    }
    const double t_order = std::chrono::duration<double>(std::chrono::steady_clock::now() - to).count();
    {
      std::size_t k = 0;
      for (int i : m.base_perm)
        if (!is_last[static_cast<std::size_t>(i)]) m.perm[k++] = i;
      for (int i : m.base_perm)
        if (is_last[static_cast<std::size_t>(i)]) m.perm[k++] = i;
    }
    m.c.nmethods = 1;
    m.c.method[0].ordering = CHOLMOD_GIVEN;
    m.c.postorder = 0;  // a postorder could move unknowns of T before others
    m.c.supernodal = CHOLMOD_SUPERNODAL;
    const auto ta = std::chrono::steady_clock::now();
    m.L = cholmod_analyze_p(&A, m.perm.data(), nullptr, 0, &m.c);
    const double t_analyse = std::chrono::duration<double>(std::chrono::steady_clock::now() - ta).count();
    if (!m.L) throw std::runtime_error("BlockCholesky: CHOLMOD analysis failed");
    const int* P = static_cast<const int*>(m.L->Perm);
    for (Eigen::Index k = 0; k < n; ++k) {
      m.perm[static_cast<std::size_t>(k)] = P[k];
      if ((k >= m.n_first) != (is_last[static_cast<std::size_t>(P[k])] == 1))
        throw std::logic_error("BlockCholesky: CHOLMOD did not keep the trailing block last");
    }
    const auto tn = std::chrono::steady_clock::now();
    cholmod_factorize(&A, m.L, &m.c);
    m.numeric_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tn).count();
    if (tracing(TraceTopic::cholmod))
      std::fprintf(
          stderr,
          "BlockCholesky: n %ld, flops %.3g, lnz %.3g, nsuper %zu, ordering %.2f s, analysis %.2f s, numeric %.2f s\n",
          static_cast<long>(n), m.c.fl, m.c.lnz, m.L->nsuper, t_order, t_analyse, m.numeric_seconds);
    if (m.c.status == CHOLMOD_NOT_POSDEF || m.L->minor < static_cast<std::size_t>(n)) return false;
    if (!m.L->is_super) throw std::logic_error("BlockCholesky: expected a supernodal factor");
    const Supernodes sn(m.L);
    const int *super = sn.super, *pi = sn.pi, *Ls = sn.s;
    m.nnz = 0.0;
    m.flops = m.c.fl;
    for (std::size_t s = 0; s < m.L->nsuper; ++s) {
      const int nscol = super[s + 1] - super[s], nsrow = pi[s + 1] - pi[s];
      m.nnz += static_cast<double>(nscol) * (nsrow - 0.5 * (nscol - 1));
    }
    // the supernodal elimination tree: a supernode's parent holds its first row below the diagonal block
    m.node_start.assign(super, super + m.L->nsuper + 1);
    m.parent.assign(m.L->nsuper, -1);
    for (std::size_t s = 0; s < m.L->nsuper; ++s) {
      const int nscol = super[s + 1] - super[s];
      if (pi[s + 1] - pi[s] > nscol) m.parent[s] = node_of(m.node_start, Ls[pi[s] + nscol]);
    }
    m.iperm.assign(static_cast<std::size_t>(n), 0);
    for (Eigen::Index k = 0; k < n; ++k)
      m.iperm[static_cast<std::size_t>(m.perm[static_cast<std::size_t>(k)])] = static_cast<int>(k);
    return true;
  }
#endif
  std::vector<int> first, second;
  for (Eigen::Index i = 0; i < n; ++i)
    (is_last[static_cast<std::size_t>(i)] ? second : first).push_back(static_cast<int>(i));
  const auto o1 = amd_of_subset(K, first), o2 = amd_of_subset(K, second);
  for (std::size_t k = 0; k < first.size(); ++k) m.perm[k] = first[static_cast<std::size_t>(o1[k])];
  for (std::size_t k = 0; k < second.size(); ++k) m.perm[first.size() + k] = second[static_cast<std::size_t>(o2[k])];
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> Pinv(n);  // old -> new
  for (Eigen::Index k = 0; k < n; ++k) Pinv.indices()[m.perm[static_cast<std::size_t>(k)]] = static_cast<int>(k);
  Eigen::SparseMatrix<double> Kp(n, n);
  Kp.selfadjointView<Eigen::Lower>() = K.selfadjointView<Eigen::Lower>().twistedBy(Pinv);
  m.eigen.analyzePattern(Kp);
  const auto tn = std::chrono::steady_clock::now();
  m.eigen.factorize(Kp);
  m.numeric_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tn).count();
  if (m.eigen.info() != Eigen::Success) return false;
  const Eigen::SparseMatrix<double>& L = m.eigen.matrixL().nestedExpression();
  m.nnz = static_cast<double>(L.nonZeros());
  // (column j with c_j entries costs about c_j^2 operations)
  m.flops = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    double c = 0.0;
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it) c += 1.0;
    m.flops += c * c;
  }
  // the elimination tree of the columns: a column's parent is its smallest row below the diagonal
  m.parent.assign(static_cast<std::size_t>(n), -1);
  m.node_start.resize(static_cast<std::size_t>(n) + 1);
  for (Eigen::Index j = 0; j <= n; ++j) m.node_start[static_cast<std::size_t>(j)] = static_cast<int>(j);
  for (Eigen::Index j = 0; j < n; ++j) {
    int& p = m.parent[static_cast<std::size_t>(j)];
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it)
      if (it.row() > j && (p < 0 || it.row() < p)) p = static_cast<int>(it.row());
  }
  m.iperm.assign(static_cast<std::size_t>(n), 0);
  for (Eigen::Index k = 0; k < n; ++k)
    m.iperm[static_cast<std::size_t>(m.perm[static_cast<std::size_t>(k)])] = static_cast<int>(k);
  return true;
}

namespace {
#if defined(TOUGHNESS_HAVE_CHOLMOD)
/// y <- L^-1 y (sys = CHOLMOD_L) or L^-T y (CHOLMOD_Lt) with a CHOLMOD factor.
void cholmod_triangular(int sys, cholmod_factor* L, cholmod_common& c, Eigen::VectorXd& y) {
  cholmod_dense B{};
  B.nrow = static_cast<std::size_t>(y.size());
  B.ncol = 1;
  B.nzmax = B.d = B.nrow;
  B.x = y.data();
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* X = cholmod_solve(sys, L, &B, &c);
  if (!X) throw std::runtime_error("BlockCholesky: CHOLMOD solve failed");
  std::copy_n(static_cast<const double*>(X->x), y.size(), y.data());
  cholmod_free_dense(&X, &c);
}
#endif
}  // namespace

Eigen::VectorXd BlockCholesky::forward(const Eigen::VectorXd& b) const {
  const Impl& m = *impl_;
  Eigen::VectorXd y(m.n);
  for (Eigen::Index k = 0; k < m.n; ++k) y[k] = b[m.perm[static_cast<std::size_t>(k)]];
#if defined(TOUGHNESS_HAVE_CHOLMOD)
  if (m.use_cholmod) {
    cholmod_triangular(CHOLMOD_L, m.L, const_cast<cholmod_common&>(m.c), y);
    return y;
  }
#endif
  m.eigen.matrixL().solveInPlace(y);
  return y;
}

Eigen::VectorXd BlockCholesky::backward(const Eigen::VectorXd& y_in) const {
  const Impl& m = *impl_;
  Eigen::VectorXd y = y_in;
#if defined(TOUGHNESS_HAVE_CHOLMOD)
  if (m.use_cholmod)
    cholmod_triangular(CHOLMOD_Lt, m.L, const_cast<cholmod_common&>(m.c), y);
  else
#endif
    m.eigen.matrixU().solveInPlace(y);
  Eigen::VectorXd x(m.n);
  for (Eigen::Index k = 0; k < m.n; ++k) x[m.perm[static_cast<std::size_t>(k)]] = y[k];
  return x;
}

namespace {
/// The tree nodes (supernodes or columns) on the paths from the positions of `unknowns` to the roots,
/// ascending (children before parents).
std::vector<int> reach_nodes(const std::vector<int>& iperm, const std::vector<int>& node_start,
                             const std::vector<int>& parent, const std::vector<int>& unknowns) {
  std::vector<std::uint8_t> mark(parent.size(), 0);
  std::vector<int> nodes;
  for (int u : unknowns) {
    if (u < 0 || static_cast<std::size_t>(u) >= iperm.size())
      throw std::invalid_argument("BlockCholesky: an unknown is out of range");
    for (int s = node_of(node_start, iperm[static_cast<std::size_t>(u)]); s >= 0 && !mark[static_cast<std::size_t>(s)];
         s = parent[static_cast<std::size_t>(s)]) {
      mark[static_cast<std::size_t>(s)] = 1;
      nodes.push_back(s);
    }
  }
  std::sort(nodes.begin(), nodes.end());
  return nodes;
}
}  // namespace

std::size_t BlockCholesky::reach(const std::vector<int>& unknowns) const {
  const Impl& m = *impl_;
  std::size_t rows = 0;
  for (int s : reach_nodes(m.iperm, m.node_start, m.parent, unknowns)) {
    rows += static_cast<std::size_t>(m.node_start[static_cast<std::size_t>(s) + 1] -
                                     m.node_start[static_cast<std::size_t>(s)]);
  }
  return rows;
}

BlockCholesky::Columns BlockCholesky::forward_columns(const std::vector<int>& unknowns) const {
  const Impl& m = *impl_;
  const std::vector<int> nodes = reach_nodes(m.iperm, m.node_start, m.parent, unknowns);
  Columns out;
  const auto r = static_cast<Eigen::Index>(unknowns.size());
  // the rows: the columns of the reached nodes, ascending; X starts as the unit columns
  std::vector<int> local(static_cast<std::size_t>(m.n), -1);
  for (int s : nodes) {
    for (int k = m.node_start[static_cast<std::size_t>(s)]; k < m.node_start[static_cast<std::size_t>(s) + 1]; ++k) {
      local[static_cast<std::size_t>(k)] = static_cast<int>(out.rows.size());
      out.rows.push_back(k);
    }
  }
  Eigen::MatrixXd& X = out.values;
  X = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(out.rows.size()), r);
  for (Eigen::Index j = 0; j < r; ++j)
    X(local[static_cast<std::size_t>(m.iperm[static_cast<std::size_t>(unknowns[static_cast<std::size_t>(j)])])], j) =
        1.0;
#if defined(TOUGHNESS_HAVE_CHOLMOD)
  if (m.use_cholmod) {
    // per supernode: its diagonal block solved in place, its rows below updated (dense, all columns)
    const Supernodes sn(m.L);
    const int *super = sn.super, *pi = sn.pi, *px = sn.px, *Ls = sn.s;
    const double* Lx = sn.x;
    Eigen::MatrixXd T;
    for (int s : nodes) {
      const int nscol = super[s + 1] - super[s], nsrow = pi[s + 1] - pi[s];
      const Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> B(Lx + px[s], nsrow, nscol,
                                                                         Eigen::OuterStride<>(nsrow));
      auto Xs = X.middleRows(local[static_cast<std::size_t>(super[s])], nscol);
      B.topRows(nscol).triangularView<Eigen::Lower>().solveInPlace(Xs);
      if (nsrow == nscol) continue;
      T.noalias() = B.bottomRows(nsrow - nscol) * Xs;
      for (int i = 0; i < nsrow - nscol; ++i) X.row(local[static_cast<std::size_t>(Ls[pi[s] + nscol + i])]) -= T.row(i);
    }
    return out;
  }
#endif
  const Eigen::SparseMatrix<double>& L = m.eigen.matrixL().nestedExpression();
  for (int k : nodes) {
    const int lk = local[static_cast<std::size_t>(k)];
    double diag = 0.0;
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, k); it; ++it)
      if (it.row() == k) diag = it.value();
    X.row(lk) /= diag;
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, k); it; ++it)
      if (it.row() > k) X.row(local[static_cast<std::size_t>(it.row())]) -= it.value() * X.row(lk);
  }
  return out;
}

Eigen::MatrixXd BlockCholesky::trailing_factor() const {
  const Impl& m = *impl_;
  const Eigen::Index nt = m.n - m.n_first;
  Eigen::MatrixXd Ltt = Eigen::MatrixXd::Zero(nt, nt);
  if (nt == 0) return Ltt;
#if defined(TOUGHNESS_HAVE_CHOLMOD)
  if (m.use_cholmod) {
    // from the supernodes that hold the trailing columns (the last ones)
    const Supernodes sn(m.L);
    const int *super = sn.super, *pi = sn.pi, *px = sn.px, *Ls = sn.s;
    const double* Lx = sn.x;
    for (auto s = static_cast<std::size_t>(node_of(m.node_start, static_cast<int>(m.n_first))); s < m.L->nsuper; ++s) {
      const int k1 = super[s], k2 = super[s + 1], nsrow = pi[s + 1] - pi[s];
      for (int j = std::max<int>(k1, static_cast<int>(m.n_first)); j < k2; ++j)
        for (int ii = j - k1; ii < nsrow; ++ii)
          Ltt(Ls[pi[s] + ii] - m.n_first, j - m.n_first) = Lx[px[s] + ii + (j - k1) * nsrow];
    }
    return Ltt;
  }
#endif
  const Eigen::SparseMatrix<double>& L = m.eigen.matrixL().nestedExpression();
  for (Eigen::Index j = m.n_first; j < m.n; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it)
      if (it.row() >= j) Ltt(it.row() - m.n_first, j - m.n_first) = it.value();
  return Ltt;
}

}  // namespace toughness::core

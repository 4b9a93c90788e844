#pragma once
// What the element-wise Newton tangents need of a problem, as concepts: any model whose energy is a sum
// over elements of a few particles' DOFs can use the low-rank tangent (low_rank_tangent.hpp) and the
// condensed region (condensed_region.hpp); brick_mortar::BrickSystem is the one that does.
#include <Eigen/SparseCore>
#include <concepts>
#include <cstddef>
#include <vector>

namespace toughness::core {

/// An energy over size() DOFs with its gradient and sparse Hessian (core/minimize.hpp's Problem), split
/// into num_elements() elements of element_size DOFs each (element_dofs), with each element's Hessian
/// block (row-major, element_size^2).
template <class P>
concept ElementProblem = requires(const P& p, std::size_t k, const double* x, double* v, int* dofs,
                                  Eigen::SparseMatrix<double>& K) {
  { P::element_size } -> std::convertible_to<int>;
  { p.size() } -> std::convertible_to<std::size_t>;
  { p.gradient(x, v) } -> std::convertible_to<double>;
  p.hessian_values(x, K, true);  // true: the secant stand-in where an element softens
  { p.num_elements() } -> std::convertible_to<std::size_t>;
  p.element_dofs(k, dofs);
  p.element_hessians(x, v, true);
};

/// An ElementProblem whose DOFs come in particles of dofs_per_particle consecutive DOFs and that also
/// gives each element's energy and gradient, its tangent, its block of the
/// undamaged reference stiffness, how far it has softened and how close it is to failing (the condensed
/// region grows where elements soften, condensed_region.hpp).
template <class P>
concept RegionProblem = ElementProblem<P> &&
    requires(const P& p, std::size_t k, const double* x, double* v, Eigen::SparseMatrix<double>& K) {
  { P::dofs_per_particle } -> std::convertible_to<int>;
  { p.element_gradient(k, x, v) } -> std::convertible_to<double>;
  p.element_hessian(k, x, v);
  { p.hessian_pattern() } -> std::convertible_to<const Eigen::SparseMatrix<double>&>;
  p.initial_hessian_values(K);
  p.initial_element_hessian(k, v);
  { p.element_softening(x) } -> std::convertible_to<std::vector<double>>;
  { p.element_progress(k, x) } -> std::convertible_to<double>;
};

}  // namespace toughness::core

#include "peridynamics/model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/exec.hpp"

namespace toughness::peridynamics {

namespace {

std::vector<StencilBond> make_stencil(const GridSpec& s, int d) {
  const double delta = s.horizon_factor * s.dx;
  const double reach = s.partial_volume == PartialVolume::linear ? delta + 0.5 * s.dx : delta;
  const double tol = 1e-9 * s.dx;
  const int r = static_cast<int>(std::ceil(reach / s.dx)) + 1;
  std::vector<StencilBond> out;
  const int rz = d == 3 ? r : 0;
  // Ordered c, b, a: with points numbered x fastest, a row's columns come out sorted.
  for (int c = -rz; c <= rz; ++c)
    for (int b = -r; b <= r; ++b)
      for (int a = -r; a <= r; ++a) {
        if (a == 0 && b == 0 && c == 0) continue;
        const double L = s.dx * std::sqrt(static_cast<double>(a * a + b * b + c * c));
        if (L > reach + tol) continue;
        StencilBond sb;
        sb.offset = {a, b, c};
        sb.xi = {a * s.dx, b * s.dx, c * s.dx};
        sb.length = L;
        sb.inv_length = 1.0 / L;
        switch (s.partial_volume) {
          case PartialVolume::none:
            sb.beta = 1.0;
            break;
          case PartialVolume::linear:
          case PartialVolume::lammps:
            sb.beta = std::clamp((delta + 0.5 * s.dx - L) / s.dx, 0.0, 1.0);
            break;
        }
        if (sb.beta <= 0.0) continue;
        out.push_back(sb);
      }
  return out;
}

}  // namespace

PdModel build_grid(const GridSpec& s, const std::function<bool(double, double, double)>& keep) {
  if (!(s.dx > 0.0)) throw std::invalid_argument("grid: dx must be positive");
  if (!(s.horizon_factor >= 1.0)) throw std::invalid_argument("grid: horizon factor m must be at least 1");
  if (s.dim != Dimension::three && !(s.thickness > 0.0))
    throw std::invalid_argument("grid: a 2D grid needs a positive thickness");
  const int d = spatial_dimension(s.dim);
  std::array<long long, 3> n{1, 1, 1};
  for (int k = 0; k < d; ++k) {
    const double len = s.hi[k] - s.lo[k];
    if (!(len > 0.0)) throw std::invalid_argument("grid: box has no extent along axis " + std::to_string(k));
    const double cells = len / s.dx;
    n[k] = std::llround(cells);
    if (n[k] < 1 || std::abs(cells - static_cast<double>(n[k])) > 1e-6 * std::max(1.0, cells))
      throw std::invalid_argument("grid: box side " + std::to_string(len) + " m along axis " + std::to_string(k) +
                                  " is not a whole number of dx = " + std::to_string(s.dx) + " m");
  }
  const long long total = n[0] * n[1] * n[2];
  if (total > (1LL << 31) - 2) throw std::invalid_argument("grid: more than 2^31 points");

  PdModel m;
  m.dim = s.dim;
  m.dx = s.dx;
  m.delta = s.horizon_factor * s.dx;
  m.thickness = d == 3 ? 1.0 : s.thickness;
  m.partial_volume = s.partial_volume;
  m.cells = n;
  m.origin = s.lo;
  const double V = d == 3 ? s.dx * s.dx * s.dx : s.dx * s.dx * s.thickness;

  // The cell list: one cell per grid site, -1 where a point was removed.
  std::vector<std::int32_t> cell(static_cast<std::size_t>(total), -1);
  for (long long c = 0; c < n[2]; ++c)
    for (long long b = 0; b < n[1]; ++b)
      for (long long a = 0; a < n[0]; ++a) {
        const double px = s.lo[0] + (static_cast<double>(a) + 0.5) * s.dx;
        const double py = s.lo[1] + (static_cast<double>(b) + 0.5) * s.dx;
        const double pz = d == 3 ? s.lo[2] + (static_cast<double>(c) + 0.5) * s.dx : 0.0;
        if (keep && !keep(px, py, pz)) continue;
        cell[static_cast<std::size_t>(a + n[0] * (b + n[1] * c))] = static_cast<std::int32_t>(m.x.size());
        m.x.push_back(px);
        m.y.push_back(py);
        m.z.push_back(pz);
      }
  if (m.x.empty()) throw std::invalid_argument("grid: the outline leaves no points");
  const std::size_t np = m.x.size();
  m.volume.assign(np, V);
  m.scale.assign(np, 1.0);
  m.no_fail.assign(np, 0);
  m.stencil = make_stencil(s, d);
  if (m.stencil.size() > 65535) throw std::invalid_argument("grid: horizon too large for the stencil table");

  m.row.assign(np + 1, 0);
  for (long long c = 0, p = 0; c < n[2]; ++c)
    for (long long b = 0; b < n[1]; ++b)
      for (long long a = 0; a < n[0]; ++a) {
        if (cell[static_cast<std::size_t>(a + n[0] * (b + n[1] * c))] < 0) continue;
        for (std::size_t k = 0; k < m.stencil.size(); ++k) {
          const auto& o = m.stencil[k].offset;
          const long long A = a + o[0], Bq = b + o[1], C = c + o[2];
          if (A < 0 || A >= n[0] || Bq < 0 || Bq >= n[1] || C < 0 || C >= n[2]) continue;
          const std::int32_t j = cell[static_cast<std::size_t>(A + n[0] * (Bq + n[1] * C))];
          if (j < 0) continue;
          m.neighbor.push_back(j);
          m.bond.push_back(static_cast<std::uint16_t>(k));
        }
        m.row[static_cast<std::size_t>(++p)] = static_cast<std::int64_t>(m.neighbor.size());
      }
  m.broken.assign(m.neighbor.size(), 0);
  return m;
}

std::int64_t reverse_slot(const PdModel& m, std::size_t i, std::int64_t k) {
  const auto j = static_cast<std::size_t>(m.neighbor[static_cast<std::size_t>(k)]);
  const auto* first = m.neighbor.data() + m.row[j];
  const auto* last = m.neighbor.data() + m.row[j + 1];
  const auto* it = std::lower_bound(first, last, static_cast<std::int32_t>(i));
  if (it == last || *it != static_cast<std::int32_t>(i))
    throw std::logic_error("reverse_slot: family is not symmetric");
  return static_cast<std::int64_t>(it - m.neighbor.data());
}

namespace {

/// Breaks every bond for which crosses(xi, xj) holds, deciding each pair once (i < j) so both slots agree.
template <class Pred>
std::size_t cut_bonds(PdModel& m, Pred crosses) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < m.size(); ++i)
    for (auto k = m.row[i]; k < m.row[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(m.neighbor[static_cast<std::size_t>(k)]);
      if (j < i || m.broken[static_cast<std::size_t>(k)]) continue;
      if (!crosses(std::array<double, 3>{m.x[i], m.y[i], m.z[i]}, std::array<double, 3>{m.x[j], m.y[j], m.z[j]}))
        continue;
      m.broken[static_cast<std::size_t>(k)] = 1;
      m.broken[static_cast<std::size_t>(reverse_slot(m, i, k))] = 1;
      ++count;
    }
  return count;
}

/// Grid coordinates in units of 2^-30 cell: a point at a cell centre is an exact integer, a segment's end
/// is rounded to the nearest unit. Coordinates are clamped to 2^31 cells, so every product below fits in
/// 128 bits (hostile segments far outside the grid stay outside it).
constexpr double kSnap = 1073741824.0;  // 2^30
struct GridPoint {
  std::int64_t x = 0, y = 0;
};

GridPoint snap(const PdModel& m, double x, double y) {
  auto one = [&](double v, int axis) {
    const double cells = std::clamp((v - m.origin[static_cast<std::size_t>(axis)]) / m.dx, -2147483648.0, 2147483648.0);
    return static_cast<std::int64_t>(std::llround(cells * kSnap));
  };
  return {one(x, 0), one(y, 1)};
}

/// A point's cell centre, exact: its index from the rounded grid coordinate, then (i + 1/2) 2^30.
GridPoint centre(const PdModel& m, double x, double y) {
  auto one = [&](double v, int axis) {
    const auto i = std::llround((v - m.origin[static_cast<std::size_t>(axis)]) / m.dx - 0.5);
    return static_cast<std::int64_t>(i) * (1LL << 30) + (1LL << 29);
  };
  return {one(x, 0), one(y, 1)};
}

__extension__ using Wide = __int128;
int sign_of(Wide v) { return (v > 0) - (v < 0); }
/// Sign of the orientation of c against the line a -> b: > 0 on its left.
int orient_sign(GridPoint a, GridPoint b, GridPoint c) {
  return sign_of(Wide(b.x - a.x) * Wide(c.y - a.y) - Wide(b.y - a.y) * Wide(c.x - a.x));
}

}  // namespace

std::size_t cut_segment(PdModel& m, std::array<double, 2> p, std::array<double, 2> q) {
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(q[0]) || !std::isfinite(q[1]))
    throw std::invalid_argument("pre-crack segment: coordinates must be finite");
  const GridPoint P = snap(m, p[0], p[1]), Q = snap(m, q[0], q[1]);
  if (P.x == Q.x && P.y == Q.y) return 0;  // a segment shorter than 2^-30 cell cuts nothing
  return cut_bonds(m, [&](const std::array<double, 3>& a3, const std::array<double, 3>& b3) {
    const GridPoint A = centre(m, a3[0], a3[1]), B = centre(m, b3[0], b3[1]);
    const int sa = orient_sign(P, Q, A), sb = orient_sign(P, Q, B);
    if (sa * sb >= 0) return false;  // both ends strictly apart
    // the line meets the bond between the ends, or exactly at an end: a crack's end on a bond cuts it
    return orient_sign(A, B, P) * orient_sign(A, B, Q) <= 0;
  });
}

std::size_t cut_parallelogram(PdModel& m, std::array<double, 3> o, std::array<double, 3> e1, std::array<double, 3> e2) {
  const std::array<double, 3> nrm{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                  e1[0] * e2[1] - e1[1] * e2[0]};
  const double nn = nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2];
  if (!(nn > 0.0)) throw std::invalid_argument("pre-crack plane: edges are parallel");
  const double e11 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2];
  const double e22 = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
  const double e12 = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2];
  const double det = e11 * e22 - e12 * e12;
  return cut_bonds(m, [&](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    double da = 0.0, db = 0.0;
    for (int k = 0; k < 3; ++k) {
      da += (a[k] - o[k]) * nrm[k];
      db += (b[k] - o[k]) * nrm[k];
    }
    if (!((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0))) return false;
    const double t = da / (da - db);
    std::array<double, 3> r{};
    for (int k = 0; k < 3; ++k) r[k] = a[k] + t * (b[k] - a[k]) - o[k];
    const double r1 = r[0] * e1[0] + r[1] * e1[1] + r[2] * e1[2];
    const double r2 = r[0] * e2[0] + r[1] * e2[1] + r[2] * e2[2];
    const double s1 = (r1 * e22 - r2 * e12) / det;
    const double s2 = (r2 * e11 - r1 * e12) / det;
    return s1 >= 0.0 && s1 <= 1.0 && s2 >= 0.0 && s2 <= 1.0;
  });
}

std::size_t mark_no_fail(PdModel& m, const Box& box) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < m.size(); ++i)
    if (box.contains(m.x[i], m.y[i], m.z[i])) {
      m.no_fail[i] = 1;
      ++count;
    }
  return count;
}

std::vector<std::int32_t> points_in(const PdModel& m, const Box& box) {
  std::vector<std::int32_t> out;
  for (std::size_t i = 0; i < m.size(); ++i)
    if (box.contains(m.x[i], m.y[i], m.z[i])) out.push_back(static_cast<std::int32_t>(i));
  return out;
}

double family_volume(const PdModel& m, std::size_t i, bool intact_only) {
  double v = 0.0;
  for (auto k = m.row[i]; k < m.row[i + 1]; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    if (intact_only && m.broken[kk]) continue;
    v += m.stencil[m.bond[kk]].beta * m.volume[static_cast<std::size_t>(m.neighbor[kk])];
  }
  return v;
}

std::vector<double> damage(const PdModel& m) {
  std::vector<double> phi(m.size(), 0.0);
  for (std::size_t i = 0; i < m.size(); ++i) {
    double all = 0.0, intact = 0.0;  // one pass over the row for both volumes
    for (auto k = m.row[i]; k < m.row[i + 1]; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const double v = m.stencil[m.bond[kk]].beta * m.volume[static_cast<std::size_t>(m.neighbor[kk])];
      all += v;
      if (!m.broken[kk]) intact += v;
    }
    phi[i] = all > 0.0 ? 1.0 - intact / all : 0.0;
  }
  return phi;
}

std::size_t broken_bonds(const PdModel& m) {
  std::size_t n = 0;
  for (auto b : m.broken) n += b;
  return n / 2;
}

void apply_pmb_surface_correction(PdModel& m) {
  constexpr double pi = 3.14159265358979323846;
  // Continuum sum of L dV over the horizon: pi delta^4 (3D), 2 pi t delta^3 / 3 (2D).
  const double full =
      m.dim == Dimension::three ? pi * std::pow(m.delta, 4) : 2.0 * pi * m.thickness * std::pow(m.delta, 3) / 3.0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    double sum = 0.0;
    for (auto k = m.row[i]; k < m.row[i + 1]; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const auto& sb = m.stencil[m.bond[kk]];
      sum += sb.length * sb.beta * m.volume[static_cast<std::size_t>(m.neighbor[kk])];
    }
    m.scale[i] = sum > 0.0 ? full / sum : 1.0;
  }
}

}  // namespace toughness::peridynamics

#include "brick_mortar/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace toughness::brick_mortar {

std::string Architecture::check() const {
  std::ostringstream os;
  auto bad = [&](const char* what, double v) { os << what << " must be positive and finite, got " << v << "; "; };
  if (!(brick_length > 0.0) || !std::isfinite(brick_length)) bad("brick length L", brick_length);
  if (!(brick_thickness > 0.0) || !std::isfinite(brick_thickness)) bad("brick thickness t", brick_thickness);
  if (!(bed_thickness > 0.0) || !std::isfinite(bed_thickness)) bad("bed-joint thickness h", bed_thickness);
  if (!(head_thickness > 0.0) || !std::isfinite(head_thickness)) bad("head-joint thickness t1", head_thickness);
  if (!(overlap > 0.0 && overlap < 1.0)) os << "overlap s must lie in (0, 1), got " << overlap << "; ";
  if (segments < 1 || segments > 64) os << "segments per brick n_s must lie in 1..64, got " << segments << "; ";
  std::string s = os.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

std::size_t Interfaces::count_intact() const {
  return static_cast<std::size_t>(std::count(intact.begin(), intact.end(), std::uint8_t{1}));
}

namespace {

void push_interface(Interfaces& f, int a, int b, JointKind kind, double len, double ra0x, double ra0y, double ra1x,
                    double ra1y, double rb0x, double rb0y, double rb1x, double rb1y, double nx, double ny, double x0,
                    double y0, double x1, double y1) {
  f.a.push_back(a);
  f.b.push_back(b);
  f.kind.push_back(kind);
  f.length.push_back(len);
  f.ra0x.push_back(ra0x);
  f.ra0y.push_back(ra0y);
  f.ra1x.push_back(ra1x);
  f.ra1y.push_back(ra1y);
  f.rb0x.push_back(rb0x);
  f.rb0y.push_back(rb0y);
  f.rb1x.push_back(rb1x);
  f.rb1y.push_back(rb1y);
  f.nx.push_back(nx);
  f.ny.push_back(ny);
  f.x0.push_back(x0);
  f.y0.push_back(y0);
  f.x1.push_back(x1);
  f.y1.push_back(y1);
  f.intact.push_back(1);
  f.law.push_back(kind == JointKind::head ? kHeadLaw : kBedLaw);
}

}  // namespace

BrickLattice build_running_bond(const Architecture& arch, double width, double height) {
  if (const auto msg = arch.check(); !msg.empty()) throw std::invalid_argument(msg);
  if (!(width > 0.0) || !(height > 0.0)) throw std::invalid_argument("specimen width and height must be positive");

  BrickLattice lat;
  lat.arch = arch;
  lat.width = width;
  const double L = arch.brick_length, t = arch.brick_thickness, h = arch.bed_thickness;
  const double p = arch.period(), pitch = arch.row_pitch();
  // rows t + (rows - 1) h <= height, with a relative slack so that an exact fit is not lost to round-off
  lat.rows = static_cast<int>(std::floor((height + h) / pitch * (1.0 + 1e-12)));
  if (lat.rows < 2) throw std::invalid_argument("specimen height holds fewer than two brick rows");
  lat.height = lat.rows * t + (lat.rows - 1) * h;

  const double min_len = kMinPartialBrickFraction * L;
  const double tol = 1e-9 * L;
  std::vector<std::vector<int>> row_bricks(static_cast<std::size_t>(lat.rows));
  Bricks& B = lat.bricks;
  for (int j = 0; j < lat.rows; ++j) {
    const double shift = arch.overlap * p * (j % 2);
    const double cy = j * pitch + 0.5 * t;
    for (int k = 0;; ++k) {
      const double left = shift - p + k * p;
      if (left >= width - tol) break;
      const double x0 = std::max(0.0, left), x1 = std::min(width, left + L);
      if (x1 - x0 < min_len) continue;
      const int n_s = arch.segments;
      const double seg = (x1 - x0) / n_s;
      for (int m = 0; m < n_s; ++m) {
        row_bricks[static_cast<std::size_t>(j)].push_back(static_cast<int>(B.size()));
        B.cx.push_back(x0 + (m + 0.5) * seg);
        B.cy.push_back(cy);
        B.length.push_back(seg);
        B.thickness.push_back(t);
        B.row.push_back(j);
        B.parent.push_back(lat.num_bricks);
      }
      ++lat.num_bricks;
    }
    if (row_bricks[static_cast<std::size_t>(j)].empty()) throw std::invalid_argument("a brick row holds no brick");
  }

  Interfaces& F = lat.interfaces;
  // Links: consecutive segments of one brick, joined across their common section (zero thickness).
  for (const auto& rb : row_bricks) {
    for (std::size_t k = 0; k + 1 < rb.size(); ++k) {
      const int a = rb[k], b = rb[k + 1];
      if (B.parent[a] != B.parent[b]) continue;
      const double ht = 0.5 * t, xm = B.cx[a] + 0.5 * B.length[a];
      push_interface(F, a, b, JointKind::link, t, 0.5 * B.length[a], -ht, 0.5 * B.length[a], ht, -0.5 * B.length[b],
                     -ht, -0.5 * B.length[b], ht, 1.0, 0.0, xm, B.cy[a] - ht, xm, B.cy[a] + ht);
    }
  }
  // Head joints: consecutive bricks of one row whose facing ends are t1 apart.
  for (const auto& rb : row_bricks) {
    for (std::size_t k = 0; k + 1 < rb.size(); ++k) {
      const int a = rb[k], b = rb[k + 1];
      if (B.parent[a] == B.parent[b]) continue;
      const double ea = B.cx[a] + 0.5 * B.length[a], eb = B.cx[b] - 0.5 * B.length[b];
      if (std::abs((eb - ea) - arch.head_thickness) > 1e-6 * L) continue;  // a dropped sliver leaves a gap
      const double ht = 0.5 * t, xm = 0.5 * (ea + eb);
      push_interface(F, a, b, JointKind::head, t, 0.5 * B.length[a], -ht, 0.5 * B.length[a], ht, -0.5 * B.length[b],
                     -ht, -0.5 * B.length[b], ht, 1.0, 0.0, xm, B.cy[a] - ht, xm, B.cy[a] + ht);
    }
  }
  // Bed joints: every pair of bricks in rows j and j + 1 whose x ranges overlap.
  for (int j = 0; j + 1 < lat.rows; ++j) {
    const auto& lower = row_bricks[static_cast<std::size_t>(j)];
    const auto& upper = row_bricks[static_cast<std::size_t>(j + 1)];
    std::size_t m0 = 0;
    for (const int a : lower) {
      const double al = B.cx[a] - 0.5 * B.length[a], ar = B.cx[a] + 0.5 * B.length[a];
      while (m0 < upper.size() && B.cx[upper[m0]] + 0.5 * B.length[upper[m0]] <= al) ++m0;
      for (std::size_t m = m0; m < upper.size(); ++m) {
        const int b = upper[m];
        const double bl = B.cx[b] - 0.5 * B.length[b], br = B.cx[b] + 0.5 * B.length[b];
        if (bl >= ar) break;
        const double x0 = std::max(al, bl), x1 = std::min(ar, br);
        if (x1 - x0 <= tol) continue;
        const double ht = 0.5 * t, ym = B.cy[a] + ht + 0.5 * h;
        push_interface(F, a, b, JointKind::bed, x1 - x0, x0 - B.cx[a], ht, x1 - B.cx[a], ht, x0 - B.cx[b], -ht,
                       x1 - B.cx[b], -ht, 0.0, 1.0, x0, ym, x1, ym);
      }
    }
  }
  return lat;
}

double cut_bed_joint_crack(BrickLattice& lattice, int line_row, double tip_x) {
  Interfaces& F = lattice.interfaces;
  double cut = 0.0;
  for (std::size_t k = 0; k < F.size(); ++k) {
    if (F.kind[k] != JointKind::bed || lattice.bricks.row[static_cast<std::size_t>(F.a[k])] != line_row) continue;
    if (0.5 * (F.x0[k] + F.x1[k]) < tip_x) {
      F.intact[k] = 0;
      cut = std::max(cut, F.x1[k]);
    }
  }
  return cut;
}

void remove_bricks(BrickLattice& lat, const std::vector<int>& bricks) {
  std::vector<std::uint8_t> gone(static_cast<std::size_t>(lat.num_bricks), 0);
  for (const int b : bricks) {
    if (b < 0 || b >= lat.num_bricks) throw std::invalid_argument("brick index out of range in remove_bricks");
    gone[static_cast<std::size_t>(b)] = 1;
  }
  Bricks& B = lat.bricks;
  std::vector<int> new_index(B.size(), -1), new_parent(static_cast<std::size_t>(lat.num_bricks), -1);
  Bricks kept;
  int parents = 0;
  for (std::size_t i = 0; i < B.size(); ++i) {
    const auto p = static_cast<std::size_t>(B.parent[i]);
    if (gone[p]) continue;
    if (new_parent[p] < 0) new_parent[p] = parents++;
    new_index[i] = static_cast<int>(kept.size());
    kept.cx.push_back(B.cx[i]);
    kept.cy.push_back(B.cy[i]);
    kept.length.push_back(B.length[i]);
    kept.thickness.push_back(B.thickness[i]);
    kept.row.push_back(B.row[i]);
    kept.parent.push_back(new_parent[p]);
  }
  Interfaces& F = lat.interfaces;
  Interfaces G;
  for (std::size_t k = 0; k < F.size(); ++k) {
    const int a = new_index[static_cast<std::size_t>(F.a[k])], b = new_index[static_cast<std::size_t>(F.b[k])];
    if (a < 0 || b < 0) continue;
    push_interface(G, a, b, F.kind[k], F.length[k], F.ra0x[k], F.ra0y[k], F.ra1x[k], F.ra1y[k], F.rb0x[k], F.rb0y[k],
                   F.rb1x[k], F.rb1y[k], F.nx[k], F.ny[k], F.x0[k], F.y0[k], F.x1[k], F.y1[k]);
    G.intact.back() = F.intact[k];
    G.law.back() = F.law[k];
  }
  lat.bricks = std::move(kept);
  lat.interfaces = std::move(G);
  lat.num_bricks = parents;
}

int assign_law_in_box(BrickLattice& lat, double x0, double y0, double x1, double y1, int slot) {
  if (slot < 2 || slot >= kMaxLaws) throw std::invalid_argument("defect law slot must lie in 2..7");
  Interfaces& F = lat.interfaces;
  int changed = 0;
  for (std::size_t k = 0; k < F.size(); ++k) {
    if (F.kind[k] == JointKind::link || !F.intact[k]) continue;
    const double xm = 0.5 * (F.x0[k] + F.x1[k]), ym = 0.5 * (F.y0[k] + F.y1[k]);
    if (xm >= x0 && xm <= x1 && ym >= y0 && ym <= y1) {
      F.law[k] = static_cast<std::uint8_t>(slot);
      ++changed;
    }
  }
  return changed;
}

}  // namespace toughness::brick_mortar

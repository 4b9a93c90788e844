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
      row_bricks[static_cast<std::size_t>(j)].push_back(static_cast<int>(B.size()));
      B.cx.push_back(0.5 * (x0 + x1));
      B.cy.push_back(cy);
      B.length.push_back(x1 - x0);
      B.thickness.push_back(t);
      B.row.push_back(j);
    }
    if (row_bricks[static_cast<std::size_t>(j)].empty()) throw std::invalid_argument("a brick row holds no brick");
  }

  Interfaces& F = lat.interfaces;
  // Head joints: consecutive bricks of one row whose facing ends are t1 apart.
  for (const auto& rb : row_bricks) {
    for (std::size_t k = 0; k + 1 < rb.size(); ++k) {
      const int a = rb[k], b = rb[k + 1];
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

}  // namespace toughness::brick_mortar

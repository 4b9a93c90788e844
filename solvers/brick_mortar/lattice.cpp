#include "brick_mortar/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace toughness::brick_mortar {

std::string Architecture::check() const {
  // a std::string, not a stream: a campaign of a million cases checks each one
  std::string out;
  auto number = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return std::string(buf);
  };
  auto add = [&](const std::string& msg) { out += (out.empty() ? "" : "; ") + msg; };
  auto positive = [&](const char* what, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) add(std::string(what) + " must be positive and finite, got " + number(v));
  };
  positive("brick length L", brick_length);
  positive("brick thickness t", brick_thickness);
  positive("bed-joint thickness h", bed_thickness);
  positive("head-joint thickness t1", head_thickness);
  if (!(overlap > 0.0 && overlap < 1.0)) add("overlap s must lie in (0, 1), got " + number(overlap));
  if (!(segments == 1 || segments == kAutoSegments || (segments >= 3 && segments <= kMaxSegments)))
    add("segments per brick n_s must be 1 (rigid bricks), 3.." + std::to_string(kMaxSegments) + " or auto, got " +
        std::to_string(segments));
  if (segments == kAutoSegments) positive("shear-lag decay length L/k2 (graded segments)", decay_length);
  return out;
}

std::size_t Interfaces::count_intact() const {
  return static_cast<std::size_t>(std::count(intact.begin(), intact.end(), std::uint8_t{1}));
}

namespace {

void push_interface(Interfaces& f, int a, int b, JointKind kind, double len, double ra0x, double ra0y, double ra1x,
                    double ra1y, double rb0x, double rb0y, double rb1x, double rb1y, double nx, double ny, double x0,
                    double y0, double x1, double y1, double span = 0.0) {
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
  f.span.push_back(span);
  f.intact.push_back(1);
  f.law.push_back(kind == JointKind::head ? kHeadLaw : kBedLaw);
}

/// Appends the edges after `a` of `count` uniform segments of [a, b], or (count 0) of segments growing
/// by kSegmentGrowth from `first` at both ends towards the middle, which is split uniformly into segments
/// no longer than the next size.
void split_stretch(double a, double b, int count, double first, std::vector<double>& edges) {
  const double l = b - a;
  std::vector<double> ends;
  double rest = l;
  if (count == 0) {
    double size = std::min(first, 0.5 * l);
    while (rest >= (2.0 + kSegmentGrowth) * size) {
      ends.push_back(size);
      rest -= 2.0 * size;
      size *= kSegmentGrowth;
    }
    count = std::max(1, static_cast<int>(std::ceil(rest / size - 1e-9)));
  }
  double x = a;
  for (const double e : ends) edges.push_back(x += e);
  for (int i = 1; i < count; ++i) edges.push_back(x + rest * i / count);
  x += rest;
  if (!ends.empty()) edges.push_back(x);
  for (auto e = ends.rbegin(); e != ends.rend(); ++e) edges.push_back(x += *e);
  edges.push_back(b);
  if (!ends.empty()) edges.erase(edges.end() - 2);  // the last grown edge is b up to round-off
}

}  // namespace

std::vector<double> segment_edges(const Architecture& arch, bool odd_row) {
  const double L = arch.brick_length, tol = 1e-6 * L;
  if (!arch.elastic()) return {0.0, L};
  if (odd_row) {  // the mirror image of an unshifted row's brick: the same stretches, so the same segments
    std::vector<double> e = segment_edges(arch, false);
    std::reverse(e.begin(), e.end());
    for (double& x : e) x = L - x;
    e.front() = 0.0;
    return e;
  }
  // the head gap [g0, g1] of the rows above and below, from this brick's left end
  const double g1 = arch.overlap * arch.period(), g0 = g1 - arch.head_thickness;
  std::vector<double> cuts{0.0};
  for (const double x : {g0, g1})
    if (x > cuts.back() + tol && x < L - tol) cuts.push_back(x);
  cuts.push_back(L);
  auto is_gap = [&](std::size_t i) { return cuts[i] >= g0 - tol && cuts[i + 1] <= g1 + tol; };
  // segments of each stretch: explicit n_s shared by length among the stretches facing bed mortar
  std::vector<int> count(cuts.size() - 1, 0);
  if (arch.segments != kAutoSegments) {
    double bed_length = 0.0;
    int gaps = 0;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      if (is_gap(i))
        ++gaps;
      else
        bed_length += cuts[i + 1] - cuts[i];
    }
    int left = arch.segments - gaps;
    std::size_t longest = cuts.size();
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      if (is_gap(i)) {
        count[i] = 1;
        continue;
      }
      const double share = (arch.segments - gaps) * (cuts[i + 1] - cuts[i]) / bed_length;
      count[i] = std::max(1, static_cast<int>(std::lround(share)));
      left -= count[i];
      if (longest == cuts.size() || cuts[i + 1] - cuts[i] > cuts[longest + 1] - cuts[longest]) longest = i;
    }
    if (longest < cuts.size()) count[longest] += left;  // rounding: the longest stretch takes the difference
  }
  const double first = kEndSegmentFraction * std::max(std::min(arch.decay_length, L / kMinGradedK2), 1e-4 * L);
  std::vector<double> edges{0.0};
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
    split_stretch(cuts[i], cuts[i + 1], is_gap(i) ? 1 : count[i], first, edges);
  return edges;
}

namespace {

/// The particles of whole rows parallel to x, each brick (and its segments) clipped to [0, width]; a
/// brick or segment shorter than kMinPartialBrickFraction of its own length is dropped. Returns each
/// row's particles, left to right.
std::vector<std::vector<int>> place_aligned_rows(const Architecture& arch, double width, BrickLattice& lat) {
  const double L = arch.brick_length, t = arch.brick_thickness;
  const double p = arch.period(), pitch = arch.row_pitch();
  const double min_len = kMinPartialBrickFraction * L, tol = 1e-9 * L;
  std::vector<std::vector<int>> row_bricks(static_cast<std::size_t>(lat.rows));
  Particles& B = lat.particles;
  const std::vector<double> edges[2] = {segment_edges(arch, false), segment_edges(arch, true)};
  for (int j = 0; j < lat.rows; ++j) {
    const double shift = arch.overlap * p * (j % 2);
    const double cy = j * pitch + 0.5 * t;
    const auto& e = edges[j % 2];
    for (int k = 0;; ++k) {
      const double left = shift - p + k * p;
      if (left >= width - tol) break;
      const double x0 = std::max(0.0, left), x1 = std::min(width, left + L);
      if (x1 - x0 < min_len) continue;
      for (std::size_t m = 0; m + 1 < e.size(); ++m) {  // segments clipped by the outline
        const double s0 = std::max(x0, left + e[m]), s1 = std::min(x1, left + e[m + 1]);
        if (s1 - s0 < kMinPartialBrickFraction * (e[m + 1] - e[m])) continue;
        row_bricks[static_cast<std::size_t>(j)].push_back(static_cast<int>(B.size()));
        B.cx.push_back(0.5 * (s0 + s1));
        B.cy.push_back(cy);
        B.length.push_back(s1 - s0);
        B.thickness.push_back(t);
        B.row.push_back(j);
        B.parent.push_back(lat.num_bricks);
      }
      ++lat.num_bricks;
    }
    if (row_bricks[static_cast<std::size_t>(j)].empty()) throw std::invalid_argument("a brick row holds no brick");
  }
  return row_bricks;
}

/// Within each row: links between consecutive segments of one brick, joined across their common section
/// (zero thickness), then head joints between consecutive bricks whose facing ends are t1 apart.
void add_aligned_row_joints(const Architecture& arch, const std::vector<std::vector<int>>& row_bricks,
                            BrickLattice& lat) {
  const Particles& B = lat.particles;
  Interfaces& F = lat.interfaces;
  const double t = arch.brick_thickness, ht = 0.5 * t;
  for (const auto& rb : row_bricks) {
    auto same = [&](std::size_t i, std::size_t k) { return i < rb.size() && B.parent[rb[i]] == B.parent[rb[k]]; };
    for (std::size_t k = 0; k + 1 < rb.size(); ++k) {
      const int a = rb[k], b = rb[k + 1];
      if (!same(k + 1, k)) continue;
      const double xm = B.cx[a] + 0.5 * B.length[a];
      const double span =
          link_span(B.cx[b] - B.cx[a], k == 0 || !same(k - 1, k), B.length[a], !same(k + 2, k + 1), B.length[b]);
      push_interface(F, a, b, JointKind::link, t, 0.5 * B.length[a], -ht, 0.5 * B.length[a], ht, -0.5 * B.length[b],
                     -ht, -0.5 * B.length[b], ht, 1.0, 0.0, xm, B.cy[a] - ht, xm, B.cy[a] + ht, span);
    }
  }
  for (const auto& rb : row_bricks) {
    for (std::size_t k = 0; k + 1 < rb.size(); ++k) {
      const int a = rb[k], b = rb[k + 1];
      if (B.parent[a] == B.parent[b]) continue;
      const double ea = B.cx[a] + 0.5 * B.length[a], eb = B.cx[b] - 0.5 * B.length[b];
      if (std::abs((eb - ea) - arch.head_thickness) > 1e-6 * arch.brick_length) continue;  // a dropped sliver
      const double xm = 0.5 * (ea + eb);
      push_interface(F, a, b, JointKind::head, t, 0.5 * B.length[a], -ht, 0.5 * B.length[a], ht, -0.5 * B.length[b],
                     -ht, -0.5 * B.length[b], ht, 1.0, 0.0, xm, B.cy[a] - ht, xm, B.cy[a] + ht);
    }
  }
}

/// Bed joints: every pair of particles in rows j and j + 1 whose x ranges overlap.
void add_aligned_bed_joints(const Architecture& arch, const std::vector<std::vector<int>>& row_bricks,
                            BrickLattice& lat) {
  const Particles& B = lat.particles;
  const double ht = 0.5 * arch.brick_thickness, tol = 1e-9 * arch.brick_length;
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
        const double ym = B.cy[a] + ht + 0.5 * arch.bed_thickness;
        push_interface(lat.interfaces, a, b, JointKind::bed, x1 - x0, x0 - B.cx[a], ht, x1 - B.cx[a], ht, x0 - B.cx[b],
                       -ht, x1 - B.cx[b], -ht, 0.0, 1.0, x0, ym, x1, ym);
      }
    }
  }
}

}  // namespace

BrickLattice build_running_bond(const Architecture& arch, double width, double height) {
  if (const auto msg = arch.check(); !msg.empty()) throw std::invalid_argument(msg);
  if (!(width > 0.0) || !(height > 0.0)) throw std::invalid_argument("specimen width and height must be positive");
  BrickLattice lat;
  lat.arch = arch;
  lat.width = width;
  const double t = arch.brick_thickness, h = arch.bed_thickness;
  // rows t + (rows - 1) h <= height, with a relative slack so that an exact fit is not lost to round-off
  lat.rows = static_cast<int>(std::floor((height + h) / arch.row_pitch() * (1.0 + 1e-12)));
  if (lat.rows < 2) throw std::invalid_argument("specimen height holds fewer than two brick rows");
  lat.height = lat.rows * t + (lat.rows - 1) * h;
  const auto row_bricks = place_aligned_rows(arch, width, lat);
  add_aligned_row_joints(arch, row_bricks, lat);
  add_aligned_bed_joints(arch, row_bricks, lat);
  return lat;
}

double cut_bed_joint_crack(BrickLattice& lattice, int line_row, double tip_x) {
  Interfaces& F = lattice.interfaces;
  double cut = 0.0;
  for (std::size_t k = 0; k < F.size(); ++k) {
    if (F.kind[k] != JointKind::bed || lattice.particles.row[static_cast<std::size_t>(F.a[k])] != line_row) continue;
    if (0.5 * (F.x0[k] + F.x1[k]) < tip_x) {
      F.intact[k] = 0;
      cut = std::max(cut, F.x1[k]);
    }
  }
  return cut;
}

CutExtent cut_line_crack(BrickLattice& lattice, double line_y, double x_from, double x_to) {
  Interfaces& F = lattice.interfaces;
  const Particles& B = lattice.particles;
  CutExtent e{1e300, -1e300, 0};
  for (std::size_t k = 0; k < F.size(); ++k) {
    if (!F.intact[k]) continue;
    const bool above_a = B.cy[static_cast<std::size_t>(F.a[k])] >= line_y;
    const bool above_b = B.cy[static_cast<std::size_t>(F.b[k])] >= line_y;
    const double xm = 0.5 * (F.x0[k] + F.x1[k]);
    if (above_a == above_b || xm < x_from || xm > x_to) continue;
    F.intact[k] = 0;
    e.x_min = std::min({e.x_min, F.x0[k], F.x1[k]});
    e.x_max = std::max({e.x_max, F.x0[k], F.x1[k]});
    ++e.interfaces;
  }
  if (e.interfaces == 0) e.x_min = e.x_max = 0.0;
  return e;
}

namespace {

struct P2 {
  double x, y;
};

/// Sutherland-Hodgman clip of a polygon by the rectangle [0, W] x [0, H].
std::vector<P2> clip_to_box(std::vector<P2> poly, double W, double H) {
  auto clip = [&](auto inside, auto cross) {
    std::vector<P2> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const P2 a = poly[i], b = poly[(i + 1) % poly.size()];
      const bool ia = inside(a), ib = inside(b);
      if (ia) out.push_back(a);
      if (ia != ib) out.push_back(cross(a, b));
    }
    poly = std::move(out);
  };
  auto at_x = [](P2 a, P2 b, double x) { return P2{x, a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x)}; };
  auto at_y = [](P2 a, P2 b, double y) { return P2{a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y), y}; };
  clip([](P2 p) { return p.x >= 0.0; }, [&](P2 a, P2 b) { return at_x(a, b, 0.0); });
  if (!poly.empty()) clip([&](P2 p) { return p.x <= W; }, [&](P2 a, P2 b) { return at_x(a, b, W); });
  if (!poly.empty()) clip([](P2 p) { return p.y >= 0.0; }, [&](P2 a, P2 b) { return at_y(a, b, 0.0); });
  if (!poly.empty()) clip([&](P2 p) { return p.y <= H; }, [&](P2 a, P2 b) { return at_y(a, b, H); });
  return poly;
}

/// Liang-Barsky: the parameter range [u0, u1] of p + u (q - p), u in [0, 1], inside the box; false if none.
bool clip_segment(P2 p, P2 q, double W, double H, double& u0, double& u1) {
  u0 = 0.0;
  u1 = 1.0;
  const double dx = q.x - p.x, dy = q.y - p.y;
  const double pp[4] = {-dx, dx, -dy, dy}, qq[4] = {p.x, W - p.x, p.y, H - p.y};
  for (int i = 0; i < 4; ++i) {
    if (pp[i] == 0.0) {
      if (qq[i] < 0.0) return false;
      continue;
    }
    const double r = qq[i] / pp[i];
    if (pp[i] < 0.0)
      u0 = std::max(u0, r);
    else
      u1 = std::min(u1, r);
  }
  return u1 > u0;
}

/// The lattice frame of an oriented outline: lattice coordinates (xi along the rows, eta across them)
/// about the outline's centre, turned by the angle, and the outline's bounding box in them.
struct OrientedFrame {
  double c, s, xo, yo, width, height;
  double xi_min = 1e300, xi_max = -1e300, eta_min = 1e300, eta_max = -1e300;
  OrientedFrame(double w, double h, double angle)
      : c(std::cos(angle)), s(std::sin(angle)), xo(0.5 * w), yo(0.5 * h), width(w), height(h) {
    for (const P2 p : {P2{0, 0}, P2{w, 0}, P2{w, h}, P2{0, h}}) {
      const double xi = c * (p.x - xo) + s * (p.y - yo), eta = -s * (p.x - xo) + c * (p.y - yo);
      xi_min = std::min(xi_min, xi);
      xi_max = std::max(xi_max, xi);
      eta_min = std::min(eta_min, eta);
      eta_max = std::max(eta_max, eta);
    }
  }
  P2 to_specimen(double xi, double eta) const { return P2{xo + c * xi - s * eta, yo + s * xi + c * eta}; }
};

/// A segment of a lattice row, kept as a particle or dropped (-1: too little of it inside the outline).
struct RowSegment {
  int particle;
  double xi0;  ///< lattice-frame left end
  double len;
  int parent_key;
};

/// The area and centroid of a polygon (shoelace); area 0 for an empty one.
void polygon_centroid(const std::vector<P2>& poly, double& area, double& cx, double& cy) {
  area = cx = cy = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const P2 p = poly[i], q = poly[(i + 1) % poly.size()];
    const double cr = p.x * q.y - q.x * p.y;
    area += cr;
    cx += (p.x + q.x) * cr;
    cy += (p.y + q.y) * cr;
  }
  area *= 0.5;
  if (area != 0.0) {
    cx /= 6.0 * area;
    cy /= 6.0 * area;
  }
}

/// Rows j0..j1 of the running bond in the lattice frame, their segments clipped to the outline: a segment
/// whose clipped area is at least kMinPartialBrickFraction of its own becomes a particle at the clipped
/// centroid. Returns the rows; lat gets the particles (rows numbered from the first kept row) and bricks.
std::vector<std::vector<RowSegment>> place_segments(const Architecture& arch, const OrientedFrame& fr, int j0, int j1,
                                                    BrickLattice& lat) {
  const double t = arch.brick_thickness, P = arch.period(), pitch = arch.row_pitch();
  const std::vector<double> edges[2] = {segment_edges(arch, false), segment_edges(arch, true)};
  Particles& B = lat.particles;
  std::vector<std::vector<RowSegment>> rows;
  int first_row = -1, parents = 0;
  for (int j = j0; j <= j1; ++j) {
    std::vector<RowSegment> row;
    const int odd = ((j % 2) + 2) % 2;
    const double shift = arch.overlap * P * odd, eta0 = j * pitch;
    const auto& e = edges[odd];
    const int k0 = static_cast<int>(std::floor((fr.xi_min - shift) / P)) - 1;
    const int k1 = static_cast<int>(std::ceil((fr.xi_max - shift) / P)) + 1;
    for (int k = k0; k <= k1; ++k) {
      const double left = shift + k * P;
      bool any = false;
      for (std::size_t m = 0; m + 1 < e.size(); ++m) {
        const double a = left + e[m], b = left + e[m + 1];
        double area = 0.0, cx = 0.0, cy = 0.0;
        polygon_centroid(clip_to_box({fr.to_specimen(a, eta0), fr.to_specimen(b, eta0), fr.to_specimen(b, eta0 + t),
                                      fr.to_specimen(a, eta0 + t)},
                                     fr.width, fr.height),
                         area, cx, cy);
        int id = -1;
        if (area >= kMinPartialBrickFraction * (b - a) * t) {
          if (first_row < 0) first_row = j;
          id = static_cast<int>(B.size());
          B.cx.push_back(cx);
          B.cy.push_back(cy);
          B.length.push_back(b - a);
          B.thickness.push_back(t);
          B.row.push_back(j);
          B.parent.push_back(parents);
          any = true;
        }
        row.push_back({id, a, b - a, parents});
      }
      if (any) ++parents;
    }
    rows.push_back(std::move(row));
  }
  if (B.size() < 2) throw std::invalid_argument("the lattice orientation leaves fewer than two bricks in the specimen");
  for (int& r : B.row) r -= first_row;
  lat.num_bricks = parents;
  lat.rows = 0;
  for (int r : B.row) lat.rows = std::max(lat.rows, r + 1);
  return rows;
}

/// Adds a joint whose mid-plane runs from (xi_a, eta_a) to (xi_b, eta_b) in lattice coordinates, clipped
/// to the outline, with the material points of particle a offset by -off and those of b by +off along
/// the joint normal; nothing where a particle was dropped or the clipped joint has no length.
struct JointAdder {
  const OrientedFrame& fr;
  BrickLattice& lat;
  void operator()(int a, int b, JointKind kind, double xi_a, double eta_a, double xi_b, double eta_b, double off_x,
                  double off_y, double nrm_x, double nrm_y, double span) const {
    if (a < 0 || b < 0) return;
    const P2 p = fr.to_specimen(xi_a, eta_a), q = fr.to_specimen(xi_b, eta_b);
    double u0, u1;
    if (!clip_segment(p, q, fr.width, fr.height, u0, u1)) return;
    const P2 m0{p.x + u0 * (q.x - p.x), p.y + u0 * (q.y - p.y)}, m1{p.x + u1 * (q.x - p.x), p.y + u1 * (q.y - p.y)};
    const double len = std::hypot(m1.x - m0.x, m1.y - m0.y);
    if (len <= 1e-9 * lat.arch.brick_length) return;
    const Particles& B = lat.particles;
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    push_interface(lat.interfaces, a, b, kind, len, m0.x - off_x - B.cx[ua], m0.y - off_y - B.cy[ua],
                   m1.x - off_x - B.cx[ua], m1.y - off_y - B.cy[ua], m0.x + off_x - B.cx[ub], m0.y + off_y - B.cy[ub],
                   m1.x + off_x - B.cx[ub], m1.y + off_y - B.cy[ub], nrm_x, nrm_y, m0.x, m0.y, m1.x, m1.y, span);
  }
};

/// Within each row: links between the segments of one brick, head joints (thickness t1) between bricks.
void add_row_joints(const Architecture& arch, const OrientedFrame& fr, int j0,
                    const std::vector<std::vector<RowSegment>>& rows, const JointAdder& add) {
  const Particles& B = add.lat.particles;
  const double t = arch.brick_thickness, pitch = arch.row_pitch(), tx = fr.c, ty = fr.s;  // the head-joint normal
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double eta0 = (j0 + static_cast<int>(r)) * pitch;
    const auto& row = rows[r];
    // a segment ends its (clipped) brick where the next one along the row is another brick's or dropped
    auto ends = [&](std::size_t i, std::size_t k) {
      return i >= row.size() || row[i].parent_key != row[k].parent_key || row[i].particle < 0;
    };
    for (std::size_t i = 0; i + 1 < row.size(); ++i) {
      const RowSegment &A = row[i], &Bs = row[i + 1];
      if (A.parent_key == Bs.parent_key) {  // link across the common section
        const double xi = A.xi0 + A.len;
        if (A.particle < 0 || Bs.particle < 0) continue;
        const auto ua = static_cast<std::size_t>(A.particle), ub = static_cast<std::size_t>(Bs.particle);
        const double span = link_span(std::hypot(B.cx[ub] - B.cx[ua], B.cy[ub] - B.cy[ua]), i == 0 || ends(i - 1, i),
                                      A.len, ends(i + 2, i + 1), Bs.len);
        add(A.particle, Bs.particle, JointKind::link, xi, eta0, xi, eta0 + t, 0.0, 0.0, tx, ty, span);
      } else {
        const double xi = A.xi0 + A.len + 0.5 * arch.head_thickness, off = 0.5 * arch.head_thickness;
        add(A.particle, Bs.particle, JointKind::head, xi, eta0, xi, eta0 + t, off * tx, off * ty, tx, ty, 0.0);
      }
    }
  }
}

/// Between neighbouring rows: a bed joint (thickness h) over each overlap of a lower and an upper segment.
void add_bed_joints(const Architecture& arch, const OrientedFrame& fr, int j0,
                    const std::vector<std::vector<RowSegment>>& rows, const JointAdder& add) {
  const double h = arch.bed_thickness, nx = -fr.s, ny = fr.c;  // lattice normal (0, 1) in the specimen frame
  for (std::size_t r = 0; r + 1 < rows.size(); ++r) {
    const double eta_mid = (j0 + static_cast<int>(r)) * arch.row_pitch() + arch.brick_thickness + 0.5 * h,
                 off = 0.5 * h;
    const auto& lower = rows[r];
    const auto& upper = rows[r + 1];
    std::size_t m0 = 0;
    for (const RowSegment& A : lower) {
      const double al = A.xi0, ar = A.xi0 + A.len;
      while (m0 < upper.size() && upper[m0].xi0 + upper[m0].len <= al) ++m0;
      for (std::size_t m = m0; m < upper.size() && upper[m].xi0 < ar; ++m) {
        const double x0 = std::max(al, upper[m].xi0), x1 = std::min(ar, upper[m].xi0 + upper[m].len);
        if (x1 - x0 <= 1e-9 * arch.brick_length) continue;
        add(A.particle, upper[m].particle, JointKind::bed, x0, eta_mid, x1, eta_mid, off * nx, off * ny, nx, ny, 0.0);
      }
    }
  }
}

}  // namespace

BrickLattice build_oriented_running_bond(const Architecture& arch, double width, double height, double angle) {
  if (const auto msg = arch.check(); !msg.empty()) throw std::invalid_argument(msg);
  if (!(width > 0.0) || !(height > 0.0)) throw std::invalid_argument("specimen width and height must be positive");
  if (!std::isfinite(angle)) throw std::invalid_argument("lattice orientation must be finite");
  const OrientedFrame fr(width, height, angle);
  const double pitch = arch.row_pitch();
  const int j0 = static_cast<int>(std::floor(fr.eta_min / pitch)) - 1,
            j1 = static_cast<int>(std::ceil(fr.eta_max / pitch)) + 1;
  BrickLattice lat;
  lat.arch = arch;
  lat.width = width;
  lat.height = height;
  const auto rows = place_segments(arch, fr, j0, j1, lat);
  const JointAdder add{fr, lat};
  add_row_joints(arch, fr, j0, rows, add);
  add_bed_joints(arch, fr, j0, rows, add);
  return lat;
}

void remove_bricks(BrickLattice& lat, const std::vector<int>& bricks) {
  std::vector<std::uint8_t> gone(static_cast<std::size_t>(lat.num_bricks), 0);
  for (const int b : bricks) {
    if (b < 0 || b >= lat.num_bricks) throw std::invalid_argument("brick index out of range in remove_bricks");
    gone[static_cast<std::size_t>(b)] = 1;
  }
  Particles& B = lat.particles;
  std::vector<int> new_index(B.size(), -1), new_parent(static_cast<std::size_t>(lat.num_bricks), -1);
  Particles kept;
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
                   F.rb1x[k], F.rb1y[k], F.nx[k], F.ny[k], F.x0[k], F.y0[k], F.x1[k], F.y1[k], F.span[k]);
    G.intact.back() = F.intact[k];
    G.law.back() = F.law[k];
  }
  lat.particles = std::move(kept);
  lat.interfaces = std::move(G);
  lat.num_bricks = parents;
}

int keep_largest_connected_part(BrickLattice& lat) {
  const std::size_t n = lat.particles.size();
  std::vector<int> root(n);
  for (std::size_t i = 0; i < n; ++i) root[i] = static_cast<int>(i);
  auto find = [&](int i) {
    while (root[static_cast<std::size_t>(i)] != i)
      i = root[static_cast<std::size_t>(i)] = root[static_cast<std::size_t>(root[static_cast<std::size_t>(i)])];
    return i;
  };
  const Interfaces& F = lat.interfaces;
  for (std::size_t k = 0; k < F.size(); ++k)
    if (F.intact[k]) root[static_cast<std::size_t>(find(F.a[k]))] = find(F.b[k]);
  std::vector<int> count(n, 0);
  for (std::size_t i = 0; i < n; ++i) ++count[static_cast<std::size_t>(find(static_cast<int>(i)))];
  const auto largest = static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(lat.num_bricks), 0);
  for (std::size_t i = 0; i < n; ++i)
    if (find(static_cast<int>(i)) == largest) keep[static_cast<std::size_t>(lat.particles.parent[i])] = 1;
  std::vector<int> gone;
  for (int b = 0; b < lat.num_bricks; ++b)
    if (!keep[static_cast<std::size_t>(b)]) gone.push_back(b);
  if (!gone.empty()) remove_bricks(lat, gone);
  return static_cast<int>(gone.size());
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

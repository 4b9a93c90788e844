#include "analysis/case_size.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

namespace toughness::studies {

namespace sp = toughness::specimens;

namespace {

/// The outline's area: the standard outline, or the DCB's L x 2h.
double outline_area(const BrickCase& c) {
  if (const DcbSpec* d = c.dcb()) return d->parameters.length * 2.0 * d->parameters.arm_height;
  return sp::standard_outline(c.standard()->parameters).area();
}

std::string bytes_text(double b) {
  char buf[48];
  const double mb = b / 1e6;
  if (mb < 1e4)
    std::snprintf(buf, sizeof buf, "about %.0f MB", mb);
  else
    std::snprintf(buf, sizeof buf, "about %.3g GiB", b / (1024.0 * 1024.0 * 1024.0));
  return buf;
}

}  // namespace

CaseSize brick_case_size(const BrickCase& c) {
  CaseSize s;
  const double cell = c.arch.period() * c.arch.row_pitch();
  double per_brick = 1.0;
  if (c.arch.elastic()) {
    const auto a = brick_mortar::segment_edges(c.arch, false), b = brick_mortar::segment_edges(c.arch, true);
    per_brick = 0.5 * static_cast<double>(a.size() + b.size() - 2);
    s.unit = "segments";
  }
  s.particles = std::ceil(outline_area(c) / cell * per_brick);
  s.bytes = s.particles * kBytesPerBrickParticle;
  return s;
}

CaseSize pd_case_size(const sp::StandardParameters& p, const sp::PdGridOptions& grid) {
  const double m = grid.horizon_factor / 3.0;
  CaseSize s;
  s.unit = "points";
  s.particles = sp::pd_standard_points(p, grid.dx);
  s.bytes = s.particles * kBytesPerPdPoint * m * m;
  return s;
}

CaseSize sph_case_size(const sp::StandardParameters& p, const sp::PdGridOptions& grid) {
  CaseSize s = pd_case_size(p, grid);
  s.unit = "particles";
  s.bytes *= 3.0;
  return s;
}

double physical_memory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

std::string describe(const CaseSize& s) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.0f ", s.particles);
  if (s.particles >= 1e9) std::snprintf(buf, sizeof buf, "%.3g ", s.particles);
  return buf + s.unit + ", " + bytes_text(s.bytes);
}

std::string size_problem(const CaseSize& s) {
  if (!std::isfinite(s.particles) || s.particles > static_cast<double>(std::numeric_limits<std::int32_t>::max()))
    return describe(s) + ": more than 2^31 - 1 particles";
  const double mem = physical_memory();
  if (mem > 0.0 && s.bytes > mem) return describe(s) + "; this machine has " + bytes_text(mem).substr(6);
  return "";
}

}  // namespace toughness::studies

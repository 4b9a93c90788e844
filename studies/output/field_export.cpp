#include "output/field_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "campaign/h5.hpp"
#include "campaign/result_store.hpp"
#include "output/xdmf.hpp"

namespace fs = std::filesystem;

namespace toughness::studies {
namespace {

bool has_prefix(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

xdmf::Grid pd_grid(const std::string& name, std::size_t n, double time) {
  return {name, "Polyvertex", n, n, 1, "/fields/points", "/fields/vertex", {}, time};
}

/// The snapshot groups of a pd results file in the order they were taken.
std::vector<std::string> snapshot_names(hid_t f) {
  if (!h5::exists(f, "snapshots")) return {};
  std::vector<std::string> names = h5::member_names(h5::open_group(f, "snapshots"));
  std::sort(names.begin(), names.end(), [](const auto& a, const auto& b) { return std::stoll(a) < std::stoll(b); });
  return names;
}

using Fields = std::vector<std::pair<std::string, std::vector<double>>>;

/// Every 1-D dataset of a case's /fields group.
Fields read_fields(hid_t g) {
  Fields out;
  for (const auto& name : h5::member_names(g)) out.emplace_back(name, h5::read_doubles(g, name));
  return out;
}

const std::vector<double>& field(const Fields& f, const std::string& name) {
  for (const auto& [k, v] : f)
    if (k == name) return v;
  throw std::runtime_error("the case's fields have no " + name);
}

bool has_field(const Fields& f, const std::string& name) {
  return std::any_of(f.begin(), f.end(), [&](const auto& kv) { return kv.first == name; });
}

/// Bricks as quadrilaterals: each brick's corners, its axes turned by the lattice orientation phi, and
/// each corner's displacement as the brick's rigid motion (u, v, rotation theta about its centre).
xdmf::Grid brick_grid(hid_t out, const Fields& f, double phi) {
  const auto &cx = field(f, "brick_x"), &cy = field(f, "brick_y"), &L = field(f, "brick_length"),
             &t = field(f, "brick_thickness"), &u = field(f, "brick_u"), &v = field(f, "brick_v"),
             &th = field(f, "brick_theta");
  const std::size_t n = cx.size();
  std::vector<double> xyz(12 * n, 0.0), disp(12 * n, 0.0), centre(3 * n, 0.0);
  std::vector<std::int64_t> quads(4 * n);
  const double c = std::cos(phi), s = std::sin(phi);
  const double corner[4][2] = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
  for (std::size_t i = 0; i < n; ++i) {
    const double ct = std::cos(th[i]) - 1.0, st = std::sin(th[i]);
    for (std::size_t k = 0; k < 4; ++k) {
      const double lx = corner[k][0] * L[i], ly = corner[k][1] * t[i];
      const double rx = c * lx - s * ly, ry = s * lx + c * ly;
      const std::size_t p = 4 * i + k;
      xyz[3 * p] = cx[i] + rx;
      xyz[3 * p + 1] = cy[i] + ry;
      disp[3 * p] = u[i] + ct * rx - st * ry;
      disp[3 * p + 1] = v[i] + st * rx + ct * ry;
      quads[p] = static_cast<std::int64_t>(p);
    }
    centre[3 * i] = u[i];
    centre[3 * i + 1] = v[i];
  }
  h5::Handle g = h5::create_group(out, "bricks");
  h5::write_matrix(g, "points", xyz, 4 * n, 3, "m");
  h5::write_index_matrix(g, "quadrilaterals", quads, n, 4);
  h5::write_matrix(g, "corner_displacement", disp, 4 * n, 3, "m");
  h5::write_matrix(g, "displacement", centre, n, 3, "m");
  h5::write_doubles(g, "rotation", th, "rad");
  h5::write_doubles(g, "length", L, "m");
  h5::write_doubles(g, "thickness", t, "m");
  return {"bricks",
          "Quadrilateral",
          4 * n,
          n,
          4,
          "/bricks/points",
          "/bricks/quadrilaterals",
          {{"corner_displacement", "/bricks/corner_displacement", false, 3},
           {"displacement", "/bricks/displacement", true, 3},
           {"rotation", "/bricks/rotation", true, 1},
           {"length", "/bricks/length", true, 1},
           {"thickness", "/bricks/thickness", true, 1}},
          std::nullopt};
}

/// The mortar interfaces as line cells from (x0, y0) to (x1, y1), with every other interface field.
xdmf::Grid interface_grid(hid_t out, const Fields& f) {
  const auto &x0 = field(f, "interface_x0"), &y0 = field(f, "interface_y0"), &x1 = field(f, "interface_x1"),
             &y1 = field(f, "interface_y1");
  const std::size_t n = x0.size();
  std::vector<double> xyz(6 * n, 0.0);
  std::vector<std::int64_t> lines(2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    xyz[6 * k] = x0[k];
    xyz[6 * k + 1] = y0[k];
    xyz[6 * k + 3] = x1[k];
    xyz[6 * k + 4] = y1[k];
    lines[2 * k] = static_cast<std::int64_t>(2 * k);
    lines[2 * k + 1] = static_cast<std::int64_t>(2 * k + 1);
  }
  h5::Handle g = h5::create_group(out, "interfaces");
  h5::write_matrix(g, "points", xyz, 2 * n, 3, "m");
  h5::write_index_matrix(g, "lines", lines, n, 2);
  xdmf::Grid grid{"interfaces", "Polyline", 2 * n, n, 2, "/interfaces/points", "/interfaces/lines", {}, std::nullopt};
  for (const auto& [name, values] : f) {
    if (!has_prefix(name, "interface_") || name == "interface_x0" || name == "interface_y0" || name == "interface_x1" ||
        name == "interface_y1" || values.size() != n)
      continue;
    const std::string short_name = name.substr(10);
    h5::write_doubles(g, short_name, values, "");
    grid.attributes.push_back({short_name, "/interfaces/" + short_name, true, 1});
  }
  return grid;
}

/// A peridynamic case's grid points (point_x, point_y) with every other point field.
xdmf::Grid point_grid(hid_t out, const Fields& f) {
  const auto &x = field(f, "point_x"), &y = field(f, "point_y");
  const std::size_t n = x.size();
  std::vector<double> xyz(3 * n, 0.0);
  std::vector<std::int64_t> vertex(n);
  for (std::size_t i = 0; i < n; ++i) {
    xyz[3 * i] = x[i];
    xyz[3 * i + 1] = y[i];
    vertex[i] = static_cast<std::int64_t>(i);
  }
  h5::Handle g = h5::create_group(out, "points");
  h5::write_matrix(g, "points", xyz, n, 3, "m");
  h5::write_index_matrix(g, "vertex", vertex, n, 1);
  xdmf::Grid grid{"points", "Polyvertex", n, n, 1, "/points/points", "/points/vertex", {}, std::nullopt};
  for (const auto& [name, values] : f) {
    if (!has_prefix(name, "point_") || name == "point_x" || name == "point_y" || values.size() != n) continue;
    const std::string short_name = name.substr(6);
    h5::write_doubles(g, short_name, values, "");
    grid.attributes.push_back({short_name, "/points/" + short_name, false, 1});
  }
  return grid;
}

/// The cases to export: those named (a 16-digit id or a row index), or every case that stores fields.
std::vector<std::string> selected_cases(hid_t all, const std::vector<std::string>& wanted, const std::string& file) {
  const std::vector<std::string> ids = h5::member_names(all);
  if (wanted.empty()) {
    std::vector<std::string> out;
    for (const auto& id : ids)
      if (h5::exists(h5::open_group(all, id), "fields")) out.push_back(id);
    if (out.empty()) throw std::runtime_error(file + ": no case stores fields (the campaign's output.fields)");
    return out;
  }
  std::vector<std::string> out;
  for (const auto& w : wanted) {
    auto it = std::find(ids.begin(), ids.end(), w);
    if (it == ids.end() && !w.empty() &&
        std::all_of(w.begin(), w.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
      it = std::find_if(ids.begin(), ids.end(), [&](const std::string& id) {
        const auto index = h5::read_attr_double(h5::open_group(all, id), "index");
        return index && w.size() < 16 && *index == std::stod(w);
      });
    if (it == ids.end()) throw std::runtime_error(file + ": no case " + w + " (give a case id or a row index)");
    if (!h5::exists(h5::open_group(all, *it), "fields"))
      throw std::runtime_error(file + ": case " + w + " stores no fields (" +
                               h5::read_attr_string(h5::open_group(all, *it), "status").value_or("?") + ")");
    out.push_back(*it);
  }
  return out;
}

/// The lattice orientation of a case [rad], from the parameters it ran with (0 where none is given).
double orientation_of(hid_t c) {
  const auto p = nlohmann::json::parse(h5::read_attr_string(c, "parameters").value_or("{}"), nullptr, false);
  const auto* spec = p.is_object() && p.contains("specimen") ? &p["specimen"] : nullptr;
  return spec && spec->contains("orientation") && (*spec)["orientation"].is_number()
             ? (*spec)["orientation"].get<double>()
             : 0.0;
}

/// Writes one case's export file and its XDMF documents into outdir; returns the documents.
std::vector<std::string> export_case(hid_t c, const std::string& id, const fs::path& outdir) {
  const Fields f = read_fields(h5::open_group(c, "fields"));
  const auto index = static_cast<long long>(h5::read_attr_double(c, "index").value_or(-1));
  const std::string stem = "case-" + std::to_string(index) + "-" + id;
  const fs::path h5_path = outdir / (stem + ".h5");
  std::vector<xdmf::Grid> grids;
  write_file_atomically(h5_path.string(), h5_path.string() + ".writing", [&](hid_t out) {
    if (has_field(f, "brick_x")) grids.push_back(brick_grid(out, f, orientation_of(c)));
    if (has_field(f, "interface_x0")) grids.push_back(interface_grid(out, f));
    if (has_field(f, "point_x")) grids.push_back(point_grid(out, f));
  });
  std::vector<std::string> docs;
  for (const auto& g : grids) {
    const std::string doc = (outdir / (stem + "-" + g.name + ".xdmf")).string();
    xdmf::write_document(doc, xdmf::document(stem + ".h5", {g}));
    docs.push_back(doc);
  }
  return docs;
}

}  // namespace

std::vector<std::string> export_campaign_fields(const std::string& results_path, const std::string& outdir,
                                                const std::vector<std::string>& cases) {
  h5::QuietErrors quiet;
  h5::Handle f = h5::open_file_read(results_path);
  if (!h5::exists(f, "cases")) throw std::runtime_error(results_path + ": not a campaign results file (no /cases)");
  h5::Handle all = h5::open_group(f, "cases");
  const std::vector<std::string> ids = selected_cases(all, cases, results_path);
  fs::create_directories(outdir);
  std::vector<std::string> docs;
  for (const auto& id : ids) {
    const auto more = export_case(h5::open_group(all, id), id, fs::path(outdir));
    docs.insert(docs.end(), more.begin(), more.end());
  }
  return docs;
}

std::string xdmf_path_for(const std::string& results_path) {
  return fs::path(results_path).replace_extension(".xdmf").string();
}

void write_pd_xdmf(const std::string& results_path, const std::string& xdmf_path) {
  h5::QuietErrors quiet;
  h5::Handle f = h5::open_file_read(results_path);
  if (!h5::exists(f, "fields") || !h5::exists(h5::open_group(f, "fields"), "points"))
    throw std::runtime_error(results_path + ": no fields to export (the run had output.fields false)");
  h5::Handle fields = h5::open_group(f, "fields");
  const std::size_t n = h5::read_doubles(fields, "damage").size();
  const double t_end = h5::read_attr_double(fields, "time").value_or(0.0);
  const double last_step = h5::read_attr_double(fields, "step").value_or(0.0);
  std::vector<xdmf::Grid> grids;
  for (const auto& k : snapshot_names(f)) {
    h5::Handle s = h5::open_group(h5::open_group(f, "snapshots"), k);
    const double t = h5::read_attr_double(s, "time").value_or(0.0);
    if (h5::read_attr_double(s, "step").value_or(0.0) >= last_step) break;  // the final state follows
    xdmf::Grid g =
        pd_grid("step " + std::to_string(static_cast<long long>(h5::read_attr_double(s, "step").value_or(0))), n, t);
    g.attributes = {{"displacement", "/snapshots/" + k + "/displacement", false, 3},
                    {"damage", "/snapshots/" + k + "/damage", false, 1}};
    grids.push_back(g);
  }
  xdmf::Grid last = pd_grid("final", n, t_end);
  last.attributes = {{"displacement", "/fields/displacement", false, 3},
                     {"velocity", "/fields/velocity", false, 3},
                     {"damage", "/fields/damage", false, 1},
                     {"energy_density", "/fields/energy_density", false, 1}};
  grids.push_back(last);
  const std::string rel = fs::relative(fs::absolute(results_path), fs::absolute(xdmf_path).parent_path()).string();
  xdmf::write_document(xdmf_path, xdmf::document(rel, grids));
}

}  // namespace toughness::studies

#include "output/xdmf.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace toughness::studies::xdmf {
namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string data_item(const std::string& file, const std::string& dataset, std::size_t rows, std::size_t cols,
                      bool integer) {
  std::ostringstream o;
  o << "<DataItem DataType=\"" << (integer ? "Int" : "Float") << "\" Precision=\"8\" Dimensions=\"" << rows;
  if (cols > 1 || integer) o << ' ' << cols;
  o << "\" Format=\"HDF\">" << escape(file) << ':' << escape(dataset) << "</DataItem>";
  return o.str();
}

void grid(std::ostringstream& o, const std::string& file, const Grid& g, const std::string& indent) {
  o << indent << "<Grid Name=\"" << escape(g.name) << "\" GridType=\"Uniform\">\n";
  if (g.time) {
    char t[40];
    std::snprintf(t, sizeof t, "%.17g", *g.time);
    o << indent << "  <Time Value=\"" << t << "\"/>\n";
  }
  o << indent << "  <Topology TopologyType=\"" << g.topology << "\" NumberOfElements=\"" << g.cells
    << "\" NodesPerElement=\"" << g.nodes_per_cell << "\">"
    << data_item(file, g.connectivity, g.cells, g.nodes_per_cell, true) << "</Topology>\n";
  o << indent << "  <Geometry GeometryType=\"XYZ\">" << data_item(file, g.geometry, g.points, 3, false)
    << "</Geometry>\n";
  for (const Attribute& a : g.attributes) {
    o << indent << "  <Attribute Name=\"" << escape(a.name) << "\" AttributeType=\""
      << (a.components == 3 ? "Vector" : "Scalar") << "\" Center=\"" << (a.cell ? "Cell" : "Node") << "\">"
      << data_item(file, a.dataset, a.cell ? g.cells : g.points, a.components, false) << "</Attribute>\n";
  }
  o << indent << "</Grid>\n";
}

}  // namespace

std::string document(const std::string& h5_file, const std::vector<Grid>& grids) {
  if (grids.empty()) throw std::invalid_argument("an XDMF document needs a grid");
  const bool temporal = grids.front().time.has_value();
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
  if (temporal) o << "    <Grid Name=\"series\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Grid& g : grids) grid(o, h5_file, g, temporal ? "      " : "    ");
  if (temporal) o << "    </Grid>\n";
  o << "  </Domain>\n</Xdmf>\n";
  return o.str();
}

void write_document(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".writing." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error("cannot write " + path);
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path);
  }
}

}  // namespace toughness::studies::xdmf

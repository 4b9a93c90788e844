#pragma once
// XDMF 3 documents (the light XML half of an XDMF pair) describing particle and line-cell grids whose
// data lie in an HDF5 file, so that ParaView (and meshio, VTK) opens toughness fields.
#include <optional>
#include <string>
#include <vector>

namespace toughness::studies::xdmf {

/// A field on a grid: a dataset of one value (or 3 components) per point or per cell.
struct Attribute {
  std::string name;
  std::string dataset;  ///< path inside the HDF5 file
  bool cell = false;    ///< per cell, else per point
  std::size_t components = 1;
};

/// One grid: points (an n x 3 dataset) and cells of one type (an m x k index dataset).
struct Grid {
  std::string name;
  std::string topology;  ///< "Polyvertex", "Polyline" or "Quadrilateral"
  std::size_t points = 0, cells = 0, nodes_per_cell = 1;
  std::string geometry, connectivity;  ///< dataset paths
  std::vector<Attribute> attributes;
  std::optional<double> time;  ///< grids with times form a temporal collection
};

/// The XDMF document of grids whose datasets are in h5_file (a path relative to the document): one
/// uniform grid, or a temporal collection where the grids carry times.
std::string document(const std::string& h5_file, const std::vector<Grid>& grids);

/// Writes text to path through a temporary beside it, so that a reader never sees half a document.
void write_document(const std::string& path, const std::string& text);

}  // namespace toughness::studies::xdmf

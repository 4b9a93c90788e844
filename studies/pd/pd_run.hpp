#pragma once
// Runs a `toughness pd` input: builds the grid and law, applies regions, pre-cracks and conditions,
// integrates, and writes the HDF5 results (histories, final fields, resolved input, provenance).
#include <functional>
#include <string>

#include "pd/pd_input.hpp"

namespace toughness::studies {

struct PdRunOptions {
  std::string output;    ///< results file
  int threads = 0;       ///< 0 = all
  bool progress = true;  ///< progress lines on stderr
};

/// Runs the simulation and returns its summary (also stored as /summary attributes). Throws
/// InputError for input that only the built model can refute (an unstable time step, an empty region).
json run_pd(const PdInput& in, const PdRunOptions& opt);

/// Whether `path` is a results file of run_pd (its "kind" attribute is "peridynamics").
bool is_pd_results(const std::string& path);

/// A run_pd results file's provenance (toolkit_version, git_sha, created), its summary and, per history
/// group ("" for the top level), the histories it holds with their number of rows.
json read_pd_results(const std::string& path);

}  // namespace toughness::studies

#pragma once
// Where and how a results file was made: the command line, the host, the compiler and the versions of
// the libraries this build runs, written beside the toolkit and model versions of every results file
// (docs/results.md) and listed by `toughness version`.
#include <hdf5.h>

#include <nlohmann/json.hpp>
#include <string>

namespace toughness::studies {

/// Records the process's command line; main calls it once, before any results are written.
void record_command_line(int argc, const char* const* argv);
/// The recorded command line, each word shell-quoted where it needs it ("" before record_command_line).
const std::string& command_line();
/// This machine's host name ("" where it cannot be read).
std::string host_name();
/// What this build compiles with and links: compiler, eigen, hdf5 (the running library), cholmod, blas
/// (the running BLAS), nlopt, mpi and cuda ("" where the build has none).
nlohmann::json library_versions();
/// Writes the attributes command_line, host and libraries (JSON of library_versions) on `file`.
void write_run_provenance(hid_t file);

}  // namespace toughness::studies

#include "campaign/provenance.hpp"

#include <unistd.h>

#include <Eigen/Core>
#include <climits>

#include "campaign/farm.hpp"
#include "campaign/h5.hpp"
#include "core/sparse_cholesky.hpp"
#include "toughness/build_info.hpp"

namespace toughness::studies {

namespace {

std::string& recorded() {
  static std::string line;
  return line;
}

/// A word as a POSIX shell reads it back: as it is when it holds only safe characters, else in single
/// quotes (a single quote inside as '\'').
std::string shell_word(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+@%") ==
                        std::string::npos)
    return w;
  std::string out = "'";
  for (char c : w) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

void record_command_line(int argc, const char* const* argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) line += (i ? " " : "") + shell_word(argv[i] ? argv[i] : "");
  recorded() = line;
}

const std::string& command_line() { return recorded(); }

std::string host_name() {
  char name[HOST_NAME_MAX + 1] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "";
  return name;
}

nlohmann::json library_versions() {
  unsigned major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  return {{"compiler", compiler},
          {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                        std::to_string(EIGEN_MINOR_VERSION)},
          {"hdf5", std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(release)},
          {"cholmod", core::cholmod_version()},
          {"blas", core::blas_version()},
          {"nlopt", nlopt_version},
          {"mpi", farm::mpi_library_version()},
          {"cuda", cuda_version}};
}

void write_run_provenance(hid_t file) {
  h5::write_attr(file, "command_line", command_line());
  h5::write_attr(file, "host", host_name());
  h5::write_attr(file, "libraries", library_versions().dump());
}

}  // namespace toughness::studies

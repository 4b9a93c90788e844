// Checks on an output path made before any work: it must not be a folder or an input file, and a
// campaign must not replace another campaign's results unless asked to.
#include <filesystem>
#include <string>

#include "campaign/h5.hpp"
#include "common.hpp"

namespace toughness::cli {

namespace fs = std::filesystem;
namespace h5 = toughness::studies::h5;

std::string output_conflict(const std::string& output, const std::string& input) {
  std::error_code ec;
  if (fs::is_directory(output, ec)) return output + ": is a directory; -o names the results file to write";
  if (fs::exists(output, ec) && fs::equivalent(output, input, ec))
    return output + ": is the input file; writing the results there would destroy it (choose another -o)";
  return "";
}

std::string campaign_conflict(const std::string& output, const std::string& campaign) {
  std::error_code ec;
  if (!fs::exists(output, ec)) return "";
  h5::Handle f = h5::try_open_file_read(output);
  const auto held = f.valid() ? h5::read_attr_string(f, "campaign") : std::nullopt;
  if (!held) return output + ": exists and is not a toughness results file";
  if (*held != campaign) return output + ": holds the results of campaign \"" + *held + "\", not \"" + campaign + "\"";
  return "";
}

}  // namespace toughness::cli

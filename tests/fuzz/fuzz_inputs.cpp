// libFuzzer target for the input readers: the bytes are the text of an input file, read as every
// command reads one (parse_json_text: nesting cap, repeated keys, NUL bytes), then validated as what
// `toughness validate` takes it for: a calibration file, a PD input, or a campaign manifest (whose
// materials entries are the schema of a lone material). An InputError is the expected answer to a bad
// input; any other exception, a crash or (with the sanitizers) undefined behaviour is a finding.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "calibration/spec.hpp"
#include "campaign/manifest.hpp"
#include "pd/pd_input.hpp"

namespace {

using toughness::studies::json;

/// True when a file name in a calibration file could leave the empty folder the fuzzer reads from
/// ("/dev/zero", "../x"): such names read files outside the input, which is no reader's fault.
bool leaves_folder(const json& doc) {
  for (const char* key : {"base", "reference"}) {
    if (!doc.contains(key)) continue;
    const json& v = doc[key];
    const json* name = v.is_string() ? &v : (v.is_object() && v.contains("file") ? &v["file"] : nullptr);
    if (name && name->is_string() && name->get<std::string>().find('/') != std::string::npos) return true;
  }
  return false;
}

const std::string& empty_folder() {
  static const std::string dir = [] {
    const auto d = std::filesystem::temp_directory_path() / "toughness-fuzz-empty";
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace st = toughness::studies;
  namespace cal = toughness::calibration;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const json doc = st::parse_json_text(text, "fuzz.json");
    if (cal::is_calibration(doc)) {
      if (!leaves_folder(doc)) cal::parse_calibration(doc, "fuzz.json", empty_folder());
    } else if (doc.is_object() && doc.contains("grid")) {
      st::parse_pd_input(doc, "fuzz.json");
    } else {
      // a small case cap keeps each input fast; the cap itself is checked before any case is made
      st::parse_manifest(text, "fuzz.json", 1000);
    }
  } catch (const st::InputError&) {
  }
  return 0;
}

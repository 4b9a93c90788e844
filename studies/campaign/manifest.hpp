#pragma once
// Campaign manifests: parse, validate (every error at once, before any work), expand sweeps into cases.
// The format is documented in docs/manifest.md.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "input/diagnostics.hpp"

namespace toughness::studies {

using json = nlohmann::json;

/// Version of the physics a case id is bound to: bump it when a change alters any result.
inline constexpr const char* kModelVersion = "brick-mortar/7";

struct CaseSpec {
  std::size_t index = 0;       ///< position in the expansion order
  std::string id;              ///< case_id(parameters)
  json parameters;             ///< resolved, SI: {"material": .., "specimen": .., "loading": .., "solver": ..}
  json swept;                  ///< {case pointer: value} of the swept parameters of this case
  double expected_cost = 0.0;  ///< for scheduling (analysis/fracture.hpp), from the validation's sizing
  std::string label() const;   ///< "material / specimen  key=value ..."
};

struct OutputOptions {
  bool store_fields = true;
  double field_window = 0.0;  ///< > 0: fields keep only what lies within this distance of a crack tip
};

/// The case with the largest estimated memory (case_size.hpp).
struct LargestCase {
  std::size_t index = 0;
  std::string label;
  double particles = 0.0, bytes = 0.0;
  std::string unit;  ///< "bricks", "segments" or "points"
};

struct Manifest {
  std::string file;
  std::string name;
  std::string description;
  json canonical;    ///< the manifest as given, keys sorted
  std::string hash;  ///< hash of canonical.dump()
  OutputOptions output;
  std::vector<std::string> swept_parameters;  ///< case pointers that vary across cases, in first-seen order
  std::size_t case_count = 0;                 ///< cases the manifest expands to
  std::vector<CaseSpec> cases;                ///< the cases (empty when only counted)
  LargestCase largest;                        ///< by estimated memory; bytes 0 when no case could be sized
  /// Options the manifest sets that some case does not use, each once: "POINTER: why (first case)".
  std::vector<std::string> warnings;
};

/// Largest input file read (64 MiB; a 200000-value sweep is about 5 MB).
inline constexpr std::size_t kMaxInputBytes = std::size_t{64} << 20;

/// The text of an input file, or an InputError worded alike for every input: "no such file", "a
/// directory", "a file that cannot be read (permission)", more than kMaxInputBytes.
std::string read_input_file(const std::string& path, const std::string& what = "a readable JSON file");

/// Most cases a manifest may expand to unless asked for more (`--allow-large`): a kept case costs about
/// 5 kB, so this bounds an expansion at about 500 MB (validation, which keeps none, at a fraction of it).
inline constexpr std::size_t kMaxCases = 100000;

/// Whether the expansion keeps the cases or only checks and counts them (`validate`: a million cases in
/// a few seconds and a few tens of MB).
enum class CaseList { keep, count };

/// Reads and validates `path`; throws InputError listing every problem (at most 100, then a count). A
/// manifest that expands to more than `max_cases` cases is refused after counting them, before any case
/// is made.
Manifest load_manifest(const std::string& path, std::size_t max_cases = kMaxCases, CaseList list = CaseList::keep);
/// Same from text; `file` names the source in messages.
Manifest parse_manifest(const std::string& text, const std::string& file, std::size_t max_cases = kMaxCases,
                        CaseList list = CaseList::keep);

/// Reads the materials of `path` for `homogenize`: either one material object (the schema of a
/// manifest's materials entry) or any JSON with a "materials" array (a manifest). Validated like a
/// manifest, sweeps refused; returns the resolved materials (SI), and in `pointers` (when given) the JSON
/// pointer of each ("" for a lone material). Throws InputError.
std::vector<json> load_materials(const std::string& path, std::vector<std::string>* pointers = nullptr);

/// 64-bit FNV-1a of `text` as 16 hex digits.
std::string hash_hex(const std::string& text);
/// Most values one "range" may generate (docs/manifest.md); more is a typo, not a campaign.
inline constexpr std::size_t kMaxRangeValues = 100000;

/// Deepest nesting of objects and arrays an input may have (docs/manifest.md).
inline constexpr std::size_t kMaxJsonDepth = 200;

/// JSON from text, or an InputError naming the file, line and column. Refuses nesting deeper than
/// kMaxJsonDepth and a key repeated within one object, each with its JSON pointer. Every input file
/// (manifests, materials, PD inputs, calibration files and their JSON data) is read through it.
json parse_json_text(const std::string& text, const std::string& file);
/// Case id: hash of the model version and the canonical resolved parameters.
std::string case_id(const json& parameters);

}  // namespace toughness::studies

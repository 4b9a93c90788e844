#include "campaign/merge.hpp"

#include <filesystem>
#include <limits>
#include <map>

#include "campaign/h5.hpp"
#include "campaign/manifest.hpp"

namespace toughness::studies {

namespace fs = std::filesystem;

namespace {

/// What identifies the campaign of a results file: its manifest and the model that computed it.
struct Provenance {
  std::string file, campaign, manifest, manifest_hash, manifest_file, model_version;
  std::vector<std::string> ids;  ///< the cases it holds
};

std::vector<std::string> case_ids(hid_t f) {
  std::vector<std::string> ids;
  if (!h5::exists(f, "cases")) return ids;
  h5::Handle cases = h5::open_group(f, "cases");
  H5G_info_t info;
  h5::check_status(H5Gget_info(cases, &info), "listing /cases");
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t n = H5Lget_name_by_idx(cases, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    std::string name(static_cast<std::size_t>(std::max<ssize_t>(n, 0)), '\0');
    H5Lget_name_by_idx(cases, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1, H5P_DEFAULT);
    ids.push_back(name);
  }
  return ids;
}

Provenance read_input(const std::string& file) {
  h5::QuietErrors quiet;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw MergeRefused(file + ": no such results file");
  h5::Handle f = h5::try_open_file_read(file);
  if (!f.valid()) throw MergeRefused(file + ": not an HDF5 file");
  Provenance p;
  p.file = file;
  auto attr = [&](const char* k) {
    const auto v = h5::read_attr_string(f, k);
    if (!v) throw MergeRefused(file + ": not a toughness results file (no " + k + ")");
    return *v;
  };
  p.campaign = attr("campaign");
  p.manifest = attr("manifest");
  p.manifest_hash = attr("manifest_hash");
  p.model_version = attr("model_version");
  p.manifest_file = h5::read_attr_string(f, "manifest_file").value_or("");
  p.ids = case_ids(f);
  return p;
}

void check_same_campaign(const Provenance& first, const Provenance& p) {
  if (p.model_version != first.model_version)
    throw MergeRefused(p.file + " was computed by model " + p.model_version + ", " + first.file + " by " +
                       first.model_version + ": results of different model versions are not comparable; run the " +
                       "older one again");
  if (p.manifest_hash != first.manifest_hash)
    throw MergeRefused(p.file + " holds results of another manifest (campaign \"" + p.campaign + "\", manifest " +
                       p.manifest_hash + ") than " + first.file + " (campaign \"" + first.campaign + "\", manifest " +
                       first.manifest_hash + ")");
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
}

/// Every case id in more than one input with other results there (the first file's copy against each
/// later one).
std::vector<MergeConflict> conflicts_among(const std::vector<Provenance>& in) {
  std::map<std::string, std::pair<std::string, std::string>> first;  // id -> (digest, file)
  std::vector<MergeConflict> out;
  for (const auto& p : in)
    for (const auto& id : p.ids) {
      const std::string d = results_digest(p.file, id);
      const auto [it, fresh] = first.emplace(id, std::pair{d, p.file});
      if (!fresh && it->second.first != d) out.push_back({id, it->second.second, p.file});
    }
  return out;
}

std::string conflict_message(const std::vector<MergeConflict>& c) {
  std::string s = std::to_string(c.size()) + " case" + (c.size() == 1 ? "" : "s") +
                  " hold different results in two inputs (run them again into one file, or merge without one "
                  "of the files):";
  for (std::size_t i = 0; i < c.size() && i < 20; ++i)
    s += "\n  case " + c[i].id + ": " + c[i].first_file + " and " + c[i].second_file;
  if (c.size() > 20) s += "\n  ... and " + std::to_string(c.size() - 20) + " more";
  return s;
}

/// An existing output must be a results file of the same campaign: it is merged into, never replaced.
void check_output(const std::string& output, const Provenance& first) {
  std::error_code ec;
  if (!fs::exists(output, ec)) return;
  if (fs::is_directory(output, ec)) throw MergeRefused(output + ": is a folder; -o names the merged results file");
  try {
    check_same_campaign(first, read_input(output));
  } catch (const MergeRefused& e) {
    throw MergeRefused(std::string(e.what()) + " (the output exists: merge into another -o, or remove it)");
  }
}

}  // namespace

MergeSummary merge_results(const std::vector<std::string>& inputs, const std::string& output) {
  if (inputs.empty()) throw MergeRefused("no results files to merge");
  std::vector<Provenance> in;
  for (const auto& file : inputs) {
    if (same_file(file, output)) throw MergeRefused(file + ": the output is one of the inputs; choose another -o");
    in.push_back(read_input(file));
    check_same_campaign(in.front(), in.back());
  }
  if (const auto c = conflicts_among(in); !c.empty()) throw MergeRefused(conflict_message(c));
  check_output(output, in.front());
  const Manifest m =
      parse_manifest(in.front().manifest, in.front().manifest_file, std::numeric_limits<std::size_t>::max());
  if (m.hash != in.front().manifest_hash)
    throw MergeRefused(in.front().file + ": its stored manifest does not reproduce its hash (" +
                       in.front().manifest_hash + " stored, " + m.hash + " now): written by another toolkit?");
  MergeSummary s;
  s.campaign = m.name;
  s.inputs = in.size();
  s.cases = m.cases.size();
  ResultStore store(output);
  std::vector<MergeConflict> with_output;
  for (const auto& p : in)
    for (const auto& id : p.ids) switch (store.import_case(p.file, id)) {
        case ImportOutcome::added:
          ++s.added;
          break;
        case ImportOutcome::identical:
          ++s.identical;
          break;
        case ImportOutcome::different:
          with_output.push_back({id, output, p.file});
          break;
      }
  if (!with_output.empty()) throw MergeRefused(conflict_message(with_output));
  s.counts = store.assemble(m);
  return s;
}

}  // namespace toughness::studies

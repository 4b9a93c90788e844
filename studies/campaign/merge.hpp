#pragma once
// `toughness merge`: the results files of shards (or of separate runs) of one manifest combined into one
// results file, the same as a single run of the manifest would write. Every input must hold results of
// the same manifest (by its hash) and model version; a case found in several inputs is kept once when
// its results are the same in all of them, and refused when they differ.
#include <stdexcept>
#include <string>
#include <vector>

#include "campaign/result_store.hpp"

namespace toughness::studies {

/// The inputs cannot be merged (not results files, other manifests or model versions, the output among
/// them, or one case with different results in two inputs); nothing was written.
class MergeRefused : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct MergeConflict {
  std::string id, first_file, second_file;
};

struct MergeSummary {
  std::string campaign;
  std::size_t inputs = 0, cases = 0;  ///< files merged; cases of the manifest
  std::size_t added = 0;              ///< cases copied into the output
  std::size_t identical = 0;          ///< cases met again with the same results (kept once)
  AssemblyCounts counts;              ///< of the assembled output
};

/// Merges `inputs` into the results file `output` (its parts folder `output`.parts holds every merged case,
/// so `toughness run` can resume into it; parts already there count as one more input). Throws
/// MergeRefused, with at most 20 conflicts listed and then a count: before writing anything when the
/// inputs disagree, before assembling the output when a part already in its folder does. WriteError
/// when the output cannot be written.
MergeSummary merge_results(const std::vector<std::string>& inputs, const std::string& output);

}  // namespace toughness::studies

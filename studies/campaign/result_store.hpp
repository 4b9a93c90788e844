#pragma once
// The results file of ARCHITECTURE.md section 5, written crash-safely.
//
// Every finished case is first written to its own small HDF5 file, <results>.parts/<id>.h5, under a
// temporary name that is renamed into place once complete: a case is on disk completely or not at all.
// The results file itself is assembled from those parts into a temporary file and renamed over the old
// one, so a reader (or a crash) only ever sees a complete, valid results file. Resume reads the parts.
#include <hdf5.h>

#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/case_result.hpp"
#include "campaign/manifest.hpp"

namespace toughness::studies {

/// Another process holds the results store (its lock file is locked).
class StoreBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A write to the results store failed (disk full, quota, I/O error); what was stored before is intact.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An exclusive advisory lock (flock) on <results>.lock, held for the life of the object, so that two
/// processes never write one store. The lock file records the holder's pid for the message and is left
/// in place: removing it would let a third process lock a file the second one no longer sees.
class StoreLock {
 public:
  /// Throws StoreBusy when another process holds the lock, WriteError when the lock file cannot be made.
  explicit StoreLock(const std::string& results_path);
  ~StoreLock();
  StoreLock(const StoreLock&) = delete;
  StoreLock& operator=(const StoreLock&) = delete;

 private:
  int fd_ = -1;
};

/// What importing a case from another results file did: added its part, or found one already there with
/// the same results (identical) or other results (different).
enum class ImportOutcome { added, identical, different };

struct AssemblyCounts {
  std::size_t done = 0, failed = 0, missing = 0;
};

class ResultStore {
 public:
  /// Locks the store (StoreLock), prepares <path>.parts/ and removes temporary files a crash may have left.
  explicit ResultStore(std::string path);

  const std::string& path() const { return path_; }
  std::string parts_dir() const { return path_ + ".parts"; }

  /// Status ("done" or "failed") of every case with a complete part on disk, by id.
  std::map<std::string, std::string> recorded() const;
  /// Writes one case's part. Thread-safe.
  void write(const CaseResult& result);
  /// One recorded case read back from its part: id, status, message, parameters, summary, units and the
  /// load-path curves (no fields). Empty when the case has no complete part. Thread-safe.
  std::optional<CaseResult> read_part(const std::string& id) const;
  /// Removes a case's part (for --force and retries).
  void forget(const std::string& id);
  /// Copies case `id` of the results file `results_file` (its /cases/<id> group, which holds the case's
  /// part whole) into this store as its part, unless a part is already there; then compares the two by
  /// their results (results_digest). Throws when the copy does not verify. Thread-safe.
  ImportOutcome import_case(const std::string& results_file, const std::string& id);
  /// Rebuilds the results file from the parts of `manifest`'s cases, in manifest order. Thread-safe.
  AssemblyCounts assemble(const Manifest& manifest);

 private:
  std::string path_;
  StoreLock lock_;
  mutable std::mutex mutex_;
};

/// Flushes a written file to disk before it is renamed into place. Throws WriteError when it cannot.
void fsync_path(const std::string& path);

/// Throws WriteError when a file of `bytes` cannot be written at `path`: less free space on its file
/// system, or a smaller file size limit (RLIMIT_FSIZE, ulimit -f).
void check_room(const std::string& path, std::uintmax_t bytes);

/// Writes the HDF5 file `path` so that it is complete or absent: `fill` writes into `tmp` (a copy of
/// `copy_of` when given, else a new file), which is flushed, closed and fsynced with every status
/// checked and then renamed over `path`. On any failure `tmp` is removed, `path` is left as it was and
/// WriteError says why (with the system's reason when it is a full disk, a size limit or an I/O error).
void write_file_atomically(const std::string& path, const std::string& tmp, const std::function<void(hid_t)>& fill,
                           const std::string& copy_of = "");

/// The digest of case `id`'s results in a results file: everything it stores but what differs between two
/// runs of the case (wall time, solver statistics, toolkit version).
std::string results_digest(const std::string& results_file, const std::string& id);

/// /summary of a results file as one JSON object per row (column name -> value).
nlohmann::json read_summary(const std::string& results_path);
/// Root attributes of a results file (provenance).
nlohmann::json read_provenance(const std::string& results_path);
/// One case: attributes (parameters, status, summary, solver stats) and the names of its datasets.
nlohmann::json read_case(const std::string& results_path, const std::string& id);

}  // namespace toughness::studies

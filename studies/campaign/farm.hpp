#pragma once
// The MPI task farm: `mpirun -np N toughness run` (and `calibrate`) with rank 0 as the only reader of the
// inputs and the only writer of the result store, and the other ranks as case solvers.
//
// Rank 0 runs the ordinary campaign runner (or calibration) with one slot per case that can run at once
// anywhere: its own slots solve in the runner's threads, a remote slot sends the case to its rank and
// waits for the result. So scheduling (largest first), resume, --force, --retry-failed, progress, ETA,
// interrupts and exit codes are the same code as without MPI. One communication thread per rank makes
// every MPI call (MPI_THREAD_SERIALIZED) and sleeps while there is nothing to do, so that waiting never
// takes a core from the solvers. Results travel to rank 0 as messages (campaign/case_wire.hpp) rather than
// as part files on a shared file system: no shared file system is needed, rank 0 keeps its single-writer
// store lock, and a result is in the store exactly when a single-process run would have put it there.
//
// A rank that dies takes the job down (the launcher ends every rank); the cases finished before are in
// the store, and the next run solves the rest.
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "campaign/runner.hpp"

namespace toughness::studies::farm {

/// The environment's MPI launcher (Open MPI's mpirun, or a PMI/PMIx launcher such as srun) started this
/// process as one of `launched_size()` ranks (1 when there is no launcher).
int launched_size();

/// True when this build has the task farm (TOUGHNESS_ENABLE_MPI).
bool available();

/// The MPI library's version line (MPI_Get_library_version); "" in a build without MPI.
std::string mpi_library_version();

/// What the farm did, for the end of a run: the cases solved on other ranks and the mean time each spent
/// outside its solve (sending, queueing, receiving).
struct FarmStats {
  int ranks = 1, slots = 0, remote_slots = 0;
  std::size_t remote_cases = 0;
  double overhead_seconds = 0.0;  ///< summed over the remote cases
  double result_bytes = 0.0;      ///< the results' messages, summed
};

/// Where rank 0's runner has its cases solved: its own slots and every other rank's.
class CaseFarm {
 public:
  virtual ~CaseFarm() = default;
  virtual int slots() const = 0;  ///< local and remote slots together
  /// Sends the other ranks the context their case function is built from (CaseFunctionFactory).
  virtual void start(const nlohmann::json& context) = 0;
  /// The case function of the runner: solves locally with `local` while a local slot is free, otherwise
  /// on a free remote slot. Call it from at most slots() threads at once.
  virtual CaseFunction solver(CaseFunction local) = 0;
  virtual FarmStats stats() const = 0;
};

/// Builds a rank's case function from the context rank 0 sent.
using CaseFunctionFactory = std::function<CaseFunction(const nlohmann::json& context)>;

/// A command as rank 0 runs it: with the farm, or with nullptr when there is no launcher. Returns the
/// exit code, which the other ranks end with too.
using FarmCommand = std::function<int(CaseFarm* farm)>;

/// Runs `rank0` alone when no launcher started several ranks; otherwise as a task farm: MPI is
/// initialised, rank 0 runs `rank0` with `jobs` slots of its own (0: one per available thread), and every
/// other rank offers `jobs` slots and solves the cases it is sent with the function `make` builds. Throws
/// std::runtime_error when several ranks were launched but this build has no MPI.
int run_as_farm(int jobs, const CaseFunctionFactory& make, const FarmCommand& rank0);

}  // namespace toughness::studies::farm

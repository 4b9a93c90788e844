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

/// MPI for the life of the object: MPI_Init_thread at construction, MPI_Finalize at destruction.
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

/// What the farm did, for the end of a run: the cases solved on other ranks and the mean time each spent
/// outside its solve (sending, queueing, receiving).
struct FarmStats {
  int ranks = 1, slots = 0, remote_slots = 0;
  std::size_t remote_cases = 0;
  double overhead_seconds = 0.0;  ///< summed over the remote cases
  double result_bytes = 0.0;      ///< the results' messages, summed
};

/// Rank 0's side. Construction collects every other rank's slot count; start() sends them the context
/// their case function is built from; finish() (or the destructor) tells them to stop with an exit code.
class Dispatcher {
 public:
  Dispatcher(Session& session, int local_slots);
  ~Dispatcher();
  Dispatcher(const Dispatcher&) = delete;
  Dispatcher& operator=(const Dispatcher&) = delete;

  int slots() const;  ///< local and remote slots together
  void start(const nlohmann::json& context);
  /// The case function of the runner: solves locally with `local` while a local slot is free, otherwise
  /// on a free remote slot. Call it from at most slots() threads at once.
  CaseFunction solver(CaseFunction local);
  void finish(int exit_code);
  FarmStats stats() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Builds a rank's case function from the context rank 0 sent.
using CaseFunctionFactory = std::function<CaseFunction(const nlohmann::json& context)>;

/// A rank other than 0: offers `slots` slots (0: one per available thread), solves the cases it is sent
/// with the function `make` builds, and returns the exit code rank 0 finishes with.
int serve(Session& session, int slots, const CaseFunctionFactory& make);

}  // namespace toughness::studies::farm

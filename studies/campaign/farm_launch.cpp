// The part of the task farm that every build has: whether a launcher started this process as one of
// several ranks, and whether this build can serve them (campaign/farm.hpp); without MPI, run_as_farm
// runs the command alone and refuses several ranks.
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "campaign/farm.hpp"

namespace toughness::studies::farm {

namespace {

int env_int(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : 0;
}

}  // namespace

int launched_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const int n = env_int(name); n > 0) return n;
  if (std::getenv("PMIX_RANK"))  // srun --mpi=pmix
    if (const int n = env_int("SLURM_STEP_NUM_TASKS"); n > 0) return n;
  return 1;
}

bool available() { return TOUGHNESS_HAVE_MPI != 0; }

#if !TOUGHNESS_HAVE_MPI
std::string mpi_library_version() { return ""; }

int run_as_farm(int, const CaseFunctionFactory&, const FarmCommand& rank0) {
  if (launched_size() <= 1) return rank0(nullptr);
  throw std::runtime_error("started as one of " + std::to_string(launched_size()) +
                           " MPI ranks, but this toughness was built without MPI (TOUGHNESS_ENABLE_MPI needs an MPI "
                           "library, Debian: libopenmpi-dev): every rank would do the whole work. Rebuild with "
                           "MPI, or run separate processes with --shard i/N and combine them with toughness merge");
}
#endif

}  // namespace toughness::studies::farm

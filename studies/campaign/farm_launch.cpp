// The part of the task farm that every build has: whether a launcher started this process as one of
// several ranks, and whether this build can serve them (campaign/farm.hpp).
#include <cstdlib>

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

}  // namespace toughness::studies::farm

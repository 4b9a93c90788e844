#include "exec.hpp"

#include <omp.h>

namespace toughness::core {

int available_threads() {
  const int n = omp_get_max_threads();
  return n > 0 ? n : 1;
}

int host_threads(const Exec& exec) { return exec.threads > 0 ? exec.threads : available_threads(); }

}  // namespace toughness::core

#include "wait_policy.hpp"

#include <cstdlib>
#include <unistd.h>

namespace mcdem::io {

void choose_wait_policy(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  if (setenv("OMP_WAIT_POLICY", "passive", 1) != 0) return;
  execv("/proc/self/exe", argv);
}

} // namespace mcdem::io

#pragma once
// The most resident memory the process has held so far [bytes], for the memory per grain a run
// reports and the benchmark that measures it.
#include <cstddef>
#include <sys/resource.h>

namespace mcdem {

inline std::size_t peak_resident_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<std::size_t>(usage.ru_maxrss) * 1024; // Linux counts kibibytes
}

} // namespace mcdem

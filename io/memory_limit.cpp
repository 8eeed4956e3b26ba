#include "memory_limit.hpp"

#include "particle_records.hpp"

#include <fmt/format.h>

#include <sys/resource.h>

#include <fstream>
#include <sstream>

namespace mcdem::io {

std::optional<MemoryLimit> memory_limit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    return MemoryLimit{static_cast<double>(limit.rlim_cur),
                       "the address-space limit of the process (ulimit -v)"};
  std::ifstream meminfo("/proc/meminfo");
  std::string line;
  while (std::getline(meminfo, line)) {
    std::istringstream fields(line);
    std::string key;
    double kibibytes = 0.0;
    if (fields >> key >> kibibytes && key == "MemAvailable:")
      return MemoryLimit{kibibytes * 1024.0,
                         "the memory available (MemAvailable in /proc/meminfo)"};
  }
  return std::nullopt;
}

double least_run_bytes_per_grain() {
  // Particles holds 18 arrays of doubles (position, velocity, spin, force, torque, radius and the
  // inverse mass and inertia) and 2 of 32-bit integers (material, tag). Two copies exist at the
  // start, the scene's and the engine's, next to the records read from the input and a row
  // offset per grain in each half of the neighbour list. Arrays added to Particles later only
  // make this a looser lower bound.
  constexpr double particle_bytes = 18.0 * sizeof(double) + 2.0 * sizeof(std::uint32_t);
  return 2.0 * particle_bytes + sizeof(ParticleRecord) + 2.0 * sizeof(std::uint32_t);
}

std::string describe_gibibytes(double bytes) {
  return fmt::format("{:.3g} GiB", bytes / (1024.0 * 1024.0 * 1024.0));
}

std::string describe_memory_limit() {
  const auto limit = memory_limit();
  return limit ? fmt::format("{} is {}", limit->source, describe_gibibytes(limit->bytes))
               : std::string("no limit could be read");
}

std::optional<std::string> memory_refusal(double needed, std::string_view what) {
  const auto limit = memory_limit();
  if (!limit || needed <= limit->bytes) return std::nullopt;
  return fmt::format("{} needs at least {}, more than the {} of {}", what,
                     describe_gibibytes(needed), describe_gibibytes(limit->bytes), limit->source);
}

} // namespace mcdem::io

#pragma once
// Thrown when the state stops being physical: a non-finite value, or a grain that crosses more
// than a fraction of its radius in one step (it would tunnel through its partners). The message
// names the step, the time, the grain and its neighbours, for the run to report before it stops.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcdem {

class BlowUp : public std::runtime_error {
public:
  BlowUp(std::uint64_t step, double time, std::uint32_t grain,
         std::vector<std::uint32_t> neighbours, const std::string& what);
  std::uint64_t step;
  double time;
  std::uint32_t grain;                   // tag
  std::vector<std::uint32_t> neighbours; // tags
};

} // namespace mcdem

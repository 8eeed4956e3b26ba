#include "blow_up.hpp"

namespace mcdem {

namespace {
std::string describe(std::uint64_t step, double time, std::uint32_t grain,
                     const std::vector<std::uint32_t>& neighbours, const std::string& what) {
  std::string s = "unstable at step " + std::to_string(step) + " (t = " + std::to_string(time) +
                  " s): grain " + std::to_string(grain) + " " + what + "; its neighbours:";
  if (neighbours.empty()) s += " none";
  for (auto n : neighbours)
    s += " " + std::to_string(n);
  return s;
}
} // namespace

BlowUp::BlowUp(std::uint64_t step_, double time_, std::uint32_t grain_,
               std::vector<std::uint32_t> neighbours_, const std::string& what)
    : std::runtime_error(describe(step_, time_, grain_, neighbours_, what)), step(step_),
      time(time_), grain(grain_), neighbours(std::move(neighbours_)) {}

} // namespace mcdem

#include "kernel/wall_loads.hpp"

namespace mcdem {

void WallLoads::total(std::vector<Wall>& walls) const {
  const std::size_t blocks = walls_ == 0 ? 0 : partial_.size() / walls_;
  for (std::size_t w = 0; w < walls_; ++w) {
    Load sum;
    for (std::size_t b = 0; b < blocks; ++b) {
      sum.force += partial_[b * walls_ + w].force;
      sum.torque += partial_[b * walls_ + w].torque;
    }
    walls[w].force = sum.force, walls[w].torque = sum.torque;
  }
}

} // namespace mcdem

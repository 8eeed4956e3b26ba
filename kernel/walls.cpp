#include "walls.hpp"

#include <algorithm>
#include <stdexcept>

namespace mcdem {

WallMotion WallMotion::constant_velocity(Vec3 velocity) {
  WallMotion m;
  m.kind_ = Kind::constant_velocity;
  m.velocity_ = velocity;
  return m;
}

WallMotion WallMotion::program(std::vector<double> times, std::vector<Vec3> displacements) {
  if (times.size() != displacements.size() || times.size() < 2)
    throw std::invalid_argument("a wall program needs at least two (time, displacement) knots");
  if (!std::is_sorted(times.begin(), times.end()) ||
      std::adjacent_find(times.begin(), times.end()) != times.end())
    throw std::invalid_argument("a wall program's times must increase strictly");
  WallMotion m;
  m.kind_ = Kind::program;
  m.times_ = std::move(times);
  m.displacements_ = std::move(displacements);
  return m;
}

Vec3 WallMotion::displacement(double time) const {
  switch (kind_) {
  case Kind::fixed:
    return {};
  case Kind::constant_velocity:
    return time * velocity_;
  case Kind::program:
    break;
  }
  if (time <= times_.front()) return displacements_.front();
  if (time >= times_.back()) return displacements_.back();
  const auto upper = std::upper_bound(times_.begin(), times_.end(), time);
  const std::size_t k = static_cast<std::size_t>(upper - times_.begin());
  const double fraction = (time - times_[k - 1]) / (times_[k] - times_[k - 1]);
  return displacements_[k - 1] + fraction * (displacements_[k] - displacements_[k - 1]);
}

Vec3 WallMotion::velocity(double time) const {
  switch (kind_) {
  case Kind::fixed:
    return {};
  case Kind::constant_velocity:
    return velocity_;
  case Kind::program:
    break;
  }
  if (time < times_.front() || time >= times_.back()) return {};
  const auto upper = std::upper_bound(times_.begin(), times_.end(), time);
  const std::size_t k = static_cast<std::size_t>(upper - times_.begin());
  return (1.0 / (times_[k] - times_[k - 1])) * (displacements_[k] - displacements_[k - 1]);
}

void Wall::move_to(double time) {
  point = initial_point + motion.displacement(time);
  velocity = motion.velocity(time);
}

} // namespace mcdem

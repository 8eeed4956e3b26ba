#pragma once
// Rigid planes with a prescribed translation. A wall's normal points into the region the grains
// fill, so a grain at signed distance h = (x − point)·normal overlaps it by r − h.
#include "vec3.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace mcdem {

// Displacement from the wall's initial point as a function of time: fixed, a constant
// velocity, or a piecewise-linear program through (time, displacement) knots that holds its
// last displacement after the last knot.
class WallMotion {
public:
  static WallMotion fixed() { return {}; }
  static WallMotion constant_velocity(Vec3 velocity);
  static WallMotion program(std::vector<double> times, std::vector<Vec3> displacements);

  Vec3 displacement(double time) const;
  Vec3 velocity(double time) const;
  bool moves() const { return kind_ != Kind::fixed; }

private:
  enum class Kind { fixed, constant_velocity, program };
  Kind kind_ = Kind::fixed;
  Vec3 velocity_;
  std::vector<double> times_;
  std::vector<Vec3> displacements_;
};

struct Wall {
  std::string name;
  Vec3 initial_point;
  Vec3 normal; // unit, into the grains' side
  std::uint32_t material = 0;
  WallMotion motion;

  Vec3 point;    // at the current time
  Vec3 velocity; // at the current time
  Vec3 force;    // exerted by the grains on the wall, last evaluation
  Vec3 torque;   // of that force about the current point

  void move_to(double time);
  double signed_distance(const Vec3& position) const { return dot(position - point, normal); }
};

} // namespace mcdem

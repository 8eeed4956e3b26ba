#pragma once
// Where each point of a measured curve lies on the curve a scene makes. The scene's curve has a
// row per probe row (steps 0, output.every, 2·output.every, …, and the last), at which its wall
// has the displacement its prescribed motion gives, the same for every run of a fit; the force
// at a measured point is interpolated linearly between the two rows around it.
#include "io/fit/measured_curve.hpp"
#include "io/scene/scene.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace mcdem::io {

enum class Abscissa { displacement, time };
enum class Branch { loading, unloading, all };

std::string_view to_string(Abscissa abscissa);
std::string_view to_string(Branch branch);

// The wall's displacement along its normal, from where it starts (positive into the grains), and
// the time, at each row of the scene's curve.
struct ModelPath {
  std::vector<std::uint64_t> steps;
  std::vector<double> time;
  std::vector<double> displacement;
};

// The path of the wall `wall` of the scene; throws InputError, naming --wall, for a wall whose
// path the run decides (a servo, or stages that may give it one).
ModelPath model_path(const Scene& scene, std::size_t wall);

// The force the grains exert on a wall, along −normal: positive when they push it back.
double wall_push(const Wall& wall);

// A measured point used by the fit, between rows `row` and `row + 1` of the scene's curve at
// `weight` of the way (row + 1 is never read at weight 0).
struct MatchedPoint {
  std::size_t point = 0; // in MeasuredCurve::points
  std::size_t row = 0;
  double weight = 0.0;
};

// The fit needs more points than it has parameters, and a few more to tell a misfit from noise.
inline constexpr std::size_t least_curve_points = 3;

// Matches the measured points on the branch with the scene's curve: with the displacement as the
// abscissa, the k-th monotonic part of the file with the k-th of the scene (`all`), or the file,
// which must then increase (`loading`) or decrease (`unloading`) from row to row, with the
// scene's first part of that direction; with the time, every point whose time lies in a part of
// that direction. Throws InputError naming the file and line of a point that does not fit, and
// for fewer than least_curve_points points.
std::vector<MatchedPoint> match_curve(const MeasuredCurve& curve, const ModelPath& path,
                                      Abscissa abscissa, Branch branch);

// The scene's force at each matched point, from the force at each row.
std::vector<double> model_forces(const std::vector<MatchedPoint>& matched,
                                 const std::vector<double>& row_forces);

} // namespace mcdem::io

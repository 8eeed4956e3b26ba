#include "io/fit/curve_match.hpp"

#include "io/files/input_error.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace mcdem::io {

namespace {

// A monotonic part of a curve: rows first to last, the displacement rising (+1) or falling (−1).
struct Part {
  std::size_t first = 0, last = 0;
  int direction = 0;
};

int direction_of(double from, double to) {
  return to > from ? 1 : to < from ? -1 : 0;
}

const char* branch_word(int direction) {
  return direction > 0 ? "loading" : "unloading";
}

// The scene's parts; rows where the wall stands still belong to none.
std::vector<Part> parts_of(const std::vector<double>& x) {
  std::vector<Part> parts;
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    const int d = direction_of(x[k], x[k + 1]);
    if (d == 0) continue;
    if (!parts.empty() && parts.back().direction == d && parts.back().last == k)
      parts.back().last = k + 1;
    else
      parts.push_back({k, k + 1, d});
  }
  return parts;
}

[[noreturn]] void fail_at(const MeasuredCurve& curve, std::size_t point, std::string_view what) {
  fail_at_line(curve.file, curve.points[point].line, what);
}

// The row k of `part` with x between x[k] and x[k + 1], and how far along; `value` lies in the
// part's range.
MatchedPoint locate(const std::vector<double>& x, const Part& part, std::size_t point,
                    double value) {
  for (std::size_t k = part.first; k < part.last; ++k) {
    const double lo = std::min(x[k], x[k + 1]), hi = std::max(x[k], x[k + 1]);
    if (value < lo || value > hi) continue;
    if (value == x[k]) return {point, k, 0.0};
    return {point, k, (value - x[k]) / (x[k + 1] - x[k])};
  }
  return {point, part.last - 1, 1.0}; // the last row itself
}

void require_within(const MeasuredCurve& curve, std::size_t point, const std::vector<double>& x,
                    const Part& part, std::string_view what) {
  const double lo = std::min(x[part.first], x[part.last]);
  const double hi = std::max(x[part.first], x[part.last]);
  const double value = curve.points[point].abscissa;
  if (value < lo || value > hi)
    fail_at(curve, point,
            fmt::format("{} {:.6g} lies outside the scene's {}, from {:.6g} to {:.6g}", what, value,
                        what == "time" ? "run" : branch_word(part.direction), lo, hi));
}

std::vector<MatchedPoint> match_displacement(const MeasuredCurve& curve, const ModelPath& path,
                                             Branch branch) {
  const std::vector<double>& x = path.displacement;
  const std::vector<Part> scene_parts = parts_of(x);
  const auto& points = curve.points;
  // The file's parts: a point that turns the direction closes its part.
  std::vector<Part> file_parts;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const int d = direction_of(points[i].abscissa, points[i + 1].abscissa);
    if (d == 0)
      fail_at(curve, i + 1,
              fmt::format("displacement {:.6g} repeats that of line {}: along a branch the "
                          "displacement must change from row to row",
                          points[i + 1].abscissa, points[i].line));
    if (branch != Branch::all && d != (branch == Branch::loading ? 1 : -1))
      fail_at(curve, i + 1,
              fmt::format("displacement {:.6g} {} the {:.6g} of line {}: on the {} branch it must "
                          "{} from row to row",
                          points[i + 1].abscissa, d > 0 ? "is above" : "is below",
                          points[i].abscissa, points[i].line, to_string(branch),
                          branch == Branch::loading ? "increase" : "decrease"));
    if (file_parts.empty())
      file_parts.push_back({0, i + 1, d});
    else if (file_parts.back().direction == d)
      file_parts.back().last = i + 1;
    else
      file_parts.push_back({i + 1, i + 1, d});
  }
  std::vector<MatchedPoint> matched;
  std::size_t next_scene_part = 0;
  for (const Part& part : file_parts) {
    // `all` takes the scene's parts in order; a branch, the first of its direction.
    std::size_t s = next_scene_part;
    if (branch != Branch::all)
      while (s < scene_parts.size() && scene_parts[s].direction != part.direction)
        ++s;
    if (s >= scene_parts.size())
      fail_at(curve, part.first,
              branch == Branch::all
                  ? fmt::format("the file's part from this line on has no counterpart: the "
                                "scene's wall makes only {} monotonic parts",
                                scene_parts.size())
                  : fmt::format("the scene's wall has no {} branch: it never moves {} the grains",
                                branch_word(part.direction),
                                part.direction > 0 ? "into" : "back from"));
    if (scene_parts[s].direction != part.direction)
      fail_at(curve, part.first,
              fmt::format("the file's part from this line on is {}, the scene's part {} of its "
                          "wall is {}",
                          branch_word(part.direction), s + 1,
                          branch_word(scene_parts[s].direction)));
    next_scene_part = s + 1;
    for (std::size_t i = part.first; i <= part.last; ++i) {
      require_within(curve, i, x, scene_parts[s], "displacement");
      matched.push_back(locate(x, scene_parts[s], i, points[i].abscissa));
    }
  }
  return matched;
}

std::vector<MatchedPoint> match_time(const MeasuredCurve& curve, const ModelPath& path,
                                     Branch branch) {
  const std::vector<double>& t = path.time;
  const Part run{0, t.size() - 1, 1};
  std::vector<Part> kept = parts_of(path.displacement);
  std::erase_if(kept, [&](const Part& p) {
    return branch != Branch::all && p.direction != (branch == Branch::loading ? 1 : -1);
  });
  std::vector<MatchedPoint> matched;
  for (std::size_t i = 0; i < curve.points.size(); ++i) {
    const double time = curve.points[i].abscissa;
    if (i > 0 && !(time > curve.points[i - 1].abscissa))
      fail_at(curve, i,
              fmt::format("time {:.6g} does not follow the {:.6g} of line {}: the times must "
                          "increase from row to row",
                          time, curve.points[i - 1].abscissa, curve.points[i - 1].line));
    require_within(curve, i, t, run, "time");
    const bool on_branch = branch == Branch::all || std::ranges::any_of(kept, [&](const Part& p) {
                             return time >= t[p.first] && time <= t[p.last];
                           });
    if (on_branch) matched.push_back(locate(t, run, i, time));
  }
  return matched;
}

} // namespace

std::string_view to_string(Abscissa abscissa) {
  return abscissa == Abscissa::time ? "time" : "displacement";
}

std::string_view to_string(Branch branch) {
  return branch == Branch::loading ? "loading" : branch == Branch::unloading ? "unloading" : "all";
}

ModelPath model_path(const Scene& scene, std::size_t wall_index) {
  const Wall& wall = scene.setup.walls[wall_index];
  if (wall.servo)
    throw InputError(fmt::format("--wall {}: a servo wall goes where its load takes it, so its "
                                 "path is not the same from run to run; the fit needs a wall "
                                 "that is fixed or follows a prescribed motion",
                                 wall.name));
  if (!scene.setup.stages.empty())
    throw InputError(fmt::format("--wall {}: {} has [[stages]], which may change how the walls "
                                 "move; the fit needs a scene whose walls follow one prescribed "
                                 "motion",
                                 wall.name, scene.file.string()));
  ModelPath path;
  const std::uint64_t every = scene.output.every;
  for (std::uint64_t step = 0;; step = std::min(step + every, scene.steps)) {
    // The time and the wall's point as the run computes them, to the bit.
    const double time = static_cast<double>(step) * scene.setup.dt;
    const Vec3 point = wall.initial_point + wall.motion.displacement(time);
    path.steps.push_back(step);
    path.time.push_back(time);
    path.displacement.push_back(dot(point - wall.initial_point, wall.normal));
    if (step == scene.steps) break;
  }
  return path;
}

double wall_push(const Wall& wall) {
  return -dot(wall.force, wall.normal);
}

std::vector<MatchedPoint> match_curve(const MeasuredCurve& curve, const ModelPath& path,
                                      Abscissa abscissa, Branch branch) {
  const auto too_few = [&](std::size_t count, std::string_view where) {
    fail_at_line(curve.file, 0,
                 fmt::format("{} {} point{}; the fit needs at least {}", where, count,
                             count == 1 ? "" : "s", least_curve_points));
  };
  if (curve.points.size() < least_curve_points) too_few(curve.points.size(), "the file holds");
  std::vector<MatchedPoint> matched = abscissa == Abscissa::time
                                          ? match_time(curve, path, branch)
                                          : match_displacement(curve, path, branch);
  if (matched.size() < least_curve_points)
    too_few(matched.size(), fmt::format("the scene's {} branch holds", to_string(branch)).c_str());
  return matched;
}

std::vector<double> model_forces(const std::vector<MatchedPoint>& matched,
                                 const std::vector<double>& row_forces) {
  std::vector<double> forces;
  forces.reserve(matched.size());
  for (const MatchedPoint& m : matched)
    forces.push_back(m.weight == 0.0 ? row_forces[m.row]
                                     : row_forces[m.row] +
                                           m.weight * (row_forces[m.row + 1] - row_forces[m.row]));
  return forces;
}

} // namespace mcdem::io

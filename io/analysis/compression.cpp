#include "io/analysis/compression.hpp"

#include "io/analysis/least_squares.hpp"
#include "io/files/input_error.hpp"
#include "io/files/input_file.hpp"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string_view>

namespace mcdem::io {

namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t from = 0;
  while (true) {
    const std::size_t comma = line.find(',', from);
    out.push_back(line.substr(from, comma - from));
    if (comma == std::string_view::npos) return out;
    from = comma + 1;
  }
}

// A probes file is a few hundred bytes a row; a file far larger than any run writes is refused
// before it is read.
constexpr std::uintmax_t most_probes_bytes = std::uintmax_t{1} << 34;

} // namespace

PlateSeries read_plate_probes(const std::filesystem::path& file, const std::string& wall) {
  require_regular_file(file, "probes file", most_probes_bytes);
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line) || line.rfind("step,time", 0) != 0)
    fail_at_line(file, 1, "the header does not start with step,time; it is not a probes.csv");
  const std::vector<std::string_view> header = split(line);
  std::array<std::size_t, 6> column{};
  const char* names[6] = {"x", "y", "z", "fx", "fy", "fz"};
  for (std::size_t c = 0; c < 6; ++c) {
    const std::string name = fmt::format("wall.{}.{}", wall, names[c]);
    std::size_t at = 0;
    while (at < header.size() && header[at] != name)
      ++at;
    if (at == header.size()) return {};
    column[c] = at;
  }
  PlateSeries series;
  series.source = file;
  for (std::size_t line_number = 2; std::getline(in, line); ++line_number) {
    if (line.empty()) continue;
    const std::vector<std::string_view> cells = split(line);
    if (cells.size() != header.size())
      fail_at_line(
          file, line_number,
          fmt::format("the row has {} columns, the header {}", cells.size(), header.size()));
    std::uint64_t step = 0;
    const auto [end, error] =
        std::from_chars(cells[0].data(), cells[0].data() + cells[0].size(), step);
    if (error != std::errc{} || end != cells[0].data() + cells[0].size())
      fail_at_line(file, line_number,
                   fmt::format("step is {}; it must be a whole number", cells[0]));
    std::array<double, 6> value{};
    for (std::size_t c = 0; c < 6; ++c) {
      const std::string_view cell = cells[column[c]];
      const auto [stop, failed] = std::from_chars(cell.data(), cell.data() + cell.size(), value[c]);
      if (failed != std::errc{} || stop != cell.data() + cell.size() || !std::isfinite(value[c]))
        fail_at_line(
            file, line_number,
            fmt::format("column {} is {}; it must be a finite number", header[column[c]], cell));
    }
    series.step.push_back(step);
    series.point.push_back({value[0], value[1], value[2]});
    series.force.push_back({value[3], value[4], value[5]});
  }
  return series;
}

double Compression::advance(const Vec3& normal, const Vec3& point) const {
  return dot(normal, point - reference);
}

Compression fit_compression(const PlateSeries& series, const Vec3& normal) {
  Compression c;
  const std::size_t rows = series.step.size();
  std::size_t first = 0;
  while (first < rows && !(-dot(normal, series.force[first]) > 0.0))
    ++first;
  if (first == rows) return c;
  c.touched = true;
  c.first_contact_step = series.step[first];
  c.reference = series.point[first == 0 ? 0 : first - 1];
  std::size_t turn = first;
  while (turn + 1 < rows &&
         c.advance(normal, series.point[turn + 1]) >= c.advance(normal, series.point[turn]))
    ++turn;
  c.turning_step = series.step[turn];
  c.largest_advance = c.advance(normal, series.point[turn]);
  std::vector<double> log_advance, log_force;
  for (std::size_t k = first; k <= turn; ++k) {
    const double delta = c.advance(normal, series.point[k]), f = -dot(normal, series.force[k]);
    if (!(delta > 0.0) || !(f > 0.0)) continue;
    log_advance.push_back(std::log(delta));
    log_force.push_back(std::log(f));
  }
  const LineFit fit = fit_line(log_advance, log_force);
  c.rows = fit.points;
  c.beta = fit.slope;
  c.prefactor = std::exp(fit.intercept);
  return c;
}

} // namespace mcdem::io

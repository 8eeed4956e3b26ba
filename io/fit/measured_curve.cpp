#include "io/fit/measured_curve.hpp"

#include "io/files/input_error.hpp"
#include "io/files/input_file.hpp"
#include "io/particles/number_text.hpp"
#include "io/particles/text_lines.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <fstream>

namespace mcdem::io {

MeasuredCurve read_measured_curve(const std::filesystem::path& file) {
  require_regular_file(file, "curve file", most_curve_bytes);
  std::ifstream in(file);
  if (!in) fail_at_line(file, 0, "cannot open the curve file");
  MeasuredCurve curve{file, {}};
  constexpr std::array<const char*, 2> column_names{"abscissa", "force"};
  std::size_t line_number = 0;
  bool first_row = true;
  std::string raw;
  while (std::getline(in, raw)) {
    ++line_number;
    const std::string_view line = strip_comment(raw);
    if (line.empty()) continue;
    const auto fields = split_fields(line, ',');
    if (fields.size() != 2)
      fail_at_line(
          file, line_number,
          fmt::format("a row has 2 columns (abscissa, force), this one {}", fields.size()));
    std::array<std::optional<double>, 2> values{parse_number<double>(fields[0]),
                                                parse_number<double>(fields[1])};
    if (first_row && !values[0] && !values[1]) {
      first_row = false;
      continue;
    }
    first_row = false;
    MeasuredPoint point;
    point.line = line_number;
    for (std::size_t k = 0; k < 2; ++k) {
      if (!values[k])
        fail_at_line(file, line_number,
                     fmt::format("column {} '{}' is not a number", column_names[k], fields[k]));
      if (!std::isfinite(*values[k]))
        fail_at_line(
            file, line_number,
            fmt::format("column {} is {}; it must be a finite number", column_names[k], fields[k]));
    }
    point.abscissa = *values[0];
    point.force = *values[1];
    curve.points.push_back(point);
  }
  if (in.bad()) fail_at_line(file, 0, "cannot read the curve file");
  if (curve.points.empty()) fail_at_line(file, 0, "the file holds no point");
  return curve;
}

} // namespace mcdem::io

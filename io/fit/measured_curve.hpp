#pragma once
// A measured force curve for `mcdem fit`: a CSV file of two columns, the abscissa (the wall's
// displacement or the time) and the force, one point a row. Blank lines and `#` comments are
// skipped; a first row that is not two numbers is the header.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace mcdem::io {

struct MeasuredPoint {
  double abscissa = 0.0; // [m] or [s]
  double force = 0.0;    // [N]
  std::size_t line = 0;  // in the file, for messages
};

struct MeasuredCurve {
  std::filesystem::path file;
  std::vector<MeasuredPoint> points;
};

// A curve file is a few thousand rows; what is far larger is something else given by mistake.
inline constexpr std::uintmax_t most_curve_bytes = 64u << 20;

// Throws InputError naming the file and line: a row without two columns, a value that is not a
// finite number, a file with no point.
MeasuredCurve read_measured_curve(const std::filesystem::path& file);

} // namespace mcdem::io

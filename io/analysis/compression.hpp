#pragma once
// The plate's response of `mcdem analyze` (definitions: docs/user-guide.md, "mcdem analyze"):
// the exponent β of the plate force F ∝ Δ^β over the first loading, Δ the plate's advance since
// first contact, from probes.csv or the frames' walls; and the frames' Δ, to set the contacts'
// mean overlap against.
#include "kernel/vec3.hpp"

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace mcdem::io {

// A wall's point and the grains' force on it at a series of steps.
struct PlateSeries {
  std::filesystem::path source;
  std::vector<std::uint64_t> step;
  std::vector<Vec3> point, force;
};

// The columns wall.NAME.x … wall.NAME.fz of a probes.csv. Throws InputError "FILE:LINE: …" for
// a file that is not a probes file, a row of another width, a value that is not a finite number;
// returns an empty series (no source) when the file has no such columns.
PlateSeries read_plate_probes(const std::filesystem::path& file, const std::string& wall);

struct Compression {
  // F = −n · force, what the grains push the plate back with; Δ = n · (point − reference),
  // n the wall's normal into the grains.
  std::uint64_t first_contact_step = 0; // the first row with F > 0
  std::uint64_t turning_step = 0;       // the last row of the first loading
  Vec3 reference;                       // the point of the row before first contact
  double largest_advance = 0.0;         // Δ at the turning step [m]
  double beta = std::numeric_limits<double>::quiet_NaN();
  double prefactor = std::numeric_limits<double>::quiet_NaN(); // A of F = A Δ^β [N m^-β]
  std::size_t rows = 0;                                        // fitted
  bool touched = false;                                        // whether any row has F > 0

  double advance(const Vec3& normal, const Vec3& point) const;
  bool on_first_loading(std::uint64_t step) const {
    return touched && step >= first_contact_step && step <= turning_step;
  }
};

// From the rows of the series: the first loading runs from the first row with F > 0 while the
// plate does not move back; the fit is of ln F against ln Δ over its rows with Δ > 0.
Compression fit_compression(const PlateSeries& series, const Vec3& normal);

} // namespace mcdem::io

#include "cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mcdem {

std::array<int, 3> CellGrid::cell_of(const Vec3& p) const {
  const auto clamp_cell = [&](double coordinate, double origin, int dim) {
    const double cell = std::floor((coordinate - origin) / cell_size_);
    // Grains drift by at most half the skin between rebuilds, so a clamp to the edge cells keeps
    // them in the stencil of every partner they can have; non-finite positions land in cell 0.
    if (!(cell >= 0.0)) return 0;
    return static_cast<int>(std::min(cell, static_cast<double>(dim - 1)));
  };
  return {clamp_cell(p.x, origin_.x, dims_[0]), clamp_cell(p.y, origin_.y, dims_[1]),
          clamp_cell(p.z, origin_.z, dims_[2])};
}

void CellGrid::build(const Particles& particles, double min_cell_size) {
  const std::size_t n = particles.size();
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
          std::numeric_limits<double>::max()};
  Vec3 hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    lo = {std::min(lo.x, particles.x[i]), std::min(lo.y, particles.y[i]),
          std::min(lo.z, particles.z[i])};
    hi = {std::max(hi.x, particles.x[i]), std::max(hi.y, particles.y[i]),
          std::max(hi.z, particles.z[i])};
  }
  if (n == 0) lo = hi = {};
  origin_ = lo;
  const Vec3 extent = hi - lo;
  const double max_cells = 2.0 * static_cast<double>(n) + 64.0;
  cell_size_ = min_cell_size;
  for (;;) {
    for (int axis = 0; axis < 3; ++axis) {
      const double e = axis == 0 ? extent.x : axis == 1 ? extent.y : extent.z;
      dims_[axis] = std::max(1, static_cast<int>(std::min(e / cell_size_, 1e9)) + 1);
    }
    if (static_cast<double>(dims_[0]) * dims_[1] * dims_[2] <= max_cells) break;
    cell_size_ *= 1.25;
  }
  const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  cell_start_.assign(cells + 1, 0);
  AlignedVector<std::uint32_t> cell_index(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = cell_of(particles.position(i));
    cell_index[i] = static_cast<std::uint32_t>(linear(c[0], c[1], c[2]));
    ++cell_start_[cell_index[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c)
    cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  AlignedVector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    sorted_[fill[cell_index[i]]++] = static_cast<std::uint32_t>(i);
}

} // namespace mcdem

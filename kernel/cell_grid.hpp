#pragma once
// Cell-linked list as a counting sort: count grains per cell, scan, scatter. Cells are at least
// the largest interaction distance wide, so every partner of a grain lies in its 27-cell stencil.
#include "aligned_vector.hpp"
#include "particles.hpp"

#include <array>
#include <cstdint>

namespace mcdem {

class CellGrid {
public:
  // Covers the grains' bounding box. The cell count is capped near the grain count (the grid
  // coarsens instead) so that a stray grain far away cannot make the grid explode in memory.
  void build(const Particles& particles, double min_cell_size);

  template <class Visit> void for_each_candidate(const Vec3& position, Visit&& visit) const {
    const auto c = cell_of(position);
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = c[2] + dz;
      if (z < 0 || z >= dims_[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = c[1] + dy;
        if (y < 0 || y >= dims_[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = c[0] + dx;
          if (x < 0 || x >= dims_[0]) continue;
          const std::size_t cell = linear(x, y, z);
          for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k)
            visit(sorted_[k]);
        }
      }
    }
  }

  std::array<int, 3> dims() const { return dims_; }
  double cell_size() const { return cell_size_; }
  std::size_t bytes() const { return capacity_bytes(cell_start_) + capacity_bytes(sorted_); }

private:
  std::array<int, 3> cell_of(const Vec3& p) const;
  std::size_t linear(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
  }

  Vec3 origin_;
  double cell_size_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
  AlignedVector<std::uint32_t> cell_start_;
  AlignedVector<std::uint32_t> sorted_;
};

} // namespace mcdem

#pragma once
// Cell-linked list as a counting sort: count grains per cell, scan, scatter. Cells are at least
// the largest interaction distance wide, so every partner of a grain lies in its 27-cell stencil.
#include "aligned_vector.hpp"
#include "domain.hpp"
#include "particles.hpp"

#include <array>
#include <cstdint>

namespace mcdem {

class CellGrid {
public:
  // Covers the grains' bounding box, and on a periodic axis of the domain the whole cell, in
  // fractional coordinates (so that a tilted cell's bins are parallelepipeds at least the
  // interaction distance across) and with the stencil wrapped around. The cell count is capped
  // near the grain count (the grid coarsens instead) so that a stray grain far away cannot make
  // the grid explode in memory.
  void build(const Particles& particles, double min_cell_size, const Domain& domain = {});

  template <class Visit> void for_each_candidate(const Vec3& position, Visit&& visit) const {
    const auto c = cell_of(position);
    std::array<std::array<int, 3>, 3> neighbours;
    std::array<int, 3> counts;
    for (int axis = 0; axis < 3; ++axis)
      counts[axis] = stencil(axis, c[axis], neighbours[axis]);
    for (int kz = 0; kz < counts[2]; ++kz)
      for (int ky = 0; ky < counts[1]; ++ky)
        for (int kx = 0; kx < counts[0]; ++kx) {
          const std::size_t cell = linear(neighbours[0][kx], neighbours[1][ky], neighbours[2][kz]);
          for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k)
            visit(sorted_[k]);
        }
  }

  std::array<int, 3> dims() const { return dims_; }
  double cell_size() const { return cell_size_; }
  std::size_t bytes() const { return capacity_bytes(cell_start_) + capacity_bytes(sorted_); }

private:
  std::array<int, 3> cell_of(const Vec3& p) const;
  // The cells next to `cell` along `axis`, each once (a periodic axis of one or two cells has
  // fewer than three), in increasing offset; returns how many.
  int stencil(int axis, int cell, std::array<int, 3>& out) const {
    const int dim = dims_[axis];
    int count = 0;
    if (periodic_[axis] && dim < 3) {
      for (int k = 0; k < dim; ++k)
        out[count++] = k;
      return count;
    }
    for (int d = -1; d <= 1; ++d) {
      int k = cell + d;
      if (periodic_[axis])
        k = k < 0 ? k + dim : k >= dim ? k - dim : k;
      else if (k < 0 || k >= dim)
        continue;
      out[count++] = k;
    }
    return count;
  }
  std::size_t linear(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
  }

  Domain domain_;
  std::array<bool, 3> periodic_{false, false, false};
  Vec3 origin_;
  double cell_size_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
  AlignedVector<std::uint32_t> cell_start_;
  AlignedVector<std::uint32_t> sorted_;
};

} // namespace mcdem

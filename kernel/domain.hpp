#pragma once
// The simulation cell at one instant (docs/model.md §6): its lower corner and edge vectors
// a = (lx, 0, 0), b = (xy, ly, 0), c = (xz, yz, lz) (LAMMPS' triclinic convention), which axes are
// periodic, and the velocity gradient of the affine flow while it deforms. On a periodic axis a
// grain's partner is its nearest image: the pair's separation is shifted by whole edge vectors,
// without a branch, so the loops that take it stay vector loops. An axis that is not periodic
// has a zero inverse length, and its shift is exactly zero.
#include "kernel/vec3.hpp"

#include <array>
#include <cmath>
#include <cstdint>

namespace mcdem {

// The velocity gradient of an upper-triangular cell: v(x) = G x, G upper triangular.
struct VelocityGradient {
  double xx = 0.0, yy = 0.0, zz = 0.0, xy = 0.0, xz = 0.0, yz = 0.0;

  Vec3 operator*(const Vec3& d) const {
    return {xx * d.x + xy * d.y + xz * d.z, yy * d.y + yz * d.z, zz * d.z};
  }
  bool zero() const {
    return xx == 0.0 && yy == 0.0 && zz == 0.0 && xy == 0.0 && xz == 0.0 && yz == 0.0;
  }
};

struct Domain {
  std::array<bool, 3> periodic{false, false, false};
  Vec3 lo;                             // the cell's lower corner [m]
  Vec3 length;                         // lx, ly, lz [m]
  double xy = 0.0, xz = 0.0, yz = 0.0; // tilts [m], each within half the edge it leans along
  VelocityGradient gradient;           // of the affine flow [1/s]; zero for a fixed cell

  // The box [lo, hi] periodic along all three axes, untilted and fixed.
  static Domain periodic_box(const Vec3& lo, const Vec3& hi) {
    Domain d;
    d.periodic = {true, true, true};
    d.lo = lo, d.length = hi - lo;
    d.update_shifts();
    return d;
  }

  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
  bool deforming() const { return !gradient.zero(); }
  double volume() const { return length.x * length.y * length.z; }

  // The shortest image of a separation, z first so that c's tilts are taken out before b's and
  // a's: exact for every pair closer than half the cell's narrowest width. Non-periodic axes
  // shift by 0 · 0.
  Vec3 minimum_image(Vec3 d) const {
    const double nz = std::nearbyint(d.z * inverse_z_);
    d.x -= nz * xz_shift_, d.y -= nz * yz_shift_, d.z -= nz * z_shift_;
    const double ny = std::nearbyint(d.y * inverse_y_);
    d.x -= ny * xy_shift_, d.y -= ny * y_shift_;
    const double nx = std::nearbyint(d.x * inverse_x_);
    d.x -= nx * x_shift_;
    return d;
  }

  // Whether a tilt shifts a periodic axis's images: if not, minimum_image_untilted gives
  // minimum_image's separations.
  bool tilted() const { return xy_shift_ != 0.0 || xz_shift_ != 0.0 || yz_shift_ != 0.0; }
  // minimum_image in an untilted cell: the three axes' roundings are independent, not a chain.
  Vec3 minimum_image_untilted(Vec3 d) const {
    d.x -= std::nearbyint(d.x * inverse_x_) * x_shift_;
    d.y -= std::nearbyint(d.y * inverse_y_) * y_shift_;
    d.z -= std::nearbyint(d.z * inverse_z_) * z_shift_;
    return d;
  }

  // The distance between each pair of opposite faces: the cell's widths across a, b and c.
  Vec3 widths() const;
  // Fractional coordinates s of a point, x = lo + s_a a + s_b b + s_c c.
  Vec3 fractional(const Vec3& x) const;
  // How many edges a, b, c lie between the cell and x along its periodic axes (0 along the
  // others): x − lattice(n) is inside the cell.
  Vec3 images_outside(const Vec3& x) const {
    const Vec3 s = fractional(x);
    return {periodic[0] ? std::floor(s.x) : 0.0, periodic[1] ? std::floor(s.y) : 0.0,
            periodic[2] ? std::floor(s.z) : 0.0};
  }
  // The edge vector combination n_a a + n_b b + n_c c.
  Vec3 lattice(double na, double nb, double nc) const {
    return {na * length.x + nb * xy + nc * xz, nb * length.y + nc * yz, nc * length.z};
  }

  // After any change of the fields above: the shifts the minimum image uses.
  void update_shifts();

private:
  double inverse_x_ = 0.0, inverse_y_ = 0.0, inverse_z_ = 0.0;
  double x_shift_ = 0.0, y_shift_ = 0.0, z_shift_ = 0.0;
  double xy_shift_ = 0.0, xz_shift_ = 0.0, yz_shift_ = 0.0;
};

} // namespace mcdem

#include "integrator/velocity_verlet.hpp"

#include "kernel/parallel.hpp"
#include "kernel/stage_timer.hpp"

namespace mcdem {

namespace {

// Restrict parameters, because GCC honours restrict only there: through the Particles' arrays it
// cannot rule out that a force array is a velocity array, and kept both loops scalar.
void kick_range(std::size_t first, std::size_t last, double h, const double* __restrict inv_mass,
                const double* __restrict inv_inertia, const double* __restrict fx,
                const double* __restrict fy, const double* __restrict fz,
                const double* __restrict tx, const double* __restrict ty,
                const double* __restrict tz, double* __restrict vx, double* __restrict vy,
                double* __restrict vz, double* __restrict wx, double* __restrict wy,
                double* __restrict wz) {
  for (std::size_t i = first; i < last; ++i) {
    const double a = h * inv_mass[i], b = h * inv_inertia[i];
    vx[i] += a * fx[i], vy[i] += a * fy[i], vz[i] += a * fz[i];
    wx[i] += b * tx[i], wy[i] += b * ty[i], wz[i] += b * tz[i];
  }
}

void drift_range(std::size_t first, std::size_t last, double dt, const double* __restrict vx,
                 const double* __restrict vy, const double* __restrict vz, double* __restrict x,
                 double* __restrict y, double* __restrict z) {
  for (std::size_t i = first; i < last; ++i)
    x[i] += dt * vx[i], y[i] += dt * vy[i], z[i] += dt * vz[i];
}

} // namespace

void half_kick(Particles& p, double dt) {
  const StageScope stage(Stage::integration);
  const double h = 0.5 * dt;
  parallel_for_ranges(
      p.size(), range_per_thread(p.size()), [&](std::size_t first, std::size_t last) {
        kick_range(first, last, h, p.inv_mass.data(), p.inv_inertia.data(), p.fx.data(),
                   p.fy.data(), p.fz.data(), p.tx.data(), p.ty.data(), p.tz.data(), p.vx.data(),
                   p.vy.data(), p.vz.data(), p.wx.data(), p.wy.data(), p.wz.data());
      });
}

void drift(Particles& p, double dt) {
  const StageScope stage(Stage::integration);
  parallel_for_ranges(p.size(), range_per_thread(p.size()),
                      [&](std::size_t first, std::size_t last) {
                        drift_range(first, last, dt, p.vx.data(), p.vy.data(), p.vz.data(),
                                    p.x.data(), p.y.data(), p.z.data());
                      });
}

} // namespace mcdem

// fluid: boundary particles after Akinci, Ihmsen, Akinci, Solenthaler & Teschner 2012, "Versatile rigid-fluid
// coupling for incompressible SPH" (eq. 4: the volume of a boundary particle from its boundary neighbors).
#include <algorithm>

#include "fluid.hpp"

namespace usph_fluid {

// Setup, pair pass: V_b = 1 / sum_k W_bk over boundary neighbors k (self included) for boundary particles;
// m / rho0 (or the lattice volume where there is no rest density) for every other particle.
void boundary_volume(const usph_pass_context& c) {
  const auto k = usph::sdk::kernel_of(c);
  double* v = usph::sdk::data(c, volume);
  const double lattice_volume = c.dimensions == 3 ? c.spacing * c.spacing * c.spacing : c.spacing * c.spacing;
  for (int32_t i = c.begin; i < c.end; ++i) {
    if (!is_boundary(c, i)) {
      const double rho0 = std::isfinite(c.rest_density[i]) ? c.rest_density[i] : 0.0;
      v[i] = rho0 > 0.0 ? c.mass[i] / rho0 : lattice_volume;
      continue;
    }
    double sum = k.value(0.0);
    usph::sdk::for_each_neighbor(c, i, [&](int32_t j, const auto&, double r) {
      if (is_boundary(c, j)) sum += k.value(r);
    });
    // Capped at the lattice volume: at a wall surface half the kernel is missing from the sum, which would
    // overestimate V_b and raise the near-wall density by 3-7 % on a lattice-sampled wall.
    v[i] = std::min(1.0 / sum, lattice_volume);
  }
}

// Forces stage, pair pass over static boundary particles: p_b = sum_f (p_f + rho_f g (y_f - y_b)) W_bf / sum_f W_bf
// over fluid neighbors (Adami, Hu & Adams 2012, eq. 27, a static wall, gravity along -y), so the wall's pressure
// belongs to the wall particle and its push on a fluid particle is a central force: unlike the mirrored p_i, it has
// no curl beside a side wall to pump a circulation there (fluid README, "Walls").
void wall_pressure(const usph_pass_context& c) {
  const auto k = usph::sdk::kernel_of(c);
  Instance& in = instance(c);
  for (int32_t i = c.begin; i < c.end; ++i) {
    if (!is_boundary(c, i)) continue;
    double num = 0.0, den = 0.0;
    usph::sdk::for_each_neighbor(c, i, [&](int32_t j, const auto& x_bf, double r) {
      const double w = usph::sdk::weight(c, j);
      if (w == 0.0 || is_boundary(c, j)) return;
      const double W = w * k.value(r);
      const double g = usph::sdk::get(c, reference_gravity, j);
      // y_f - y_b = -(x_b - x_f)_y, the minimum image on a periodic y axis.
      num += (c.pressure[j] - c.density[j] * g * x_bf[1]) * W;
      den += W;
    });
    in.state[size_t(i)].wall_pressure = den > 0.0 ? std::max(0.0, num / den) : 0.0;
  }
}

}  // namespace usph_fluid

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

}  // namespace usph_fluid

// Heat conduction after Cleary & Monaghan 1999 (JCP 148, 227-264), their eq. (22) with the harmonic mean of
// eq. (24):
//   c_i dT_i/dt = sum_j w_ij m_j 4 k_i k_j / (rho_i rho_j (k_i + k_j)) (T_i - T_j) x_ij . grad W_ij / (r^2 + eta^2)
// with eta^2 = 0.01 h^2 (h = H/2, the smoothing length of their kernel) and w_ij = min(w_i, w_j) the pair weight. x_ij . grad W_ij <= 0, so heat flows from hot to
// cold; the pair factor is symmetric, so sum_i m_i c_i dT_i/dt = 0 to rounding (exact conservation). Explicit Euler
// in the end stage, with the rate gathered at the step's start positions in the forces stage.
#include <cmath>

#include "heat.hpp"

namespace usph_heat {

void initial_state(const usph_pass_context& c) {
  double* T = usph::sdk::data(c, temperature);
  usph::sdk::for_each_weighted(c, [&](int32_t i, double) {
    const double fixed = usph::sdk::get(c, fixed_temperature, i);
    T[i] = std::isnan(fixed) ? usph::sdk::get(c, initial_temperature, i) : fixed;
  });
}

void conduction_rate(const usph_pass_context& c) {
  const usph::kernels::Kernel kernel = usph::sdk::kernel_of(c);
  const double h = 0.5 * c.support;
  const double eta2 = 0.01 * h * h;
  const double* T = usph::sdk::data(c, temperature);
  double* rate = usph::sdk::data(c, heat_rate);
  for (int32_t i = c.begin; i < c.end; ++i) rate[i] = 0.0;
  usph::sdk::for_each_weighted(c, [&](int32_t i, double wi) {
    const double ki = usph::sdk::get(c, conductivity, i);
    const double rhoi = heat_density(c, i);
    double sum = 0.0;
    usph::sdk::for_each_neighbor(c, i, [&](int32_t j, const auto&, double r) {
      const double wij = usph::sdk::pair_weight(wi, usph::sdk::weight(c, j));
      const double kj = usph::sdk::get(c, conductivity, j);
      if (wij == 0.0 || ki + kj == 0.0 || r >= c.support) return;
      // x_ij . grad W_ij = r dW/dr = r^2 (dW/dr / r).
      const double xgrad = r * r * kernel.derivative_over_r(r);
      const double pair = 4.0 * c.mass[j] * ki * kj / (rhoi * heat_density(c, j) * (ki + kj));
      sum += wij * pair * (T[i] - T[j]) * xgrad / (r * r + eta2);
    });
    rate[i] = sum / usph::sdk::get(c, heat_capacity, i);
  });
}

void update_temperature(const usph_pass_context& c) {
  double* T = usph::sdk::data(c, temperature);
  const double* rate = usph::sdk::data(c, heat_rate);
  usph::sdk::for_each_weighted(c, [&](int32_t i, double) {
    const double fixed = usph::sdk::get(c, fixed_temperature, i);
    T[i] = std::isnan(fixed) ? T[i] + c.dt * rate[i] : fixed;
  });
}

}  // namespace usph_heat

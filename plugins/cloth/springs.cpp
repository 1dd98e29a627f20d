// The cloth's forces, gathered over each particle's bonds (no neighbor lists: a sheet in air pays for none):
//  - stretch (Provot 1995 springs on the rest neighborhood, Kelvin-Voigt damped), per bond (i, j):
//      f_i = w_ij k_ij [(r - l0) + tau_ij (v_j - v_i) . n] n,  n = (x_j - x_i) / r,  k_ij = Y_ij kappa W(l0)
//    (kappa from the full rest lattice, lattice() in rest_shape.cpp, so that the sheet's uniaxial stiffness is Y);
//  - bending, minus the gradient of E_b = sum_i 1/2 w_i kb_i |Delta_i|^2, Delta_i = sum_j c_ij (x_j - x_i),
//    kb_i = B_i A (A the area per particle): f_p = w_p kb_p s_p Delta_p - sum_i w_i kb_i c_ip Delta_i, s_p = sum_j c_pj.
// Both are symmetric in (i, j) and gathered on both sides, so momentum is conserved to round-off; the stretch
// forces are central, so angular momentum too.
#include <algorithm>
#include <cmath>

#include "cloth.hpp"

namespace usph_cloth {

void laplacian_pass(const usph_pass_context& ctx) {
  const auto B = usph::sdk::data(ctx, bonds);
  const auto R = usph::sdk::data(ctx, bond_rest);
  const int32_t* cloth = usph::sdk::data(ctx, state);
  for (int32_t i = ctx.begin; i < ctx.end; ++i) {
    Vec delta{0.0, 0.0, 0.0};
    if (cloth[i])
      for (int32_t e = B.begin(i); e < B.end(i); ++e) {
        const Vec x = offset(ctx, i, B.at()[e]);
        for (int a = 0; a < 3; ++a) delta[size_t(a)] += R.at(own_coefficient)[e] * x[size_t(a)];
      }
    for (uint32_t a = 0; a < 3; ++a) usph::sdk::data(ctx, laplacian, a)[i] = delta[a];
  }
}

namespace {

Vec laplacian_of(const usph_pass_context& ctx, int32_t i) {
  return {usph::sdk::data(ctx, laplacian, 0)[i], usph::sdk::data(ctx, laplacian, 1)[i], usph::sdk::data(ctx, laplacian, 2)[i]};
}

struct Sums {
  Vec force{0.0, 0.0, 0.0};
  double energy = 0.0, strain = 0.0;
};

void stretch_forces(const usph_pass_context& ctx, const Constants& cst, int32_t i, Sums& s) {
  const auto B = usph::sdk::data(ctx, bonds);
  const auto R = usph::sdk::data(ctx, bond_rest);
  const double wi = usph::sdk::weight(ctx, i), tau_i = usph::sdk::get(ctx, damping, i);
  for (int32_t e = B.begin(i); e < B.end(i); ++e) {
    const int32_t j = B.at()[e];
    const double l0 = R.at(rest_length)[e];
    const Vec x = offset(ctx, i, j);
    const double r = std::sqrt(dot(x, x));
    if (!(r > 1e-12 * ctx.spacing)) continue;  // coincident: no direction
    const double w = usph::sdk::pair_weight(wi, usph::sdk::weight(ctx, j));
    const double k = cst.spring(ctx, i, j, l0), tau = 0.5 * (tau_i + usph::sdk::get(ctx, damping, j));
    double rate = 0.0;
    for (uint32_t a = 0; a < ctx.dimensions; ++a) rate += (ctx.velocity[a][j] - ctx.velocity[a][i]) * x[a] / r;
    const double magnitude = w * k * ((r - l0) + tau * rate);
    for (int a = 0; a < 3; ++a) s.force[size_t(a)] += magnitude * x[size_t(a)] / r;
    s.energy += 0.25 * w * k * (r - l0) * (r - l0);
    s.strain = std::max(s.strain, (r - l0) / l0);
  }
}

void bending_forces(const usph_pass_context& ctx, const Constants& cst, int32_t i, Sums& s) {
  const auto B = usph::sdk::data(ctx, bonds);
  const auto R = usph::sdk::data(ctx, bond_rest);
  const double own = usph::sdk::weight(ctx, i) * cst.bending(ctx, i);
  const Vec di = laplacian_of(ctx, i);
  double sum_c = 0.0;
  for (int32_t e = B.begin(i); e < B.end(i); ++e) {
    const int32_t j = B.at()[e];
    sum_c += R.at(own_coefficient)[e];
    const double other = usph::sdk::weight(ctx, j) * cst.bending(ctx, j) * R.at(other_coefficient)[e];
    if (other == 0.0) continue;
    const Vec dj = laplacian_of(ctx, j);
    for (int a = 0; a < 3; ++a) s.force[size_t(a)] -= other * dj[size_t(a)];
  }
  for (int a = 0; a < 3; ++a) s.force[size_t(a)] += own * sum_c * di[size_t(a)];
  s.energy += 0.5 * own * dot(di, di);
}

}  // namespace

void force_pass(const usph_pass_context& ctx) {
  const int32_t* cloth = usph::sdk::data(ctx, state);
  double* E = usph::sdk::data(ctx, energy);
  double* strain = usph::sdk::data(ctx, stretch);
  const Constants cst(ctx);
  for (int32_t i = ctx.begin; i < ctx.end; ++i) {
    E[i] = strain[i] = 0.0;
    if (!cloth[i]) continue;
    Sums s;
    stretch_forces(ctx, cst, i, s);
    bending_forces(ctx, cst, i, s);
    for (uint32_t a = 0; a < ctx.dimensions; ++a) ctx.acceleration[a][i] += s.force[a] / ctx.mass[i];
    E[i] = s.energy, strain[i] = s.strain;
  }
}

}  // namespace usph_cloth

namespace usph_cloth {

// Integrate stage, after the host's velocity update: linear air drag as an exact decay.
void drag_pass(const usph_pass_context& ctx) {
  const int32_t* cloth = usph::sdk::data(ctx, state);
  usph::sdk::for_each_weighted(ctx, [&](int32_t i, double w) {
    const double gamma = usph::sdk::get(ctx, air_drag, i);
    if (!cloth[i] || gamma == 0.0) return;
    const double f = std::exp(-w * gamma * ctx.dt);
    for (uint32_t a = 0; a < ctx.dimensions; ++a) ctx.velocity[a][i] *= f;
  });
}

}  // namespace usph_cloth

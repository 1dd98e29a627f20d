// Per steered particle i (forces stage, over the wide list: the control particles j within reach; Thuerey et al.
// 2006, sec. 4-5, as El'Beem's finishControl and the velocity blend):
//  attraction   F_i = sum_j w_j a_j e_ij,  s_i = sum_j w_j a_j f(q_ij),  acc = alpha F_i (s_i <= 1 ? s_i : 1 / s_i)
//               (e_ij the unit vector to c_j; for s_i > 1 the falloff-normalised mean direction: stacked control
//               particles do not multiply the pull)
//  velocity     o_ij = w_j (1 - q_ij)(1 - 0.75 a_j),  u_i = sum o u_j / sum o,  vhat_i = sum o vbar_j / sum o,
//               beta_i = min(1, sum o) (1 - (1 - beta)^(dt / 10 ms)),
//               dv_i = beta_i [(u_i - vhat_i) + gamma (vhat_i - v_i)]  as the acceleration dv_i / dt
//  shielding    acc -= g min(1, sum_j w_j f(q_ij)), g the gravity_shielding property (0: none)
// w_j is the control particle's blended weight, so fading the behavior out releases the fluid smoothly; the
// particle's own control weight w_i scales it all by (1 - w_i). dt is the previous step's (abi.h): the first step
// has no velocity term. Pinned particles are not steered.
#include <algorithm>
#include <cmath>

#include "control.hpp"

namespace usph_control {

namespace {
struct Sums {
  double pull[3] = {0.0, 0.0, 0.0}, target[3] = {0.0, 0.0, 0.0}, lowpass[3] = {0.0, 0.0, 0.0};
  double s = 0.0, o = 0.0, inside = 0.0;
  double alpha = 0.0, beta = 0.0, gamma = 0.0;  // the o-weighted means of the control particles' settings
  double g[3] = {0.0, 0.0, 0.0};
};

void gather(const usph_pass_context& ctx, int32_t i, Sums& s) {
  const double* a = usph::sdk::data(ctx, coverage);
  const double* vb[3] = {usph::sdk::data(ctx, fluid_velocity, 0), usph::sdk::data(ctx, fluid_velocity, 1),
                         usph::sdk::data(ctx, fluid_velocity, 2)};
  double wsum = 0.0;
  for (int32_t e = ctx.wide_neighbor_offsets[i]; e < ctx.wide_neighbor_offsets[i + 1]; ++e) {
    const int32_t j = ctx.wide_neighbors[e];
    const double wj = usph::sdk::weight(ctx, j);
    if (wj == 0.0) continue;
    double d[3] = {0.0, 0.0, 0.0}, r2 = 0.0;
    for (uint32_t c = 0; c < ctx.dimensions; ++c) d[c] = -usph::sdk::delta(ctx, int(c), i, j), r2 += d[c] * d[c];
    const double r = std::sqrt(r2), R = usph::sdk::get(ctx, radius, j) * ctx.support, q = r / R;
    if (q >= 1.0) continue;
    const double f = falloff(q);
    if (r > 0.0)
      for (uint32_t c = 0; c < ctx.dimensions; ++c) s.pull[c] += wj * a[j] * d[c] / r;
    s.s += wj * a[j] * f;
    s.inside += wj * f;
    const double o = wj * (1.0 - q) * (1.0 - 0.75 * a[j]);
    s.o += o;
    for (uint32_t c = 0; c < ctx.dimensions; ++c) s.target[c] += o * ctx.velocity[c][j], s.lowpass[c] += o * vb[c][j];
    // The control particles' settings, weighted by their pull on i.
    const double share = wj * f;
    wsum += share;
    s.alpha += share * usph::sdk::get(ctx, attraction, j);
    s.beta += share * usph::sdk::get(ctx, velocity_influence, j);
    s.gamma += share * usph::sdk::get(ctx, detail_damping, j);
    const auto gj = usph::sdk::get(ctx, shielding, j);
    for (int c = 0; c < 3; ++c) s.g[c] += share * gj[size_t(c)];
  }
  if (wsum > 0.0) {
    s.alpha /= wsum, s.beta /= wsum, s.gamma /= wsum;
    for (double& g : s.g) g /= wsum;
  }
}
}  // namespace

void steering_pass(const usph_pass_context& ctx) {
  double* inf = usph::sdk::data(ctx, influence);
  for (int32_t i = ctx.begin; i < ctx.end; ++i) {
    inf[i] = 0.0;
    const double own = usph::sdk::weight(ctx, i);
    if (!ctx.wide_neighbor_offsets || own >= 1.0 || usph::sdk::pinned(ctx, i)) continue;
    if (ctx.wide_neighbor_offsets[i] == ctx.wide_neighbor_offsets[i + 1]) continue;
    Sums s;
    gather(ctx, i, s);
    inf[i] = s.inside;
    if (s.inside == 0.0) continue;
    const double scale = 1.0 - own;
    double acc[3] = {0.0, 0.0, 0.0};
    const double normalise = s.s <= 1.0 ? s.s : 1.0 / s.s;
    for (uint32_t c = 0; c < ctx.dimensions; ++c) acc[c] += s.alpha * s.pull[c] * normalise;
    for (uint32_t c = 0; c < ctx.dimensions; ++c) acc[c] -= s.g[c] * std::min(1.0, s.inside);
    if (s.o > 0.0 && ctx.dt > 0.0) {
      const double beta = std::min(1.0, s.o) * (1.0 - std::pow(1.0 - s.beta, ctx.dt / 0.01));
      for (uint32_t c = 0; c < ctx.dimensions; ++c) {
        const double u = s.target[c] / s.o, vhat = s.lowpass[c] / s.o;
        acc[c] += beta * ((u - vhat) + s.gamma * (vhat - ctx.velocity[c][i])) / ctx.dt;
      }
    }
    for (uint32_t c = 0; c < ctx.dimensions; ++c) ctx.acceleration[c][i] += scale * acc[c];
  }
}

}  // namespace usph_control

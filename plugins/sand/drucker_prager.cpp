// Drucker-Prager sand on the deviatoric stress (methods-round2 sec. 2.5), tension positive, sigma = -p I + s:
//   L_i = sum_j V_j (v_j - v_i) (x) grad_i W_ij,  D = sym L,  Omega = skew L   (end stage, new velocities)
//   a_i += sum_j m_j (s_i / rho_i^2 + s_j / rho_j^2) grad_i W_ij  (sand neighbors, pair weight)
//        + sum_b (2 / rho_i) s_i^w V_b grad_i W_ib                 (boundaries: the stress mirrored, a rough
//                                                                   wall; s^w = s tan phi_w / tan phi)  (forces)
//   with a boundary neighbor b as i's mirrored ghost in L: v_b - v_i becomes 2 (v_b - v_i)
//   s <- s + dt (2 G dev D + s Omega^T + Omega s), then the return onto the cone: with p clamped at 0,
//   tau = 3 alpha p + k; sqrt(J2) > tau: s *= tau / sqrt(J2); tau <= 0: s = 0                          (end)
// (Bui, Fukagawa, Sako & Ohno 2008, eqs. 20-33; SPHinXsys's shear-stress update and return mapping.) The pressure
// is the fluid's (its equation of state on the same particle); the update runs at the end of an accepted step with
// its dt and the velocity gradient of its new velocities (symplectic Euler for v and s; sand.cpp), so a retried step
// sees the same stress.
#include <algorithm>
#include <cmath>

#include "sand.hpp"

namespace usph_sand {
namespace {

using Mat3 = Eigen::Matrix3d;

bool is_wall(const usph_pass_context& ctx, int32_t j) { return ctx.set_is_boundary[ctx.set_index[j]] != 0; }

double lattice_volume(const usph_pass_context& ctx) {
  return ctx.dimensions == 3 ? ctx.spacing * ctx.spacing * ctx.spacing : ctx.spacing * ctx.spacing;
}

// Volume of a neighbor: m / rho from the density stage; a wall particle's is the lattice's.
double volume_of(const usph_pass_context& ctx, int32_t j) {
  if (is_wall(ctx, j) || !(ctx.density[j] > 0.0)) return lattice_volume(ctx);
  return ctx.mass[j] / ctx.density[j];
}

Mat3 load_gradient(const usph_pass_context& ctx, int32_t i) {
  Mat3 L;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) L(r, c) = usph::sdk::data(ctx, velocity_gradient, uint32_t(3 * r + c))[i];
  return L;
}

Mat3 load_stress(const usph_pass_context& ctx, int32_t i) {
  const double* s[6];
  for (uint32_t c = 0; c < 6; ++c) s[c] = usph::sdk::data(ctx, stress, c);
  Mat3 m;
  m << s[0][i], s[3][i], s[4][i], s[3][i], s[1][i], s[5][i], s[4][i], s[5][i], s[2][i];
  return m;
}

void store_stress(const usph_pass_context& ctx, int32_t i, const Mat3& m) {
  const double v[6] = {m(0, 0), m(1, 1), m(2, 2), m(0, 1), m(0, 2), m(1, 2)};
  for (uint32_t c = 0; c < 6; ++c) usph::sdk::data(ctx, stress, c)[i] = v[c];
}

// grad_i W_ij as a 3-vector from the offset x_ij = x_i - x_j.
template <class Offset>
Eigen::Vector3d gradient(const usph::kernels::Kernel& k, const Offset& x, double r) {
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  const double f = k.derivative_over_r(r);
  for (size_t a = 0; a < x.size(); ++a) g(Eigen::Index(a)) = f * x[a];
  return g;
}

double wall_scale(const usph_pass_context& ctx, int32_t i) {
  const double phi_w = usph::sdk::get(ctx, wall_friction_angle, i), phi = usph::sdk::get(ctx, friction_angle, i);
  if (std::isnan(phi_w) || phi <= 0.0) return 1.0;
  return std::tan(phi_w * M_PI / 180.0) / std::tan(phi * M_PI / 180.0);
}

}  // namespace

void velocity_gradient_pass(const usph_pass_context& ctx) {
  const usph::kernels::Kernel k = usph::sdk::kernel_of(ctx);
  usph::sdk::for_each_weighted(ctx, [&](int32_t i, double) {
    Mat3 L = Mat3::Zero();
    usph::sdk::for_each_neighbor(ctx, i, [&](int32_t j, const auto& x, double r) {
      if (r <= 0.0 || r >= ctx.support) return;
      Eigen::Vector3d dv = Eigen::Vector3d::Zero();
      // A wall particle stands for i's ghost mirrored through the wall: velocity 2 v_b - v_i (no slip; Adami, Hu &
      // Adams 2012) and stress s_i (the force pass). Then the wall's force is the adjoint of this term, so it does
      // no more work than the stress stores; with v_b (sand 1.1.0 and before) it did twice that and pumped grains
      // beside walls.
      const double ghost = is_wall(ctx, j) ? 2.0 : 1.0;
      for (uint32_t a = 0; a < ctx.dimensions; ++a) dv(a) = ghost * (ctx.velocity[a][j] - ctx.velocity[a][i]);
      L += volume_of(ctx, j) * dv * gradient(k, x, r).transpose();
    });
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) usph::sdk::data(ctx, velocity_gradient, uint32_t(3 * r + c))[i] = L(r, c);
  });
}

void stress_force_pass(const usph_pass_context& ctx) {
  const usph::kernels::Kernel k = usph::sdk::kernel_of(ctx);
  usph::sdk::for_each_weighted(ctx, [&](int32_t i, double wi) {
    const Mat3 own = load_stress(ctx, i);
    const Mat3 si = own / (ctx.density[i] * ctx.density[i]);
    const Mat3 wall = (2.0 / ctx.density[i]) * wall_scale(ctx, i) * own;
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    const double vi = volume_of(ctx, i), wi0 = vi * k.value(0.0);
    double p_sum = wi0 * std::max(0.0, ctx.pressure[i]), w_sum = wi0;
    usph::sdk::for_each_neighbor(ctx, i, [&](int32_t j, const auto& x, double r) {
      if (r >= ctx.support) return;
      if (!is_wall(ctx, j) && usph::sdk::weight(ctx, j) > 0.0) {
        const double vw = volume_of(ctx, j) * k.value(r);
        p_sum += vw * std::max(0.0, ctx.pressure[j]), w_sum += vw;
      }
      if (r <= 0.0) return;
      const Eigen::Vector3d g = gradient(k, x, r);
      if (is_wall(ctx, j)) {
        a += wi * wall * g * lattice_volume(ctx);
        return;
      }
      const double wij = usph::sdk::pair_weight(wi, usph::sdk::weight(ctx, j));
      if (wij == 0.0) return;
      a += wij * ctx.mass[j] * (si + load_stress(ctx, j) / (ctx.density[j] * ctx.density[j])) * g;
    });
    for (uint32_t c = 0; c < ctx.dimensions; ++c) ctx.acceleration[c][i] += a(c);
    usph::sdk::data(ctx, yield_pressure)[i] = p_sum / w_sum;
  });
}

void stress_update_pass(const usph_pass_context& ctx) {
  int32_t* flowing = usph::sdk::data(ctx, yielding);
  for (int32_t i = ctx.begin; i < ctx.end; ++i) flowing[i] = 0;
  usph::sdk::for_each_weighted(ctx, [&](int32_t i, double) {
    const Mat3 L = load_gradient(ctx, i);
    const Mat3 D = 0.5 * (L + L.transpose()), W = 0.5 * (L - L.transpose());
    const Mat3 dev = D - D.trace() / 3.0 * Mat3::Identity();
    Mat3 s = load_stress(ctx, i);
    s += ctx.dt * (2.0 * usph::sdk::get(ctx, shear_modulus, i) * dev + s * W.transpose() + W * s);
    const Cone cn = cone(usph::sdk::get(ctx, friction_angle, i), usph::sdk::get(ctx, cohesion, i));
    const double tau = 3.0 * cn.alpha * usph::sdk::data(ctx, yield_pressure)[i] + cn.k;
    const double j2 = std::sqrt(0.5 * (s.array() * s.array()).sum());
    if (tau <= 0.0) {
      s.setZero();
      flowing[i] = 1;
    } else if (j2 > tau) {
      s *= tau / j2;
      flowing[i] = 1;
    }
    store_stress(ctx, i, s);
  });
}

}  // namespace usph_sand

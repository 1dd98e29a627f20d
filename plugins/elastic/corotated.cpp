// Corotated SPH elasticity (Becker, Ihmsen & Teschner 2009, VRIPHYS: rotation from the deformation of the rest
// neighborhood, linear stress in the rotated frame) in the total-Lagrangian form with the corrected kernel gradient
// (Bonet & Lok 1999, CMAME 180; as in Ganzenmueller 2015, CMAME 286, eqs. 5-11):
//   F_i = sum_j V0_j (x_j - x_i) (L_i grad W0_ij)^T,   L_i = (sum_j V0_j grad W0_ij X_ij^T)^-1
//   F_i = R_i S_i (polar),  eps_i = S_i - I - eps_p,i,  sigma_i = 2 mu eps_i + lambda tr(eps_i) I,  P_i = R_i sigma_i
//   f_i = sum_j V0_i V0_j (w_i P_i L_i grad W0_ij - w_j P_j L_j grad W0_ji)
// P = dPsi/dF for Psi = mu |S - I|^2 + lambda/2 tr(S - I)^2, so the force is minus the gradient of the stored energy
// sum_i w_i V0_i Psi_i: momentum and (up to the time integration) energy are conserved, and a rigid rotation (S = I) has
// no stress. Zero-energy modes: the penalty of Ganzenmueller 2015, eq. 24, on the part of a bond's length that F
// does not explain.
#include <cmath>

#include "elastic.hpp"

namespace usph_elastic {

namespace {
// sum_j V0_j d_j g_ij^T over i's bonds, with d_j = difference(j) (x_j - x_i for F, v_j - v_i for dF/dt).
template <int D, class Difference>
Mat<D> bond_sum(const usph_pass_context& ctx, int32_t i, Difference&& difference) {
  const auto B = usph::sdk::data(ctx, bonds);
  const auto G = usph::sdk::data(ctx, bond_gradient);
  const double* V0 = usph::sdk::data(ctx, volume);
  Mat<D> sum = Mat<D>::Zero();
  for (int32_t e = B.begin(i); e < B.end(i); ++e) {
    const int32_t j = B.at()[e];
    sum += V0[j] * difference(j) * bond_vector<D>(G, e).transpose();
  }
  return sum;
}
}  // namespace

template <int D>
Mat<D> deformation_gradient(const usph_pass_context& ctx, int32_t i) {
  return bond_sum<D>(ctx, i, [&](int32_t j) { return current_offset<D>(ctx, i, j); });
}

template <>
Mat<2> rotation_of<2>(const Mat<2>& F) {
  // The rotation maximizing tr(R^T F): the polar factor for det F > 0, and still a rotation when F is inverted.
  const double angle = std::atan2(F(1, 0) - F(0, 1), F(0, 0) + F(1, 1));
  Mat<2> R;
  R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return R;
}

template <>
Mat<3> rotation_of<3>(const Mat<3>& F) {
  const Eigen::JacobiSVD<Mat<3>> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat<3> U = svd.matrixU();
  const Mat<3>& V = svd.matrixV();
  // A reflection is turned into the nearest rotation by flipping the direction of least stretch.
  if ((U * V.transpose()).determinant() < 0.0) U.col(2) = -U.col(2);
  return U * V.transpose();
}

template <int D>
Mat<D> correction_matrix(const usph_pass_context& ctx, const usph::kernels::Kernel& k, int32_t i) {
  const auto B = usph::sdk::data(ctx, bonds);
  const auto X = usph::sdk::data(ctx, rest);
  const double* V0 = usph::sdk::data(ctx, volume);
  Mat<D> M = Mat<D>::Zero();
  for (int32_t e = B.begin(i); e < B.end(i); ++e) {
    const Vec<D> x = rest_vector<D>(X, e);
    M += V0[B.at()[e]] * rest_gradient<D>(k, x) * x.transpose();
  }
  const double scale = std::pow(std::abs(M.trace()) / D, D);
  if (std::abs(M.determinant()) > 1e-6 * scale) return M.inverse();
  return M.completeOrthogonalDecomposition().pseudoInverse();
}

template <int D>
void cache_bond_gradients(const usph_pass_context& ctx, const usph::kernels::Kernel& k) {
  const auto B = usph::sdk::data(ctx, bonds);
  const auto X = usph::sdk::data(ctx, rest);
  const auto G = usph::sdk::data(ctx, bond_gradient);
  for (int32_t i = 0; i < ctx.particle_count; ++i) {
    if (B.count(i) == 0) continue;
    const Mat<D> Li = load<D>(ctx, correction, i);
    for (int32_t e = B.begin(i); e < B.end(i); ++e) {
      const Mat<D> Lj = load<D>(ctx, correction, B.at()[e]);
      const Vec<D> Xij = rest_vector<D>(X, e), Xji = rest_vector<D>(X, e, true);
      const Vec<D> gij = Li * rest_gradient<D>(k, Xij), gji = Lj * rest_gradient<D>(k, Xji);
      for (int a = 0; a < 3; ++a) {
        G.at(uint32_t(a))[e] = a < D ? gij(a) : 0.0;
        G.at(uint32_t(a + 3))[e] = a < D ? gji(a) : 0.0;
      }
      G.at(6)[e] = k.value(Xij.norm()) / Xij.squaredNorm();
    }
  }
}

template Mat<2> deformation_gradient<2>(const usph_pass_context&, int32_t);
template Mat<3> deformation_gradient<3>(const usph_pass_context&, int32_t);
template void cache_bond_gradients<2>(const usph_pass_context&, const usph::kernels::Kernel&);
template void cache_bond_gradients<3>(const usph_pass_context&, const usph::kernels::Kernel&);
template Mat<2> correction_matrix<2>(const usph_pass_context&, const usph::kernels::Kernel&, int32_t);
template Mat<3> correction_matrix<3>(const usph_pass_context&, const usph::kernels::Kernel&, int32_t);

namespace {

// sigma = 2 mu eps + lambda tr(eps) I.
template <int D>
Mat<D> hooke(const Lame& m, const Mat<D>& eps) {
  return 2.0 * m.mu * eps + m.lambda * eps.trace() * Mat<D>::Identity();
}

// von Mises equivalent stress; in 2D (plane strain) sigma_zz = lambda tr(eps).
template <int D>
double von_mises_of(const Mat<D>& sigma, double sigma_zz) {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  s.topLeftCorner<D, D>() = sigma;
  if (D == 2) s(2, 2) = sigma_zz;
  const Eigen::Matrix3d dev = s - s.trace() / 3.0 * Eigen::Matrix3d::Identity();
  return std::sqrt(1.5 * dev.squaredNorm());
}

// dF/dt = sum_j V0_j (v_j - v_i) g_ij^T: the strain rate Kelvin-Voigt damping acts on.
template <int D>
Mat<D> deformation_rate(const usph_pass_context& ctx, int32_t i) {
  return bond_sum<D>(ctx, i, [&](int32_t j) {
    Vec<D> dv;
    for (int a = 0; a < D; ++a) dv(a) = ctx.velocity[a][j] - ctx.velocity[a][i];
    return dv;
  });
}

template <int D>
void unstressed(const usph_pass_context& ctx, int32_t i) {
  store<D>(ctx, deformation, i, Mat<D>::Identity(), 1.0);
  store<D>(ctx, force_matrix, i, Mat<D>::Zero());
  store<D>(ctx, elastic_strain, i, Mat<D>::Zero());
  usph::sdk::data(ctx, energy_density)[i] = 0.0;
  usph::sdk::data(ctx, von_mises)[i] = 0.0;
}

template <int D>
void deform(const usph_pass_context& ctx) {
  const int32_t* solid = usph::sdk::data(ctx, state);
  const auto B = usph::sdk::data(ctx, bonds);
  for (int32_t i = ctx.begin; i < ctx.end; ++i) {
    if (solid[i] != solid_state || usph::sdk::weight(ctx, i) == 0.0 || B.count(i) == 0) {
      unstressed<D>(ctx, i);
      continue;
    }
    const Mat<D> F = deformation_gradient<D>(ctx, i);
    const Mat<D> R = rotation_of<D>(F);
    const Mat<D> S = 0.5 * (R.transpose() * F + F.transpose() * R);
    const Mat<D> eps = S - Mat<D>::Identity() - load<D>(ctx, plastic, i);
    const Lame m = lame(ctx, i);
    Mat<D> sigma = hooke<D>(m, eps);
    const double energy = m.mu * eps.squaredNorm() + 0.5 * m.lambda * eps.trace() * eps.trace();
    const double vm = von_mises_of<D>(sigma, m.lambda * eps.trace());
    if (const double tau = usph::sdk::get(ctx, kelvin_voigt_time, i); tau > 0.0) {
      const Mat<D> dF = deformation_rate<D>(ctx, i);
      const Mat<D> rate = 0.5 * (R.transpose() * dF + dF.transpose() * R);
      sigma += tau * hooke<D>(m, rate);
    }
    store<D>(ctx, deformation, i, F, 1.0);
    // The stored energy is sum_i w_i V0_i Psi_i: each particle's stress acts with its own weight.
    store<D>(ctx, force_matrix, i, usph::sdk::weight(ctx, i) * usph::sdk::data(ctx, volume)[i] * R * sigma);
    store<D>(ctx, elastic_strain, i, eps);
    usph::sdk::data(ctx, energy_density)[i] = energy;
    usph::sdk::data(ctx, von_mises)[i] = vm;
  }
}

// Ganzenmueller 2015, eq. 24: f_i = -1/2 alpha E V0_i V0_j W0 / |X|^2 (delta_ij + delta_ji) x_ij/|x_ij|, with
// delta_ij = (F_i X_ij - x_ij) . x_ij/|x_ij| the bond's stretch that F_i does not predict. A degenerate particle has
// no F of its own (it stores I), so its side takes its partner's delta: with I its half pulled toward the rest
// directions in the world frame, which is no potential force (suspected, not shown, in the 3D candle's swinging drip).
template <int D>
Vec<D> hourglass(const usph_pass_context& ctx, const int32_t* solid, int32_t i, int32_t j, const Vec<D>& Xij,
                 const Vec<D>& Xji, const Vec<D>& xij, const Mat<D>& Fi, double w0_over_X2) {
  const double alpha = 0.5 * (usph::sdk::get(ctx, hourglass_control, i) + usph::sdk::get(ctx, hourglass_control, j));
  const double r = xij.norm();
  if (alpha == 0.0 || r == 0.0) return Vec<D>::Zero();
  const Vec<D> n = xij / r;
  const bool own_i = solid[i] == solid_state, own_j = solid[j] == solid_state;
  if (!own_i && !own_j) return Vec<D>::Zero();
  const double delta_ij = (Fi * Xij - xij).dot(n);
  const double delta_ji = -(load<D>(ctx, deformation, j) * Xji + xij).dot(n);
  const double delta = (own_i ? delta_ij : delta_ji) + (own_j ? delta_ji : delta_ij);
  const double E = 0.5 * (usph::sdk::get(ctx, youngs_modulus, i) + usph::sdk::get(ctx, youngs_modulus, j));
  const double* V0 = usph::sdk::data(ctx, volume);
  return -0.5 * alpha * E * V0[i] * V0[j] * w0_over_X2 * delta * n;
}

template <int D>
void accelerate(const usph_pass_context& ctx) {
  const int32_t* solid = usph::sdk::data(ctx, state);
  const auto B = usph::sdk::data(ctx, bonds);
  const auto X = usph::sdk::data(ctx, rest);
  const auto G = usph::sdk::data(ctx, bond_gradient);
  const double* V0 = usph::sdk::data(ctx, volume);
  usph::sdk::for_each_weighted(ctx, [&](int32_t i, double wi) {
    if (!solid[i]) return;
    const Mat<D> Bi = load<D>(ctx, force_matrix, i);
    const Mat<D> Fi = load<D>(ctx, deformation, i);
    Vec<D> f = Vec<D>::Zero();
    for (int32_t e = B.begin(i); e < B.end(i); ++e) {
      const int32_t j = B.at()[e];
      const double wij = usph::sdk::pair_weight(wi, usph::sdk::weight(ctx, j));
      if (wij == 0.0) continue;
      // B = w V0 P carries its own particle's weight and volume: w_i V0_i V0_j P_i g_ij = V0_j B_i g_ij, and so
      // for j: minus the gradient of sum_i w_i V0_i Psi_i, so partial weights add no work of their own.
      f += V0[j] * (Bi * bond_vector<D>(G, e)) - V0[i] * (load<D>(ctx, force_matrix, j) * bond_vector<D>(G, e, true));
      f += wij * hourglass<D>(ctx, solid, i, j, rest_vector<D>(X, e), rest_vector<D>(X, e, true),
                              current_offset<D>(ctx, i, j), Fi, G.at(6)[e]);
    }
    for (int a = 0; a < D; ++a) ctx.acceleration[a][i] += f(a) / ctx.mass[i];
  });
}

}  // namespace

void deformation_pass(const usph_pass_context& ctx) {
  if (ctx.dimensions == 2) deform<2>(ctx);
  else deform<3>(ctx);
}

void force_pass(const usph_pass_context& ctx) {
  if (ctx.dimensions == 2) accelerate<2>(ctx);
  else accelerate<3>(ctx);
}

namespace {
template <int D>
void flow(const usph_pass_context& ctx) {
  const int32_t* solid = usph::sdk::data(ctx, state);
  for (int32_t i = ctx.begin; i < ctx.end; ++i) {
    const double limit = usph::sdk::get(ctx, elastic_limit, i);
    if (solid[i] != solid_state || std::isnan(limit)) continue;
    const double cap = usph::sdk::get(ctx, plastic_limit, i);
    const double fraction = std::min(1.0, usph::sdk::get(ctx, creep, i) * ctx.dt);
    const Mat<D> eps_p = plastic_return<D>(load<D>(ctx, elastic_strain, i), load<D>(ctx, plastic, i), limit,
                                           std::isnan(cap) ? HUGE_VAL : cap, fraction);
    store<D>(ctx, plastic, i, eps_p);
  }
}
}  // namespace

// Explicit plastic flow after the step (the end stage runs once per accepted step, so a retried step never flows
// twice), over the step's own dt, from the elastic strain the step's stress used.
void plastic_flow_pass(const usph_pass_context& ctx) {
  if (ctx.dimensions == 2) flow<2>(ctx);
  else flow<3>(ctx);
}

}  // namespace usph_elastic

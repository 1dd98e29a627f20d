// elastic: corotated SPH elasticity over a stored rest neighborhood (Becker, Ihmsen & Teschner 2009) with the
// corrected kernel gradient (Bonet & Lok 1999), zero-energy-mode control (Ganzenmueller 2015) and von Mises
// plasticity on the elastic strain (Mueller et al. 2004). Tables, handles and the per-bond geometry shared by
// elastic.cpp (descriptor, time step), rest_shape.cpp (capture and drop of bonds), corotated.cpp (deformation,
// stress, forces) and plasticity.cpp (the return rule).
#pragma once

#include <vector>

#include <Eigen/Dense>
#include <usph/sdk.hpp>
#include <usph/state.hpp>

namespace usph_elastic {

inline constexpr uint32_t per_particle = USPH_PROP_ANIMATABLE | USPH_PROP_PER_PARTICLE;

inline constexpr usph_property_desc properties[] = {
    usph::sdk::real_property("youngs_modulus", "Young's modulus E: stiffness in tension", "Pa", 1.0e5, 1.0e-6, 1.0e12,
                             per_particle),
    usph::sdk::real_property("poisson_ratio", "Poisson's ratio nu: lateral contraction; 0.5 would be incompressible",
                             "1", 0.3, 0.0, 0.499, USPH_PROP_PER_PARTICLE),
    usph::sdk::real_property("rest_density", "density of the undeformed material: sets the particle mass", "kg/m^3",
                             1000.0, 1.0e-3, 1.0e6, USPH_PROP_PER_PARTICLE),
    usph::sdk::real_property("damping", "rate gamma at which motion relative to the body's rigid motion decays: "
                             "each step v -> v_rigid + (v - v_rigid) exp(-w gamma dt); a body (particles joined by "
                             "bonds) that holds a pinned particle has no rigid motion. Every vibration mode decays "
                             "as exp(-gamma t / 2); 2 omega damps a mode omega critically", "1/s", 0.0, 0.0, 1.0e6,
                             per_particle),
    usph::sdk::real_property("kelvin_voigt_time", "Kelvin-Voigt retardation time tau: a stress tau dsigma/dt on the "
                             "strain rate in the rotated frame (rigid motion is not damped); a mode of angular "
                             "frequency omega loses the fraction tau omega / 2 of critical damping; costs a step "
                             "dt <= 0.125 h^2 / (tau c^2)", "s", 0.0, 0.0, 10.0, per_particle),
    usph::sdk::real_property("elastic_limit", "von Mises yield: norm of the deviatoric elastic strain above which "
                             "the material flows plastically; absent: purely elastic", "1", 0.0, 0.0, 10.0,
                             USPH_PROP_DERIVED | per_particle),
    usph::sdk::real_property("plastic_limit", "largest norm of the plastic strain (Mueller et al. 2004 c_max); "
                             "absent: no limit", "1", 0.0, 0.0, 100.0, USPH_PROP_DERIVED | per_particle),
    usph::sdk::real_property("creep", "rate at which the strain beyond the yield surface turns plastic; the "
                             "fraction min(1, creep dt) of it flows per step (1e6: at once, perfect plasticity)",
                             "1/s", 1.0e6, 0.0, 1.0e12, per_particle),
    usph::sdk::real_property("hourglass_control", "Ganzenmueller 2015 alpha: penalty on the part of a bond's "
                             "stretch that the particle's deformation gradient does not explain (zero-energy modes)",
                             "1", 0.1, 0.0, 100.0, USPH_PROP_PER_PARTICLE),
};
inline constexpr auto youngs_modulus = usph::sdk::scalar_handle(properties, "youngs_modulus");
inline constexpr auto poisson_ratio = usph::sdk::scalar_handle(properties, "poisson_ratio");
inline constexpr auto rest_density = usph::sdk::scalar_handle(properties, "rest_density");
inline constexpr auto damping = usph::sdk::scalar_handle(properties, "damping");
inline constexpr auto kelvin_voigt_time = usph::sdk::scalar_handle(properties, "kelvin_voigt_time");
inline constexpr auto elastic_limit = usph::sdk::scalar_handle(properties, "elastic_limit");
inline constexpr auto plastic_limit = usph::sdk::scalar_handle(properties, "plastic_limit");
inline constexpr auto creep = usph::sdk::scalar_handle(properties, "creep");
inline constexpr auto hourglass_control = usph::sdk::scalar_handle(properties, "hourglass_control");

inline constexpr uint32_t kept = USPH_CHANNEL_PERSISTENT | USPH_CHANNEL_NO_OUTPUT;

inline constexpr usph_channel_desc channels[] = {
    usph::sdk::channel("elastic_bonds", "rest neighbors: the particles bonded to this one", "1",
                       USPH_CHANNEL_PARTICLE_INDEX, 1, USPH_CHANNEL_PERSISTENT | USPH_CHANNEL_RAGGED),
    usph::sdk::channel("elastic_rest", "per bond: rest vector X_ij in i's frame, then X_ji in j's frame", "m",
                       USPH_CHANNEL_REAL, 6, kept | USPH_CHANNEL_RAGGED),
    usph::sdk::channel("elastic_bond_gradient", "per bond, fixed between transitions: L_i grad W0_ij, then "
                       "L_j grad W0_ji, then W0(|X_ij|) / |X_ij|^2 for the hourglass penalty", "1/m^D",
                       USPH_CHANNEL_REAL, 7, kept | USPH_CHANNEL_RAGGED),
    usph::sdk::channel("elastic_volume", "rest volume V0 = m / rest_density at capture", "m^3", USPH_CHANNEL_REAL, 1,
                       kept),
    usph::sdk::channel("elastic_correction", "corrected-gradient matrix L = (sum_j V0_j grad W0_ij X_ij^T)^-1", "1",
                       USPH_CHANNEL_REAL, 9, kept),
    usph::sdk::channel("elastic_state", "1: solid (holds a rest neighborhood); 2: bonded but its bonds span too "
                       "little (|L| over 4 times a full lattice's) or are fewer than a lattice corner's, so it "
                       "carries no stress of its own; 0: not solid", "1", USPH_CHANNEL_INT32, 1,
                       USPH_CHANNEL_PERSISTENT),
    usph::sdk::channel("elastic_plastic_strain", "plastic strain in the rest frame (3x3, row-major)", "1",
                       USPH_CHANNEL_REAL, 9, USPH_CHANNEL_PERSISTENT),
    usph::sdk::channel("elastic_strain", "elastic strain S - I - eps_p of the step's start, in the rest frame; the "
                       "end stage returns it to the yield surface", "1", USPH_CHANNEL_REAL, 9, USPH_CHANNEL_NO_OUTPUT),
    usph::sdk::channel("elastic_deformation", "deformation gradient F (3x3, row-major)", "1", USPH_CHANNEL_REAL, 9,
                       USPH_CHANNEL_NO_OUTPUT),
    usph::sdk::channel("elastic_force_matrix", "w V0 P: weight x rest volume x first Piola-Kirchhoff stress "
                       "(3x3, row-major)", "N m", USPH_CHANNEL_REAL, 9, USPH_CHANNEL_NO_OUTPUT),
    usph::sdk::channel("elastic_energy_density", "stored elastic energy per rest volume", "J/m^3", USPH_CHANNEL_REAL,
                       1, 0u),
    usph::sdk::channel("elastic_von_mises", "von Mises equivalent of the stress in the rotated frame", "Pa",
                       USPH_CHANNEL_REAL, 1, 0u),
};
inline constexpr auto bonds = usph::sdk::ragged_handle<int32_t>(channels, "elastic_bonds");
inline constexpr auto rest = usph::sdk::ragged_handle<usph_real>(channels, "elastic_rest");
inline constexpr auto bond_gradient = usph::sdk::ragged_handle<usph_real>(channels, "elastic_bond_gradient");
inline constexpr auto volume = usph::sdk::channel_handle<usph_real>(channels, "elastic_volume");
inline constexpr auto correction = usph::sdk::channel_handle<usph_real>(channels, "elastic_correction");
inline constexpr auto state = usph::sdk::channel_handle<int32_t>(channels, "elastic_state");
inline constexpr auto plastic = usph::sdk::channel_handle<usph_real>(channels, "elastic_plastic_strain");
inline constexpr auto elastic_strain = usph::sdk::channel_handle<usph_real>(channels, "elastic_strain");
inline constexpr auto deformation = usph::sdk::channel_handle<usph_real>(channels, "elastic_deformation");
inline constexpr auto force_matrix = usph::sdk::channel_handle<usph_real>(channels, "elastic_force_matrix");
inline constexpr auto energy_density = usph::sdk::channel_handle<usph_real>(channels, "elastic_energy_density");
inline constexpr auto von_mises = usph::sdk::channel_handle<usph_real>(channels, "elastic_von_mises");

template <int D>
using Mat = Eigen::Matrix<double, D, D>;
template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

// A 3x3 row-major matrix channel: component (r, c) of particle i.
inline double get9(const usph_pass_context& ctx, usph::sdk::ChannelHandle<usph_real> h, int32_t i, int r, int c) {
  return usph::sdk::data(ctx, h, uint32_t(3 * r + c))[i];
}
template <int D>
Mat<D> load(const usph_pass_context& ctx, usph::sdk::ChannelHandle<usph_real> h, int32_t i) {
  Mat<D> m;
  for (int r = 0; r < D; ++r)
    for (int c = 0; c < D; ++c) m(r, c) = get9(ctx, h, i, r, c);
  return m;
}
// Stores the D x D block; the rest of the 3x3 stays as `fill` on the diagonal (1 for F in 2D, 0 otherwise).
template <int D>
void store(const usph_pass_context& ctx, usph::sdk::ChannelHandle<usph_real> h, int32_t i, const Mat<D>& m,
           double fill = 0.0) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      usph::sdk::data(ctx, h, uint32_t(3 * r + c))[i] = (r < D && c < D) ? m(r, c) : (r == c ? fill : 0.0);
}

// Component c of bond e's cached vector: the corrected gradient g_ij (0-2) or g_ji (3-5).
template <int D>
Vec<D> bond_vector(const usph::sdk::Ragged<usph_real>& G, int32_t e, bool reverse = false) {
  Vec<D> v;
  for (int a = 0; a < D; ++a) v(a) = G.at(uint32_t(a + (reverse ? 3 : 0)))[e];
  return v;
}

// Bond e of particle i: its rest vector X_ij (in i's frame) or X_ji (in j's frame, `reverse`).
template <int D>
Vec<D> rest_vector(const usph::sdk::Ragged<usph_real>& R, int32_t e, bool reverse = false) {
  Vec<D> v;
  for (int a = 0; a < D; ++a) v(a) = R.at(uint32_t(a + (reverse ? 3 : 0)))[e];
  return v;
}

// grad_i W(x0_i - x0_j) for the rest vector X = x0_j - x0_i: -(dW/dr / r) X.
template <int D>
Vec<D> rest_gradient(const usph::kernels::Kernel& k, const Vec<D>& X) {
  return -k.derivative_over_r(X.norm()) * X;
}

// x_j - x_i now (minimum image on periodic axes).
template <int D>
Vec<D> current_offset(const usph_pass_context& ctx, int32_t i, int32_t j) {
  Vec<D> v;
  for (int a = 0; a < D; ++a) v(a) = -usph::sdk::delta(ctx, a, i, j);
  return v;
}

// Lame parameters of particle i.
struct Lame {
  double lambda, mu;
};
inline Lame lame(const usph_pass_context& ctx, int32_t i) {
  const double E = usph::sdk::get(ctx, youngs_modulus, i), nu = usph::sdk::get(ctx, poisson_ratio, i);
  return {E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), E / (2.0 * (1.0 + nu))};
}

// F_i = sum_j V0_j (x_j - x_i) g_ij^T over i's bonds, g_ij = L_i grad W0_ij (corrected: exact for a linear field).
template <int D>
Mat<D> deformation_gradient(const usph_pass_context& ctx, int32_t i);
// R of the polar decomposition F = R S (det R = +1, also for an inverted F).
template <int D>
Mat<D> rotation_of(const Mat<D>& F);
// L_i from i's bonds and rest volumes; the pseudo-inverse where the bonds span fewer than D directions.
template <int D>
Mat<D> correction_matrix(const usph_pass_context& ctx, const usph::kernels::Kernel& k, int32_t i);
// Fills elastic_bond_gradient from the rest vectors and every particle's L (after a transition).
template <int D>
void cache_bond_gradients(const usph_pass_context& ctx, const usph::kernels::Kernel& k);

// Plastic strain after the return of `elastic_strain` (total minus plastic, rotated frame) over the fraction f.
template <int D>
Mat<D> plastic_return(const Mat<D>& elastic_strain, const Mat<D>& plastic_strain, double limit, double cap,
                      double fraction);

// Per-body sums of the damping hook, kept between steps so that it allocates only when the particle count grows.
struct BodySums {
  std::vector<int32_t> parent;  // union-find over bonds; -1: not in a body
  std::vector<int32_t> body;    // dense body index of each root
  std::vector<double> sums;     // per body: mass, m r, m v, m r x v, inertia (see damping.cpp)
};

// Per-instance state: what has been reported once, and the damping hook's buffers.
struct Instance {
  bool warned_no_lists = false;
  double lattice_correction = 0.0;  // |L|_2 of a particle inside a full lattice (0: not computed yet)
  int corner_bonds = 0;             // bonds of a lattice corner (with lattice_correction): fewer carry no stress
  BodySums bodies;
  // Checkpoints (ABI 1.3): the warning flag; the lattice value is recomputed and the body sums are per step.
  void save(usph::sdk::StateWriter& w) const { w.put(uint8_t(warned_no_lists)); }
  void load(usph::sdk::StateReader& r) { warned_no_lists = r.get<uint8_t>("the elastic warning flag") != 0; }
};

inline constexpr int solid_state = 1, degenerate_state = 2;
// A bond set whose |L|_2 exceeds this multiple of the full lattice's would make the particle too stiff for the
// step (a lattice corner has 3.0 in 2D, 3.4 in 3D).
inline constexpr double max_correction_ratio = 4.0;

// The passes and the hooks.
void deformation_pass(const usph_pass_context& ctx);
void force_pass(const usph_pass_context& ctx);
void plastic_flow_pass(const usph_pass_context& ctx);
void update_rest_shape(const usph_pass_context& ctx);
// The integrate-stage hook: motion relative to each body's rigid motion decays at the rate `damping`.
void damp_relative_motion(const usph_pass_context& ctx);

}  // namespace usph_elastic

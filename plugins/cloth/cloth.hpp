// cloth: a sheet of particles held by springs to its rest neighborhood (Lenaerts & Dutre 2009, sec. 4: the elastic
// model with the orientation of the reference neighbors discarded; Provot 1995 springs with Kelvin-Voigt damping)
// and a bending energy on a linear-precision Laplacian of the rest neighborhood (a particle form of the quadratic
// bending model of Bergou, Wardetzky, Harmon, Zorin & Grinspun 2006). Tables and handles shared by cloth.cpp
// (descriptor, time step), rest_shape.cpp (capture and drop of bonds, the coefficients), springs.cpp (the forces).
#pragma once

#include <array>

#include <usph/sdk.hpp>
#include <usph/state.hpp>

namespace usph_cloth {

inline constexpr uint32_t per_particle = USPH_PROP_ANIMATABLE | USPH_PROP_PER_PARTICLE;

inline constexpr usph_property_desc properties[] = {
    usph::sdk::real_property("stretch_stiffness", "membrane stiffness Y t: tension per unit width per unit strain "
                             "under uniaxial stress along the sheet's lattice axes (a 2D scene's line: tension per "
                             "metre of depth per unit strain)", "N/m", 1.0e3, 0.0, 1.0e9, per_particle),
    usph::sdk::real_property("bend_stiffness", "bending rigidity B = Y t^3 / (12 (1 - nu^2)): moment per unit width "
                             "per unit curvature; the rest shape it returns to is flat", "N m", 0.0, 0.0, 1.0e6,
                             per_particle),
    usph::sdk::real_property("damping", "Kelvin-Voigt time tau of the springs: a bond's force is k (stretch + tau "
                             "d stretch/dt); a mode of angular frequency omega loses the fraction tau omega / 2 of "
                             "critical damping; rigid motion is not damped", "s", 0.0, 0.0, 10.0, per_particle),
    usph::sdk::real_property("air_drag", "rate gamma at which the air slows the sheet: each step v -> v exp(-w "
                             "gamma dt), exact, so it limits no step (a linear drag: it damps swinging and settles a "
                             "drape; 2 omega damps a mode omega critically)", "1/s", 0.0, 0.0, 1.0e6, per_particle),
    usph::sdk::real_property("rest_density", "density of the one-spacing-thick sheet: the areal density is "
                             "rest_density x particle_spacing (cotton, 0.15 kg/m^2, is 15 kg/m^3 at d = 1 cm)",
                             "kg/m^3", 100.0, 1.0e-3, 1.0e6, USPH_PROP_PER_PARTICLE),
};
inline constexpr auto stretch_stiffness = usph::sdk::scalar_handle(properties, "stretch_stiffness");
inline constexpr auto bend_stiffness = usph::sdk::scalar_handle(properties, "bend_stiffness");
inline constexpr auto damping = usph::sdk::scalar_handle(properties, "damping");
inline constexpr auto air_drag = usph::sdk::scalar_handle(properties, "air_drag");
inline constexpr auto rest_density = usph::sdk::scalar_handle(properties, "rest_density");

inline constexpr uint32_t kept = USPH_CHANNEL_PERSISTENT | USPH_CHANNEL_NO_OUTPUT;

// Per bond (i, j), stored on both particles: the rest length, i's Laplacian coefficient for j, j's for i.
inline constexpr uint32_t rest_length = 0, own_coefficient = 1, other_coefficient = 2;

inline constexpr usph_channel_desc channels[] = {
    usph::sdk::channel("cloth_bonds", "rest neighbors: the particles of the same sheet bonded to this one", "1",
                       USPH_CHANNEL_PARTICLE_INDEX, 1, USPH_CHANNEL_PERSISTENT | USPH_CHANNEL_RAGGED),
    usph::sdk::channel("cloth_bond_rest", "per bond: rest length l0, this particle's Laplacian coefficient c_ij, "
                       "the partner's c_ji", "m, 1/m^2, 1/m^2", USPH_CHANNEL_REAL, 3, kept | USPH_CHANNEL_RAGGED),
    usph::sdk::channel("cloth_state", "1: bonded (holds a rest neighborhood); 0: not cloth", "1", USPH_CHANNEL_INT32,
                       1, USPH_CHANNEL_PERSISTENT),
    usph::sdk::channel("cloth_laplacian", "bending vector Delta_i = sum_j c_ij (x_j - x_i): the Laplacian of the "
                       "position, the mean-curvature normal for a sheet", "1/m", USPH_CHANNEL_REAL, 3,
                       USPH_CHANNEL_NO_OUTPUT),
    usph::sdk::channel("cloth_stretch", "largest strain (l - l0) / l0 of the particle's bonds at the step's start",
                       "1", USPH_CHANNEL_REAL, 1, 0u),
    usph::sdk::channel("cloth_energy", "stored energy at the step's start: half of each bond's spring energy "
                       "plus the particle's bending energy", "J", USPH_CHANNEL_REAL, 1, 0u),
};
inline constexpr auto bonds = usph::sdk::ragged_handle<int32_t>(channels, "cloth_bonds");
inline constexpr auto bond_rest = usph::sdk::ragged_handle<usph_real>(channels, "cloth_bond_rest");
inline constexpr auto state = usph::sdk::channel_handle<int32_t>(channels, "cloth_state");
inline constexpr auto laplacian = usph::sdk::channel_handle<usph_real>(channels, "cloth_laplacian");
inline constexpr auto stretch = usph::sdk::channel_handle<usph_real>(channels, "cloth_stretch");
inline constexpr auto energy = usph::sdk::channel_handle<usph_real>(channels, "cloth_energy");

using Vec = std::array<double, 3>;

// x_j - x_i now (minimum image on periodic axes); the z component is 0 in 2D.
inline Vec offset(const usph_pass_context& ctx, int32_t i, int32_t j) {
  Vec d{0.0, 0.0, 0.0};
  for (uint32_t a = 0; a < ctx.dimensions; ++a) d[a] = -usph::sdk::delta(ctx, int(a), i, j);
  return d;
}
inline double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The network's constants for the scene's kernel, support and spacing, from a full rest lattice of the sheet
// (a line in 2D, a square lattice in 3D): spring k_ij = Y kappa W(l0_ij) gives the membrane stiffness Y under
// uniaxial stress along a lattice axis.
struct Lattice {
  double kappa = 0.0;  // 0: not computed yet
  double area = 0.0;   // the sheet's area per particle, d (2D: length per metre of depth) or d^2
};

// Per-instance state: what has been reported once, and the lattice constants (recomputed, not saved).
struct Instance {
  bool warned_no_lists = false;
  bool warned_thick = false;
  Lattice lattice;
  void save(usph::sdk::StateWriter& w) const { w.put(uint8_t(warned_no_lists)), w.put(uint8_t(warned_thick)); }
  void load(usph::sdk::StateReader& r) {
    warned_no_lists = r.get<uint8_t>("the cloth no-lists warning flag") != 0;
    warned_thick = r.get<uint8_t>("the cloth thickness warning flag") != 0;
  }
};

const Lattice& lattice(const usph_pass_context& ctx);

// What the force and step-limit loops need per pass, looked up once.
struct Constants {
  usph::kernels::Kernel kernel;
  Lattice lattice;
  explicit Constants(const usph_pass_context& ctx) : kernel(usph::sdk::kernel_of(ctx)), lattice(usph_cloth::lattice(ctx)) {}
  // Spring constant of the bond (i, j) of rest length l0, N/m (2D: per metre of depth).
  double spring(const usph_pass_context& ctx, int32_t i, int32_t j, double l0) const {
    const double Y = 0.5 * (usph::sdk::get(ctx, stretch_stiffness, i) + usph::sdk::get(ctx, stretch_stiffness, j));
    return Y * lattice.kappa * kernel.value(l0);
  }
  // Bending constant of particle i: B_i times its area, so that E_i = 1/2 kb_i |Delta_i|^2.
  double bending(const usph_pass_context& ctx, int32_t i) const {
    return usph::sdk::get(ctx, bend_stiffness, i) * lattice.area;
  }
};

// The passes and the hooks.
void laplacian_pass(const usph_pass_context& ctx);
void force_pass(const usph_pass_context& ctx);
void drag_pass(const usph_pass_context& ctx);
void update_rest_shape(const usph_pass_context& ctx);

}  // namespace usph_cloth

// cohesion: surface tension after Akinci, Akinci & Teschner 2013, "Versatile surface tension and adhesion for SPH
// fluids" (ACM TOG 32(6), eq. 1-4): a cohesion term with the spline C(r) of eq. 2 and a curvature term on the
// surface normals n_i = h sum_j m_j / rho_j grad W_ij of eq. 3, corrected by K_ij = 2 rho0 / (rho_i + rho_j):
//   a_i += -gamma_ij sum_j w_ij K_ij [ m_j C(r_ij) x_ij / r_ij + (n_i - n_j) ]
// with the pair weight w_ij = min(w_i, w_j) and gamma_ij the pair mean. It needs the fluid's densities, so it runs
// after the fluid's density stage: normals in the state stage, forces in the forces stage. See README.md.
//
// Built only against the installed SDK (find_package(usph)): it includes nothing but <usph/sdk.hpp>.
#include <cmath>

#include <usph/sdk.hpp>

namespace {

constexpr usph_property_desc properties[] = {
    usph::sdk::real_property("tension",
                             "the coefficient gamma of Akinci et al. 2013, eq. 1 and 2, on both the cohesion and the "
                             "curvature term (a model coefficient, not the physical surface tension in N/m)",
                             "see README", 1.0, 0.0, 1.0e3, USPH_PROP_ANIMATABLE | USPH_PROP_PER_PARTICLE),
};
constexpr auto tension = usph::sdk::scalar_handle(properties, "tension");

constexpr usph_channel_desc channels[] = {
    usph::sdk::channel("cohesion_normal", "surface normal n = h sum_j m_j / rho_j grad W_ij (Akinci 2013, eq. 3)", "1",
                       USPH_CHANNEL_REAL, 3, 0),
};
constexpr auto normal = usph::sdk::channel_handle<usph_real>(channels, "cohesion_normal");

// Akinci 2013, eq. 2: C(r) = 32 / (pi H^9) * {2 (H - r)^3 r^3 - H^6 / 64 for r <= H/2; (H - r)^3 r^3 for r <= H}.
double spline(double r, double H) {
  if (r <= 0.0 || r >= H) return 0.0;
  const double a = (H - r) * (H - r) * (H - r) * r * r * r;
  const double H3 = H * H * H;
  const double value = 2.0 * r > H ? a : 2.0 * a - H3 * H3 / 64.0;
  return 32.0 / (usph::kernels::pi * H3 * H3 * H3) * value;
}

// A neighbor takes part when it carries the behavior and has a density (the fluid computed one).
bool takes_part(const usph_pass_context& c, int32_t j) { return usph::sdk::weight(c, j) > 0.0 && c.density[j] > 0.0; }

// State stage (pair): the densities of every particle were written in the density stage, so a neighbor's may be
// read here; the normal is written for the particles of this range only.
void normals(const usph_pass_context& c) {
  const auto k = usph::sdk::kernel_of(c);
  const double h = 0.5 * c.support;
  double* n[3] = {usph::sdk::data(c, normal, 0), usph::sdk::data(c, normal, 1), usph::sdk::data(c, normal, 2)};
  for (int32_t i = c.begin; i < c.end; ++i) n[0][i] = n[1][i] = n[2][i] = 0.0;
  usph::sdk::for_each_weighted(c, [&](int32_t i, double) {
    double sum[3] = {0.0, 0.0, 0.0};
    usph::sdk::for_each_neighbor(c, i, [&](int32_t j, const auto& d, double r) {
      if (!takes_part(c, j)) return;
      const double f = k.derivative_over_r(r) * c.mass[j] / c.density[j];
      for (size_t a = 0; a < d.size(); ++a) sum[a] += f * d[a];
    });
    for (int a = 0; a < 3; ++a) n[a][i] = h * sum[a];
  });
}

// Forces stage (pair): the normals of every particle were written in the state stage.
void forces(const usph_pass_context& c) {
  const double H = c.support;
  const double* n[3] = {usph::sdk::data(c, normal, 0), usph::sdk::data(c, normal, 1), usph::sdk::data(c, normal, 2)};
  usph::sdk::for_each_weighted(c, [&](int32_t i, double wi) {
    if (!(c.density[i] > 0.0)) return;
    const double rho0 = std::isfinite(c.rest_density[i]) ? c.rest_density[i] : c.density[i];
    const double gi = usph::sdk::get(c, tension, i);
    double acc[3] = {0.0, 0.0, 0.0};
    usph::sdk::for_each_neighbor(c, i, [&](int32_t j, const auto& d, double r) {
      if (!takes_part(c, j) || r <= 0.0) return;
      // Symmetric in i and j (pair weight, mean gamma, K_ij), so equal-mass pairs conserve momentum.
      const double wij = usph::sdk::pair_weight(wi, usph::sdk::weight(c, j));
      const double gamma = 0.5 * (gi + usph::sdk::get(c, tension, j));
      const double K = 2.0 * rho0 / (c.density[i] + c.density[j]);
      const double cohesion = c.mass[j] * spline(r, H) / r;
      for (size_t a = 0; a < d.size(); ++a) acc[a] -= wij * gamma * K * (cohesion * d[a] + (n[a][i] - n[a][j]));
    });
    for (uint32_t a = 0; a < c.dimensions; ++a) c.acceleration[a][i] += acc[a];
  });
}

constexpr usph_pass_desc passes[] = {
    usph::sdk::pass("normals", USPH_PASS_PAIR, USPH_STAGE_STATE, &usph::sdk::kernel<&normals>),
    usph::sdk::pass("tension", USPH_PASS_PAIR, USPH_STAGE_FORCES, &usph::sdk::kernel<&forces>),
};

constexpr usph_behavior_desc cohesion = usph::sdk::behavior(
    "cohesion", "1.0.0",
    "Surface tension after Akinci, Akinci & Teschner 2013 (eq. 1-4): cohesion with the spline C(r) and curvature "
    "from the surface normals n = h sum m_j/rho_j grad W, corrected by K_ij = 2 rho0/(rho_i + rho_j). Property "
    "tension (gamma, a model coefficient in [0, 1e3], default 1). Needs a fluid for the densities. Failure modes: "
    "explicit and stiff for large gamma (the step is not limited by it); the 3D normalisation of C is used in 2D "
    "too; particles of unequal mass break exact momentum conservation of the curvature term.",
    properties, channels, passes);

const usph_behavior_desc* const behaviors[] = {&cohesion};
constexpr usph_library_desc library = usph::sdk::library("usph-cohesion-example", "1.0.0", behaviors);

}  // namespace

const usph_library_desc* usph_cohesion_entry(uint32_t, uint32_t, const usph_host_api*) { return &library; }
USPH_PLUGIN_ENTRY(usph_cohesion_entry)
USPH_ADVERTISE_BEHAVIOR(usph_cohesion_entry, cohesion)

// gravity: a uniform body force (Lenaerts & Dutré 2009, section 3.1: "Gravitation is a simple example of such a
// behavior, where the constant gravitational acceleration g is a property"). Adds w * g to each particle's
// acceleration, w being the particle's blended weight of this behavior.
#include <usph/sdk.hpp>

namespace {

constexpr usph_property_desc properties[] = {
    usph::sdk::vec3_property("g", "gravitational acceleration vector; in 2D give [gx, gy]", "m/s^2", 0.0, -9.81,
                             0.0, -1.0e4, 1.0e4, USPH_PROP_ANIMATABLE | USPH_PROP_PER_PARTICLE),
};
constexpr auto prop_g = usph::sdk::vec3_handle(properties, "g");

void apply_gravity(const usph_pass_context& ctx) {
  const usph_real_view& w = ctx.weight;
  const usph_real_view& g = ctx.properties[prop_g.index];
  for (uint32_t a = 0; a < ctx.dimensions; ++a) {
    usph_real* acc = ctx.acceleration[a];
    for (int32_t i = ctx.begin; i < ctx.end; ++i) {
      const double wi = w.data[i * w.stride];
      acc[i] += wi * g.data[i * g.stride + a * g.component_stride];
    }
  }
}

constexpr usph_pass_desc passes[] = {
    usph::sdk::pass("gravity", USPH_PASS_PARTICLE, USPH_STAGE_FORCES, &usph::sdk::kernel<&apply_gravity>),
};

constexpr usph_behavior_desc gravity = usph::sdk::behavior(
    "gravity", "1.0.0",
    "Uniform gravitational acceleration g applied to every particle in proportion to its weight "
    "(Lenaerts & Dutre 2009, sec. 3.1). Failure modes: none of its own; a large |g| shortens the force-limited "
    "time step dt <= 0.25 sqrt(h/|g|).",
    properties, passes);

const usph_behavior_desc* const behaviors[] = {&gravity};
constexpr usph_library_desc library = usph::sdk::library("usph-gravity", "1.0.0", behaviors);

}  // namespace

const usph_library_desc* usph_gravity_entry(uint32_t, uint32_t, const usph_host_api*) { return &library; }
USPH_PLUGIN_ENTRY(usph_gravity_entry)
USPH_ADVERTISE_BEHAVIOR(usph_gravity_entry, gravity)

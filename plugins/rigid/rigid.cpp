// rigid: the descriptors (rigid, and contact: rigid's contact alone), the hooks that capture, drop and commit bodies, and the time-step limit. The method is in
// body.cpp (sums and integration) and contact.cpp (contact); README.md has the equations, parameters and failure
// modes.
#include <algorithm>
#include <cmath>
#include <limits>

#include "rigid.hpp"

namespace usph_rigid {
namespace {

bool carries_weight(const usph_pass_context& ctx, int32_t k) {
  for (int32_t e = ctx.cluster_offsets[k]; e < ctx.cluster_offsets[k + 1]; ++e)
    if (usph::sdk::weight(ctx, ctx.cluster_members[e]) > 0.0) return true;
  return false;
}

// Setup captures every body that carries weight; begin captures a body whose weight first rises above 0 and drops
// one whose weight has fallen to 0 everywhere; end commits the accepted step's motion.
void stage_hook(const usph_pass_context& ctx, uint32_t stage) {
  auto& bodies = instance(ctx).bodies;
  if (bodies.size() < size_t(ctx.set_count)) bodies.resize(size_t(ctx.set_count));
  for (int32_t k = 0; k < ctx.cluster_count; ++k) {
    Body& b = bodies[size_t(ctx.cluster_set[k])];
    if (stage == USPH_STAGE_END) {
      b.now = b.next;
    } else if (stage == USPH_STAGE_SETUP || !b.live) {
      if (carries_weight(ctx, k)) capture_body(ctx, k);
    } else if (!carries_weight(ctx, k)) {
      b.live = false;
    }
  }
}

// Contact springs: dt <= courant h / c, h = H/2, for the contact speed c (a contact's angular frequency is c / d),
// on the particles that may touch something within the step. The host's CFL bounds keep a step's travel below
// courant h (velocity) + courant^2 h / 2 (acceleration), so two particles close by at most twice that: a pair
// farther apart than d + (2 courant + courant^2) h cannot meet (a body afloat or in flight keeps the others'
// step). Where that reach is not inside the support, the lists cannot tell, and every particle is bounded.
template <bool Rigid>
double max_dt(const usph_pass_context& ctx) {
  const double h = 0.5 * ctx.support;
  const double reach = ctx.spacing + (2.0 + ctx.courant) * ctx.courant * h;
  const bool lists_see = reach + 0.125 * ctx.spacing < ctx.support && ctx.neighbor_offsets != nullptr;
  double dt = std::numeric_limits<double>::infinity();
  for (int32_t i = 0; i < ctx.particle_count; ++i) {
    if (!(usph::sdk::weight(ctx, i) > 0.0)) continue;
    const double bound = ctx.courant * h / usph::sdk::get(ctx, contact_speed, i);
    if (bound < dt && (!lists_see || may_touch<Rigid>(ctx, i, reach))) dt = bound;
  }
  return dt;
}

constexpr usph_pass_desc passes[] = {
    usph::sdk::pass("clear_contacts", USPH_PASS_PARTICLE, USPH_STAGE_SETUP, &usph::sdk::kernel<&clear_contacts>),
    usph::sdk::pass("presence", USPH_PASS_PARTICLE, USPH_STAGE_BEGIN, &usph::sdk::kernel<&publish_presence<true>>),
    usph::sdk::pass("contact", USPH_PASS_PAIR, USPH_STAGE_FORCES, &usph::sdk::kernel<&contact_forces<true>>),
    usph::sdk::pass("body_forces", USPH_PASS_CLUSTER, USPH_STAGE_CLUSTERS, &usph::sdk::kernel<&sum_forces>),
    usph::sdk::pass("rigid_motion", USPH_PASS_CLUSTER, USPH_STAGE_INTEGRATE, &usph::sdk::kernel<&move_rigidly>),
    usph::sdk::pass("contact_history", USPH_PASS_PAIR, USPH_STAGE_END,
                    &usph::sdk::kernel<&update_contact_history<true>>),
};

constexpr usph_behavior_desc make_rigid() {
  usph_behavior_desc d = usph::sdk::behavior(
      "rigid", "1.1.0",
      "Rigid bodies from particles, one per set (Lenaerts & Dutre 2009 Fig. 3c; methods brief sec. 9): F = sum w m a "
      "and tau = sum w (x - c) x m a over the body's particles, v += dt F/M, L += dt tau, omega = R I0^-1 R^T L, "
      "q <- exp(omega dt) q, particles moved to c + R r0 with v + omega x R r0 (blended by weight). Contact with "
      "other bodies, sets carrying contact and static boundaries: spring-dashpot with Coulomb friction and tangential history (Cundall & "
      "Strack 1979), k = m_eff (contact_speed/d)^2. dt <= courant h / contact_speed while a particle may touch "
      "something within the step. Fluids see the particles as "
      "moving boundaries and push back through them. Failure modes: a body thinner than two particles can be "
      "tunnelled through; bodies lighter than about a tenth of the fluid's density are unstable (explicit coupling), "
      "under DFSPH (by a model, not measured) bodies lighter than about a fifth of their added mass (a square below "
      "about 0.25 of the fluid's "
      "density; fluid README).",
      properties, channels, passes);
  d.hook_stages = 1u << USPH_STAGE_SETUP | 1u << USPH_STAGE_BEGIN | 1u << USPH_STAGE_END;
  d.stage_hook = &usph::sdk::hook<&stage_hook>;
  d.max_dt = &usph::sdk::max_dt<&max_dt<true>>;
  d.create = &usph::sdk::create_state<Instance>;
  d.destroy = &usph::sdk::destroy_state<Instance>;
  d.save_state = &usph::sdk::save_state<Instance>;
  d.load_state = &usph::sdk::load_state<Instance>;
  return d;
}

constexpr usph_pass_desc contact_passes[] = {
    usph::sdk::pass("clear_contacts", USPH_PASS_PARTICLE, USPH_STAGE_SETUP, &usph::sdk::kernel<&clear_contacts>),
    usph::sdk::pass("presence", USPH_PASS_PARTICLE, USPH_STAGE_BEGIN, &usph::sdk::kernel<&publish_presence<false>>),
    usph::sdk::pass("contact", USPH_PASS_PAIR, USPH_STAGE_FORCES, &usph::sdk::kernel<&contact_forces<false>>),
    usph::sdk::pass("contact_history", USPH_PASS_PAIR, USPH_STAGE_END,
                    &usph::sdk::kernel<&update_contact_history<false>>),
};

// The rigid behavior's contact alone, for solids without their own (an elastic body is a set that carries it).
constexpr usph_behavior_desc make_contact() {
  usph_behavior_desc d = usph::sdk::behavior(
      "contact", "1.1.0",
      "Contact through the particles for solids without their own (elastic bodies): a particle of a set that carries "
      "contact touches static boundaries (one smooth wall) and the particles of rigid bodies and of other sets that "
      "carry contact, closer than the spacing d; spring-dashpot with Coulomb friction and tangential history (Cundall & Strack "
      "1979), k = m_eff (contact_speed/d)^2, the same law as rigid's. dt <= courant h / contact_speed while a "
      "particle may touch something within the step. Particles "
      "of one set never touch each other. Failure modes: a set that also carries rigid is pushed twice; bodies "
      "thinner than two particles can be tunnelled through.",
      contact_properties, contact_channels, contact_passes);
  d.max_dt = &usph::sdk::max_dt<&max_dt<false>>;
  return d;
}

constexpr usph_behavior_desc rigid = make_rigid();
constexpr usph_behavior_desc contact = make_contact();
const usph_behavior_desc* const behaviors[] = {&rigid, &contact};
constexpr usph_library_desc library = usph::sdk::library("usph-rigid", "1.0.0", behaviors);

}  // namespace
}  // namespace usph_rigid

const usph_library_desc* usph_rigid_entry(uint32_t, uint32_t, const usph_host_api*) { return &usph_rigid::library; }
USPH_PLUGIN_ENTRY(usph_rigid_entry)
USPH_ADVERTISE_BEHAVIOR(usph_rigid_entry, rigid)
USPH_ADVERTISE_BEHAVIOR(usph_rigid_entry, contact)

// rigid: particle-sampled rigid bodies (methods brief sec. 9; Lenaerts & Dutre 2009 Fig. 3c, the cluster pass), one
// body per set that carries the behavior. Forces from every behavior on the body's particles are summed into force
// and torque in the clusters stage; the body integrates its momentum and angular momentum (quaternion orientation,
// inertia tensor from the particles) in the integrate stage and moves its particles rigidly. Contact between bodies
// and with static boundaries is a particle spring-dashpot with Coulomb friction after Cundall & Strack 1979.
// Tables, handles and the body state shared by rigid.cpp (descriptors, hooks), body.cpp (sums, integration) and
// contact.cpp (contact forces and their tangential history), which also serves the `contact` behavior: the same
// contact for solids without their own (elastic bodies).
#pragma once

#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <usph/sdk.hpp>
#include <usph/state.hpp>

namespace usph_rigid {

// The contact laws' properties, first in both tables so that their handles serve the rigid and the contact
// behavior alike.
#define USPH_CONTACT_PROPERTIES                                                                                        \
  usph::sdk::real_property("friction", "Coulomb friction coefficient mu of contacts with other bodies and static "    \
                           "boundaries (a body rests on a slope up to atan mu)", "1", 0.5, 0.0, 10.0,                 \
                           USPH_PROP_PER_PARTICLE),                                                                     \
  usph::sdk::real_property("restitution", "coefficient of restitution e of a contact: the normal dashpot's damping "  \
                           "ratio is -ln e / sqrt(pi^2 + ln^2 e)", "1", 0.2, 1.0e-3, 1.0, USPH_PROP_PER_PARTICLE),   \
  usph::sdk::real_property("contact_speed", "sets the contact stiffness k = m_eff (c / d)^2: a contact's period is "  \
                           "2 pi d / c, a body resting on N particles sinks N g d^2 / c^2, and dt <= courant h / c",  \
                           "m/s", 20.0, 1.0e-3, 1.0e4, USPH_PROP_PER_PARTICLE)

inline constexpr usph_property_desc contact_properties[] = {USPH_CONTACT_PROPERTIES};
inline constexpr usph_property_desc properties[] = {
    USPH_CONTACT_PROPERTIES,
    usph::sdk::real_property("rest_density", "density of the body's material: sets the particle mass", "kg/m^3",
                             1000.0, 1.0e-3, 1.0e6, USPH_PROP_PER_PARTICLE),
};
#undef USPH_CONTACT_PROPERTIES
inline constexpr auto rest_density = usph::sdk::scalar_handle(properties, "rest_density");
inline constexpr auto friction = usph::sdk::scalar_handle(properties, "friction");
inline constexpr auto restitution = usph::sdk::scalar_handle(properties, "restitution");
inline constexpr auto contact_speed = usph::sdk::scalar_handle(properties, "contact_speed");

// Tangential contact history: up to `slots` partners per particle, each with its accumulated shear displacement.
inline constexpr uint32_t slots = 8;
inline constexpr uint32_t kept = USPH_CHANNEL_PERSISTENT | USPH_CHANNEL_NO_OUTPUT;
inline constexpr uint32_t presence_components = 5;

#define USPH_CONTACT_CHANNELS                                                                                          \
  usph::sdk::channel("contact_partner", "contact partners of the tangential history (-1: free slot)", "1",             \
                     USPH_CHANNEL_PARTICLE_INDEX, slots, kept),                                                         \
  /* A channel holds at most 9 components: one per axis, a component per slot. */                                     \
  usph::sdk::channel("contact_shear_x", "per slot: accumulated tangential displacement, x", "m", USPH_CHANNEL_REAL,    \
                     slots, kept),                                                                                      \
  usph::sdk::channel("contact_shear_y", "per slot: accumulated tangential displacement, y", "m", USPH_CHANNEL_REAL,    \
                     slots, kept),                                                                                      \
  usph::sdk::channel("contact_shear_z", "per slot: accumulated tangential displacement, z", "m", USPH_CHANNEL_REAL,    \
                     slots, kept),                                                                                      \
  usph::sdk::channel("contact_wall_shear", "accumulated tangential displacement of the contact with static "           \
                     "boundaries", "m", USPH_CHANNEL_REAL, 3, kept),                                                    \
  usph::sdk::channel("contact_count", "contacts of this particle: other bodies' particles it touches, plus 1 when "   \
                     "it touches a static boundary", "1", USPH_CHANNEL_INT32, 1, 0u),                                  \
  /* What each behavior tells the other of its particles, so that rigid bodies and contact sets touch: written in */ \
  /* the begin stage of every step the behavior is active, stamped with the step's time (an older stamp: absent). */ \
  usph::sdk::channel("rigid_presence", "rigid weight, the step time it was written at, friction, restitution, "       \
                     "contact_speed", "1", USPH_CHANNEL_REAL, presence_components, kept, -1.0),                         \
  usph::sdk::channel("contact_presence", "contact weight, the step time it was written at, friction, restitution, "   \
                     "contact_speed", "1", USPH_CHANNEL_REAL, presence_components, kept, -1.0)

inline constexpr usph_channel_desc contact_channels[] = {USPH_CONTACT_CHANNELS};
inline constexpr usph_channel_desc channels[] = {
    USPH_CONTACT_CHANNELS,
    usph::sdk::channel("rigid_offset", "rest offset from the body's centre of mass, in the body frame", "m",
                       USPH_CHANNEL_REAL, 3, kept),
};
#undef USPH_CONTACT_CHANNELS
inline constexpr auto offset = usph::sdk::channel_handle<usph_real>(channels, "rigid_offset");
inline constexpr auto partner = usph::sdk::channel_handle<int32_t>(channels, "contact_partner");
inline constexpr usph::sdk::ChannelHandle<usph_real> shear[3] = {
    usph::sdk::channel_handle<usph_real>(channels, "contact_shear_x"),
    usph::sdk::channel_handle<usph_real>(channels, "contact_shear_y"),
    usph::sdk::channel_handle<usph_real>(channels, "contact_shear_z")};
inline constexpr auto wall_shear = usph::sdk::channel_handle<usph_real>(channels, "contact_wall_shear");
inline constexpr auto contacts = usph::sdk::channel_handle<int32_t>(channels, "contact_count");
inline constexpr auto rigid_presence = usph::sdk::channel_handle<usph_real>(channels, "rigid_presence");
inline constexpr auto contact_presence = usph::sdk::channel_handle<usph_real>(channels, "contact_presence");
// contact.cpp serves both behaviors with rigid's handles: the contact tables are the rigid tables' first entries.
static_assert(usph::sdk::scalar_handle(contact_properties, "contact_speed").index == contact_speed.index &&
              usph::sdk::scalar_handle(contact_properties, "friction").index == friction.index &&
              usph::sdk::scalar_handle(contact_properties, "restitution").index == restitution.index);
static_assert(usph::sdk::channel_handle<int32_t>(contact_channels, "contact_count").index == contacts.index &&
              usph::sdk::channel_handle<usph_real>(contact_channels, "contact_wall_shear").index == wall_shear.index &&
              usph::sdk::channel_handle<usph_real>(contact_channels, "rigid_presence").index == rigid_presence.index &&
              usph::sdk::channel_handle<usph_real>(contact_channels, "contact_presence").index ==
                  contact_presence.index);

// The state of one body: committed at the end of each accepted step, `next` written by the integrate pass.
struct Motion {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();    // centre of mass, m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // of the centre of mass, m/s
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();  // angular momentum about the centre, kg m^2/s
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

struct Body {
  bool live = false;
  double mass = 0.0;                                     // sum w m, kg (kg per metre of depth in 2D)
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();     // body frame, about the centre
  Eigen::Vector3d force = Eigen::Vector3d::Zero();       // clusters stage: sum w m a
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();      // clusters stage: sum w (x - c) x m a
  Motion now, next;
};

// Per-instance state: one body per set index.
struct Instance {
  std::vector<Body> bodies;
  // Checkpoints (ABI 1.3): every body, field by field (Eigen types are not trivially copyable).
  void save(usph::sdk::StateWriter& w) const;
  void load(usph::sdk::StateReader& r);
};

inline Instance& instance(const usph_pass_context& ctx) { return *static_cast<Instance*>(ctx.instance); }

// Angular velocity of a body in the given orientation: I(q)^-1 L with I(q) = R I0 R^T (about z alone in 2D).
Eigen::Vector3d angular_velocity(const Body& b, const Motion& m, uint32_t dimensions);

// Body and channel setup of cluster k (the setup hook, and the begin hook when a set's weight first rises).
void capture_body(const usph_pass_context& ctx, int32_t k);
// Cluster passes: force and torque (clusters stage), the body's step and the rigid projection (integrate stage).
void sum_forces(const usph_pass_context& ctx);
void move_rigidly(const usph_pass_context& ctx);
// Pair passes: contact forces (forces stage) and the tangential history of accepted steps (end stage), for the rigid
// behavior (Rigid) or the contact behavior; publish_presence (begin stage) fills the behavior's presence channel.
void clear_contacts(const usph_pass_context& ctx);
template <bool Rigid>
void publish_presence(const usph_pass_context& ctx);
template <bool Rigid>
void contact_forces(const usph_pass_context& ctx);
template <bool Rigid>
void update_contact_history(const usph_pass_context& ctx);
// Whether i has a partner (another body's particle within reach, or a static boundary particle within reach + d/8)
// that it may touch within the step; reach must be below the support (the lists hold no pair beyond it).
template <bool Rigid>
bool may_touch(const usph_pass_context& ctx, int32_t i, double reach);

}  // namespace usph_rigid

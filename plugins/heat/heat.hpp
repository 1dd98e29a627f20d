// heat: conduction after Cleary & Monaghan 1999 (J. Comput. Phys. 148, eq. 22/24) over every neighbor that carries
// heat. Tables and handles shared by heat.cpp (descriptor, time step, initial state) and conduction.cpp (the pair
// pass and the update).
#pragma once

#include <usph/sdk.hpp>

namespace usph_heat {

inline constexpr usph_property_desc properties[] = {
    usph::sdk::real_property("conductivity", "thermal conductivity k; the pair term takes the harmonic mean "
                             "2 k_i k_j / (k_i + k_j), so a jump between materials conducts as in series", "W/(m K)",
                             0.6, 0.0, 1.0e4, USPH_PROP_ANIMATABLE | USPH_PROP_PER_PARTICLE),
    usph::sdk::real_property("heat_capacity", "specific heat capacity c (at constant pressure): energy per kilogram "
                             "per kelvin", "J/(kg K)", 4186.0, 1.0e-6, 1.0e8, USPH_PROP_ANIMATABLE |
                             USPH_PROP_PER_PARTICLE),
    usph::sdk::real_property("initial_temperature", "temperature of the instance's particles at the start", "K",
                             293.15, 0.0, 1.0e5, USPH_PROP_PER_PARTICLE),
    usph::sdk::real_property("fixed_temperature", "held temperature (a heater, a flame, a cold wall): the particles "
                             "keep it every step and exchange heat with their neighbors; absent: temperature evolves",
                             "K", 0.0, 0.0, 1.0e5, USPH_PROP_DERIVED | USPH_PROP_ANIMATABLE | USPH_PROP_PER_PARTICLE),
};
inline constexpr auto conductivity = usph::sdk::scalar_handle(properties, "conductivity");
inline constexpr auto heat_capacity = usph::sdk::scalar_handle(properties, "heat_capacity");
inline constexpr auto initial_temperature = usph::sdk::scalar_handle(properties, "initial_temperature");
inline constexpr auto fixed_temperature = usph::sdk::scalar_handle(properties, "fixed_temperature");

// A particle that carries no heat keeps the channel default (room temperature).
inline constexpr double room_temperature = 293.15;

inline constexpr usph_channel_desc channels[] = {
    usph::sdk::channel("temperature", "temperature (room temperature where no heat instance applies)", "K",
                       USPH_CHANNEL_REAL, 1, USPH_CHANNEL_PERSISTENT, room_temperature),
    usph::sdk::channel("heat_rate", "dT/dt of the step from conduction", "K/s", USPH_CHANNEL_REAL, 1,
                       USPH_CHANNEL_NO_OUTPUT),
};
inline constexpr auto temperature = usph::sdk::channel_handle<usph_real>(channels, "temperature");
inline constexpr auto heat_rate = usph::sdk::channel_handle<usph_real>(channels, "heat_rate");

// Particle i's density for the heat equation: its mass over its lattice volume d^D (the rest density of its set
// or behaviors), the same on both sides of every pair, so the pair sum conserves energy exactly.
inline double heat_density(const usph_pass_context& c, int32_t i) {
  const double volume = c.dimensions == 2 ? c.spacing * c.spacing : c.spacing * c.spacing * c.spacing;
  return c.mass[i] / volume;
}

void initial_state(const usph_pass_context& c);
void conduction_rate(const usph_pass_context& c);
void update_temperature(const usph_pass_context& c);

}  // namespace usph_heat

// Typed handles to a behavior's own properties and channels, resolved by name against its static tables at
// compile time, so a handle cannot drift from the table's order:
//
//   constexpr usph_property_desc properties[] = {usph::sdk::real_property("drag", ...), ...};
//   constexpr auto drag = usph::sdk::scalar_handle(properties, "drag");   // a typo does not compile
//   ... usph::sdk::get(ctx, drag, i) ...
//
// A name that is not in the table, or a handle of the wrong kind (a vec3 property as a scalar, an int32 channel
// as real, a flat channel as ragged), stops compilation at the call of a function whose name says what is wrong
// (for example `no_property_of_this_name_in_the_table`).
//
// Thread-safety: handles are constants; the accessors only read the pass context.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "usph/abi.h"

namespace usph::sdk {

// A real, int, bool or enum property (int and bool and enum are stored as reals).
struct ScalarProperty {
  uint32_t index;
};
// A vec3 property (the third component is 0 in 2D).
struct Vec3Property {
  uint32_t index;
};
// A flat channel of T (double for real channels, int32_t for int32 and particle-index channels).
template <class T>
struct ChannelHandle {
  uint32_t index;
  uint32_t components;
};
// A ragged (CSR) channel of T.
template <class T>
struct RaggedHandle {
  uint32_t index;
  uint32_t components;
};

namespace detail {
// Not constexpr on purpose: reaching one in a constant evaluation is the compile error, and its name the message.
void no_property_of_this_name_in_the_table();
void this_property_is_a_vec3_use_vec3_handle();
void this_property_is_not_a_vec3_use_scalar_handle();
void no_channel_of_this_name_in_the_table();
void this_channel_has_another_element_type();
void this_channel_is_ragged_use_ragged_handle();
void this_channel_is_flat_use_channel_handle();
void no_pass_of_this_name_in_the_table();

constexpr bool same_name(const char* a, const char* b) {
  if (!a || !b) return false;
  while (*a && *a == *b) ++a, ++b;
  return *a == *b;
}

// The lookups are constexpr, not consteval: clang 14 refuses a consteval call on a consteval function's own
// parameters. The public *_handle functions stay consteval, so every lookup still happens at compile time.
template <size_t N>
constexpr uint32_t property_index(const usph_property_desc (&table)[N], const char* name) {
  for (size_t k = 0; k < N; ++k)
    if (same_name(table[k].name, name)) return uint32_t(k);
  no_property_of_this_name_in_the_table();
  return 0;
}

template <class T>
constexpr bool element_type_matches(uint32_t type) {
  if constexpr (std::is_floating_point_v<T>)
    return type == USPH_CHANNEL_REAL;
  else
    return type == USPH_CHANNEL_INT32 || type == USPH_CHANNEL_PARTICLE_INDEX;
}

template <class T, size_t N>
constexpr uint32_t channel_index(const usph_channel_desc (&table)[N], const char* name, bool ragged) {
  static_assert(std::is_same_v<T, usph_real> || std::is_same_v<T, int32_t>, "channel elements are usph_real or int32_t");
  for (size_t k = 0; k < N; ++k) {
    if (!same_name(table[k].name, name)) continue;
    if (!element_type_matches<T>(table[k].type)) this_channel_has_another_element_type();
    const bool is_ragged = (table[k].flags & USPH_CHANNEL_RAGGED) != 0;
    if (is_ragged && !ragged) this_channel_is_ragged_use_ragged_handle();
    if (!is_ragged && ragged) this_channel_is_flat_use_channel_handle();
    return uint32_t(k);
  }
  no_channel_of_this_name_in_the_table();
  return 0;
}
}  // namespace detail

template <size_t N>
consteval ScalarProperty scalar_handle(const usph_property_desc (&table)[N], const char* name) {
  const uint32_t k = detail::property_index(table, name);
  if (table[k].type == USPH_PROP_VEC3) detail::this_property_is_a_vec3_use_vec3_handle();
  return ScalarProperty{k};
}

template <size_t N>
consteval Vec3Property vec3_handle(const usph_property_desc (&table)[N], const char* name) {
  const uint32_t k = detail::property_index(table, name);
  if (table[k].type != USPH_PROP_VEC3) detail::this_property_is_not_a_vec3_use_scalar_handle();
  return Vec3Property{k};
}

template <class T, size_t N>
consteval ChannelHandle<T> channel_handle(const usph_channel_desc (&table)[N], const char* name) {
  const uint32_t k = detail::channel_index<T>(table, name, false);
  return ChannelHandle<T>{k, table[k].components};
}

template <class T, size_t N>
consteval RaggedHandle<T> ragged_handle(const usph_channel_desc (&table)[N], const char* name) {
  const uint32_t k = detail::channel_index<T>(table, name, true);
  return RaggedHandle<T>{k, table[k].components};
}

// The index of pass `name` in the pass table, for usph_host_api.run_pass.
template <size_t N>
consteval uint32_t pass_index(const usph_pass_desc (&table)[N], const char* name) {
  for (size_t k = 0; k < N; ++k)
    if (detail::same_name(table[k].name, name)) return uint32_t(k);
  detail::no_pass_of_this_name_in_the_table();
  return 0;
}

// ---- accessors -----------------------------------------------------------------------------------------------

// Property p of particle i (component c of a vec3), from the evaluated view the host hands the pass.
inline double get(const usph_pass_context& ctx, ScalarProperty p, int32_t i) {
  const usph_real_view& v = ctx.properties[p.index];
  return v.data[int64_t(i) * v.stride];
}
inline std::array<double, 3> get(const usph_pass_context& ctx, Vec3Property p, int32_t i) {
  const usph_real_view& v = ctx.properties[p.index];
  const usph_real* e = v.data + int64_t(i) * v.stride;
  return {e[0], e[v.component_stride], e[2 * v.component_stride]};
}
// True when the property has one value for every particle (a stride-0 view): a kernel may hoist it.
inline bool uniform(const usph_pass_context& ctx, ScalarProperty p) { return ctx.properties[p.index].stride == 0; }
inline bool uniform(const usph_pass_context& ctx, Vec3Property p) { return ctx.properties[p.index].stride == 0; }

// ABI 1.7: whether the property varies over particles or steps (keyframed, channel-driven, or different between
// sets or merged instances), so that the value below is only its value at the start. A 1.6 host does not say: true.
inline bool varies(const usph_instance_info& info, uint32_t property) {
  return info.struct_size < offsetof(usph_instance_info, property_varies) + sizeof(info.property_varies) ||
         !info.property_varies || info.property_varies[property] != 0;
}
inline bool varies(const usph_instance_info& info, ScalarProperty p) { return varies(info, p.index); }
inline bool varies(const usph_instance_info& info, Vec3Property p) { return varies(info, p.index); }

// The instance's uniform values, as create() sees them.
inline double get(const usph_instance_info& info, ScalarProperty p) { return info.properties[p.index][0]; }
inline std::array<double, 3> get(const usph_instance_info& info, Vec3Property p) {
  const usph_real* v = info.properties[p.index];
  return {v[0], v[1], v[2]};
}

// Component c of a flat channel as a plain array indexed by particle.
template <class T>
T* data(const usph_pass_context& ctx, ChannelHandle<T> h, uint32_t c = 0) {
  const usph_channel_view& v = ctx.channels[h.index];
  return static_cast<T*>(v.data) + int64_t(c) * v.component_stride;
}

// ABI 1.7: whether the channel is allocated in this scene. A channel flagged USPH_CHANNEL_ON_REQUEST that no
// instance asked for is not: its data is NULL and the behavior must not touch it.
template <class T>
bool allocated(const usph_pass_context& ctx, ChannelHandle<T> h) {
  return ctx.channels[h.index].data != nullptr;
}
template <class T>
bool allocated(const usph_pass_context& ctx, RaggedHandle<T> h) {
  return ctx.channels[h.index].offsets != nullptr;
}
// The channel's bit in what usph_behavior_desc.channel_requests returns.
template <class H>
constexpr uint64_t request_bit(H h) {
  return uint64_t(1) << h.index;
}

// A ragged channel: particle i owns elements [begin(i), end(i)); component c of element e is at(c)[e].
template <class T>
struct Ragged {
  T* base;
  const int32_t* offsets;
  int64_t component_stride;
  int32_t begin(int32_t i) const { return offsets[i]; }
  int32_t end(int32_t i) const { return offsets[i + 1]; }
  int32_t count(int32_t i) const { return offsets[i + 1] - offsets[i]; }
  T* at(uint32_t c = 0) const { return base + int64_t(c) * component_stride; }
};
template <class T>
Ragged<T> data(const usph_pass_context& ctx, RaggedHandle<T> h) {
  const usph_channel_view& v = ctx.channels[h.index];
  return Ragged<T>{static_cast<T*>(v.data), v.offsets, v.component_stride};
}

}  // namespace usph::sdk

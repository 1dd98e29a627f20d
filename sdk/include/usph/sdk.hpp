// usph behavior SDK: the header-only C++ layer compiled into each plugin, on top of the C ABI in abi.h.
//
//  - constexpr builders for the static descriptor tables (struct_size and the ABI version filled in for you);
//  - usph::sdk::kernel<&fn>: wraps `void fn(const usph_pass_context&)` (or one returning usph_status) into an
//    ABI kernel behind an exception firewall: nothing thrown in a plugin ever crosses into the host;
//  - small accessors for properties, weights and minimum-image distances; typed handles (handles.hpp) and the
//    neighbor loops and pair weights (neighbors.hpp) of the pair-pass contract in abi.h;
//  - USPH_PLUGIN_ENTRY / USPH_ADVERTISE_BEHAVIOR: export the one versioned entry and the behavior ids in the
//    usph_v1 section, so the host can pre-screen a file without loading it.
//
// Thread-safety: everything here is reentrant; see abi.h for what a kernel may write.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <type_traits>

#include <boost/dll/alias.hpp>

#include "usph/abi.h"
#include "usph/handles.hpp"
#include "usph/kernels.hpp"
#include "usph/neighbors.hpp"

namespace usph::sdk {

// ---- descriptor builders -------------------------------------------------------------------------------------

constexpr usph_property_desc real_property(const char* name, const char* doc, const char* unit,
                                           double default_value, double min_value, double max_value,
                                           uint32_t flags = 0) {
  return usph_property_desc{sizeof(usph_property_desc), USPH_PROP_REAL, name, doc, unit,
                            {default_value, 0.0, 0.0}, min_value, max_value, flags, 0u, nullptr};
}

constexpr usph_property_desc int_property(const char* name, const char* doc, double default_value,
                                          double min_value, double max_value, uint32_t flags = 0) {
  return usph_property_desc{sizeof(usph_property_desc), USPH_PROP_INT, name, doc, "1",
                            {default_value, 0.0, 0.0}, min_value, max_value, flags, 0u, nullptr};
}

constexpr usph_property_desc bool_property(const char* name, const char* doc, bool default_value,
                                           uint32_t flags = 0) {
  return usph_property_desc{sizeof(usph_property_desc), USPH_PROP_BOOL, name, doc, "1",
                            {default_value ? 1.0 : 0.0, 0.0, 0.0}, 0.0, 1.0, flags, 0u, nullptr};
}

// enum_values: "a|b|c"; default_index selects the default.
constexpr usph_property_desc enum_property(const char* name, const char* doc, const char* enum_values,
                                           int default_index, uint32_t flags = 0) {
  return usph_property_desc{sizeof(usph_property_desc), USPH_PROP_ENUM, name, doc, "1",
                            {double(default_index), 0.0, 0.0}, 0.0, 1e9, flags, 0u, enum_values};
}

constexpr usph_property_desc vec3_property(const char* name, const char* doc, const char* unit, double x,
                                           double y, double z, double min_value, double max_value,
                                           uint32_t flags = 0) {
  return usph_property_desc{sizeof(usph_property_desc), USPH_PROP_VEC3, name, doc, unit, {x, y, z},
                            min_value, max_value, flags, 0u, nullptr};
}

// The same property with the unit as it reads in a 2D scene (ABI 1.1), e.g.
//   unit_in_2d(real_property("areal_density", ..., "kg/m^2", ...), "kg/m per metre of depth")
constexpr usph_property_desc unit_in_2d(usph_property_desc p, const char* unit_2d) {
  p.unit_2d = unit_2d;
  return p;
}

constexpr usph_channel_desc channel(const char* name, const char* doc, const char* unit, uint32_t type,
                                    uint32_t components, uint32_t flags, double default_value = 0.0) {
  return usph_channel_desc{sizeof(usph_channel_desc), type, components, flags, name, doc, unit, default_value};
}

constexpr usph_pass_desc pass(const char* name, uint32_t kind, uint32_t stage, usph_kernel_fn kernel) {
  return usph_pass_desc{sizeof(usph_pass_desc), kind, stage, 0u, name, kernel};
}

// A pass the host never runs by itself: a hook of `stage` runs it with host->run_pass (an iterative solver's sweep).
constexpr usph_pass_desc on_demand_pass(const char* name, uint32_t kind, uint32_t stage, usph_kernel_fn kernel) {
  return usph_pass_desc{sizeof(usph_pass_desc), kind, stage, USPH_PASS_ON_DEMAND, name, kernel};
}

// A behavior with no channels of its own.
template <size_t N, size_t K>
constexpr usph_behavior_desc behavior(const char* id, const char* version, const char* doc,
                                      const usph_property_desc (&properties)[N],
                                      const usph_pass_desc (&passes)[K]) {
  usph_behavior_desc d{};
  d.struct_size = sizeof(usph_behavior_desc);
  d.abi_major = USPH_ABI_MAJOR;
  d.abi_minor = USPH_ABI_MINOR;
  d.id = id;
  d.version = version;
  d.doc = doc;
  d.properties = properties;
  d.property_count = uint32_t(N);
  d.passes = passes;
  d.pass_count = uint32_t(K);
  return d;
}

template <size_t N, size_t M, size_t K>
constexpr usph_behavior_desc behavior(const char* id, const char* version, const char* doc,
                                      const usph_property_desc (&properties)[N],
                                      const usph_channel_desc (&channels)[M], const usph_pass_desc (&passes)[K]) {
  usph_behavior_desc d = behavior(id, version, doc, properties, passes);
  d.channels = channels;
  d.channel_count = uint32_t(M);
  return d;
}

template <size_t N>
constexpr usph_library_desc library(const char* name, const char* version,
                                    const usph_behavior_desc* const (&behaviors)[N]) {
  usph_library_desc d{};
  d.struct_size = sizeof(usph_library_desc);
  d.abi_major = USPH_ABI_MAJOR;
  d.abi_minor = USPH_ABI_MINOR;
  d.real_size = sizeof(usph_real);
  d.behavior_count = uint32_t(N);
  d.name = name;
  d.version = version;
  d.behaviors = behaviors;
  return d;
}

// ---- reporting and the exception firewall ----------------------------------------------------------------------

inline void report(const usph_pass_context& ctx, int32_t level, const char* message) {
  if (ctx.host && ctx.host->report) ctx.host->report(ctx.host_context, level, message);
}

template <class F>
usph_status guard(const usph_pass_context* ctx, F&& body) noexcept {
  try {
    if constexpr (std::is_void_v<decltype(body())>) {
      body();
      return USPH_OK;
    } else {
      return body();
    }
  } catch (const std::exception& e) {
    if (ctx) report(*ctx, USPH_LOG_ERROR, e.what());
  } catch (...) {
    if (ctx) report(*ctx, USPH_LOG_ERROR, "unknown exception");
  }
  return USPH_EXCEPTION;
}

// usph::sdk::kernel<&fn> is an ABI kernel calling `fn(const usph_pass_context&)` behind the firewall.
template <auto Fn>
usph_status kernel(const usph_pass_context* ctx) noexcept {
  return guard(ctx, [&] { return Fn(*ctx); });
}

// usph::sdk::hook<&fn>: the same for stage hooks `fn(const usph_pass_context&, uint32_t stage)`.
template <auto Fn>
usph_status hook(const usph_pass_context* ctx, uint32_t stage) noexcept {
  return guard(ctx, [&] { return Fn(*ctx, stage); });
}

// usph::sdk::max_dt<&fn>: `double fn(const usph_pass_context&)` returning the step limit in seconds.
template <auto Fn>
usph_status max_dt(const usph_pass_context* ctx, usph_real* out) noexcept {
  return guard(ctx, [&] { *out = Fn(*ctx); });
}

// usph::sdk::channel_requests<&fn>: usph_behavior_desc.channel_requests (ABI 1.7) from `uint64_t fn(const
// usph_instance_info&)`, the request_bit()s of the USPH_CHANNEL_ON_REQUEST channels this instance uses. An
// exception asks for every channel, which is what a host before 1.7 allocates.
template <auto Fn>
uint64_t channel_requests(const usph_instance_info* info) noexcept {
  try {
    return Fn(*info);
  } catch (...) {
    return ~uint64_t(0);
  }
}

// usph::sdk::create_state<T> / destroy_state<T>: create() and destroy() for per-instance state that is a
// default-constructed T (d.create = &usph::sdk::create_state<Instance>; d.destroy = &usph::sdk::destroy_state<Instance>).
template <class T>
usph_status create_state(const usph_instance_info*, void** out) noexcept {
  try {
    *out = new T();
    return USPH_OK;
  } catch (...) {
    return USPH_OUT_OF_MEMORY;
  }
}
template <class T>
void destroy_state(void* instance) noexcept {
  delete static_cast<T*>(instance);
}

// ---- accessors ---------------------------------------------------------------------------------------------------

// Property k of particle i, component c (stride 0 views are uniform).
inline double property(const usph_pass_context& ctx, uint32_t k, int32_t i, int c = 0) {
  const usph_real_view& v = ctx.properties[k];
  return v.data[int64_t(i) * v.stride + c * v.component_stride];
}

inline double weight(const usph_pass_context& ctx, int32_t i) {
  return ctx.weight.data[int64_t(i) * ctx.weight.stride];
}

// x wrapped into the periodic axis a as the host wraps it, [origin, origin + period) (ABI 1.2); x on a
// non-periodic axis, or from an older host's smaller context, unchanged.
inline double wrap(const usph_pass_context& ctx, int a, double x) {
  if (ctx.period[a] <= 0.0 || ctx.struct_size < offsetof(usph_pass_context, period_origin) + sizeof(ctx.period_origin))
    return x;
  return x - ctx.period[a] * std::floor((x - ctx.period_origin[a]) / ctx.period[a]);
}

// Whether the host holds particle i in place (ABI 1.2; false from an older host's smaller context).
inline bool pinned(const usph_pass_context& ctx, int32_t i) {
  return ctx.struct_size >= offsetof(usph_pass_context, pinned) + sizeof(ctx.pinned) && ctx.pinned && ctx.pinned[i];
}

// Whether the sets of particles i and j list a common instance of this behavior (ABI 1.6): two bodies of different
// instances, run in one merged call, are told apart by it. True from an older host's smaller context, which cannot
// tell (every instance then counts as one).
inline bool share_instance(const usph_pass_context& ctx, int32_t i, int32_t j) {
  if (ctx.struct_size < offsetof(usph_pass_context, set_instances) + sizeof(ctx.set_instances) || !ctx.set_instances)
    return true;
  return (ctx.set_instances[ctx.set_index[i]] & ctx.set_instances[ctx.set_index[j]]) != 0;
}

// Calls f(i, w) for the particles of the kernel's range that carry this behavior (weight w > 0): pair-pass
// contract item 1 (boundary particles always have weight 0).
template <class F>
void for_each_weighted(const usph_pass_context& ctx, F&& f) {
  const usph_real_view& v = ctx.weight;
  for (int32_t i = ctx.begin; i < ctx.end; ++i) {
    const double w = v.data[int64_t(i) * v.stride];
    if (w > 0.0) f(i, w);
  }
}

// A flat real channel's component c as a plain array.
inline usph_real* real_channel(const usph_pass_context& ctx, uint32_t k, int c = 0) {
  const usph_channel_view& v = ctx.channels[k];
  return static_cast<usph_real*>(v.data) + c * v.component_stride;
}

inline int32_t* int_channel(const usph_pass_context& ctx, uint32_t k, int c = 0) {
  const usph_channel_view& v = ctx.channels[k];
  return static_cast<int32_t*>(v.data) + c * v.component_stride;
}

// x_i - x_j along `axis`, wrapped to the minimum image on periodic axes.
inline double delta(const usph_pass_context& ctx, int axis, int32_t i, int32_t j) {
  double d = ctx.position[axis][i] - ctx.position[axis][j];
  const double L = ctx.period[axis];
  if (L > 0.0) d -= L * std::nearbyint(d / L);
  return d;
}

inline usph::kernels::Kernel kernel_of(const usph_pass_context& ctx) {
  return usph::kernels::Kernel::make(ctx.kernel, int(ctx.dimensions), ctx.support);
}

}  // namespace usph::sdk

// Export the library entry `fn` (a function at namespace scope with the usph_entry_fn signature).
#define USPH_PLUGIN_ENTRY(fn) BOOST_DLL_ALIAS_SECTIONED(fn, usph_plugin_entry, usph_v1)
// Advertise behavior id `id` (a C identifier) in the section, so the host loads this file only for scenes
// that use it. `fn` is the same entry function.
#define USPH_ADVERTISE_BEHAVIOR(fn, id) BOOST_DLL_ALIAS_SECTIONED(fn, usph_behavior_##id, usph_v1)

// The host function table handed to kernels through usph_pass_context.host.
#include <cmath>
#include <limits>
#include <span>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "call.hpp"

namespace usph::core {

struct HostApi {
  static void report(void* hc, int32_t level, const char* message) {
    auto* h = static_cast<Simulation::HostContext*>(hc);
    if (!h || !h->sim) return;
    Simulation& sim = *h->sim;
    const Simulation::Call& call = *sim.calls_[size_t(h->call)];
    std::string tag = std::string(call.desc->id);
    if (h->pass >= 0) tag += "/" + std::string(call.desc->passes[h->pass].name);
    const std::string msg = message ? message : "";
    std::lock_guard<std::mutex> lock(sim.failure_->mutex);
    // Errors go into the failure message (or are printed at the end of the stage), once, with their count.
    if (level >= USPH_LOG_ERROR) {
      if (h->error_count == 0 || h->last_error != msg) h->last_error = msg, h->error_count = 0;
      ++h->error_count;
      return;
    }
    // A line repeated by every chunk is printed once; the end of the stage says how many more times it came.
    if (msg == h->last_report && level == h->last_level && !msg.empty()) {
      ++h->repeats;
      return;
    }
    if (h->repeats > 0 && sim.log_)
      sim.log_(h->last_level, "[" + tag + "] repeated " + std::to_string(h->repeats) + " more times: " + h->last_report);
    h->last_report = msg;
    h->last_level = level;
    h->repeats = 0;
    if (sim.log_) sim.log_(level, "[" + tag + "] " + msg);
  }

  static usph_status ragged_resize(void* hc, uint32_t channel, const int32_t* counts) {
    auto* h = static_cast<Simulation::HostContext*>(hc);
    Simulation& sim = *h->sim;
    Simulation::Call& call = *sim.calls_[size_t(h->call)];
    if (channel >= call.channel_ids.size() || !counts || call.channel_ids[channel] < 0) return USPH_INVALID_ARGUMENT;
    Channel& c = sim.store_.channel(call.channel_ids[channel]);
    if (!c.spec().ragged) return USPH_INVALID_ARGUMENT;
    c.resize_ragged(std::span<const int32_t>(counts, size_t(sim.store_.size())));
    sim.refresh_views();
    return USPH_OK;
  }

  static usph_status run_pass(void* hc, uint32_t pass) {
    auto* h = static_cast<Simulation::HostContext*>(hc);
    Simulation& sim = *h->sim;
    Simulation::Call& call = *sim.calls_[size_t(h->call)];
    if (pass >= call.desc->pass_count) return USPH_INVALID_ARGUMENT;
    sim.run_pass_all(call, pass);
    return sim.failure_->failed ? USPH_ERROR : USPH_OK;
  }

  static usph_status reduce(void* hc, const usph_real* values, int32_t op, usph_real* out) {
    auto* h = static_cast<Simulation::HostContext*>(hc);
    if (!values || !out || op < 0 || op > 2) return USPH_INVALID_ARGUMENT;
    Simulation& sim = *h->sim;
    const Simulation::Call& call = *sim.calls_[size_t(h->call)];
    const usph_real_view w = call.ctx.weight;
    const double identity = op == USPH_REDUCE_SUM ? 0.0
                            : op == USPH_REDUCE_MAX ? -std::numeric_limits<double>::infinity()
                                                     : std::numeric_limits<double>::infinity();
    auto combine = [op](double a, double b) {
      return op == USPH_REDUCE_SUM ? a + b : op == USPH_REDUCE_MAX ? std::max(a, b) : std::min(a, b);
    };
    // Deterministic: the same chunks combine in the same order whatever the thread count.
    *out = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<int32_t>(0, sim.store_.size(), 1024), identity,
        [&](const tbb::blocked_range<int32_t>& r, double acc) {
          for (int32_t i = r.begin(); i < r.end(); ++i)
            if (w.data[int64_t(i) * w.stride] > 0.0) acc = combine(acc, values[i]);
          return acc;
        },
        combine);
    return USPH_OK;
  }
};

const usph_host_api* make_engine_host_api() {
  static const usph_host_api api = {sizeof(usph_host_api), USPH_ABI_MAJOR, USPH_ABI_MINOR, &HostApi::report,
                                    &HostApi::ragged_resize, &HostApi::run_pass, &HostApi::reduce};
  return &api;
}

}  // namespace usph::core

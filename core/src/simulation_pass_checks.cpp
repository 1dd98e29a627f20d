// Simulation: the checks of what passes write. The non-finite check (check_passes, and the retry after a
// non-finite step) names the pass that wrote a NaN or infinity first. The gather-only check (check_writes,
// `usph run --check-writes`) runs each kernel call between a copy of every channel and a comparison with it
// outside the call's range, so a kernel that writes another chunk's particles is named before its chunks race.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <sstream>

#include "call.hpp"

namespace usph::core {

// ---- pass checks (check_passes, and the retry after a non-finite step) ------------------------------------------

void Simulation::begin_checked_attempt() {
  producer_->found = false;
  producer_->who.clear();
  producer_->channel.clear();
  producer_->particle = -1;
  producer_->count = 0;
  checked_channels_.clear();
  const int32_t n = store_.size();
  for (ChannelId k = 0; k < store_.channel_count(); ++k) {
    Channel& ch = store_.channel(k);
    const ChannelSpec& sp = ch.spec();
    // Real flat channels that passes write: built-ins and behaviors' own (dotted names are the host's blends;
    // a rest density is NaN by design where no behavior gives one).
    if (sp.type != ChannelType::real || sp.ragged || k == store_.rest_density || sp.name.find('.') != std::string::npos)
      continue;
    const bool recomputed = !sp.persistent || k == store_.density || k == store_.pressure;
    int64_t stale = 0;
    for (uint32_t c = 0; c < sp.components; ++c) {
      double* v = ch.reals(c);
      for (int32_t i = 0; i < n; ++i)
        if (!std::isfinite(v[i])) {
          // Outputs recomputed every step start clean, so what is found later was written in this attempt.
          if (recomputed) v[i] = 0.0;
          ++stale;
        }
    }
    // A persistent channel that already holds non-finite values cannot tell who writes new ones: left out.
    if (recomputed || stale == 0) checked_channels_.push_back(k);
    else if (log_)
      log_(USPH_LOG_WARNING, "channel " + sp.name + " holds " + std::to_string(stale) +
                                 " non-finite values from an earlier step; it is not checked");
  }
}

void Simulation::check_outputs(const Call* call, int pass, uint32_t stage, int32_t begin, int32_t end) {
  if (producer_->found.load(std::memory_order_relaxed)) return;
  for (ChannelId k : checked_channels_) {
    const Channel& ch = store_.channel(k);
    for (uint32_t c = 0; c < ch.spec().components; ++c) {
      const double* v = ch.reals(c);
      int64_t count = 0;
      int32_t first = -1;
      for (int32_t i = begin; i < end; ++i)
        if (!std::isfinite(v[i])) {
          if (first < 0) first = i;
          ++count;
        }
      if (count == 0) continue;
      std::lock_guard<std::mutex> lock(failure_->mutex);
      if (producer_->found) return;
      std::string who = "the host's symplectic Euler update";
      if (call)
        who = std::string("behavior '") + call->desc->id + "' (" + call->source + ") " +
              (pass >= 0 ? std::string("pass '") + call->desc->passes[pass].name + "'" : "stage hook");
      static const char* axis[3] = {"x", "y", "z"};
      producer_->who = who;
      producer_->stage = stage;
      producer_->channel = ch.spec().name + (ch.spec().components == 3 ? std::string(" ") + axis[c]
                                             : ch.spec().components > 1 ? "[" + std::to_string(c) + "]" : "");
      producer_->particle = first;
      producer_->count = count;
      producer_->found = true;
      return;
    }
  }
}

// ---- the gather-only check (check_writes) ----------------------------------------------------------------------

usph_status Simulation::call_checked(const Call& c, uint32_t p, const usph_pass_context& x) {
  write_shadow_.resize(size_t(store_.channel_count()));
  for (ChannelId k = 0; k < store_.channel_count(); ++k) {
    const Channel& ch = store_.channel(k);
    const size_t bytes = size_t(ch.elements()) * ch.spec().components * ch.element_bytes();
    write_shadow_[size_t(k)].assign(static_cast<const char*>(ch.data()), bytes);
  }
  const usph_pass_desc& pd = c.desc->passes[p];
  const usph_status st = pd.kernel(&x);
  for (ChannelId k = 0; k < store_.channel_count(); ++k) {
    const Channel& ch = store_.channel(k);
    const ChannelSpec& sp = ch.spec();
    const size_t eb = ch.element_bytes();
    const std::string& before = write_shadow_[size_t(k)];
    const int64_t elements = ch.elements();
    // The chunk's own elements: its particles, or the ragged elements they own.
    const int64_t lo = sp.ragged ? ch.offsets()[size_t(x.begin)] : x.begin;
    const int64_t hi = sp.ragged ? ch.offsets()[size_t(x.end)] : x.end;
    const auto* now = static_cast<const char*>(ch.data());
    auto same = [&](int64_t from, int64_t to, uint32_t comp) {
      const size_t at = (size_t(comp) * size_t(elements) + size_t(from)) * eb;
      return to <= from || std::memcmp(now + at, before.data() + at, size_t(to - from) * eb) == 0;
    };
    for (uint32_t comp = 0; comp < sp.components; ++comp) {
      if (same(0, lo, comp) && same(hi, elements, comp)) continue;
      for (int64_t e = 0; e < elements; ++e) {
        if (e == lo) e = hi;
        if (e >= elements) break;
        if (same(e, e + 1, comp)) continue;
        const auto& off = ch.offsets();
        const int64_t particle =
            sp.ragged ? int64_t(std::upper_bound(off.begin(), off.end(), int32_t(e)) - off.begin()) - 1 : e;
        static const char* axis[3] = {"x", "y", "z"};
        std::ostringstream os;
        os << "behavior '" << c.desc->id << "' (" << c.source << ") pass '" << pd.name << "' (stage "
           << stage_label(pd.stage) << ") wrote particle " << particle << " (global id " << store_.ids()[particle]
           << "), outside its range [" << x.begin << ", " << x.end << "), in channel " << sp.name
           << (sp.components == 3 ? std::string(" ") + axis[comp] : sp.components > 1 ? "[" + std::to_string(comp) + "]" : "")
           << ": a kernel writes only the particles of its range (gather, never scatter; abi.h, pair passes 5), "
           << "or its chunks race when they run in parallel";
        throw PluginError(os.str());
      }
    }
  }
  return st;
}

}  // namespace usph::core

// Simulation: the per-step pipeline (neighbors, stages, dt, integration, rollback).
#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "call.hpp"

namespace usph::core {

const usph_host_api* make_engine_host_api();

const char* stage_label(uint32_t s) {
  static const char* names[USPH_STAGE_COUNT] = {"setup", "neighbors", "begin", "density", "state",
                                                "forces", "clusters", "solve", "integrate", "end"};
  return s < USPH_STAGE_COUNT ? names[s] : "?";
}

namespace {
using clock_type = std::chrono::steady_clock;
double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}
constexpr int32_t chunk = 256;
// Particles per chunk of the integrator's loops; the rollback copy is laid out chunk by chunk.
constexpr int32_t rollback_chunk = 4096;

// Chunks of [0, n) in parallel, or one after another (check_writes: a kernel's writes are told apart by chunk).
template <class F>
void for_chunks(int32_t n, int32_t grain, bool serial, F&& f) {
  if (!serial) {
    tbb::parallel_for(tbb::blocked_range<int32_t>(0, n, grain), f);
    return;
  }
  for (int32_t b = 0; b < n; b += grain) f(tbb::blocked_range<int32_t>(b, std::min(n, b + grain), grain));
}

const char* status_name(usph_status s) {
  switch (s) {
    case USPH_OK: return "ok";
    case USPH_ERROR: return "error";
    case USPH_INVALID_ARGUMENT: return "invalid argument";
    case USPH_OUT_OF_MEMORY: return "out of memory";
    case USPH_NON_FINITE: return "non-finite";
    case USPH_EXCEPTION: return "exception";
    case USPH_UNSUPPORTED: return "unsupported";
    case USPH_UNSTABLE: return "unstable";
  }
  return "unknown status";
}

std::string fmt_vec(const double* const v[3], int32_t i, int dims) {
  std::ostringstream os;
  os << "(";
  for (int a = 0; a < dims; ++a) os << (a ? ", " : "") << v[a][i];
  os << ")";
  return os.str();
}
}  // namespace

void Simulation::sort_and_build(bool setup) {
  const auto t0 = clock_type::now();
  const int32_t n = store_.size();
  {
    const double* xs[3] = {store_.x(0), store_.x(1), store_.x(2)};
    try {
      grid_->sort(xs, n, permutation_);
    } catch (const std::runtime_error& e) {
      stop(e.what(), -1);
    }
  }
  const auto t1 = clock_type::now();
  if (!grid_->last_sort_identity()) store_.permute(permutation_);
  const auto t2 = clock_type::now();
  const double* xs[3] = {store_.x(0), store_.x(1), store_.x(2)};
  grid_->build(xs, store_.sets(), setup ? setup_mask_ : mask_, n);
  const auto t3 = clock_type::now();
  if (!setup)
    for (auto& cp : calls_)
      if (cp->wide_support > 0.0)
        grid_->build_wide(xs, store_.sets(), cp->wide_mask, n, cp->wide_support, cp->wide_offsets, cp->wide_neighbors);
  neighbor_parts_.sort += std::chrono::duration<double>(t1 - t0).count();
  neighbor_parts_.permute += std::chrono::duration<double>(t2 - t1).count();
  neighbor_parts_.lists += std::chrono::duration<double>(t3 - t2).count();
  neighbor_parts_.wide += seconds_since(t3);
  neighbor_seconds_ += seconds_since(t0);
}

void Simulation::fail_plugin(const Call& c, int pass, const char* name, uint32_t stage, usph_status status) {
  std::lock_guard<std::mutex> lock(failure_->mutex);
  int index = -1;
  for (size_t k = 0; k < calls_.size(); ++k)
    if (calls_[k].get() == &c) index = int(k);
  if (failure_->failed) {
    if (failure_->call == index && failure_->pass == pass) ++failure_->failed_calls;
    return;
  }
  failure_->failed = true;
  failure_->non_finite = status == USPH_NON_FINITE;
  failure_->retryable = status == USPH_NON_FINITE || status == USPH_UNSTABLE;
  failure_->call = index;
  failure_->pass = pass;
  failure_->pass_name = name;
  failure_->stage = stage;
  failure_->status = status;
  failure_->time = time_;
  failure_->failed_calls = 1;
}

std::string Simulation::failure_text() const {
  const Failure& f = *failure_;
  if (!f.failed || f.call < 0) return "";
  const Call& c = *calls_[size_t(f.call)];
  const HostContext& h = f.pass >= 0 ? c.contexts[size_t(f.pass)] : c.contexts.back();
  std::ostringstream os;
  os << "behavior '" << c.desc->id << "' (" << c.source << ") failed in " << f.pass_name << " (stage "
     << stage_label(f.stage) << ") at t = " << f.time << " s: " << status_name(f.status);
  if (!h.last_error.empty()) os << ": " << h.last_error;
  // Once, with the count: every chunk of a pass tends to fail the same way.
  if (f.total_calls > 1) os << " (in " << f.failed_calls << " of " << f.total_calls << " chunks)";
  return os.str();
}

void Simulation::flush_reports(const char* where) {
  if (!log_) return;
  for (size_t k = 0; k < calls_.size(); ++k) {
    Call& c = *calls_[k];
    for (size_t p = 0; p < c.contexts.size(); ++p) {
      HostContext& h = c.contexts[p];
      const bool consumed = failure_->failed && failure_->call == int(k) &&
                            (failure_->pass >= 0 ? size_t(failure_->pass) == p : p + 1 == c.contexts.size());
      const std::string tag = std::string("[") + c.desc->id + (h.pass >= 0 ? std::string("/") + c.desc->passes[h.pass].name : "") + "] ";
      if (h.error_count > 0 && !consumed)
        log_(USPH_LOG_ERROR, tag + h.last_error + (h.error_count > 1 ? " (reported " + std::to_string(h.error_count) + " times)" : ""));
      if (h.repeats > 0)
        log_(h.last_level, tag + "repeated " + std::to_string(h.repeats) + " more times in " + where + ": " + h.last_report);
      if (!consumed) h.last_error.clear(), h.error_count = 0;
      h.last_report.clear();
      h.repeats = 0;
    }
  }
}

void Simulation::run_pass_all(Call& c, uint32_t p) {
  const usph_pass_desc& pd = c.desc->passes[p];
  const int32_t count = pd.kind == USPH_PASS_CLUSTER ? c.ctx.cluster_count : store_.size();
  const int32_t grain = pd.kind == USPH_PASS_CLUSTER ? 1 : chunk;
  std::atomic<int64_t> chunks{0};
  const bool serial = settings_.check_writes && pd.kind != USPH_PASS_CLUSTER;
  for_chunks(count, grain, serial, [&](const tbb::blocked_range<int32_t>& r) {
    chunks.fetch_add(1, std::memory_order_relaxed);
    usph_pass_context x = c.ctx;
    x.begin = r.begin();
    x.end = r.end();
    x.host_context = &c.contexts[p];
    const usph_status st = serial ? call_checked(c, p, x) : pd.kernel(&x);
    if (st != USPH_OK) fail_plugin(c, int(p), pd.name, pd.stage, st);
    if (checking_ && pd.kind != USPH_PASS_CLUSTER) check_outputs(&c, int(p), pd.stage, r.begin(), r.end());
  });
  if (failure_->failed && failure_->call >= 0 && calls_[size_t(failure_->call)].get() == &c && failure_->pass == int(p))
    failure_->total_calls = chunks.load();
  if (checking_ && pd.kind == USPH_PASS_CLUSTER) check_outputs(&c, int(p), pd.stage, 0, store_.size());
}

void Simulation::run_stage(uint32_t stage) {
  // Setup prepares every behavior that will ever carry weight, active now or not.
  std::vector<uint8_t> restore;
  if (stage == USPH_STAGE_SETUP)
    for (auto& cp : calls_) {
      restore.push_back(cp->active ? 1 : 0);
      cp->active = cp->potentially_active;
    }
  const auto t0 = clock_type::now();
  struct Item {
    Call* call;
    uint32_t pass;
  };
  Item items[64];
  int n_items = 0;
  for (auto& cp : calls_) {
    Call& c = *cp;
    if (!c.active) continue;
    c.ctx.time = time_;
    if (c.desc->stage_hook && ((c.desc->hook_stages >> stage) & 1u)) {
      usph_pass_context x = c.ctx;
      x.begin = 0;
      x.end = store_.size();
      x.host_context = &c.contexts.back();
      const usph_status st = c.desc->stage_hook(&x, stage);
      if (st != USPH_OK) fail_plugin(c, -1, "stage hook", stage, st);
      if (checking_) check_outputs(&c, -1, stage, 0, store_.size());
      if (failure_->failed) break;
    }
    for (uint32_t p = 0; p < c.desc->pass_count; ++p) {
      const usph_pass_desc& pd = c.desc->passes[p];
      if (pd.stage == stage && pd.kind != USPH_PASS_CLUSTER && !(pd.flags & USPH_PASS_ON_DEMAND) && n_items < 64)
        items[n_items++] = Item{&c, p};
    }
  }
  // Per chunk, every active behavior's kernel for this stage in turn, while the chunk is in cache.
  if (n_items > 0 && !failure_->failed) {
    std::atomic<int64_t> chunks{0};
    for_chunks(store_.size(), chunk, settings_.check_writes, [&](const tbb::blocked_range<int32_t>& r) {
      chunks.fetch_add(1, std::memory_order_relaxed);
      for (int k = 0; k < n_items; ++k) {
        Call& c = *items[k].call;
        const usph_pass_desc& pd = c.desc->passes[items[k].pass];
        usph_pass_context x = c.ctx;
        x.begin = r.begin();
        x.end = r.end();
        x.host_context = &c.contexts[items[k].pass];
        const usph_status st = settings_.check_writes ? call_checked(c, items[k].pass, x) : pd.kernel(&x);
        if (checking_) check_outputs(&c, int(items[k].pass), stage, r.begin(), r.end());
        if (st != USPH_OK) {
          fail_plugin(c, int(items[k].pass), pd.name, stage, st);
          return;
        }
      }
    });
    if (failure_->failed) failure_->total_calls = chunks.load();
  }
  for (auto& cp : calls_) {
    if (!cp->active || failure_->failed) continue;
    for (uint32_t p = 0; p < cp->desc->pass_count; ++p)
      if (cp->desc->passes[p].stage == stage && cp->desc->passes[p].kind == USPH_PASS_CLUSTER &&
          !(cp->desc->passes[p].flags & USPH_PASS_ON_DEMAND))
        run_pass_all(*cp, p);
  }
  if (stage == USPH_STAGE_SETUP)
    for (size_t k = 0; k < calls_.size(); ++k) calls_[k]->active = restore[k] != 0;
  stage_seconds_[stage] += seconds_since(t0);
  flush_reports((std::string("stage ") + stage_label(stage)).c_str());
  if (failure_->failed && !failure_->retryable) throw PluginError(failure_text());
}

double Simulation::choose_dt(double cap, DtLimit& why, int32_t& culprit) {
  const int32_t n = store_.size();
  const int dims = settings_.dimensions;
  const int32_t* set_of = store_.sets();
  struct Peak {
    double v2 = 0.0, a2 = 0.0;
    int32_t vi = -1, ai = -1;
  };
  const double* v[3] = {store_.v(0), store_.v(1), store_.v(2)};
  const double* acc[3] = {store_.a(0), store_.a(1), store_.a(2)};
  const Peak peak = tbb::parallel_reduce(
      tbb::blocked_range<int32_t>(0, n, 4096), Peak{},
      [&](const tbb::blocked_range<int32_t>& r, Peak p) {
        for (int32_t i = r.begin(); i < r.end(); ++i) {
          if (set_is_boundary_[size_t(set_of[i])]) continue;
          double v2 = 0.0, a2 = 0.0;
          for (int a = 0; a < dims; ++a) {
            v2 += v[a][i] * v[a][i];
            a2 += acc[a][i] * acc[a][i];
          }
          if (std::isfinite(v2) && v2 > p.v2) p.v2 = v2, p.vi = i;
          // Non-finite state is left to the post-step check, which rolls the step back and retries.
          if (std::isfinite(a2) && a2 > p.a2) p.a2 = a2, p.ai = i;
        }
        return p;
      },
      [](Peak a, const Peak& b) {
        if (b.v2 > a.v2) a.v2 = b.v2, a.vi = b.vi;
        if (b.a2 > a.a2) a.a2 = b.a2, a.ai = b.ai;
        return a;
      });
  const double h = 0.5 * support();
  double dt = settings_.max_dt;
  why = DtLimit::scene_max;
  culprit = -1;
  if (peak.v2 > 0.0) {
    const double c = settings_.cfl * h / std::sqrt(peak.v2);
    if (c < dt) dt = c, why = DtLimit::cfl, culprit = peak.vi;
  }
  if (peak.a2 > 0.0) {
    const double f = settings_.cfl * std::sqrt(h / std::sqrt(peak.a2));
    if (f < dt) dt = f, why = DtLimit::force, culprit = peak.ai;
  }
  // An emitter places its particles at the start of a step: at most half a spacing of flow per step, so that a
  // scene that starts empty does not take one long step and then place many layers at once.
  for (const Emitter& e : emitters_) {
    const auto& u = e.spec.velocity;
    const double speed = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (speed > 0.0 && time_ < e.spec.end && 0.5 * settings_.spacing / speed < dt)
      dt = 0.5 * settings_.spacing / speed, why = DtLimit::emitter, culprit = -1;
  }
  for (auto& cp : calls_) {
    Call& c = *cp;
    if (!c.active || !c.desc->max_dt) continue;
    usph_pass_context x = c.ctx;
    x.begin = 0;
    x.end = n;
    x.host_context = &c.contexts.back();
    usph_real m = std::numeric_limits<double>::infinity();
    const usph_status st = c.desc->max_dt(&x, &m);
    if (st != USPH_OK) {
      fail_plugin(c, -1, "max_dt", USPH_STAGE_FORCES, st);
      flush_reports("max_dt");
      throw PluginError(failure_text());
    }
    if (m > 0.0 && m < dt) dt = m, why = DtLimit::behavior, culprit = -1;
  }
  if (cap < dt) dt = cap, why = DtLimit::retry;
  return dt;
}

void Simulation::stop(const std::string& reason, int32_t i) {
  std::ostringstream os;
  os << "simulation stopped at t = " << time_ << " s (step " << steps_ << "): " << reason;
  if (i >= 0 && i < store_.size()) {
    const int dims = settings_.dimensions;
    const double* x[3] = {store_.x(0), store_.x(1), store_.x(2)};
    const double* v[3] = {store_.v(0), store_.v(1), store_.v(2)};
    const double* a[3] = {store_.a(0), store_.a(1), store_.a(2)};
    const int set = store_.sets()[i];
    os << "; particle " << i << " (global id " << store_.ids()[i] << ") of set '" << sets_[size_t(set)].name
       << "' at " << fmt_vec(x, i, dims) << " m, velocity " << fmt_vec(v, i, dims) << " m/s, acceleration "
       << fmt_vec(a, i, dims) << " m/s^2; active behaviors there: " << active_behaviors(set);
  }
  throw SimulationError(os.str());
}

bool Simulation::integrate_and_check(double dt, int32_t& bad, std::string& what, bool& non_finite) {
  const int32_t n = store_.size();
  const int dims = settings_.dimensions;
  const int32_t* set_of = store_.sets();
  double* x[3] = {store_.x(0), store_.x(1), store_.x(2)};
  double* v[3] = {store_.v(0), store_.v(1), store_.v(2)};
  const double* acc[3] = {store_.a(0), store_.a(1), store_.a(2)};
  const double pmin[3] = {settings_.period_min[0], settings_.period_min[1], settings_.period_min[2]};
  const double plen[3] = {settings_.period_length[0], settings_.period_length[1], settings_.period_length[2]};
  const int32_t* pinned = store_.pins();
  auto wrap = [&](int a, int32_t i) {
    if (plen[a] > 0.0) x[a][i] -= plen[a] * std::floor((x[a][i] - pmin[a]) / plen[a]);
  };
  auto moves = [&](int32_t i) { return !set_is_boundary_[size_t(set_of[i])]; };
  // The rollback copy holds the positions and velocities of the particles of non-boundary sets only (the host
  // never integrates a static boundary particle, and behaviors leave them alone), six values each, chunk by chunk
  // in store order, in the scratch arena (the sort and the permutation are done with it by now).
  const int32_t chunks = (n + rollback_chunk - 1) / rollback_chunk;
  rollback_start_.assign(size_t(chunks) + 1, 0);
  auto for_each_chunk = [&](const auto& f) {
    tbb::parallel_for(tbb::blocked_range<int32_t>(0, chunks, 1), [&](const tbb::blocked_range<int32_t>& r) {
      for (int32_t q = r.begin(); q < r.end(); ++q) f(q, q * rollback_chunk, std::min(n, (q + 1) * rollback_chunk));
    });
  };
  for_each_chunk([&](int32_t q, int32_t begin, int32_t end) {
    int64_t kept = 0;
    for (int32_t i = begin; i < end; ++i) kept += moves(i) ? 1 : 0;
    rollback_start_[size_t(q) + 1] = kept;
  });
  for (int32_t q = 0; q < chunks; ++q) rollback_start_[size_t(q) + 1] += rollback_start_[size_t(q)];
  double* saved = static_cast<double*>(scratch_.lend(size_t(rollback_start_.back()) * 6 * sizeof(double)));
  // Symplectic Euler: v += dt a, then x += dt v, for every unpinned particle of a non-boundary set.
  for_each_chunk([&](int32_t q, int32_t begin, int32_t end) {
    double* s = saved + 6 * rollback_start_[size_t(q)];
    for (int32_t i = begin; i < end; ++i) {
      if (!moves(i)) continue;
      for (int a = 0; a < 3; ++a) s[a] = x[a][i], s[3 + a] = v[a][i];
      s += 6;
    }
    for (int a = 0; a < dims; ++a)
      for (int32_t i = begin; i < end; ++i) {
        if (!moves(i) || pinned[i]) continue;
        v[a][i] += dt * acc[a][i];
        x[a][i] += dt * v[a][i];
        wrap(a, i);
      }
  });
  if (checking_) check_outputs(nullptr, -1, USPH_STAGE_INTEGRATE, 0, n);
  run_stage(USPH_STAGE_INTEGRATE);
  // Pins hold whatever the integrate hooks did (a solver's position correction); kinematic particles keep their
  // motion's velocity (their next position comes from the motion at the next step). A hook's correction can carry a
  // particle past a periodic face, so positions are wrapped again: the grid's cells across the face assume them
  // inside the period.
  for_each_chunk([&](int32_t q, int32_t begin, int32_t end) {
    for (int a = 0; a < dims; ++a)
      for (int32_t i = begin; i < end; ++i)
        if (moves(i)) wrap(a, i);
    const double* s = saved + 6 * rollback_start_[size_t(q)];
    for (int32_t i = begin; i < end; ++i) {
      if (!moves(i)) {
        if (pinned[i] == 1)
          for (int a = 0; a < 3; ++a) v[a][i] = 0.0;
        continue;
      }
      if (pinned[i])
        for (int a = 0; a < 3; ++a) x[a][i] = s[a], v[a][i] = pinned[i] == 2 ? s[3 + a] : 0.0;
      s += 6;
    }
  });
  // A step is bad when state is non-finite or a particle would cross more than the support radius per step.
  double limit2 = support() * support() / (dt * dt);
  if (settings_.max_speed > 0.0) limit2 = std::min(limit2, settings_.max_speed * settings_.max_speed);
  const int32_t first_bad = tbb::parallel_reduce(
      tbb::blocked_range<int32_t>(0, n, 4096), n,
      [&](const tbb::blocked_range<int32_t>& r, int32_t best) {
        for (int32_t i = r.begin(); i < r.end() && i < best; ++i) {
          double v2 = 0.0;
          bool finite = true;
          for (int a = 0; a < dims; ++a) {
            v2 += v[a][i] * v[a][i];
            finite = finite && std::isfinite(x[a][i]);
          }
          if (!finite || !std::isfinite(v2) || v2 > limit2) return i;
        }
        return best;
      },
      [](int32_t a, int32_t b) { return std::min(a, b); });
  non_finite = failure_->non_finite;
  if (first_bad == n && !failure_->failed) return true;
  if (first_bad < n) {
    bad = first_bad;
    double v2 = 0.0;
    bool finite = true;
    for (int a = 0; a < dims; ++a) {
      v2 += v[a][first_bad] * v[a][first_bad];
      finite = finite && std::isfinite(x[a][first_bad]);
    }
    if (!finite || !std::isfinite(v2)) {
      what = "non-finite position or velocity";
      non_finite = true;
    }
    else {
      std::ostringstream os;
      if (settings_.max_speed > 0.0 && v2 > settings_.max_speed * settings_.max_speed)
        // Enough digits to tell a speed just over the limit (dt halving shrinks the overshoot) from the limit.
        os << "speed " << std::setprecision(9) << std::sqrt(v2) << std::setprecision(6)
           << " m/s exceeds the scene's max_speed " << settings_.max_speed << " m/s";
      else
        os << "speed " << std::sqrt(v2) << " m/s would cross more than the support radius (" << support()
           << " m) in one step of " << dt << " s";
      what = os.str();
    }
  } else {
    bad = -1;
    what = failure_text();
  }
  // Roll back to the state before the step.
  for_each_chunk([&](int32_t q, int32_t begin, int32_t end) {
    const double* s = saved + 6 * rollback_start_[size_t(q)];
    for (int32_t i = begin; i < end; ++i) {
      if (!moves(i)) continue;
      for (int a = 0; a < 3; ++a) x[a][i] = s[a], v[a][i] = s[3 + a];
      s += 6;
    }
  });
  return false;
}

void Simulation::release_due_pins() {
  for (auto it = pin_releases_.begin(); it != pin_releases_.end();) {
    if (time_ + 1e-12 < it->second) {
      ++it;
      continue;
    }
    int32_t* pins = store_.pins();
    const int32_t* set_of = store_.sets();
    for (int32_t i = 0; i < store_.size(); ++i)
      if (set_of[i] == it->first) pins[i] = 0;
    it = pin_releases_.erase(it);
  }
}

void Simulation::step(double limit) {
  const auto t0 = clock_type::now();
  // Between steps: the store grows here only (emitters), before the sort puts new particles in place.
  if (!emitters_.empty()) emit_due();
  if (!pin_releases_.empty()) release_due_pins();
  if (needs_neighbors_) {
    sort_and_build(false);
    refresh_views();
    build_clusters();
    refresh_views();
  }
  // cap: the retry bound after a rejected step; infinite on the first attempt.
  double cap = std::numeric_limits<double>::infinity();
  int rejections = 0, non_finite_rejections = 0;
  // After a non-finite step, the retry checks every pass's outputs, so the diagnostic can name the pass.
  bool check = settings_.check_passes;
  std::string first_producer;
  double first_producer_dt = 0.0;
  for (;;) {
    failure_->clear();
    for (auto& cp : calls_)
      for (HostContext& h : cp->contexts) h.last_error.clear(), h.error_count = 0;
    // A retry sees what the first attempt saw before integration (the previous step's dt included).
    if (rejections > 0)
      for (auto& cp : calls_) cp->ctx.dt = last_dt_;
    checking_ = check;
    if (checking_) begin_checked_attempt();
    // The timeline: weights and properties at this step's time (per particle after this step's sort).
    if (timeline_dynamic_) evaluate_blend(false);
    run_stage(USPH_STAGE_BEGIN);
    run_stage(USPH_STAGE_DENSITY);
    run_stage(USPH_STAGE_STATE);
    // In parallel: at a million particles the three components are 24 MB, a few ms serial every step.
    for_chunks(store_.size(), 16384, false, [&](const tbb::blocked_range<int32_t>& r) {
      for (int a = 0; a < 3; ++a) std::fill(store_.a(a) + r.begin(), store_.a(a) + r.end(), 0.0);
    });
    run_stage(USPH_STAGE_FORCES);
    run_stage(USPH_STAGE_CLUSTERS);
    run_stage(USPH_STAGE_SOLVE);
    if (checking_ && producer_->found && producer_->stage < USPH_STAGE_INTEGRATE && non_finite_rejections > 0) {
      // Deterministic: the same inputs gave a non-finite value again, and nothing before integration
      // depends on this step's dt.
      checking_ = false;
      std::ostringstream os;
      os << producer_->who << " (stage " << stage_label(producer_->stage) << ") wrote non-finite values into "
         << producer_->channel << " (" << producer_->count << " in its range) again on the retry from the same "
         << "state: the stages before integration do not depend on the step size, so a smaller step cannot help";
      stop(os.str(), producer_->particle);
    }
    DtLimit why;
    int32_t culprit;
    double dt = choose_dt(cap, why, culprit);
    if (dt >= limit) {
      dt = limit;
      why = DtLimit::frame;
    } else if (why != DtLimit::retry) {
      // Even steps up to the frame time: no sliver of a step before landing on it.
      dt = limit / std::ceil(limit / dt - 1e-9);
    }
    if (dt < settings_.min_dt) {
      checking_ = false;
      std::ostringstream os;
      os << "time step " << dt << " s (limited by " << to_string(why) << ") is below min_dt " << settings_.min_dt
         << " s";
      stop(os.str(), culprit);
    }
    for (auto& cp : calls_) cp->ctx.dt = dt;
    int32_t bad = -1;
    std::string what;
    bool non_finite = failure_->non_finite;
    const bool ok = !failure_->failed && integrate_and_check(dt, bad, what, non_finite);
    if (failure_->failed && what.empty()) what = failure_text();
    if (ok) {
      note_attempt(false, what, bad);
      checking_ = false;
      run_stage(USPH_STAGE_END);
      time_ = dt == limit ? time_ + limit : time_ + dt;
      last_dt_ = dt;
      last_limit_ = why;
      ++steps_;
      break;
    }
    ++rejected_;
    ++rejections;
    note_attempt(true, what, bad);
    cap = 0.5 * dt;
    if (non_finite) {
      if (checking_ && producer_->found) {
        if (first_producer.empty()) {
          first_producer = producer_->who;
          first_producer_dt = dt;
        } else if (producer_->who == first_producer && dt <= first_producer_dt / 64.0) {
          checking_ = false;
          std::ostringstream os;
          os << producer_->who << " (stage " << stage_label(producer_->stage) << ") still writes non-finite values into "
             << producer_->channel << " at dt = " << dt << " s, " << first_producer_dt / dt
             << " times smaller than when it first did: halving the step further will not help";
          stop(os.str(), producer_->particle);
        }
        what += "; first written by " + producer_->who + " into " + producer_->channel;
      }
      ++non_finite_rejections;
      check = true;
    }
    checking_ = false;
    if (log_) {
      std::ostringstream os;
      os << "step at t = " << time_ << " s rejected (" << what << "); retrying with dt = " << cap << " s"
         << (non_finite && !settings_.check_passes && non_finite_rejections == 1 ? ", checking every pass's outputs" : "");
      log_(USPH_LOG_WARNING, os.str());
    }
    if (cap < settings_.min_dt) {
      std::ostringstream os;
      os << "the step was rejected " << rejections << " times (" << what << ") and dt = " << cap
         << " s fell below min_dt = " << settings_.min_dt << " s";
      stop(os.str(), bad);
    }
  }
  stepping_seconds_ += seconds_since(t0);
  if (observer_) observer_();
}

// The retry halves only the step that failed; if the limits then let dt grow back to where it fails again, the run
// spirals, most of its work thrown away. Past the share allowed it is called unstable.
void Simulation::note_attempt(bool rejected, const std::string& what, int32_t particle) {
  attempts_ = (attempts_ << 1) | uint64_t(rejected);
  attempts_seen_ = std::min(attempts_seen_ + 1, 64);
  if (!rejected || attempts_seen_ < 64) return;
  const int count = std::popcount(attempts_);
  if (count <= settings_.max_rejected_share * 64.0) return;
  checking_ = false;
  std::ostringstream os;
  os << "unstable: " << count << " of the last 64 attempted steps were rejected (the last: " << what
     << "); the step the run's limits allow keeps failing (last accepted dt = " << last_dt_
     << " s), so lower cfl or max_dt";
  stop(os.str(), particle);
}

bool Simulation::advance_to(double t) {
  if (!setup_done_) throw std::logic_error("advance_to before setup");
  while (time_ < t) {
    const double limit = t - time_;
    if (limit <= 1e-12 * std::max(1.0, std::abs(t))) {
      time_ = t;
      break;
    }
    step(limit);
    if (last_limit_ == DtLimit::frame || last_dt_ == limit) time_ = t;
    // Kinematic particles go where their motion is at the step's end, so frames and the next step see them there.
    if (!kinematics_.empty()) apply_kinematics(time_);
    // After the landing above, so that a run resumed from here takes the very steps this one would have.
    if (interrupt_ && interrupt_->load(std::memory_order_relaxed) && time_ < t) return false;
  }
  return true;
}

}  // namespace usph::core

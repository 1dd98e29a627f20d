// Simulation: emitters, the one place where the store grows (DESIGN.md, "a growing store"). At the start of a step,
// before the sort, each emitter places the particles due since the last step at free sites: a site is free when no
// particle (of any set, the ones placed in this same emission included) lies closer than 0.95 d. Two modes:
//  - layers (no rate): every d / |v| seconds a layer at every site, shifted along v by how far it would have
//    moved since it was due (SPlisHSPlasH's emitters: layers one spacing apart never overlap while they flow);
//  - rate: rate x time particles, taken round robin over the sites; what cannot be placed (sites blocked) stays
//    due, up to one per site, so the count follows rate x time whenever there is room.
// New particles go to the end of the arrays with new global ids; the blend is refreshed for them and each active
// behavior's particles_added (ABI 1.4) initialises their state; the step's sort then puts them in place.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include <Eigen/Dense>

#include "call.hpp"

namespace usph::core {

namespace {

using Point = std::array<double, 3>;

// Points hashed in cells of the query radius: near() looks at the 27 cells around a point.
class PointHash {
 public:
  explicit PointHash(double cell) : cell_(cell) {}
  void add(const Point& p) { cells_[key(p, 0, 0, 0)].push_back(p); }
  bool near(const Point& p, double r) const {
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k) {
          const auto it = cells_.find(key(p, i, j, k));
          if (it == cells_.end()) continue;
          for (const Point& q : it->second) {
            const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
            if (dx * dx + dy * dy + dz * dz < r * r) return true;
          }
        }
    return false;
  }
  template <class F>
  void each_near(const Point& p, F&& f) const {
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k)
          if (const auto it = cells_.find(key(p, i, j, k)); it != cells_.end())
            for (const Point& q : it->second) f(q);
  }

 private:
  int64_t key(const Point& p, int i, int j, int k) const {
    const int64_t a = int64_t(std::floor(p[0] / cell_)) + i, b = int64_t(std::floor(p[1] / cell_)) + j,
                  c = int64_t(std::floor(p[2] / cell_)) + k;
    return (a * 73856093) ^ (b * 19349663) ^ (c * 83492791);
  }
  double cell_;
  std::unordered_map<int64_t, std::vector<Point>> cells_;
};

struct Candidate {
  Point x, v;
};

// Unit normal of a sheet-like neighborhood: the direction of least spread of the points around p (the line's
// normal in 2D).
Point normal_of(const PointHash& h, const Point& p, double radius, int dims) {
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  h.each_near(p, [&](const Point& q) {
    const Eigen::Vector3d d(q[0] - p[0], q[1] - p[1], q[2] - p[2]);
    if (d.squaredNorm() < radius * radius) C += d * d.transpose();
  });
  if (dims == 2) C(2, 2) = C(0, 0) + C(1, 1) + 1.0;  // z is never the normal of a 2D line
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  const Eigen::Vector3d n = eig.eigenvectors().col(0);
  return {n(0), n(1), dims == 3 ? n(2) : 0.0};
}

}  // namespace

void Simulation::add_emitter(EmitterSpec e) {
  if (setup_done_) throw std::logic_error("add_emitter after setup");
  if (e.set < 0 || size_t(e.set) >= sets_.size()) throw std::invalid_argument("add_emitter: no such set");
  if (e.source_set >= int(sets_.size())) throw std::invalid_argument("add_emitter: no such source set");
  sets_[size_t(e.set)].grows = true;
  emitters_.push_back(Emitter{std::move(e)});
}

int64_t Simulation::emitted(size_t k) const { return emitters_.at(k).emitted; }

void Simulation::emit_due() {
  const double from = emitted_until_, to = time_;
  emitted_until_ = time_;
  const double d = settings_.spacing, clearance = 0.95 * d;
  const int dims = settings_.dimensions;
  for (Emitter& em : emitters_) {
    const EmitterSpec& s = em.spec;
    const double span = std::min(to, s.end) - std::max(from, s.start);
    if (!(span > 0.0)) continue;
    // What is due, before the sites are computed (a surface's normals cost a neighborhood search each).
    const size_t site_count = s.source_set >= 0 ? 2 * size_t(sets_[size_t(s.source_set)].count) : s.sites.size();
    if (site_count == 0) continue;
    const bool round_robin = s.rate > 0.0;
    const double speed = std::sqrt(s.velocity[0] * s.velocity[0] + s.velocity[1] * s.velocity[1] + s.velocity[2] * s.velocity[2]);
    int64_t due = 0;
    if (round_robin) {
      em.pending = std::min(em.pending + s.rate * span, double(site_count));
      // A hair of tolerance: the sum of rate x dt over a run lands on an integer a few ulps short.
      due = int64_t(std::floor(em.pending + 1e-9));
    } else {
      em.travelled += speed * span;
      due = em.travelled >= d * (1.0 - 1e-9) ? 1 : 0;
    }
    if (due == 0) continue;
    // The sites now: the nozzle's, or both sides of the source set's surface.
    std::vector<Candidate> sites;
    if (s.source_set >= 0) {
      PointHash source(support());
      for (int32_t i = 0; i < store_.size(); ++i)
        if (store_.sets()[i] == s.source_set) source.add({store_.x(0)[i], store_.x(1)[i], store_.x(2)[i]});
      for (int32_t i = 0; i < store_.size(); ++i) {
        if (store_.sets()[i] != s.source_set) continue;
        const Point p{store_.x(0)[i], store_.x(1)[i], store_.x(2)[i]};
        const Point n = normal_of(source, p, support(), dims);
        const Point u{store_.v(0)[i] + s.velocity[0], store_.v(1)[i] + s.velocity[1], store_.v(2)[i] + s.velocity[2]};
        for (double side : {1.0, -1.0})
          sites.push_back({{p[0] + side * d * n[0], p[1] + side * d * n[1], p[2] + side * d * n[2]}, u});
      }
    } else {
      for (const Point& p : s.sites) sites.push_back({p, s.velocity});
    }
    // The candidates of this emission.
    std::vector<Candidate> candidates;
    if (round_robin) {
      const uint64_t start = em.cursor % sites.size();
      for (size_t k = 0; k < sites.size(); ++k) candidates.push_back(sites[(start + k) % sites.size()]);
    } else {
      for (; em.travelled >= d * (1.0 - 1e-9); em.travelled -= d) {
        const double shift = std::max(0.0, em.travelled - d) / speed;
        for (const Candidate& c : sites)
          candidates.push_back({{c.x[0] + shift * c.v[0], c.x[1] + shift * c.v[1], c.x[2] + shift * c.v[2]}, c.v});
      }
      due = int64_t(candidates.size());
    }
    if (due == 0) continue;
    // What is near the candidates: every particle within their bounding box grown by the clearance.
    Point lo = candidates.front().x, hi = lo;
    for (const Candidate& c : candidates)
      for (int a = 0; a < 3; ++a) lo[size_t(a)] = std::min(lo[size_t(a)], c.x[size_t(a)]), hi[size_t(a)] = std::max(hi[size_t(a)], c.x[size_t(a)]);
    PointHash taken(clearance);
    for (int32_t i = 0; i < store_.size(); ++i) {
      const Point p{store_.x(0)[i], store_.x(1)[i], store_.x(2)[i]};
      bool inside = true;
      for (int a = 0; a < 3; ++a) inside = inside && p[size_t(a)] >= lo[size_t(a)] - clearance && p[size_t(a)] <= hi[size_t(a)] + clearance;
      if (inside) taken.add(p);
    }
    std::vector<Point> xs, vs;
    uint64_t tried = 0;
    for (const Candidate& c : candidates) {
      if (int64_t(xs.size()) == due) break;
      ++tried;
      if (taken.near(c.x, clearance)) continue;
      taken.add(c.x);
      xs.push_back(c.x), vs.push_back(c.v);
    }
    if (round_robin) em.pending -= double(xs.size()), em.cursor += tried;
    em.emitted += int64_t(xs.size());
    append_emitted(s.set, xs, vs);
  }
}

void Simulation::append_emitted(int set, const std::vector<Point>& x, const std::vector<Point>& v) {
  if (x.empty()) return;
  const int32_t first = store_.append(int32_t(x.size()));
  for (size_t k = 0; k < x.size(); ++k) {
    const size_t i = size_t(first) + k;
    for (int a = 0; a < 3; ++a) {
      store_.x(a)[i] = a < settings_.dimensions ? x[k][size_t(a)] : 0.0;
      store_.v(a)[i] = a < settings_.dimensions ? v[k][size_t(a)] : 0.0;
    }
    store_.sets()[i] = set;
    store_.ids()[i] = next_global_id_++;
  }
  sets_[size_t(set)].count += int32_t(x.size());
  evaluate_blend(false, first);
  refresh_views();
  failure_->clear();
  for (auto& cp : calls_) {
    Call& c = *cp;
    if (!c.active || !c.desc->particles_added) continue;
    usph_pass_context ctx = c.ctx;
    ctx.begin = first;
    ctx.end = store_.size();
    ctx.time = time_;
    ctx.neighbor_offsets = nullptr;
    ctx.neighbors = nullptr;
    ctx.host_context = &c.contexts.back();
    const usph_status st = c.desc->particles_added(&ctx);
    if (st != USPH_OK) fail_plugin(c, -1, "particles_added", USPH_STAGE_BEGIN, st);
  }
  flush_reports("particles_added");
  if (failure_->failed) throw PluginError(failure_text());
}

}  // namespace usph::core

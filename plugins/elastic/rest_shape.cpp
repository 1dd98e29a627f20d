// The rest neighborhood as it comes and goes (Lenaerts & Dutre 2009, sec. 4; Solenthaler et al. 2007; Keiser et al.
// 2005): a particle whose elastic weight rises above 0 captures bonds to its current neighbors that are solid or
// becoming solid, with the current shape as rest shape, so there is no force jump; one whose weight falls to 0 drops
// its bonds, and its partners drop their bond to it. Bonds are symmetric (each is stored on both particles, with
// both rest vectors), so the pair force conserves momentum. A bond added to a particle that is solid already gets
// its rest vector in that particle's rotated frame, R^T (x_j - x_i), so re-solidifying against a turned body adds
// no stress. Runs serially in the begin-stage hook, only on steps where some particle changes state.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "elastic.hpp"
#include "usph/transitions.hpp"

namespace usph_elastic {
namespace {

// Fewer bonds than D + 1 (a lattice corner has them) and the corrected gradient is ill-posed: the particle stays fluid and tries again next step.
constexpr int min_bonds(int D) { return D + 1; }

enum Change : int8_t { keep = usph::sdk::rest_keep, dropping = usph::sdk::rest_dropping, capturing = usph::sdk::rest_capturing };

struct Entry {
  int32_t partner;
  double own[3], other[3];  // X_ij in the owner's frame, X_ji in the partner's
};

// Neighbors j of a capturing particle i that it may bond to: within the support, carrying elastic weight, of a set
// that shares an elastic instance with i's (one body per instance: ABI 1.6), and solid (staying so) or capturing
// too.
template <class F>
void each_candidate(const usph_pass_context& ctx, const std::vector<int8_t>& change, int32_t i, F&& f) {
  const int32_t* solid = usph::sdk::data(ctx, state);
  for (int32_t n = ctx.neighbor_offsets[i]; n < ctx.neighbor_offsets[i + 1]; ++n) {
    const int32_t j = ctx.neighbors[n];
    double r2 = 0.0;
    for (uint32_t a = 0; a < ctx.dimensions; ++a) r2 += usph::sdk::delta(ctx, int(a), i, j) * usph::sdk::delta(ctx, int(a), i, j);
    if (r2 >= ctx.support * ctx.support || usph::sdk::weight(ctx, j) == 0.0 || !usph::sdk::share_instance(ctx, i, j))
      continue;
    const int8_t cj = change.empty() ? int8_t(keep) : change[size_t(j)];
    if ((solid[j] && cj != dropping) || cj == capturing) f(j);
  }
}

// Withdraws capture from particles with too few candidates until every remaining one has enough.
void settle_captures(const usph_pass_context& ctx, std::vector<int8_t>& change) {
  for (bool changed = true; changed;) {
    changed = false;
    for (int32_t i = 0; i < ctx.particle_count; ++i) {
      if (change[size_t(i)] != capturing) continue;
      int count = 0;
      each_candidate(ctx, change, i, [&](int32_t) { ++count; });
      if (count < min_bonds(int(ctx.dimensions))) change[size_t(i)] = keep, changed = true;
    }
  }
}

// The rotation each particle's new bonds are expressed in: identity for a fresh solid, R of F for a solid one.
template <int D>
Mat<D> frame_of(const usph_pass_context& ctx, const std::vector<int8_t>& change, int32_t i) {
  const auto B = usph::sdk::data(ctx, bonds);
  if (change[size_t(i)] == capturing || B.count(i) == 0) return Mat<D>::Identity();
  return rotation_of<D>(deformation_gradient<D>(ctx, i));
}

template <int D>
std::vector<std::vector<Entry>> new_entries(const usph_pass_context& ctx, const std::vector<int8_t>& change) {
  std::vector<std::pair<int32_t, int32_t>> edges;
  for (int32_t i = 0; i < ctx.particle_count; ++i)
    if (change[size_t(i)] == capturing)
      each_candidate(ctx, change, i, [&](int32_t j) { edges.emplace_back(std::min(i, j), std::max(i, j)); });
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<std::vector<Entry>> added(size_t(ctx.particle_count));
  for (const auto& [a, b] : edges) {
    const Vec<D> ab = frame_of<D>(ctx, change, a).transpose() * current_offset<D>(ctx, a, b);
    const Vec<D> ba = frame_of<D>(ctx, change, b).transpose() * current_offset<D>(ctx, b, a);
    Entry ea{b, {}, {}}, eb{a, {}, {}};
    for (int c = 0; c < D; ++c) ea.own[c] = eb.other[c] = ab(c), ea.other[c] = eb.own[c] = ba(c);
    added[size_t(a)].push_back(ea);
    added[size_t(b)].push_back(eb);
  }
  return added;
}

template <int D>
double spectral_norm(const Mat<D>& m) {
  return Eigen::JacobiSVD<Mat<D>>(m).singularValues()(0);
}

// |L|_2 of a particle with every lattice neighbor within the support: the scale against which a thin bond set is
// judged (it depends on the kernel and on H/d).
template <int D>
double lattice_correction(const usph_pass_context& ctx, const usph::kernels::Kernel& k) {
  auto* inst = static_cast<Instance*>(ctx.instance);
  if (inst->lattice_correction > 0.0) return inst->lattice_correction;
  const int reach = int(std::ceil(ctx.support / ctx.spacing));
  const double volume = std::pow(ctx.spacing, D);
  Mat<D> M = Mat<D>::Zero();
  int corner = 0;
  for (int a = -reach; a <= reach; ++a)
    for (int b = -reach; b <= reach; ++b)
      for (int c = (D == 3 ? -reach : 0); c <= (D == 3 ? reach : 0); ++c) {
        Vec<D> X;
        X(0) = a * ctx.spacing, X(1) = b * ctx.spacing;
        if constexpr (D == 3) X(2) = c * ctx.spacing;
        if (!(X.norm() > 0.0 && X.norm() < ctx.support)) continue;
        M += volume * rest_gradient<D>(k, X) * X.transpose();
        corner += a >= 0 && b >= 0 && c >= 0;
      }
  inst->lattice_correction = spectral_norm<D>(M.inverse());
  inst->corner_bonds = corner;
  return inst->lattice_correction;
}

// Rewrites both ragged channels: surviving old bonds, then the new ones. Returns which particles' lists changed.
std::vector<uint8_t> rebuild(const usph_pass_context& ctx, const std::vector<int8_t>& change,
                             const std::vector<std::vector<Entry>>& added) {
  const int32_t n = ctx.particle_count;
  const auto B = usph::sdk::data(ctx, bonds);
  const auto X = usph::sdk::data(ctx, rest);
  std::vector<Entry> old;
  std::vector<int32_t> old_offsets(B.offsets, B.offsets + n + 1);
  old.reserve(size_t(old_offsets.back()));
  for (int32_t e = 0; e < old_offsets.back(); ++e) {
    Entry en{B.at()[e], {}, {}};
    for (int c = 0; c < 3; ++c) en.own[c] = X.at(uint32_t(c))[e], en.other[c] = X.at(uint32_t(c + 3))[e];
    old.push_back(en);
  }
  std::vector<uint8_t> touched(size_t(n), 0);
  std::vector<int32_t> counts(size_t(n), 0);
  auto survives = [&](int32_t i, const Entry& en) {
    return change[size_t(i)] != dropping && change[size_t(en.partner)] != dropping;
  };
  for (int32_t i = 0; i < n; ++i) {
    for (int32_t e = old_offsets[size_t(i)]; e < old_offsets[size_t(i) + 1]; ++e) {
      if (survives(i, old[size_t(e)])) ++counts[size_t(i)];
      else touched[size_t(i)] = 1;
    }
    counts[size_t(i)] += int32_t(added[size_t(i)].size());
    if (!added[size_t(i)].empty()) touched[size_t(i)] = 1;
  }
  for (uint32_t ch : {bonds.index, rest.index, bond_gradient.index})
    if (ctx.host->ragged_resize(ctx.host_context, ch, counts.data()) != USPH_OK)
      throw std::runtime_error("elastic: the host refused to resize the rest-neighborhood channels");
  const auto NB = usph::sdk::data(ctx, bonds);
  const auto NX = usph::sdk::data(ctx, rest);
  for (int32_t i = 0; i < n; ++i) {
    int32_t out = NB.begin(i);
    auto put = [&](const Entry& en) {
      NB.at()[out] = en.partner;
      for (int c = 0; c < 3; ++c) NX.at(uint32_t(c))[out] = en.own[c], NX.at(uint32_t(c + 3))[out] = en.other[c];
      ++out;
    };
    for (int32_t e = old_offsets[size_t(i)]; e < old_offsets[size_t(i) + 1]; ++e)
      if (survives(i, old[size_t(e)])) put(old[size_t(e)]);
    for (const Entry& en : added[size_t(i)]) put(en);
  }
  return touched;
}

// Applies one round of captures and drops: bonds, states, rest volumes. Marks in `touched` whose bonds changed.
template <int D>
void apply_changes(const usph_pass_context& ctx, std::vector<int8_t>& change, std::vector<uint8_t>& touched) {
  settle_captures(ctx, change);
  const std::vector<uint8_t> round = rebuild(ctx, change, new_entries<D>(ctx, change));
  int32_t* solid = usph::sdk::data(ctx, state);
  double* V0 = usph::sdk::data(ctx, volume);
  for (int32_t i = 0; i < ctx.particle_count; ++i) {
    touched[size_t(i)] |= round[size_t(i)];
    if (change[size_t(i)] == keep) continue;
    solid[i] = change[size_t(i)] == capturing ? solid_state : 0;
    V0[i] = solid[i] ? ctx.mass[i] / usph::sdk::get(ctx, rest_density, i) : 0.0;
    for (uint32_t c = 0; c < 9; ++c) usph::sdk::data(ctx, plastic, c)[i] = 0.0;
  }
}

// Captures and drops until every solid particle keeps at least D + 1 bonds (a solid left with fewer, when its
// neighbors melt, drops too: with D bonds F explains any motion of them, so its stress follows no shape), then
// recomputes L of every particle whose bonds changed.
template <int D>
void transition(const usph_pass_context& ctx, std::vector<int8_t>& change) {
  std::vector<uint8_t> touched(size_t(ctx.particle_count), 0);
  int32_t* solid = usph::sdk::data(ctx, state);
  for (bool again = true; again;) {
    apply_changes<D>(ctx, change, touched);
    const auto B = usph::sdk::data(ctx, bonds);
    again = false;
    std::fill(change.begin(), change.end(), int8_t(keep));
    for (int32_t i = 0; i < ctx.particle_count; ++i)
      if (solid[i] && B.count(i) < min_bonds(D)) change[size_t(i)] = dropping, again = true;
  }
  const usph::kernels::Kernel k = usph::sdk::kernel_of(ctx);
  const double limit = max_correction_ratio * lattice_correction<D>(ctx, k);
  const int corner = static_cast<Instance*>(ctx.instance)->corner_bonds;
  const auto B = usph::sdk::data(ctx, bonds);
  // A particle needs both a bond set that spans (|L| within the limit) and at least a lattice corner's bonds: a
  // 3D rim particle left with 5-6 of them passed the |L| test and, carrying stress, jumped to 3 m/s in one frame.
  for (int32_t i = 0; i < ctx.particle_count; ++i) {
    if (!touched[size_t(i)] || !solid[i]) continue;
    const Mat<D> L = correction_matrix<D>(ctx, k, i);
    store<D>(ctx, correction, i, L);
    const bool spans = spectral_norm<D>(L) <= limit && B.count(i) >= corner;
    solid[i] = spans ? solid_state : degenerate_state;
  }
  cache_bond_gradients<D>(ctx, k);
}

void warn_no_lists(const usph_pass_context& ctx) {
  auto* inst = static_cast<Instance*>(ctx.instance);
  if (inst->warned_no_lists) return;
  inst->warned_no_lists = true;
  usph::sdk::report(ctx, USPH_LOG_WARNING,
                    "a particle's elastic weight rose above 0 after setup, but its set has no neighbor lists to "
                    "capture a rest shape from (no behavior with a pair pass, such as fluid or heat, is active on "
                    "it): it stays without elastic forces until one is");
}

}  // namespace

// Degenerate particles (too few bonds to carry stress) that now touch more stress-carrying solid neighbors than
// they have bonds, and at least a lattice corner's worth: a drip that solidified on its own and then met a body.
// Left as they are, such a particle hangs on its few partners like a pendulum and swings through the body, which
// has no contact with itself; fused, it becomes part of the body where it touches it.
template <int D>
std::vector<int32_t> fusing_particles(const usph_pass_context& ctx, const std::vector<int8_t>& change) {
  std::vector<int32_t> fusing;
  if (!ctx.neighbor_offsets) return fusing;
  const int32_t* solid = usph::sdk::data(ctx, state);
  const auto B = usph::sdk::data(ctx, bonds);
  int corner = -1;  // a lattice corner's bond count, computed with the first degenerate particle
  for (int32_t i = 0; i < ctx.particle_count; ++i) {
    if (solid[i] != degenerate_state || usph::sdk::weight(ctx, i) == 0.0) continue;
    if (!change.empty() && change[size_t(i)] != keep) continue;
    if (corner < 0) {
      lattice_correction<D>(ctx, usph::sdk::kernel_of(ctx));
      corner = static_cast<Instance*>(ctx.instance)->corner_bonds;
    }
    int touching = 0;
    each_candidate(ctx, change, i, [&](int32_t j) { touching += solid[j] == solid_state; });
    if (touching > B.count(i) && touching >= corner) fusing.push_back(i);
  }
  return fusing;
}

// The step's captures and drops, then the fusions: each fusing particle drops its bonds and captures afresh from its
// current neighbors, with the current shape as its rest shape.
// `change` is empty when no weight crossed 0 this step; then only fusions, if any, touch the bonds.
template <int D>
void update(const usph_pass_context& ctx, std::vector<int8_t>& change) {
  const std::vector<int32_t> fusing = fusing_particles<D>(ctx, change);
  if (fusing.empty() && change.empty()) return;
  if (change.empty()) change.assign(size_t(ctx.particle_count), int8_t(keep));
  if (!fusing.empty()) {
    for (int32_t i : fusing) change[size_t(i)] = dropping;
    transition<D>(ctx, change);
    std::fill(change.begin(), change.end(), int8_t(keep));
    for (int32_t i : fusing) change[size_t(i)] = capturing;
  }
  transition<D>(ctx, change);
}

void update_rest_shape(const usph_pass_context& ctx) {
  usph::sdk::RestTransitions t = usph::sdk::rest_transitions(ctx, usph::sdk::data(ctx, state));
  if (t.waiting) warn_no_lists(ctx);
  if (ctx.dimensions == 2) update<2>(ctx, t.change);
  else update<3>(ctx, t.change);
}

}  // namespace usph_elastic

// The rest neighborhood of a sheet as it comes and goes (the transition scheme of Lenaerts & Dutre 2009, sec. 4):
// a particle whose cloth weight rises above 0 bonds to its current neighbors of the same set that are cloth or
// becoming cloth, with their current distances as rest lengths (no force jump); one whose weight falls to 0 drops its
// bonds, and its partners their bond to it. Bonds are symmetric: each is stored on both particles. Then every
// particle whose bonds changed gets its Laplacian coefficients anew. Runs serially in the setup and begin hooks,
// only on steps where some particle changes state.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "cloth.hpp"
#include "usph/transitions.hpp"

namespace usph_cloth {
namespace {

enum Change : int8_t { keep = usph::sdk::rest_keep, dropping = usph::sdk::rest_dropping, capturing = usph::sdk::rest_capturing };

struct Entry {
  int32_t partner;
  double length;
};

double distance(const usph_pass_context& ctx, int32_t i, int32_t j) { return std::sqrt(dot(offset(ctx, i, j), offset(ctx, i, j))); }

// Neighbors j of a capturing particle i that it bonds to: within the support, of i's set, carrying cloth weight,
// and cloth already (staying so) or capturing too.
template <class F>
void each_candidate(const usph_pass_context& ctx, const std::vector<int8_t>& change, int32_t i, F&& f) {
  const int32_t* cloth = usph::sdk::data(ctx, state);
  for (int32_t n = ctx.neighbor_offsets[i]; n < ctx.neighbor_offsets[i + 1]; ++n) {
    const int32_t j = ctx.neighbors[n];
    if (ctx.set_index[j] != ctx.set_index[i] || usph::sdk::weight(ctx, j) == 0.0) continue;
    if (distance(ctx, i, j) >= ctx.support) continue;
    if ((cloth[j] && change[size_t(j)] != dropping) || change[size_t(j)] == capturing) f(j);
  }
}

std::vector<std::vector<Entry>> new_entries(const usph_pass_context& ctx, const std::vector<int8_t>& change) {
  std::vector<std::pair<int32_t, int32_t>> edges;
  for (int32_t i = 0; i < ctx.particle_count; ++i)
    if (change[size_t(i)] == capturing)
      each_candidate(ctx, change, i, [&](int32_t j) { edges.emplace_back(std::min(i, j), std::max(i, j)); });
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<std::vector<Entry>> added(size_t(ctx.particle_count));
  for (const auto& [a, b] : edges) {
    const double l0 = distance(ctx, a, b);
    added[size_t(a)].push_back({b, l0});
    added[size_t(b)].push_back({a, l0});
  }
  return added;
}

// Rewrites the bond channels: surviving old bonds, then the new ones. Returns which particles' bonds changed.
std::vector<uint8_t> rebuild(const usph_pass_context& ctx, const std::vector<int8_t>& change,
                             const std::vector<std::vector<Entry>>& added) {
  const int32_t n = ctx.particle_count;
  const auto B = usph::sdk::data(ctx, bonds);
  const auto R = usph::sdk::data(ctx, bond_rest);
  const std::vector<int32_t> old_offsets(B.offsets, B.offsets + n + 1);
  std::vector<Entry> old;
  old.reserve(size_t(old_offsets.back()));
  for (int32_t e = 0; e < old_offsets.back(); ++e) old.push_back({B.at()[e], R.at(rest_length)[e]});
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
  for (uint32_t ch : {bonds.index, bond_rest.index})
    if (ctx.host->ragged_resize(ctx.host_context, ch, counts.data()) != USPH_OK)
      throw std::runtime_error("cloth: the host refused to resize the rest-neighborhood channels");
  const auto NB = usph::sdk::data(ctx, bonds);
  const auto NR = usph::sdk::data(ctx, bond_rest);
  for (int32_t i = 0; i < n; ++i) {
    int32_t out = NB.begin(i);
    auto put = [&](const Entry& en) { NB.at()[out] = en.partner, NR.at(rest_length)[out] = en.length, ++out; };
    for (int32_t e = old_offsets[size_t(i)]; e < old_offsets[size_t(i) + 1]; ++e)
      if (survives(i, old[size_t(e)])) put(old[size_t(e)]);
    for (const Entry& en : added[size_t(i)]) put(en);
  }
  return touched;
}

void warn_once(const usph_pass_context& ctx, bool Instance::*flag, const char* message) {
  auto* inst = static_cast<Instance*>(ctx.instance);
  if (inst->*flag) return;
  inst->*flag = true;
  usph::sdk::report(ctx, USPH_LOG_WARNING, message);
}

// Linear-precision Laplacian weights of particle i over its bonds, from the current offsets (its rest shape):
// c_ij = phi_ij (1 + a . X_ij) with phi = W(l0) and a = -M^+ b (b = sum phi X, M = sum phi X X^T), so that
// sum_j c_ij X_ij = 0 (a linear field has no Laplacian, at edges too), scaled so that sum_j c_ij l0^2 = 2 D_t
// (D_t = 1 for a line, 2 for a sheet): then sum_j c_ij (x_j - x_i) is the Laplacian of a quadratic field inside the
// sheet. A particle whose corrected weights vanish (a line's end, where no curvature is defined) gets none.
void laplacian_coefficients(const usph_pass_context& ctx, const usph::kernels::Kernel& k, int32_t i) {
  const auto B = usph::sdk::data(ctx, bonds);
  const auto R = usph::sdk::data(ctx, bond_rest);
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  double scale = 0.0;
  for (int32_t e = B.begin(i); e < B.end(i); ++e) {
    const Vec x = offset(ctx, i, B.at()[e]);
    const Eigen::Vector3d X(x[0], x[1], x[2]);
    const double phi = k.value(R.at(rest_length)[e]);
    b += phi * X, M += phi * X * X.transpose(), scale += phi * X.squaredNorm();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);
  const double top = eig.eigenvalues().maxCoeff();
  Eigen::Matrix3d pinv = Eigen::Matrix3d::Zero();
  int rank = 0;
  for (int c = 0; c < 3; ++c)
    if (eig.eigenvalues()(c) > 1e-8 * top) {
      ++rank;
      pinv += eig.eigenvectors().col(c) * eig.eigenvectors().col(c).transpose() / eig.eigenvalues()(c);
    }
  const int tangent = int(ctx.dimensions) - 1;
  if (rank > tangent)
    warn_once(ctx, &Instance::warned_thick, "a cloth set is more than one particle thick (bonds leave the sheet's "
              "plane): its stiffness and bending are calibrated for a sheet one particle thick, so expect a stiffer "
              "cloth; sample it with shape: {sheet: ...}");
  const Eigen::Vector3d a = top > 0.0 ? Eigen::Vector3d(-pinv * b) : Eigen::Vector3d::Zero();
  double norm = 0.0;
  for (int32_t e = B.begin(i); e < B.end(i); ++e) {
    const Vec x = offset(ctx, i, B.at()[e]);
    const double c = k.value(R.at(rest_length)[e]) * (1.0 + a.dot(Eigen::Vector3d(x[0], x[1], x[2])));
    R.at(own_coefficient)[e] = c;
    norm += c * dot(x, x);
  }
  const double f = norm > 1e-9 * scale && norm > 0.0 ? 2.0 * tangent / norm : 0.0;
  for (int32_t e = B.begin(i); e < B.end(i); ++e) R.at(own_coefficient)[e] *= f;
}

// Copies each bond's partner coefficient c_ji onto the bond as i stores it.
void mirror_coefficients(const usph_pass_context& ctx) {
  const auto B = usph::sdk::data(ctx, bonds);
  const auto R = usph::sdk::data(ctx, bond_rest);
  for (int32_t i = 0; i < ctx.particle_count; ++i)
    for (int32_t e = B.begin(i); e < B.end(i); ++e) {
      const int32_t j = B.at()[e];
      R.at(other_coefficient)[e] = 0.0;
      for (int32_t f = B.begin(j); f < B.end(j); ++f)
        if (B.at()[f] == i) R.at(other_coefficient)[e] = R.at(own_coefficient)[f];
    }
}

}  // namespace

const Lattice& lattice(const usph_pass_context& ctx) {
  auto* inst = static_cast<Instance*>(ctx.instance);
  if (inst->lattice.kappa > 0.0) return inst->lattice;
  const usph::kernels::Kernel k = usph::sdk::kernel_of(ctx);
  const double d = ctx.spacing;
  const int reach = int(std::ceil(ctx.support / d));
  const bool sheet = ctx.dimensions == 3;
  // S11 = sum W l^2 n_x^4, S12 = sum W l^2 n_x^2 n_y^2 over a full lattice; C = S / (2 A) (each bond is shared).
  double s11 = 0.0, s12 = 0.0;
  for (int a = -reach; a <= reach; ++a)
    for (int b = sheet ? -reach : 0; b <= (sheet ? reach : 0); ++b) {
      const double x = a * d, y = b * d, l = std::hypot(x, y);
      if (l == 0.0 || l >= ctx.support) continue;
      const double nx = x / l, ny = y / l, wl2 = k.value(l) * l * l;
      s11 += wl2 * nx * nx * nx * nx, s12 += wl2 * nx * nx * ny * ny;
    }
  inst->lattice.area = sheet ? d * d : d;
  const double c11 = s11 / (2.0 * inst->lattice.area), c12 = s12 / (2.0 * inst->lattice.area);
  // Young's modulus under uniaxial stress along x: C11 - C12^2 / C22 (C22 = C11 by symmetry; a line has no C12).
  const double young = sheet ? c11 - c12 * c12 / c11 : c11;
  if (!(young > 0.0)) throw std::runtime_error("cloth: the support radius holds no lattice neighbor of a particle");
  inst->lattice.kappa = 1.0 / young;
  return inst->lattice;
}

void update_rest_shape(const usph_pass_context& ctx) {
  int32_t* cloth = usph::sdk::data(ctx, state);
  usph::sdk::RestTransitions t = usph::sdk::rest_transitions(ctx, cloth);
  if (t.change.empty()) return;
  if (t.waiting)
    warn_once(ctx, &Instance::warned_no_lists, "a particle's cloth weight rose above 0 after setup, but its set "
              "has no neighbor lists to capture a rest shape from (no behavior with a pair pass, such as fluid, is "
              "active on it): it stays without cloth forces until one is");
  const std::vector<int8_t>& change = t.change;
  const std::vector<uint8_t> touched = rebuild(ctx, change, new_entries(ctx, change));
  const usph::kernels::Kernel k = usph::sdk::kernel_of(ctx);
  for (int32_t i = 0; i < ctx.particle_count; ++i) {
    if (change[size_t(i)] != keep) cloth[i] = change[size_t(i)] == capturing ? 1 : 0;
    if (touched[size_t(i)]) laplacian_coefficients(ctx, k, i);
  }
  mirror_coefficients(ctx);
}

}  // namespace usph_cloth

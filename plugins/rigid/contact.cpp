// Contact through the particles: linear spring-dashpots with Coulomb friction and tangential history after Cundall &
// Strack 1979 (Geotechnique 29, 47-65), for a particle i of a rigid body or a contact set against
//  - a particle j of another body closer than the spacing d (pairwise, along n = x_ij / r, overlap d - r): another
//    set carrying this behavior or the other of rigid and contact (their presence channels, written each step);
//  - a static boundary, as one smooth wall: normal n = the direction of sum_j W(r_ij) x_ij over the boundary
//    neighbors within H, distance s = min_j x_ij . n (exact above a flat lattice wall whatever the lateral offset,
//    where pairwise contacts would make a washboard of its particles), but no less than the nearest boundary
//    particle's distance less d/8 (in a concave corner), overlap d - s.
// For an overlap delta and the normal relative speed v_n:
//   k = m_eff (c / d)^2,  c_n = 2 zeta sqrt(k m_eff),  zeta = -ln e / sqrt(pi^2 + ln^2 e)
//   f_n = max(0, k delta - c_n v_n),  f_t = -k_t xi - c_t v_t with |f_t| <= mu f_n,  k_t = 2/7 k, c_t = 2/7 c_n
// m_eff = m_i m_j / (m_i + m_j) (m_i against a wall), c the contact speed, e the restitution, mu the friction (the
// mean of both sides' between bodies). xi, the tangential displacement accumulated while a contact lasts, holds a
// body at rest on a slope below atan mu; it advances only at the end of an accepted step (xi += v_t dt, turned into
// the current tangent plane, capped at |k_t xi| = mu k delta), so a retried step sees the same forces. Between
// bodies the force is gathered on both sides with equal and opposite terms, with up to 8 partners' history per
// particle (contact_partner / contact_shear_x, _y, _z).
#include <cmath>

#include "rigid.hpp"

namespace usph_rigid {
namespace {

constexpr double tangential_ratio = 2.0 / 7.0;

struct Spring {
  double k, cn, mu;
};

bool is_wall(const usph_pass_context& ctx, int32_t j) { return ctx.set_is_boundary[ctx.set_index[j]] != 0; }

// A particle j of another body that i may touch: its weight in the behavior that makes it a body (this one, or the
// other of rigid and contact) and that behavior's contact properties. w = 0: not a partner.
struct Partner {
  double w = 0.0, mu = 0.0, e = 0.0, c = 0.0;
};

// The other behavior's presence at j, when it was written this step (else j does not carry it).
template <bool Rigid>
Partner other_presence(const usph_pass_context& ctx, int32_t j) {
  const auto h = Rigid ? contact_presence : rigid_presence;
  auto at = [&](uint32_t c) { return usph::sdk::data(ctx, h, c)[j]; };
  if (at(1) != ctx.time || !(at(0) > 0.0)) return {};
  return {at(0), at(2), at(3), at(4)};
}

// Particle j of another set that carries this behavior, or the other one (a rigid body and a contact set touch).
template <bool Rigid>
Partner partner_of(const usph_pass_context& ctx, int32_t i, int32_t j) {
  if (is_wall(ctx, j) || ctx.set_index[j] == ctx.set_index[i]) return {};
  if (const double w = usph::sdk::weight(ctx, j); w > 0.0)
    return {w, usph::sdk::get(ctx, friction, j), usph::sdk::get(ctx, restitution, j),
            usph::sdk::get(ctx, contact_speed, j)};
  return other_presence<Rigid>(ctx, j);
}

// Both sides' mean properties (i's alone against a wall, j < 0); symmetric in i and j, so the pair force is too.
Spring spring(const usph_pass_context& ctx, int32_t i, int32_t j, const Partner& pj) {
  const bool wall = j < 0;
  auto mean = [&](usph::sdk::ScalarProperty h, double other) {
    return wall ? usph::sdk::get(ctx, h, i) : 0.5 * (usph::sdk::get(ctx, h, i) + other);
  };
  const double mi = ctx.mass[i], m = wall ? mi : mi * ctx.mass[j] / (mi + ctx.mass[j]);
  const double c = mean(contact_speed, pj.c), e = mean(restitution, pj.e), d = ctx.spacing;
  const double k = m * c * c / (d * d), le = std::log(e);
  const double zeta = -le / std::sqrt(M_PI * M_PI + le * le);
  return {k, 2.0 * zeta * std::sqrt(k * m), mean(friction, pj.mu)};
}

Eigen::Vector3d velocity(const usph_pass_context& ctx, int32_t i) {
  return {ctx.velocity[0][i], ctx.velocity[1][i], ctx.velocity[2][i]};
}

// Slot of partner j in i's history, or -1.
int slot_of(const usph_pass_context& ctx, int32_t i, int32_t j) {
  for (uint32_t s = 0; s < slots; ++s)
    if (usph::sdk::data(ctx, partner, s)[i] == j) return int(s);
  return -1;
}

Eigen::Vector3d stored(const usph_pass_context& ctx, const usph::sdk::ChannelHandle<usph_real>* h, int32_t i,
                       uint32_t s) {
  return {usph::sdk::data(ctx, h[0], s)[i], usph::sdk::data(ctx, h[1], s)[i], usph::sdk::data(ctx, h[2], s)[i]};
}
Eigen::Vector3d pair_shear(const usph_pass_context& ctx, int32_t i, int s) {
  return s < 0 ? Eigen::Vector3d::Zero() : stored(ctx, shear, i, uint32_t(s));
}
Eigen::Vector3d wall_xi(const usph_pass_context& ctx, int32_t i) {
  return {usph::sdk::data(ctx, wall_shear, 0)[i], usph::sdk::data(ctx, wall_shear, 1)[i],
          usph::sdk::data(ctx, wall_shear, 2)[i]};
}

// The spring-dashpot force for overlap delta, normal n, relative velocity v and history xi (zero when apart).
Eigen::Vector3d contact_force(const Spring& p, double delta, const Eigen::Vector3d& n, const Eigen::Vector3d& v,
                              const Eigen::Vector3d& xi) {
  const double vn = v.dot(n);
  const double fn = p.k * delta - p.cn * vn;
  if (fn <= 0.0) return Eigen::Vector3d::Zero();
  Eigen::Vector3d ft = -tangential_ratio * (p.k * (xi - xi.dot(n) * n) + p.cn * (v - vn * n));
  if (const double t = ft.norm(); t > p.mu * fn) ft *= p.mu * fn / t;
  return fn * n + ft;
}

// The history after an accepted step: turned into the tangent plane, advanced by v_t dt, capped by friction.
Eigen::Vector3d advanced(const Spring& p, double delta, const Eigen::Vector3d& n, const Eigen::Vector3d& v,
                         Eigen::Vector3d xi, double dt) {
  xi = xi - xi.dot(n) * n + dt * (v - v.dot(n) * n);
  if (const double t = tangential_ratio * p.k * xi.norm(), cap = p.mu * p.k * delta; t > cap) xi *= cap / t;
  return xi;
}

// Calls f(j, partner, n, r) for each particle j of another body that i touches now (r < d).
template <bool Rigid, class F>
void each_body_contact(const usph_pass_context& ctx, int32_t i, F&& f) {
  usph::sdk::for_each_neighbor(ctx, i, [&](int32_t j, const auto& x, double r) {
    if (r <= 0.0 || r >= ctx.spacing) return;
    const Partner pj = partner_of<Rigid>(ctx, i, j);
    if (!(pj.w > 0.0)) return;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (size_t a = 0; a < x.size(); ++a) n(Eigen::Index(a)) = x[a] / r;
    f(j, pj, n, r);
  });
}

struct Wall {
  bool near = false;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double distance = INFINITY;
};

// The static boundary around i seen as one smooth wall.
Wall wall_of(const usph_pass_context& ctx, const usph::kernels::Kernel& kernel, int32_t i) {
  Wall w;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  usph::sdk::for_each_neighbor(ctx, i, [&](int32_t j, const auto& x, double r) {
    if (!is_wall(ctx, j) || r >= ctx.support) return;
    for (size_t a = 0; a < x.size(); ++a) sum(Eigen::Index(a)) += kernel.value(r) * x[a];
    w.near = true;
  });
  if (!w.near || sum.norm() == 0.0) return Wall{};
  w.normal = sum.normalized();
  double nearest = INFINITY;
  usph::sdk::for_each_neighbor(ctx, i, [&](int32_t j, const auto& x, double r) {
    if (!is_wall(ctx, j) || r >= ctx.support) return;
    double s = 0.0;
    for (size_t a = 0; a < x.size(); ++a) s += x[a] * w.normal(Eigen::Index(a));
    w.distance = std::min(w.distance, s);
    nearest = std::min(nearest, r);
  });
  // In a concave corner the normal is the diagonal and projections of the other wall's particles understate the
  // distance (a grain there was kicked out at 8 m/s); the nearest wall particle, less d/8, bounds it from below.
  // Above a flat wall the nearest is at most sqrt(s^2 + d^2/4) <= s + d/8 away (s >= d/2), so the projection stands.
  w.distance = std::max(w.distance, nearest - 0.125 * ctx.spacing);
  return w;
}

}  // namespace

void clear_contacts(const usph_pass_context& ctx) {
  for (int32_t i = ctx.begin; i < ctx.end; ++i) {
    for (uint32_t s = 0; s < slots; ++s) usph::sdk::data(ctx, partner, s)[i] = -1;
    for (uint32_t a = 0; a < 3; ++a) usph::sdk::data(ctx, wall_shear, a)[i] = 0.0;
  }
}

template <bool Rigid>
void publish_presence(const usph_pass_context& ctx) {
  const auto h = Rigid ? rigid_presence : contact_presence;
  for (int32_t i = ctx.begin; i < ctx.end; ++i) {
    usph::sdk::data(ctx, h, 0)[i] = usph::sdk::weight(ctx, i);
    usph::sdk::data(ctx, h, 1)[i] = ctx.time;
    usph::sdk::data(ctx, h, 2)[i] = usph::sdk::get(ctx, friction, i);
    usph::sdk::data(ctx, h, 3)[i] = usph::sdk::get(ctx, restitution, i);
    usph::sdk::data(ctx, h, 4)[i] = usph::sdk::get(ctx, contact_speed, i);
  }
}

template <bool Rigid>
void contact_forces(const usph_pass_context& ctx) {
  const usph::kernels::Kernel kernel = usph::sdk::kernel_of(ctx);
  int32_t* count = usph::sdk::data(ctx, contacts);
  // Both behaviors share contact_count: each clears only the particles it carries, or that neither carries.
  for (int32_t i = ctx.begin; i < ctx.end; ++i)
    if (usph::sdk::weight(ctx, i) > 0.0 || !(other_presence<Rigid>(ctx, i).w > 0.0)) count[i] = 0;
  usph::sdk::for_each_weighted(ctx, [&](int32_t i, double wi) {
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    const Eigen::Vector3d vi = velocity(ctx, i);
    each_body_contact<Rigid>(ctx, i, [&](int32_t j, const Partner& pj, const Eigen::Vector3d& n, double r) {
      const Eigen::Vector3d f = contact_force(spring(ctx, i, j, pj), ctx.spacing - r, n, vi - velocity(ctx, j),
                                              pair_shear(ctx, i, slot_of(ctx, i, j)));
      if (f.isZero()) return;
      total += usph::sdk::pair_weight(wi, pj.w) * f;
      ++count[i];
    });
    if (const Wall w = wall_of(ctx, kernel, i); w.near && w.distance < ctx.spacing) {
      const Eigen::Vector3d f =
          contact_force(spring(ctx, i, -1, {}), ctx.spacing - w.distance, w.normal, vi, wall_xi(ctx, i));
      if (!f.isZero()) total += wi * f, ++count[i];
    }
    for (uint32_t a = 0; a < ctx.dimensions; ++a) ctx.acceleration[a][i] += total(a) / ctx.mass[i];
  });
}

template <bool Rigid>
void update_contact_history(const usph_pass_context& ctx) {
  const usph::kernels::Kernel kernel = usph::sdk::kernel_of(ctx);
  usph::sdk::for_each_weighted(ctx, [&](int32_t i, double) {
    int32_t partners[slots];
    Eigen::Vector3d xis[slots];
    uint32_t used = 0;
    const Eigen::Vector3d vi = velocity(ctx, i);
    each_body_contact<Rigid>(ctx, i, [&](int32_t j, const Partner& pj, const Eigen::Vector3d& n, double r) {
      if (used == slots) return;
      const Eigen::Vector3d xi = pair_shear(ctx, i, slot_of(ctx, i, j));
      partners[used] = j;
      xis[used++] = advanced(spring(ctx, i, j, pj), ctx.spacing - r, n, vi - velocity(ctx, j), xi, ctx.dt);
    });
    for (uint32_t s = 0; s < slots; ++s) {
      usph::sdk::data(ctx, partner, s)[i] = s < used ? partners[s] : -1;
      for (int a = 0; a < 3; ++a) usph::sdk::data(ctx, shear[a], s)[i] = s < used ? xis[s](a) : 0.0;
    }
    const Wall w = wall_of(ctx, kernel, i);
    Eigen::Vector3d xi = Eigen::Vector3d::Zero();
    if (w.near && w.distance < ctx.spacing)
      xi = advanced(spring(ctx, i, -1, {}), ctx.spacing - w.distance, w.normal, vi, wall_xi(ctx, i), ctx.dt);
    for (uint32_t a = 0; a < 3; ++a) usph::sdk::data(ctx, wall_shear, a)[i] = xi(a);
  });
}

template <bool Rigid>
bool may_touch(const usph_pass_context& ctx, int32_t i, double reach) {
  // Above a flat wall its nearest particle is at most sqrt(s^2 + d^2/4) <= s + d/8 away (s >= d/2): that slack lets
  // the wall's distance s, not the nearest particle's, be what is compared with reach.
  const double wall_reach = reach + 0.125 * ctx.spacing;
  bool near = false;
  usph::sdk::for_each_neighbor(ctx, i, [&](int32_t j, const auto&, double r) {
    if (near || r >= wall_reach) return;
    near = is_wall(ctx, j) || (r < reach && partner_of<Rigid>(ctx, i, j).w > 0.0);
  });
  return near;
}

template bool may_touch<true>(const usph_pass_context&, int32_t, double);
template bool may_touch<false>(const usph_pass_context&, int32_t, double);
template void publish_presence<true>(const usph_pass_context&);
template void publish_presence<false>(const usph_pass_context&);
template void contact_forces<true>(const usph_pass_context&);
template void contact_forces<false>(const usph_pass_context&);
template void update_contact_history<true>(const usph_pass_context&);
template void update_contact_history<false>(const usph_pass_context&);

}  // namespace usph_rigid

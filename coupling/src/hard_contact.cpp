#include "coupling/hard_contact.hpp"

#include <algorithm>
#include <cmath>

namespace coupling {

namespace {

struct Side {
  Vec3 inv_m = Vec3::Zero();
  Mat3 inv_i = Mat3::Zero();
  Vec3 r = Vec3::Zero();
};

Side side_of(const RigidBody& body, const Vec3& point) {
  return {body.inverse_mass(), body.inverse_inertia_world(), point - body.state().x};
}

// Effective inverse mass of a contact along direction d.
double inverse_mass_along(const Side& s, const Vec3& d) {
  const Vec3 rn = s.r.cross(d);
  return d.dot(s.inv_m.cwiseProduct(d)) + (s.inv_i * rn).cross(s.r).dot(d);
}

Vec3 relative_velocity(const std::vector<RigidBody>& bodies, const Contact& c) {
  const Vec3 va = bodies[c.a].velocity_at(c.point);
  const Vec3 vb = c.b >= 0 ? bodies[c.b].velocity_at(c.point) : c.wall_velocity;
  return va - vb;
}

void rotate(Quat& q, const Vec3& rotation) {
  const double angle = rotation.norm();
  if (angle <= 0.0) return;
  q = (Quat(Eigen::AngleAxisd(angle, rotation / angle)) * q).normalized();
}

}  // namespace

HardContacts::HardContacts(const ContactConfig& cfg, double dx, double gravity)
    : cfg_(cfg), dx_(dx), g_(gravity) {}

double HardContacts::rest_speed(double dt) const {
  if (cfg_.rest_speed > 0.0) return cfg_.rest_speed;
  return std::max(2.0 * g_ * dt, std::sqrt(2.0 * g_ * 0.1 * dx_));
}

void HardContacts::detect(const std::vector<RigidBody>& bodies, const sph_ale::SurfaceElements& E,
                          const std::vector<std::size_t>& walls, double dt,
                          std::vector<Contact>& out) const {
  out.clear();
  const int nb = static_cast<int>(bodies.size());
  for (int a = 0; a < nb; ++a) {
    const RigidBody& A = bodies[a];
    const Shape& sa = A.shape();
    const double ra = sa.contact_radius();
    const double reach = sa.bounding_radius() + 2.0 * A.state().v.norm() * dt + 2.0 * dx_;
    // wall elements near the body
    std::vector<std::size_t> near;
    for (std::size_t b : walls)
      if ((E.x[b] - A.state().x).norm() < reach + std::sqrt(E.area[b]) + E.area[b]) near.push_back(b);
    for (const Vec3& local : sa.contact_points()) {
      const Vec3 p = A.to_world(local);
      // deepest element per normal direction
      std::vector<Contact> found;
      for (std::size_t b : near) {
        const Vec3 rel = p - E.x[b];
        const double s = rel.dot(E.n[b]);
        const double d = s - ra;
        if (d >= 0.0) continue;
        const double limit = ra + 2.0 * A.state().v.norm() * dt + 0.5 * dx_ + 1e-9;
        if (-d > limit + ra) continue;
        const double size = A.dimension() == 2 ? E.area[b] : std::sqrt(E.area[b]);
        const double half = A.dimension() == 2 ? 0.5 : 0.5 * std::sqrt(2.0);
        if ((rel - s * E.n[b]).norm() > half * size + 1e-9) continue;
        Contact c;
        c.a = a;
        c.element = b;
        c.n = E.n[b];
        c.depth = -d;
        c.point = p - ra * c.n;
        c.wall_velocity = E.u[b];
        c.e = A.restitution();
        c.mu = A.friction();
        bool merged = false;
        for (Contact& f : found)
          if (f.n.dot(c.n) > 0.9) {
            if (c.depth > f.depth) f = c;
            merged = true;
            break;
          }
        if (!merged) found.push_back(c);
      }
      out.insert(out.end(), found.begin(), found.end());
    }
  }
  // body pairs
  for (int a = 0; a < nb; ++a)
    for (int b = a + 1; b < nb; ++b) {
      const RigidBody& A = bodies[a];
      const RigidBody& B = bodies[b];
      const Vec3 d = A.state().x - B.state().x;
      if (d.norm() > A.shape().bounding_radius() + B.shape().bounding_radius() + 1e-9) continue;
      const double e = std::min(A.restitution(), B.restitution());
      const double mu = std::min(A.friction(), B.friction());
      auto add = [&](int ia, int ib, const Vec3& point, const Vec3& n, double depth) {
        Contact c;
        c.a = ia; c.b = ib; c.point = point; c.n = n; c.depth = depth; c.e = e; c.mu = mu;
        out.push_back(c);
      };
      if (A.shape().round() && B.shape().round()) {
        const double dist = d.norm();
        const double overlap = A.shape().contact_radius() + B.shape().contact_radius() - dist;
        if (overlap > 0.0 && dist > 0.0) {
          const Vec3 n = d / dist;
          add(a, b, B.state().x + (B.shape().contact_radius() - 0.5 * overlap) * n, n, overlap);
        }
        continue;
      }
      // points of one body inside the other (vertex-face contacts)
      auto points_in = [&](const RigidBody& P, const RigidBody& Q, bool p_is_a) {
        const double rp = P.shape().contact_radius();
        for (const Vec3& local : P.shape().contact_points()) {
          const Vec3 p = P.to_world(local);
          const Vec3 q_local = Q.state().q.conjugate() * (p - Q.state().x);
          const auto [sd, nq] = Q.shape().signed_distance(q_local);
          const double overlap = rp - sd;
          if (overlap <= 0.0) continue;
          const Vec3 nw = Q.state().q * nq;        // out of Q, towards P
          const Vec3 point = p - rp * nw;
          if (p_is_a) add(a, b, point, nw, overlap);
          else add(a, b, point, -nw, overlap);
        }
      };
      points_in(A, B, true);
      points_in(B, A, false);
    }
}

void HardContacts::sweep(std::vector<RigidBody>& bodies, std::vector<Contact>& cs,
                         std::vector<Vec3>& impulse, bool only_body, int body, int iterations) const {
  for (int it = 0; it < iterations; ++it) {
    for (Contact& c : cs) {
      if (only_body && c.a != body) continue;
      RigidBody& A = bodies[c.a];
      const Side sa = side_of(A, c.point);
      Side sb;
      if (c.b >= 0) sb = side_of(bodies[c.b], c.point);
      auto apply = [&](const Vec3& J) {
        A.apply_impulse(J, c.point);
        impulse[c.a] += J;
        if (c.b >= 0) {
          bodies[c.b].apply_impulse(-J, c.point);
          impulse[c.b] -= J;
        }
      };
      const double kn = inverse_mass_along(sa, c.n) + (c.b >= 0 ? inverse_mass_along(sb, c.n) : 0.0);
      if (!(kn > 0.0)) continue;
      const Vec3 vrel = relative_velocity(bodies, c);
      const double vn = vrel.dot(c.n);
      const double jn_new = std::max(c.jn + (c.target - vn) / kn, 0.0);
      apply((jn_new - c.jn) * c.n);
      c.jn = jn_new;
      if (c.mu <= 0.0) continue;
      const Vec3 v2 = relative_velocity(bodies, c);
      const Vec3 vt = v2 - v2.dot(c.n) * c.n;
      const double speed = vt.norm();
      if (speed < 1e-14) continue;
      const Vec3 t = vt / speed;
      const double kt = inverse_mass_along(sa, t) + (c.b >= 0 ? inverse_mass_along(sb, t) : 0.0);
      if (!(kt > 0.0)) continue;
      Vec3 jt_new = c.jt - (speed / kt) * t;
      const double cap = c.mu * c.jn;
      if (jt_new.norm() > cap) jt_new *= cap / jt_new.norm();
      apply(jt_new - c.jt);
      c.jt = jt_new;
    }
  }
}

void HardContacts::project(std::vector<RigidBody>& bodies, const std::vector<Contact>& cs) const {
  const double slop = cfg_.slop > 0.0 ? cfg_.slop : 1e-3 * dx_;
  std::vector<Vec3> shift(bodies.size(), Vec3::Zero());
  for (const Contact& c : cs) {
    if (c.depth <= slop) continue;
    const double wa = bodies[c.a].inverse_mass().dot(c.n.cwiseAbs());
    const double wb = c.b >= 0 ? bodies[c.b].inverse_mass().dot(c.n.cwiseAbs()) : 0.0;
    if (!(wa + wb > 0.0)) continue;
    const double need = c.depth - slop;
    const double need_a = need * wa / (wa + wb) - shift[c.a].dot(c.n);
    if (need_a > 0.0) shift[c.a] += need_a * c.n;
    if (c.b >= 0) {
      const double need_b = need * wb / (wa + wb) + shift[c.b].dot(c.n);
      if (need_b > 0.0) shift[c.b] -= need_b * c.n;
    }
  }
  for (std::size_t k = 0; k < bodies.size(); ++k) bodies[k].displace(shift[k]);
}

void HardContacts::resolve(std::vector<RigidBody>& bodies, const std::vector<BodyState>& start,
                           const sph_ale::SurfaceElements& E, const std::vector<std::size_t>& walls,
                           double dt, std::vector<Vec3>& impulse) {
  detect(bodies, E, walls, dt, contacts_);
  impacts_.clear();
  max_overlap_ = 0.0;
  if (contacts_.empty()) return;
  const double vr = rest_speed(dt);
  for (Contact& c : contacts_) {
    max_overlap_ = std::max(max_overlap_, c.depth);
    const double vn = relative_velocity(bodies, c).dot(c.n);
    c.approach = -vn;
    c.fast = vn < -vr;
    c.target = c.fast ? -c.e * vn : 0.0;
  }
  // time of impact for bodies whose only contacts are fast wall impacts
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const int a = static_cast<int>(k);
    bool fast = false, other = false;
    const Contact* deepest = nullptr;
    for (const Contact& c : contacts_) {
      if (c.a != a && c.b != a) continue;
      if (c.b >= 0 || !c.fast) { other = true; continue; }
      fast = true;
      if (!deepest || c.depth > deepest->depth) deepest = &c;
    }
    if (!fast || other || dt <= 0.0) continue;
    RigidBody& A = bodies[k];
    BodyState& s = A.state();
    const Vec3 acc = (s.v - start[k].v) / dt;
    const Vec3 dL = (s.L - start[k].L) / dt;
    const double vn = relative_velocity(bodies, *deepest).dot(deepest->n);
    const double an = acc.dot(deepest->n);
    const double disc = vn * vn + 2.0 * an * deepest->depth;
    double tau = disc > 0.0 ? 2.0 * deepest->depth / (-vn + std::sqrt(disc)) : deepest->depth / -vn;
    tau = std::clamp(tau, 0.0, dt);
    // rewind to the impact
    const Vec3 x_end = s.x;
    s.x = s.x - s.v * tau + 0.5 * acc * tau * tau;
    s.v = s.v - acc * tau;
    s.L = s.L - dL * tau;
    rotate(s.q, -A.omega() * tau);
    const Vec3 moved = s.x - x_end;
    for (Contact& c : contacts_)
      if (c.a == a) {
        c.point += moved;
        c.approach = -relative_velocity(bodies, c).dot(c.n);  // at the time of impact
        c.target = c.approach > 0.0 ? c.e * c.approach : 0.0;
      }
    sweep(bodies, contacts_, impulse, true, a, cfg_.iterations);
    for (const Contact& c : contacts_)
      if (c.a == a && c.jn > 0.0)
        impacts_.push_back({a, -1, c.element, tau, c.approach, c.jn});
    // advance again over tau with the new velocity
    s.x = s.x + s.v * tau + 0.5 * acc * tau * tau;
    s.v = s.v + acc * tau;
    s.L = s.L + dL * tau;
    rotate(s.q, A.omega() * tau);
    for (Contact& c : contacts_)
      if (c.a == a) { c.depth = 0.0; c.target = 0.0; c.fast = false; c.jn = 0.0; c.jt.setZero(); c.point -= moved; }
  }
  sweep(bodies, contacts_, impulse, false, -1, cfg_.iterations);
  for (const Contact& c : contacts_)
    if (c.fast && c.jn > 0.0) impacts_.push_back({c.a, c.b, c.element, 0.0, c.approach, c.jn});
  project(bodies, contacts_);
}

}  // namespace coupling

// Solver: open boundaries (DESIGN.md 3), surface elements through which fluid enters or
// leaves, with particles created and removed there. Model:
//   inflow, normal n into the fluid, speed U: each element imposes u*_n = U through the
//     partial Riemann problem of a wall moving at U n that stays in place,
//       p* = p_L + rho_L c_L (U - u_L.n),   no mass through the element (u0_b = U n);
//     after each step a particle is created at x_b + (dx/2) n wherever no particle lies
//     within dx of that point (moved on by the distance its nearest neighbour has passed dx,
//     at most dx/4, so that rows keep the spacing dx): volume s_b dx, velocity U n, density rho(p) of the
//     hydrostatic pressure p = rho0 |g| (level - height) (Tait inverse, eos.hpp). On a
//     lattice moving at U this adds one row each dx / U, a mass flux rho U per unit area.
//   outflow: each element imposes the hydrostatic pressure of a free surface at `level`,
//       p* = p_b = rho0 |g| max(level - height, 0),  u*_n = u_L.n + (p_b - p_L) / (rho_L c_L)
//     (riemann.hpp, solve_pressure_riemann) and moves with u*_n, so no mass crosses it in the
//     flux; the particles leave through the plane and are removed once behind it (within the
//     rectangle widened by a kernel support). An absorbing outflow (the default) moves its
//     level with the outgoing long waves so that they leave (absorb_outgoing_waves).
// No particle is created inside a body or within dx/2 of its surface.
// Both complete the kernel support at the plane as a wall does (consistency factors and
// renormalisation, solver_wall_renormalisation.cpp), without mirror images, film pressure,
// gap closure or (outflow) the anti-tunnelling reflection. Mass changes only by the
// particles created and removed (tests/python/test_open_channel.py checks the balance).
// The elements are those of Marongiu et al. 2010 (SPH-ALE boundary elements); particles are
// created and removed as in the buffer-zone methods (Lastiwka et al. 2009), here without
// buffer particles: the elements complete the kernel support.
#include <algorithm>
#include <cmath>

#include "sph_ale/domain_decomposition.hpp"
#include "sph_ale/solver.hpp"
#include "sph_ale/wall_geometry.hpp"

namespace sph_ale {

namespace {
// x lies within the open boundary's rectangle, widened by margin, across its normal
bool across_within(const OpenBoundarySpec& o, const Vec3& x, int dim, double margin) {
  for (int d = 0; d < dim; ++d)
    if (d != o.axis && (x[d] < o.min[d] - margin || x[d] > o.max[d] + margin)) return false;
  return true;
}
}  // namespace

void Solver::add_open_boundaries() {
  const double g = config_.gravity.norm();
  const Vec3 up = g > 0.0 ? Vec3(-config_.gravity / g) : Vec3::Zero();
  // the steady outflow velocity of the absorbing outflows (absorb_outgoing_waves): the
  // inflows' discharge over the absorbing outflows' wetted area, the part of each below its
  // level (all of it for an outflow under a cover, whose top lies below the level)
  double inflow_rate = 0.0, wetted = 0.0;
  for (const OpenBoundarySpec& o : config_.open_boundaries) {
    const bool inflow = o.kind == OpenBoundarySpec::Kind::Inflow;
    const int owner = elements_.add_owner(o.name);
    const std::size_t first = elements_.size();
    const Vec3 n = o.normal();
    const Vec3 velocity = inflow ? Vec3(o.speed * n) : Vec3::Zero();
    if (config_.dimension == 2) {
      add_segment(elements_, owner, o.min, o.max, n, config_.dx, velocity);
    } else {
      const int a1 = (o.axis + 1) % 3, a2 = (o.axis + 2) % 3;
      Vec3 e1 = Vec3::Zero(), e2 = Vec3::Zero();
      e1[a1] = o.max[a1] - o.min[a1];
      e2[a2] = o.max[a2] - o.min[a2];
      add_rectangle(elements_, owner, o.min, e1, e2, n, config_.dx, velocity);
    }
    for (std::size_t b = first; b < elements_.size(); ++b) {
      elements_.kind[b] = inflow ? ElementKind::Inflow : ElementKind::Outflow;
      if (!inflow) elements_.imposed_pressure[b] = config_.rho0 * g * std::max(o.level - elements_.x[b].dot(up), 0.0);
    }
    open_first_.push_back(first);
    open_end_.push_back(elements_.size());
    open_totals_.push_back({o.name, inflow, 0, 0.0});
    const double bottom = std::min(o.min.dot(up), o.max.dot(up));
    const double height = std::abs((o.max - o.min).dot(up));
    // absorbing: an outflow with a vertical extent (a horizontal one keeps its level)
    const OutflowWave wave{!inflow && o.absorbing && height > 0.0, std::max(o.level - bottom, 0.0), o.level};
    outflow_waves_.push_back(wave);
    double area = 1.0;
    for (int d = 0; d < config_.dimension; ++d)
      if (d != o.axis) area *= o.max[d] - o.min[d];
    if (inflow) inflow_rate += o.speed * area;
    if (wave.absorbing) wetted += area * std::min(wave.depth, height) / height;
  }
  absorbing_steady_velocity_ = wetted > 0.0 ? inflow_rate / wetted : 0.0;
}

void Solver::apply_open_boundaries() {
  const std::vector<OpenBoundarySpec>& specs = config_.open_boundaries;
  if (specs.empty()) return;
  Particles& P = particles_;
  const double support = kernel_.support();
  const int dim = config_.dimension;
  // under a decomposition: this rank's owned particles only (the halo is rebuilt below and
  // at the next stage); particles are created by the rank whose box holds them
  if (decomp_) P.resize(n_owned_);

  // outflows: particles behind the plane leave the fluid
  auto behind = [&](const OpenBoundarySpec& o, const Vec3& x) {
    return o.side * (x[o.axis] - o.min[o.axis]) < 0.0 && across_within(o, x, dim, support);
  };
  const std::size_t removed = P.remove_unless([&](std::size_t i) {
    for (std::size_t k = 0; k < specs.size(); ++k) {
      if (specs[k].kind != OpenBoundarySpec::Kind::Outflow || !behind(specs[k], P.x[i])) continue;
      ++open_totals_[k].particles;
      open_totals_[k].mass += P.m[i];
      return false;
    }
    return true;
  });
  if (decomp_) n_owned_ = P.size();
  if (removed > 0) particles_renumbered();
  absorb_outgoing_waves();

  // inflows: a particle dx/2 in front of each element with no particle within dx of it
  bool any_inflow = false;
  for (const OpenBoundarySpec& o : specs) any_inflow = any_inflow || o.kind == OpenBoundarySpec::Kind::Inflow;
  if (!any_inflow) return;
  // the neighbours' particles at the end of the step, so that every rank decides as a
  // single rank would (collective; the same inflows on every rank)
  if (decomp_) decomp_->exchange_halo(P, n_owned_);
  particle_grid_.build(P.x);  // the positions at the end of the step
  candidates_valid_ = false;  // the candidate pairs (build_neighbours) held the slots of the grid's last build
  const double dx = config_.dx, r2 = dx * dx, reach2 = 2.25 * dx * dx;
  const double g = config_.gravity.norm();
  const Vec3 up = g > 0.0 ? Vec3(-config_.gravity / g) : Vec3::Zero();
  const SurfaceElements& E = elements_;
  // a body over the inflow: no particle inside it or closer than dx/2 to its surface
  // (element_grid_ holds the elements' end-of-step positions: enforce_impermeability)
  const double half = dim == 2 ? 0.5 : 0.5 * std::sqrt(2.0);
  auto inside_or_beside_body = [&](const Vec3& q) {
    bool hit = false;
    element_grid_.for_each_near(q, [&](std::size_t c) {
      const std::size_t owner = static_cast<std::size_t>(E.owner[c]);
      if (hit || E.open(c) || owner >= E.owner_is_body.size() || !E.owner_is_body[owner]) return;
      const Vec3 r = q - E.x[c];
      const double d = r.dot(E.n[c]);
      const double size = dim == 2 ? E.area[c] : std::sqrt(E.area[c]);
      hit = d < 0.5 * dx && d > -support && (r - d * E.n[c]).norm() <= half * size + 0.5 * dx;
    });
    return hit;
  };
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const OpenBoundarySpec& o = specs[k];
    if (o.kind != OpenBoundarySpec::Kind::Inflow) continue;
    for (std::size_t b = open_first_[k]; b < open_end_[k]; ++b) {
      const Vec3 slot = E.x[b] + 0.5 * dx * E.n[b];
      if (decomp_ && !decomp_->box().contains(slot, dim)) continue;  // another rank's
      double nearest2 = reach2;
      particle_grid_.for_each_within(slot, reach2, [&](std::size_t, const Vec3&, double d2) { nearest2 = std::min(nearest2, d2); });
      if (nearest2 < r2 || inside_or_beside_body(slot)) continue;
      // dx behind the nearest particle (it passed dx by at most one step's travel), so the
      // rows keep the spacing dx and the mass flux its value rho U
      const double lag = std::min(std::sqrt(nearest2) - dx, 0.25 * dx);
      const Vec3 q = slot + lag * E.n[b];
      const double p = config_.rho0 * g * std::max(o.level - q.dot(up), 0.0);
      const double volume = E.area[b] * dx;  // s_b dx: area x dx in 3D, length x dx in 2D
      const double mass = eos_.density(p) * volume;
      created_.push_back({q, volume, mass, E.u[b]});
      ++open_totals_[k].particles;
      open_totals_[k].mass += mass;
    }
  }
  if (decomp_) P.resize(n_owned_);  // drop the halo: new particles go after the owned ones
  for (const Created& c : created_) P.add(c.x, c.volume, c.mass, c.velocity);
  created_.clear();
  if (decomp_) n_owned_ = P.size();
}

// Absorbing outflows: for linear long waves on a depth H (speed c = sqrt(g H)) a wave
// leaving through the outflow carries eta = (H / c) u', u' its velocity along the outward
// normal; imposing the level
//   level(t) = level_0 + sqrt(H / g) (u_out(t) - U)
// lets it pass without a reflected wave (the characteristic condition of the linearised
// shallow-water equations; Sommerfeld radiation at c = sqrt(g H)). u_out: the volume-weighted
// mean outward velocity of the particles within a kernel support of the plane (inside its
// rectangle); U: the steady outflow velocity the level belongs to, the discharge of the
// scene's inflows (speed x area) shared by the absorbing outflows in proportion to their
// wetted areas (rectangle area x H / its vertical extent), 0 without inflows; H = level_0 -
// the rectangle's lowest point (the bed at the outflow). A horizontal outflow (no vertical
// extent) keeps its level.
void Solver::absorb_outgoing_waves() {
  bool any = false;
  for (const OutflowWave& w : outflow_waves_) any = any || w.absorbing;
  if (!any) return;
  const std::vector<OpenBoundarySpec>& specs = config_.open_boundaries;
  const double g = config_.gravity.norm();
  const Vec3 up = -config_.gravity / g;  // open boundaries need gravity (scene check)
  const int dim = config_.dimension;
  const Particles& P = particles_;
  const double support = kernel_.support();
  outflow_sums_.assign(2 * specs.size(), 0.0);  // capacity kept: no allocation after the first step
  for (std::size_t i = 0; i < owned(); ++i)
    for (std::size_t k = 0; k < specs.size(); ++k) {
      if (!outflow_waves_[k].absorbing) continue;
      const OpenBoundarySpec& o = specs[k];
      const double d = o.side * (P.x[i][o.axis] - o.min[o.axis]);
      if (d < 0.0 || d >= support || !across_within(o, P.x[i], dim, 0.0)) continue;
      outflow_sums_[2 * k] += P.w[i] * (-o.side) * P.mom[i][o.axis] / P.m[i];
      outflow_sums_[2 * k + 1] += P.w[i];
    }
  if (decomp_) decomp_->sum(outflow_sums_.data(), static_cast<int>(outflow_sums_.size()));
  const double steady = absorbing_steady_velocity_;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    OutflowWave& wave = outflow_waves_[k];
    if (!wave.absorbing || !(outflow_sums_[2 * k + 1] > 0.0)) continue;
    const double u_out = outflow_sums_[2 * k] / outflow_sums_[2 * k + 1];
    wave.level = specs[k].level + std::sqrt(wave.depth / g) * (u_out - steady);
    for (std::size_t b = open_first_[k]; b < open_end_[k]; ++b)
      elements_.imposed_pressure[b] = config_.rho0 * g * std::max(wave.level - elements_.x[b].dot(up), 0.0);
  }
}

double Solver::open_boundary_level(std::size_t k) const {
  if (config_.open_boundaries[k].kind == OpenBoundarySpec::Kind::Inflow) return std::nan("");
  return outflow_waves_[k].level;
}

std::vector<OpenBoundaryTotals> Solver::open_boundary_totals() const {
  std::vector<OpenBoundaryTotals> t = open_totals_;
  if (!decomp_ || t.empty()) return t;
  std::vector<double> v;
  for (const OpenBoundaryTotals& o : t) {
    v.push_back(static_cast<double>(o.particles));
    v.push_back(o.mass);
  }
  decomp_->sum(v.data(), static_cast<int>(v.size()));
  for (std::size_t k = 0; k < t.size(); ++k) {
    t[k].particles = static_cast<std::size_t>(std::llround(v[2 * k]));
    t[k].mass = v[2 * k + 1];
  }
  return t;
}

}  // namespace sph_ale

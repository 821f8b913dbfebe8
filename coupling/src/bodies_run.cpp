#include "coupling/bodies_run.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "sph_ale/solver.hpp"

namespace coupling {

namespace {

constexpr double kLightBodyRatio = 0.2;
// fluid clearance of a body element (solver.element_clearance) beyond which the element
// faces a void: the lattice puts the first row at 0.5 dx, a body released at its floating
// equilibrium keeps 0.5-0.9 dx, a dropped one 1.6-2.1 dx (docs/bodies.md)
constexpr double kVoidClearanceDx = 1.25;
// warn at the end of a run where voids cover more of a body's wetted surface than this
constexpr double kVoidWarningFraction = 0.25;

double angle_about_z_deg(const Quat& q) {
  return 2.0 * std::atan2(q.z(), q.w()) * 180.0 / std::numbers::pi;
}

nlohmann::json vec_json(const Vec3& v, int dim) {
  nlohmann::json a = nlohmann::json::array();
  for (int d = 0; d < dim; ++d) a.push_back(v[d]);
  return a;
}

}  // namespace

void BodiesRun::attach(sph_ale::Solver& solver) {
  const sph_ale::SimConfig& cfg = solver.config();
  system_ = std::make_unique<BodySystem>(cfg.dimension, cfg.gravity, config_.contact, cfg.dx);
  for (RigidBody& b : make_bodies(config_, cfg.dimension)) {
    if (b.shape().min_extent() < 2.0 * cfg.dx) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "body '%s' is %.3g m across, smaller than two dx (2 x %.3g m): "
                    "the fluid cannot resolve it", b.name().c_str(), b.shape().min_extent(), cfg.dx);
      throw std::invalid_argument(buf);
    }
    system_->add(std::move(b));
  }
  system_->attach(solver.elements(), cfg.dx);
  // light bodies: the explicit exchange is unstable below a density ratio of about 0.2
  // (examples/added_mass/sweep.py, docs/bodies.md) unless the added mass is stabilised
  if (!cfg.blocks.empty())
    for (const RigidBody& b : system_->bodies()) {
      const double ratio = b.mass() / (cfg.rho0 * b.shape().measure());
      if (ratio < kLightBodyRatio && b.added_mass() <= 0.0)
        std::fprintf(stderr,
                     "warning: body '%s' has a density ratio %.3g to the fluid, below %.2g where the "
                     "explicit coupling was measured unstable; set body.added_mass_coefficient = 1\n",
                     b.name().c_str(), ratio, kLightBodyRatio);
    }
  // fluid the bodies occupy at the start is removed (particle centres inside a body)
  sph_ale::Particles& P = solver.particles();
  const auto& bodies = system_->bodies();
  removed_particles_ = P.remove_unless([&](std::size_t i) {
    for (const RigidBody& b : bodies) {
      const Vec3 local = b.state().q.conjugate() * (P.x[i] - b.state().x);
      if (local.norm() <= b.shape().bounding_radius() && b.shape().signed_distance(local).first < 0.0)
        return false;
    }
    return true;
  });
  impulse_at_row_.assign(system_->bodies().size(), Vec3::Zero());
  tail_impulse0_.assign(system_->bodies().size(), Vec3::Zero());
  tail_clearance_.assign(system_->bodies().size(), 0.0);
  tail_void_.assign(system_->bodies().size(), 0.0);
  tail_rows_.assign(system_->bodies().size(), 0);
  row_interval_ = cfg.output_interval / 100.0;
  tail_start_ = 0.8 * cfg.t_end;
}

void BodiesRun::open(const std::string& dir) {
  csv_.clear();
  writes_ = !dir.empty();
  // dir "" (MPI ranks other than 0): streams that are never opened, whose writes do nothing
  auto stream = [&](const std::string& file) {
    return dir.empty() ? std::make_unique<std::ofstream>() : std::make_unique<std::ofstream>(dir + "/" + file);
  };
  for (const RigidBody& b : system_->bodies()) {
    auto f = stream("body_" + b.name() + ".csv");
    f->precision(12);
    *f << "t,x,y,z,qw,qx,qy,qz,angle_deg,vx,vy,vz,wx,wy,wz,fluid_fx,fluid_fy,fluid_fz,"
          "fluid_tx,fluid_ty,fluid_tz,contact_jx,contact_jy,contact_jz,contact_fx,contact_fy,"
          "contact_fz,clearance_dx,void_fraction\n";
    csv_.push_back(std::move(f));
  }
  contacts_csv_ = stream("contacts.csv");
  contacts_csv_->precision(12);
  *contacts_csv_ << "t_impact,body,other,approach_speed,normal_impulse\n";
}

BodiesRun::Clearance BodiesRun::clearance_of(std::size_t body, const sph_ale::Solver& solver) const {
  // area-weighted over the wetted elements (a particle in front within the support)
  const sph_ale::SurfaceElements& E = solver.elements();
  const BodySurfaces& S = system_->surfaces();
  const double dx = solver.config().dx, reach = 2.0 * solver.config().h();
  double area = 0.0, sum = 0.0, voids = 0.0;
  for (std::size_t e = S.first_element(body); e < S.first_element(body) + S.element_count(body); ++e) {
    const double c = clearance_[e];
    if (!(c < reach)) continue;
    area += E.area[e];
    sum += E.area[e] * c / dx;
    if (c > kVoidClearanceDx * dx) voids += E.area[e];
  }
  if (area <= 0.0) return {std::nan(""), std::nan("")};
  return {sum / area, voids / area};
}

void BodiesRun::write_rows(const sph_ale::Solver& solver) {
  const double t = solver.time();
  const auto& bodies = system_->bodies();
  const double span = t - last_row_t_;
  solver.element_clearance(clearance_);  // collective under MPI: every rank writes rows
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const RigidBody& b = bodies[k];
    const BodyState& s = b.state();
    const Vec3 w = b.omega();
    const BodyLoad& l = system_->fluid_loads()[k];
    const Vec3 J = system_->contact_impulse()[k];
    const Vec3 f = span > 0 ? Vec3((J - impulse_at_row_[k]) / span) : Vec3(Vec3::Zero());
    std::ofstream& o = *csv_[k];
    o << t;
    for (double v : {s.x.x(), s.x.y(), s.x.z(), s.q.w(), s.q.x(), s.q.y(), s.q.z(),
                     angle_about_z_deg(s.q), s.v.x(), s.v.y(), s.v.z(), w.x(), w.y(), w.z(),
                     l.force.x(), l.force.y(), l.force.z(), l.torque.x(), l.torque.y(),
                     l.torque.z(), J.x(), J.y(), J.z(), f.x(), f.y(), f.z()})
      o << ',' << v;
    const Clearance c = clearance_of(k, solver);
    o << ',' << c.mean_dx << ',' << c.void_fraction << '\n';
    impulse_at_row_[k] = J;
    if (t >= tail_start_ && std::isfinite(c.mean_dx)) {
      tail_clearance_[k] += c.mean_dx;
      tail_void_[k] += c.void_fraction;
      ++tail_rows_[k];
    }
  }
  last_row_t_ = t;
}

void BodiesRun::after_step(const sph_ale::Solver& solver) {
  const double t = solver.time();
  const auto& names = solver.elements().owner_names;
  const auto& bodies = system_->bodies();
  for (const Impact& i : system_->contacts().last_impacts()) {
    const std::string other = i.b >= 0 ? bodies[i.b].name() : names[solver.elements().owner[i.element]];
    *contacts_csv_ << t - i.before_end << ',' << bodies[i.a].name() << ',' << other << ','
                   << i.approach_speed << ',' << i.impulse << '\n';
    ++impacts_;
  }
  max_overlap_ = std::max(max_overlap_, system_->contacts().max_overlap());
  if (tail_t0_ < 0.0 && t >= tail_start_) {
    tail_t0_ = t;
    tail_impulse0_ = system_->contact_impulse();
  }
  if (t >= next_row_ - 1e-12 * solver.config().t_end) {
    write_rows(solver);
    next_row_ = t + row_interval_;
  }
}

void BodiesRun::write_frame(const sph_ale::Solver& solver, const std::string&, bool) {
  if (solver.steps() == 0) write_rows(solver);
  for (auto& f : csv_) f->flush();
  contacts_csv_->flush();
}

std::optional<std::string> BodiesRun::check_state(const sph_ale::Solver& solver) const {
  const sph_ale::SimConfig& cfg = solver.config();
  for (const RigidBody& b : system_->bodies()) {
    const BodyState& s = b.state();
    if (!s.x.allFinite() || !s.v.allFinite() || !s.L.allFinite() || !s.q.coeffs().allFinite())
      return "body '" + b.name() + "' has a non-finite position or velocity";
    for (int d = 0; d < cfg.dimension; ++d)
      if (s.x[d] < cfg.domain_min[d] || s.x[d] > cfg.domain_max[d])
        return "body '" + b.name() + "' left the domain";
    if (cfg.c0 > 0.0 && solver.particles().size() > 0 && s.v.norm() > cfg.c0)
      return "body '" + b.name() + "' moves faster than the sound speed c0 (" +
             std::to_string(s.v.norm()) + " m/s): the explicit coupling is unstable (light body?)";
  }
  return std::nullopt;
}

std::optional<std::string> BodiesRun::stop_reason(const sph_ale::Solver& solver) const {
  const int dim = solver.config().dimension;
  const auto& bodies = system_->bodies();
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const BodySpec& spec = config_.bodies[k];
    const Vec3& x = bodies[k].state().x;
    for (int d = 0; d < dim; ++d)
      if (x[d] < spec.stop_min[d] || x[d] > spec.stop_max[d])
        return "body '" + bodies[k].name() + "' left its stop box (centre at " + std::to_string(x[d]) +
               " m along axis " + std::to_string(d) + ")";
  }
  return std::nullopt;
}

nlohmann::json BodiesRun::metrics(const sph_ale::Solver& solver) const {
  const int dim = solver.config().dimension;
  nlohmann::json out = nlohmann::json::object();
  const auto& bodies = system_->bodies();
  const double tail = solver.time() - tail_t0_;
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const RigidBody& b = bodies[k];
    const BodyState& s = b.state();
    nlohmann::json j = {
        {"mass_kg", b.mass()},
        {"volume_m3", b.shape().measure()},
        {"position_m", vec_json(s.x, dim)},
        {"velocity_m_s", vec_json(s.v, dim)},
        {"angle_deg", angle_about_z_deg(s.q)},
        {"quaternion_wxyz", {s.q.w(), s.q.x(), s.q.y(), s.q.z()}},
        {"angular_velocity_rad_s", vec_json(b.omega(), 3)},
        {"fluid_force_N", vec_json(system_->fluid_loads()[k].force, dim)},
        {"fluid_torque_Nm", vec_json(system_->fluid_loads()[k].torque, 3)},
        {"contact_impulse_Ns", vec_json(system_->contact_impulse()[k], dim)},
        {"kinetic_energy_J", b.kinetic_energy()},
    };
    if (tail_t0_ >= 0.0 && tail > 0.0)
      j["contact_force_mean_last_fifth_N"] =
          vec_json((system_->contact_impulse()[k] - tail_impulse0_[k]) / tail, dim);
    if (tail_rows_[k] > 0) {
      const double clearance = tail_clearance_[k] / tail_rows_[k], voids = tail_void_[k] / tail_rows_[k];
      j["fluid_clearance_dx_mean_last_fifth"] = clearance;
      j["void_fraction_mean_last_fifth"] = voids;
      if (voids > kVoidWarningFraction && writes_)
        std::fprintf(stderr,
                     "warning: body '%s': over the last fifth of the run the fluid stands off %.0f %% of its "
                     "wetted surface (more than %.3g dx; mean clearance %.2f dx, 0.5 dx on a lattice): its "
                     "fluid load over-reads (docs/bodies.md, 'the landing, not the equilibrium')\n",
                     b.name().c_str(), 100.0 * voids, kVoidClearanceDx, clearance);
    }
    out[b.name()] = j;
  }
  return {{"bodies", out}, {"impacts", impacts_}, {"contact_max_overlap_m", max_overlap_},
          {"fluid_particles_removed_inside_bodies", removed_particles_}};
}

}  // namespace coupling

#include "fix_sph_ale.hpp"

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <sstream>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_gravity.h"
#include "fix_mesh_surface.h"
#include "modify.h"
#include "scene.hpp"
#include "sph_ale/wall_geometry.hpp"
#include "tri_mesh.h"
#include "update.h"

namespace liggghts_sph {

using namespace LAMMPS_NS;
using coupling::Kinematics;
using sph_ale::Vec3;

namespace {

std::string vec_toml(const Vec3& v, int dim) {
  std::ostringstream s;
  s.precision(17);
  s << "[";
  for (int d = 0; d < dim; ++d) s << (d ? "," : "") << v[d];
  s << "]";
  return s.str();
}

std::vector<std::string> words(int narg, char** arg) {
  std::vector<std::string> w;
  for (int i = 3; i < narg; ++i) w.emplace_back(arg[i]);
  return w;
}

}  // namespace

FixSphAle::FixSphAle(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  try {
    settings_ = parse_fix_arguments(words(narg, arg));
  } catch (const std::exception& e) {
    error->all(FLERR, e.what());
  }
  if (comm->nprocs > 1)
    fail("runs on one MPI rank so far (the fluid's domain decomposition is not used by the fix "
         "yet); run without mpirun or with -np 1");
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    fail("needs an atom style with radius, rmass, omega and torque (atom_style granular or sphere)");
  dim_ = domain->dimension;
  // created now, so that later commands of the script (fix print, dumps) may write there
  std::error_code ec;
  std::filesystem::create_directories(settings_.out_dir, ec);
  if (ec)
    fail("keyword 'out': cannot create directory '" + settings_.out_dir + "': " + ec.message());
}

FixSphAle::~FixSphAle() = default;

int FixSphAle::setmask() { return FixConst::POST_FORCE; }

void FixSphAle::fail(const std::string& message) {
  error->all(FLERR, ("fix sph/ale: " + message).c_str());
  std::exit(1);  // error->all does not return; it is not declared [[noreturn]]
}

// A message on the screen and in the log, as LIGGGHTS writes its own.
void FixSphAle::info(const std::string& text) const {
  if (comm->me != 0) return;
  if (screen) std::fputs(text.c_str(), screen);
  if (logfile) std::fputs(text.c_str(), logfile);
}

double FixSphAle::dem_time() const { return update->get_cur_time(); }

void FixSphAle::init() {
  for (const MeshWallArg& w : settings_.walls) {
    Fix* f = modify->find_fix_id(w.mesh_id.c_str());
    if (!f) fail("wall '" + w.mesh_id + "': no fix with this ID");
    if (!dynamic_cast<FixMeshSurface*>(f))
      fail("wall '" + w.mesh_id + "' is a fix " + f->style + ", not a fix mesh/surface");
  }
}

// The scene configuration: the fix's keywords as overrides of the scene file (or of an
// empty scene), plus what LIGGGHTS decides: dimension, the box as the domain, gravity.
sph_ale::SimConfig FixSphAle::fluid_config() {
  Vec3 g = Vec3::Zero();
  bool have_gravity = false;
  for (int i = 0; i < modify->nfix; ++i)
    if (std::strcmp(modify->fix[i]->style, "gravity") == 0) {
      double a[3];
      static_cast<FixGravity*>(modify->fix[i])->get_gravity(a);
      g += Vec3(a[0], a[1], a[2]);
      have_gravity = true;
    }
  if (!have_gravity) info("fix sph/ale: warning: no fix gravity, the fluid has no gravity\n");

  std::vector<std::string> base = {
      "dimension=" + std::to_string(dim_),
      "domain.min=" + vec_toml(Vec3(domain->boxlo[0], domain->boxlo[1], domain->boxlo[2]), dim_),
      "domain.max=" + vec_toml(Vec3(domain->boxhi[0], domain->boxhi[1], domain->boxhi[2]), dim_),
      "fluid.gravity=" + vec_toml(g, dim_),
      "output.progress=false",
  };
  base.insert(base.end(), settings_.overrides.begin(), settings_.overrides.end());
  auto parse = [&](const std::vector<std::string>& ov) {
    return settings_.scene_file.empty()
               ? sph_ale::scene::parse_scene_string("", ov, ".", "keywords")
               : sph_ale::scene::load_scene(settings_.scene_file, ov);
  };
  // blocks given as keywords come after the scene file's own
  std::size_t first_block = 0;
  if (!settings_.blocks.empty() && !settings_.scene_file.empty()) {
    try {
      first_block = parse(base).blocks.size();
    } catch (const std::exception&) {
      first_block = 0;  // e.g. a scene without fluid: the keywords bring it
    }
  }
  std::vector<std::string> ov = base;
  for (std::size_t k = 0; k < settings_.blocks.size(); ++k) {
    const auto& b = settings_.blocks[k];
    const std::string p = "fluid_block." + std::to_string(first_block + k);
    ov.push_back(p + ".min=" + vec_toml(Vec3(b[0], b[2], b[4]), dim_));
    ov.push_back(p + ".max=" + vec_toml(Vec3(b[1], b[3], b[5]), dim_));
  }
  if (settings_.scene_file.empty() && settings_.blocks.empty())
    fail("no fluid: give 'block xlo xhi ylo yhi zlo zhi' or a 'scene' file with [[fluid_block]]");
  sph_ale::scene::Scene scene;
  try {
    scene = parse(ov);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  if (!scene.bodies.bodies.empty())
    fail("the scene has [[body]] entries; with LIGGGHTS the bodies are the atoms of "
         "the fix's group");
  sph_ale::SimConfig cfg = scene;
  // LIGGGHTS (as LAMMPS) sets the OpenMP threads to 1 unless OMP_NUM_THREADS is set; the
  // fluid then uses every core of this (single-rank) run unless numerics.threads says
  if (cfg.threads == 0 && !std::getenv("OMP_NUM_THREADS")) cfg.threads = omp_get_num_procs();
  cfg.out_dir = settings_.out_dir;
  cfg.progress = false;
  return cfg;
}

// The triangles of a LIGGGHTS mesh now (this rank's, which is all of them on one rank),
// oriented so that the normal points into the fluid.
std::vector<coupling::Triangle> FixSphAle::mesh_triangles(std::size_t k) {
  const MeshWallArg& w = settings_.walls[k];
  auto* fm = static_cast<FixMeshSurface*>(modify->find_fix_id(w.mesh_id.c_str()));
  if (!fm) fail("wall '" + w.mesh_id + "' no longer exists");
  TriMesh* mesh = fm->triMesh();
  std::vector<coupling::Triangle> tris(mesh->sizeLocal());
  for (int i = 0; i < mesh->sizeLocal(); ++i) {
    for (int j = 0; j < 3; ++j) {
      double p[3];
      mesh->node(i, j, p);
      tris[i][j] = Vec3(p[0], p[1], p[2]);
    }
    if (w.flip) std::swap(tris[i][1], tris[i][2]);
  }
  return tris;
}

void FixSphAle::add_mesh_walls(sph_ale::SurfaceElements& elements) {
  for (std::size_t k = 0; k < settings_.walls.size(); ++k) {
    const MeshWallArg& w = settings_.walls[k];
    if (dim_ != 3) fail("wall '" + w.mesh_id + "': mesh walls need dimension 3");
    auto* fm = static_cast<FixMeshSurface*>(modify->find_fix_id(w.mesh_id.c_str()));
    mesh_moving_.push_back(fm->triMesh()->isMoving());
    meshes_.add(elements, w.mesh_id, mesh_triangles(k), config_.dx);
    mesh_csv_.emplace_back(config_.out_dir + "/mesh_" + w.mesh_id + ".csv");
    mesh_csv_.back() << "t,triangle,fx,fy,fz\n";
    mesh_csv_.back().precision(10);
  }
}

std::vector<Kinematics> FixSphAle::sync_bodies() {
  const int nlocal = atom->nlocal;
  double** x = atom->x;
  double** v = atom->v;
  double** omega = atom->omega;
  std::vector<char> seen(bodies_.size(), 0);
  std::vector<Kinematics> now(bodies_.size());
  for (std::size_t k = 0; k < bodies_.size(); ++k) now[k] = bodies_.kinematics(k);
  std::vector<std::size_t> added;
  for (int i = 0; i < nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    Kinematics k;
    k.x = Vec3(x[i][0], x[i][1], dim_ == 3 ? x[i][2] : 0.0);
    k.v = Vec3(v[i][0], v[i][1], dim_ == 3 ? v[i][2] : 0.0);
    k.omega = dim_ == 3 ? Vec3(omega[i][0], omega[i][1], omega[i][2]) : Vec3(0, 0, omega[i][2]);
    const long long tag = atom->tag[i];
    auto it = body_of_tag_.find(tag);
    if (it == body_of_tag_.end()) {
      const double r = atom->radius[i];
      if (2.0 * r < 2.0 * config_.dx) {
        std::ostringstream m;
        m << "atom " << tag << " has diameter " << 2 * r << " m, less than 2 dx = "
          << 2 * config_.dx << " m: too small for the fluid to resolve (refine dx)";
        fail(m.str());
      }
      const coupling::Shape shape = dim_ == 3 ? coupling::Shape::sphere(r) : coupling::Shape::circle(r);
      const std::size_t b = bodies_.add(solver_->elements(), "atom" + std::to_string(tag), shape, config_.dx, k);
      body_of_tag_[tag] = b;
      tag_of_body_.push_back(tag);
      seen.push_back(1);
      now.push_back(k);
      loads_.push_back({});
      added.push_back(b);
    } else {
      seen[it->second] = 1;
      now[it->second] = k;
    }
  }
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    if (!seen[b] && bodies_.active(b)) bodies_.deactivate(b, solver_->elements());
  if (!added.empty()) {
    // fluid particles closer than dx/2 to a new body leave the fluid (the lattice keeps
    // dx/2 from walls; a particle nearer than that is hit by the body before its pressure
    // can push it away, and tunnels: tests/unit/test_prescribed_bodies.cpp)
    sph_ale::Particles& P = solver_->particles();
    const double margin = 0.5 * config_.dx;
    removed_inside_bodies_ += P.remove_unless([&](std::size_t i) {
      for (std::size_t b : added) {
        const Vec3 c = bodies_.kinematics(b).x;
        if ((P.x[i] - c).norm() < bodies_.shape(b).bounding_radius() + margin) return false;
      }
      return true;
    });
  }
  return now;
}

void FixSphAle::build_fluid() {
  config_ = fluid_config();
  try {
    solver_ = std::make_unique<sph_ale::Solver>(config_);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  add_mesh_walls(solver_->elements());
  sync_bodies();
  motion_.add(&meshes_);
  motion_.add(&bodies_);
  solver_->evaluate(&motion_);
  for (std::size_t k = 0; k < bodies_.size(); ++k) loads_[k] = {};
  std::filesystem::remove(config_.out_dir + "/summary.json");  // the directory exists (constructor)
  fluid_pvd_ = std::make_unique<sph_ale::PvdSeries>(config_.out_dir, "fluid", "vtu");
  walls_pvd_ = std::make_unique<sph_ale::PvdSeries>(config_.out_dir, "walls", "vtp");
  next_frame_time_ = dem_time();
  char line[512];
  std::snprintf(line, sizeof line,
                 "fix sph/ale: %zu fluid particles (dx %g m, c0 %g m/s, gravity %g %g %g m/s^2), %zu surface elements, "
                 "%zu bodies (%zu fluid particles inside them removed), coupling every %ld steps, "
                 "output in %s\n",
                 solver_->particles().size(), config_.dx, solver_->eos().c0, config_.gravity[0],
                 config_.gravity[1], config_.gravity[2], solver_->elements().size(),
                 bodies_.size(), removed_inside_bodies_, settings_.every, config_.out_dir.c_str());
  info(line);
}

void FixSphAle::setup(int) {
  run_start_ = std::chrono::steady_clock::now();
  if (!solver_) {
    build_fluid();
    write_frame();
  }
  add_loads();
}

// Advances the fluid from its time to the DEM time with the bodies moving from where the
// fluid last saw them to where LIGGGHTS has them now.
void FixSphAle::couple() {
  const auto t_start = std::chrono::steady_clock::now();
  const std::vector<Kinematics> end = sync_bodies();
  const double t0 = solver_->time(), t1 = dem_time();
  if (t1 <= t0) return;
  bodies_.begin_interval(t0, t1, end, solver_->elements());
  for (std::size_t k = 0; k < meshes_.size(); ++k)
    if (mesh_moving_[k]) meshes_.begin_interval(t0, t1, k, mesh_triangles(k), solver_->elements());
  const double eps = 1e-12 * std::max(1.0, t1);
  while (solver_->time() < t1 - eps) {
    solver_->step(0.0, t1 - solver_->time(), &motion_);
    if (auto bad = solver_->check_state()) {
      solver_->restore_step_start(&motion_);
      sph_ale::write_particles_vtu(config_.out_dir + "/blowup_last_good.vtu", solver_->particles());
      write_summary();
      fail("fluid " + bad->message + " (LIGGGHTS step " +
           std::to_string(update->ntimestep) + "); last good state in " + config_.out_dir +
           "/blowup_last_good.vtu");
    }
  }
  for (std::size_t k = 0; k < bodies_.size(); ++k) loads_[k] = bodies_.mean_load(k);
  ++couplings_;
  fluid_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
}

void FixSphAle::add_loads() {
  double** f = atom->f;
  double** torque = atom->torque;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    auto it = body_of_tag_.find(atom->tag[i]);
    if (it == body_of_tag_.end()) continue;  // inserted since the last coupling
    const coupling::BodyLoad& l = loads_[it->second];
    for (int d = 0; d < dim_; ++d) f[i][d] += l.force[d];
    if (dim_ == 3)
      for (int d = 0; d < 3; ++d) torque[i][d] += l.torque[d];
    else
      torque[i][2] += l.torque[2];
  }
}

void FixSphAle::post_force(int) {
  if (update->ntimestep % settings_.every == 0) couple();
  add_loads();
  const bool frame = settings_.output_every > 0
                         ? update->ntimestep % settings_.output_every == 0
                         : solver_->time() >= next_frame_time_ - 1e-12;
  if (frame) write_frame();
}

void FixSphAle::write_frame() {
  const std::string dir = config_.out_dir;
  if (config_.write_vtk) {
    sph_ale::write_particles_vtu(dir + "/" + fluid_pvd_->next_frame(solver_->time()), solver_->particles());
    fluid_pvd_->finish_frame();
    sph_ale::write_elements_vtp(dir + "/" + walls_pvd_->next_frame(solver_->time()), solver_->elements());
    walls_pvd_->finish_frame();
  }
  for (std::size_t k = 0; k < meshes_.size(); ++k) {
    const auto loads = meshes_.triangle_loads(k, solver_->elements());
    for (std::size_t j = 0; j < loads.size(); ++j)
      mesh_csv_[k] << solver_->time() << "," << j << "," << loads[j].x() << "," << loads[j].y() << ","
                   << loads[j].z() << "\n";
    mesh_csv_[k].flush();
  }
  while (next_frame_time_ <= solver_->time() + 1e-12) next_frame_time_ += config_.output_interval;
}

void FixSphAle::post_run() {
  // the fluid catches up with the DEM's end time (and sees atoms inserted since the last
  // coupling), so that summary.json and a following run start from the same time
  if (solver_ && solver_->time() < dem_time() - 1e-12 * std::max(1.0, dem_time())) couple();
  run_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start_).count();
  write_summary();
}

void FixSphAle::write_summary() const {
  if (!solver_) return;
  const sph_ale::FluidTotals tot = solver_->totals();
  nlohmann::json bodies = nlohmann::json::array();
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    const Kinematics& kin = bodies_.kinematics(k);
    nlohmann::json pos = nlohmann::json::array(), force = nlohmann::json::array();
    for (int d = 0; d < dim_; ++d) {
      pos.push_back(kin.x[d]);
      force.push_back(loads_[k].force[d]);
    }
    bodies.push_back({{"tag", tag_of_body_[k]}, {"active", bodies_.active(k)},
                      {"position_m", pos}, {"fluid_force_N", force}});
  }
  nlohmann::json walls = nlohmann::json::object();
  const auto forces = solver_->elements().owner_forces();
  for (std::size_t k = 0; k < forces.size(); ++k) {
    nlohmann::json fj = nlohmann::json::array();
    for (int d = 0; d < dim_; ++d) fj.push_back(forces[k][d]);
    walls[solver_->elements().owner_names[k]] = {{"force_N", fj}};
  }
  const double psteps = double(solver_->particles().size()) * double(solver_->steps());
  nlohmann::json summary = {
      {"scene", settings_.scene_file.empty() ? "fix sph/ale" : settings_.scene_file},
      {"driver", "liggghts fix sph/ale"},
      {"dimension", dim_},
      {"dx", config_.dx},
      {"c0", solver_->eos().c0},
      {"cfl", config_.cfl},
      {"order", config_.order},
      {"particles", solver_->particles().size()},
      {"surface_elements", solver_->elements().size()},
      {"steps", solver_->steps()},
      {"dem_steps", update->ntimestep},
      {"couplings", couplings_},
      {"coupling_every", settings_.every},
      {"simulated_time_s", solver_->time()},
      {"wall_s", run_wall_s_},
      {"fluid_wall_s", fluid_wall_s_},
      {"threads", config_.threads},
      {"fix_share_of_wall_time", run_wall_s_ > 0 ? fluid_wall_s_ / run_wall_s_ : 0.0},
      {"particle_steps_per_s", fluid_wall_s_ > 0 ? psteps / fluid_wall_s_ : 0.0},
      {"metrics",
       {{"kinetic_energy_J", tot.kinetic_energy},
        {"max_speed_m_s", tot.max_speed},
        {"max_speed_seen_m_s", solver_->max_speed_seen()},
        {"fluid_mass", tot.mass},
        {"fluid_particles_removed_inside_bodies", removed_inside_bodies_},
        {"wall_penetrations", solver_->wall_penetrations()},
        {"wall_penetration_max_depth_m", solver_->wall_penetration_max_depth()},
        {"walls", walls},
        {"bodies", bodies}}},
  };
  const std::string path = config_.out_dir + "/summary.json";
  {
    std::ofstream out(path + ".tmp");
    out << summary.dump(2) << "\n";
  }
  std::filesystem::rename(path + ".tmp", path);
}

}  // namespace liggghts_sph

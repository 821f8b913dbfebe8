#include "fix_sph_ale.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <sstream>
#include <unordered_set>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_gravity.h"
#include "fix_mesh_surface.h"
#include "modify.h"
#include "neighbor.h"
#include "scene.hpp"
#include "sph_ale/simulation.hpp"
#include "sph_ale/solid_regions.hpp"
#include "sph_ale/stl_reader.hpp"
#include "sph_ale/thread_count.hpp"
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

// Sorts rows of `width` doubles by their first value (a tag or triangle id).
void sort_rows(std::vector<double>& rows, std::size_t width) {
  const std::size_t n = rows.size() / width;
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rows[a * width] < rows[b * width]; });
  std::vector<double> sorted;
  sorted.reserve(rows.size());
  for (std::size_t i : order) sorted.insert(sorted.end(), rows.begin() + i * width, rows.begin() + (i + 1) * width);
  rows = std::move(sorted);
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

// PRE_EXCHANGE only for setup_pre_exchange (the ghost cutoff is set before LIGGGHTS
// builds its ghost atoms); pre_exchange itself does nothing.
int FixSphAle::setmask() { return FixConst::POST_FORCE | FixConst::PRE_EXCHANGE; }

void FixSphAle::fail(const std::string& message) {
  error->all(FLERR, ("fix sph/ale: " + message).c_str());
  std::exit(1);  // error->all does not return; it is not declared [[noreturn]]
}

// For a problem only some ranks see (an atom of their own): error->all would wait for
// the others forever.
void FixSphAle::fail_local(const std::string& message) {
  if (comm->nprocs == 1) fail(message);  // error->all: the log gets the message too
  error->one(FLERR, ("fix sph/ale: " + message).c_str());
  std::exit(1);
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
  // (under mpirun: the cores shared among the ranks, as if all ran on this machine)
  cfg.threads = sph_ale::threads_per_rank(cfg.threads, comm->nprocs);
  cfg.out_dir = settings_.out_dir;
  cfg.progress = false;
  return cfg;
}

// Every rank's triangles of mesh wall k now, in the order of LIGGGHTS' triangle ids
// (ids returned); collective.
std::vector<coupling::Triangle> FixSphAle::gathered_mesh_triangles(std::size_t k, std::vector<int>& ids) {
  auto* mesh = static_cast<FixMeshSurface*>(modify->find_fix_id(settings_.walls[k].mesh_id.c_str()))->triMesh();
  const std::vector<coupling::Triangle> local = mesh_triangles(k);
  std::vector<double> mine;
  for (std::size_t i = 0; i < local.size(); ++i) {
    mine.push_back(mesh->id(static_cast<int>(i)));
    for (const Vec3& p : local[i]) mine.insert(mine.end(), {p.x(), p.y(), p.z()});
  }
  std::vector<double> all = sph_ale::gather_to_all(world, mine);
  sort_rows(all, 10);
  std::vector<coupling::Triangle> tris;
  ids.clear();
  for (std::size_t r = 0; r + 10 <= all.size(); r += 10) {
    coupling::Triangle t;
    for (int j = 0; j < 3; ++j) t[j] = Vec3(all[r + 1 + 3 * j], all[r + 2 + 3 * j], all[r + 3 + 3 * j]);
    tris.push_back(t);
    ids.push_back(static_cast<int>(all[r]));
  }
  return tris;
}

// Triangles whose centroid lies in this rank's fluid box (each counted by one rank).
std::vector<char> FixSphAle::triangles_owned(const std::vector<coupling::Triangle>& tris) const {
  std::vector<char> owned(tris.size(), 1);
  if (!parallel()) return owned;
  for (std::size_t i = 0; i < tris.size(); ++i)
    owned[i] = decomp_->box().contains((tris[i][0] + tris[i][1] + tris[i][2]) / 3.0, dim_);
  return owned;
}

// The triangles of a LIGGGHTS mesh now (this rank's, which is all of them on one rank),
// oriented so that the normal points into the fluid.
std::vector<coupling::Triangle> FixSphAle::mesh_triangles(std::size_t k) {
  const MeshWallArg& w = settings_.walls[k];
  auto* fm = static_cast<FixMeshSurface*>(modify->find_fix_id(w.mesh_id.c_str()));
  if (!fm) fail("wall '" + w.mesh_id + "' no longer exists");
  TriMesh* mesh = fm->triMesh();
  const int n = mesh->sizeLocal();
  std::vector<coupling::Triangle> tris(n);
  for (int i = 0; i < n; ++i) {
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
  sph_ale::SolidRegions solids;  // the meshes' solid sides: no fluid starts there (add_if_solid)
  for (std::size_t k = 0; k < settings_.walls.size(); ++k) {
    const MeshWallArg& w = settings_.walls[k];
    if (dim_ != 3) fail("wall '" + w.mesh_id + "': mesh walls need dimension 3");
    auto* fm = static_cast<FixMeshSurface*>(modify->find_fix_id(w.mesh_id.c_str()));
    TriMesh* mesh = fm->triMesh();
    mesh_moving_.push_back(mesh->isMoving());
    std::vector<coupling::Triangle> tris = mesh_triangles(k);
    std::vector<int> ids(tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i) ids[i] = mesh->id(static_cast<int>(i));
    std::vector<char> owned(tris.size(), 1);
    if (parallel()) {
      // LIGGGHTS spreads a mesh over the ranks; the fluid of a rank needs every triangle
      // within a kernel support of its box. A static mesh: all ranks' triangles gathered
      // once, the near ones kept (the fluid's reach, a support, and the film pressure of a
      // sphere of this rank within a support of the triangle). A moving mesh: all of them,
      // gathered again at every coupling (a mesh is small next to the fluid). Each triangle
      // is counted (CSV, summary) by the rank whose box holds its centroid.
      tris = gathered_mesh_triangles(k, ids);
      add_if_solid(solids, tris);
      if (!mesh->isMoving()) {
        const double support = solver_->kernel().support();
        std::vector<coupling::Triangle> near;
        std::vector<int> near_ids;
        for (std::size_t i = 0; i < tris.size(); ++i) {
          const Vec3 c = (tris[i][0] + tris[i][1] + tris[i][2]) / 3.0;
          double reach = 0.0;
          for (const Vec3& p : tris[i]) reach = std::max(reach, (p - c).norm());
          if (decomp_->box().distance(c, dim_) > body_radius_limit_ + 2.0 * support + reach) continue;
          near.push_back(tris[i]);
          near_ids.push_back(ids[i]);
        }
        tris = std::move(near);
        ids = std::move(near_ids);
      }
      owned = triangles_owned(tris);
    } else {
      add_if_solid(solids, tris);
    }
    meshes_.add(elements, w.mesh_id, tris, config_.dx);
    mesh_triangle_ids_.push_back(std::move(ids));
    mesh_triangle_owned_.push_back(std::move(owned));
    mesh_csv_.emplace_back();
    if (comm->me == 0) {
      mesh_csv_.back().open(config_.out_dir + "/mesh_" + w.mesh_id + ".csv");
      mesh_csv_.back() << "t,triangle,fx,fy,fz,fx_mean,fy_mean,fz_mean\n";
      mesh_csv_.back().precision(10);
    }
  }
  // the scene's obstacles were carved before the decomposition (the same count on every
  // rank), the meshes after it (each rank its own): summed over the ranks, both once
  const std::size_t scene_part = solver_->removed_inside_walls();
  const std::size_t mesh_part = solver_->remove_fluid_inside(solids);
  removed_inside_walls_ = (comm->me == 0 ? scene_part : 0) + mesh_part;
}

// The fluid blocks start on the side a mesh wall's normals face: a whole mesh (every rank's
// triangles, normals into the fluid) that is closed and faces outwards (positive enclosed
// volume) loses the fluid inside it; an open one (a pier open at its foot on the bed) the
// fluid behind its nearest facet, up to four kernel supports behind it. A closed mesh facing
// inwards (a tank) keeps its fluid.
void FixSphAle::add_if_solid(sph_ale::SolidRegions& solids, const std::vector<coupling::Triangle>& whole) {
  sph_ale::TriangleMesh m{whole};
  if (!m.is_closed())
    solids.add_open_mesh(whole, 4.0 * solver_->kernel().support());
  else if (m.signed_volume() > 0.0)
    solids.add_closed_mesh(whole);
}

std::vector<Kinematics> FixSphAle::sync_bodies() {
  const int nlocal = atom->nlocal;
  // under mpirun the ghost atoms too: spheres of other ranks near this sub-box
  const int nall = nlocal + (parallel() ? atom->nghost : 0);
  double** x = atom->x;
  double** v = atom->v;
  double** omega = atom->omega;
  std::vector<char> seen(bodies_.size(), 0);
  std::vector<Kinematics> now(bodies_.size());
  for (std::size_t k = 0; k < bodies_.size(); ++k) now[k] = bodies_.kinematics(k);
  std::vector<std::size_t> added;
  for (int i = 0; i < nall; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    const long long tag = atom->tag[i];
    auto it = body_of_tag_.find(tag);
    if (it != body_of_tag_.end() && seen[it->second]) continue;  // a periodic image of a ghost
    Kinematics k;
    k.x = Vec3(x[i][0], x[i][1], dim_ == 3 ? x[i][2] : 0.0);
    k.v = Vec3(v[i][0], v[i][1], dim_ == 3 ? v[i][2] : 0.0);
    k.omega = dim_ == 3 ? Vec3(omega[i][0], omega[i][1], omega[i][2]) : Vec3(0, 0, omega[i][2]);
    const double r = atom->radius[i];
    if (parallel() && r > body_radius_limit_ * (1.0 + 1e-12)) {
      std::ostringstream m;
      m << "atom " << tag << " has radius " << r << " m, larger than the " << body_radius_limit_
        << " m the ghost cutoff was set for at the start of the run (largest atom or particle "
        << "template then); start a new run after inserting larger atoms";
      fail_local(m.str());
    }
    if (it == body_of_tag_.end()) {
      if (2.0 * r < 2.0 * config_.dx) {
        std::ostringstream m;
        m << "atom " << tag << " has diameter " << 2 * r << " m, less than 2 dx = "
          << 2 * config_.dx << " m: too small for the fluid to resolve (refine dx)";
        fail_local(m.str());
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
      const std::size_t b = it->second;
      if (!bodies_.active(b)) bodies_.reactivate(b, solver_->elements(), k);  // back in view
      seen[b] = 1;
      now[b] = k;
    }
  }
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    if (!seen[b] && bodies_.active(b)) bodies_.deactivate(b, solver_->elements());
  if (!added.empty()) {
    // fluid particles closer than dx/2 to a new body leave the fluid (the lattice keeps
    // dx/2 from walls; a particle nearer than that is hit by the body before its pressure
    // can push it away, and tunnels: tests/unit/test_prescribed_bodies.cpp). A body that
    // only comes into this rank's view (a ghost) is more than a support away from its
    // fluid and removes nothing.
    const double margin = 0.5 * config_.dx;
    removed_inside_bodies_ += solver_->remove_particles([&](const Vec3& p) {
      for (std::size_t b : added)
        if ((p - bodies_.kinematics(b).x).norm() < bodies_.shape(b).bounding_radius() + margin) return true;
      return false;
    });
  }
  update_element_keys();
  return now;
}

// Global identity of each element, the same on every rank that holds it; its order is the
// order each particle visits its elements in (Solver::set_element_order), which seeds the
// clusters of wall normals of the consistency fit:
//   scene walls (identical on every rank): index
//   mesh walls:  bit 62 | mesh << 54 | LIGGGHTS triangle id << 20 | element in triangle
//   bodies:      bit 63 | element in body << 32 | atom tag
// Bodies are ordered by element number first: LIGGGHTS numbers atoms in each rank's
// creation order, so with the tag first a particle between two disks listed their elements
// in another order on 1 and 2 ranks and clustered them differently (the many disks parted
// at 0.167 s); elements with the same number on equal spheres have the same normal (the
// fix's spheres do not turn their elements), so the order left to the tags does not change
// a cluster.
void FixSphAle::update_element_keys() {
  const sph_ale::SurfaceElements& E = solver_->elements();
  element_keys_.resize(E.size());
  element_skip_.assign(E.size(), 0);
  for (std::size_t e = 0; e < E.size(); ++e) element_keys_[e] = e;
  for (std::size_t k = 0; k < meshes_.size(); ++k) {
    const std::size_t first = meshes_.first_element(k);
    for (std::size_t j = 0; j < meshes_.element_count(k); ++j) {
      const std::size_t tri = meshes_.element_triangle(k, j);
      element_keys_[first + j] = (std::uint64_t(1) << 62) | (std::uint64_t(k) << 54) |
                                 (std::uint64_t(mesh_triangle_ids_[k][tri]) << 20) |
                                 std::uint64_t(j - meshes_.triangle_first_element(k, tri));
    }
  }
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const std::size_t first = bodies_.first_element(b);
    for (std::size_t j = 0; j < bodies_.element_count(b); ++j) {
      element_keys_[first + j] = (std::uint64_t(1) << 63) | (std::uint64_t(j) << 32) | std::uint64_t(tag_of_body_[b]);
      element_skip_[first + j] = !bodies_.active(b);
    }
  }
}

std::vector<char> FixSphAle::owned_elements() const {
  const sph_ale::SurfaceElements& E = solver_->elements();
  std::vector<char> owned(E.size(), 1);
  for (std::size_t e = 0; e < E.size(); ++e)
    owned[e] = E.area[e] > 0.0 && (!parallel() || decomp_->box().contains(E.x[e], dim_));
  return owned;
}

// Before LIGGGHTS acquires its ghost atoms (first run under mpirun): the ghost cutoff must
// reach every sphere whose surface comes within a kernel support of the sub-box, with the
// neighbour skin as the most any atom moves before LIGGGHTS re-acquires them. For atoms
// with a radius LIGGGHTS sends as ghosts only those with centres within cutghost/2 +
// skin/2 + their own radius of the sub-box (Comm::setup's slabs and Comm::decide, its
// granular optimisation), so the cutoff is 2 support + skin there: with r + support +
// skin a disk 0.039 m from the cut (0.0125 m radius, support 0.03 m) was dropped from the
// ghosts while a particle 0.027 m from its surface needed it (tests/python/test_liggghts_mpi.py).
void FixSphAle::setup_pre_exchange() {
  if (solver_ || comm->nprocs == 1) return;
  prepare_config();
  if (!comm->ghost_velocity)
    fail("under mpirun the fix needs the velocities of ghost atoms: add 'communicate single vel yes'");
  for (int d = 0; d < dim_; ++d)
    for (int side = 0; side < 2; ++side)
      if (domain->boundary[d][side] >= 2)
        fail("under mpirun the fluid needs fixed box faces ('boundary f f f' or periodic): "
             "shrink-wrapped faces move LIGGGHTS' sub-boxes, on which the fluid lives");
  double rmax = 0.0;
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit) rmax = std::max(rmax, atom->radius[i]);
  MPI_Allreduce(MPI_IN_PLACE, &rmax, 1, MPI_DOUBLE, MPI_MAX, world);
  // granular pair cutoffs are the sum of the largest radii (of atoms or particle templates)
  body_radius_limit_ = std::max(rmax, 0.5 * (neighbor->cutneighmax - neighbor->skin));
  const double support = sph_ale::WendlandC2(config_.dimension, config_.h()).support();
  const double need = std::max(2.0 * support, body_radius_limit_ + support) + neighbor->skin;
  if (comm->cutghostuser < need) comm->cutghostuser = need;
}

void FixSphAle::prepare_config() {
  if (config_ready_) return;
  config_ = fluid_config();
  config_ready_ = true;
}

// The fluid on LIGGGHTS' sub-boxes: each rank owns the fluid in its sub-box, the faces of
// the sub-boxes on the box's boundary open outwards (every particle has an owner).
void FixSphAle::decompose() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double mine[12];
  for (int d = 0; d < 3; ++d) {
    sub_lo_[d] = domain->sublo[d];
    sub_hi_[d] = domain->subhi[d];
    mine[d] = comm->myloc[d] == 0 ? -inf : domain->sublo[d];
    mine[3 + d] = comm->myloc[d] == comm->procgrid[d] - 1 ? inf : domain->subhi[d];
    mine[6 + d] = domain->sublo[d];
    mine[9 + d] = domain->subhi[d];
  }
  std::vector<double> all(12 * comm->nprocs);
  MPI_Allgather(mine, 12, MPI_DOUBLE, all.data(), 12, MPI_DOUBLE, world);
  std::vector<sph_ale::Box> boxes(comm->nprocs), sub(comm->nprocs);
  for (int r = 0; r < comm->nprocs; ++r) {
    const double* b = &all[12 * r];
    boxes[r] = {Vec3(b[0], b[1], b[2]), Vec3(b[3], b[4], b[5])};
    sub[r] = {Vec3(b[6], b[7], b[8]), Vec3(b[9], b[10], b[11])};
  }
  decomp_ = std::make_unique<sph_ale::DomainDecomposition>(world, dim_, boxes, solver_->kernel().support());
  // partners: ranks that may hold a body this rank holds (both within the ghost cutoff)
  const double reach = 2.0 * std::max({comm->cutghost[0], comm->cutghost[1], comm->cutghost[2]});
  std::vector<int> partners;
  for (int q = 0; q < comm->nprocs; ++q) {
    double gap = 0.0;  // ghosts fill a box around the sub-box: the largest gap along an axis
    for (int d = 0; d < dim_; ++d)
      gap = std::max({gap, sub[q].lo[d] - sub[comm->me].hi[d], sub[comm->me].lo[d] - sub[q].hi[d]});
    if (q != comm->me && gap <= reach) partners.push_back(q);
  }
  char line[256];
  std::snprintf(line, sizeof line, "fix sph/ale: fluid on LIGGGHTS' %d x %d x %d sub-boxes, ghost cutoff %g m (bodies up to radius %g m)\n",
                comm->procgrid[0], comm->procgrid[1], comm->procgrid[2], comm->cutghost[0], body_radius_limit_);
  info(line);
  shared_sums_ = std::make_unique<sph_ale::SharedElementSums>(world);
  shared_sums_->set_partners(partners);
  solver_->set_decomposition(decomp_.get());
  solver_->set_element_reduction([this](double* pressure, double* weight, std::size_t n) {
    if (n != element_keys_.size()) throw std::logic_error("fix sph/ale: element keys out of date");
    shared_sums_->sum(element_keys_, element_skip_, pressure, weight);
  });
}

// The fluid's boxes are LIGGGHTS' sub-boxes at the start; `fix balance` would move them.
void FixSphAle::check_sub_box_unchanged() {
  int changed = 0;
  for (int d = 0; d < 3; ++d) changed |= domain->sublo[d] != sub_lo_[d] || domain->subhi[d] != sub_hi_[d];
  MPI_Allreduce(MPI_IN_PLACE, &changed, 1, MPI_INT, MPI_MAX, world);
  if (changed)
    fail("LIGGGHTS' sub-boxes changed during the run (fix balance?); the fluid's decomposition "
         "follows the sub-boxes of the run's start");
}

void FixSphAle::build_fluid() {
  prepare_config();
  try {
    solver_ = std::make_unique<sph_ale::Solver>(config_);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  if (comm->nprocs > 1) decompose();
  add_mesh_walls(solver_->elements());
  wall_owners_ = solver_->elements().owner_names.size();
  update_element_keys();
  solver_->set_element_order(&element_keys_);
  sync_bodies();
  motion_.add(&meshes_);
  motion_.add(&bodies_);
  solver_->evaluate(&motion_);
  for (std::size_t k = 0; k < bodies_.size(); ++k) loads_[k] = {};
  std::filesystem::remove(config_.out_dir + "/summary.json");  // the directory exists (constructor)
  fluid_pvd_ = std::make_unique<sph_ale::PvdSeries>(config_.out_dir, "fluid", "vtu");
  walls_pvd_ = std::make_unique<sph_ale::PvdSeries>(config_.out_dir, "walls", "vtp");
  next_frame_time_ = dem_time();
  long long counts[3] = {static_cast<long long>(solver_->owned()), static_cast<long long>(removed_inside_bodies_),
                         static_cast<long long>(removed_inside_walls_)};
  MPI_Allreduce(MPI_IN_PLACE, counts, 3, MPI_LONG_LONG, MPI_SUM, world);
  char line[640];
  std::snprintf(line, sizeof line,
                 "fix sph/ale: %lld fluid particles (dx %g m, c0 %g m/s, gravity %g %g %g m/s^2), %zu surface elements (rank 0), "
                 "%lld fluid particles inside solid walls removed, "
                 "%zu bodies (%lld fluid particles inside them removed), coupling every %ld steps, "
                 "%d MPI rank(s), output in %s\n",
                 static_cast<long long>(counts[0]), config_.dx, solver_->eos().c0, config_.gravity[0],
                 config_.gravity[1], config_.gravity[2], solver_->elements().size(), counts[2],
                 bodies_.size(), counts[1], settings_.every, comm->nprocs, config_.out_dir.c_str());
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
  if (parallel()) check_sub_box_unchanged();
  const std::vector<Kinematics> end = sync_bodies();
  const double t0 = solver_->time(), t1 = dem_time();
  if (t1 <= t0) return;
  bodies_.begin_interval(t0, t1, end, solver_->elements());
  for (std::size_t k = 0; k < meshes_.size(); ++k)
    if (mesh_moving_[k]) {
      std::vector<int> ids;
      const std::vector<coupling::Triangle> now = parallel() ? gathered_mesh_triangles(k, ids) : mesh_triangles(k);
      meshes_.begin_interval(t0, t1, k, now, solver_->elements());
      if (parallel()) mesh_triangle_owned_[k] = triangles_owned(now);
    }
  const double eps = 1e-12 * std::max(1.0, t1);
  while (solver_->time() < t1 - eps) {
    solver_->step(0.0, t1 - solver_->time(), &motion_);
    if (auto bad = solver_->check_state()) {
      solver_->restore_step_start(&motion_);
      const sph_ale::Particles all = solver_->gathered_particles();
      if (comm->me == 0) sph_ale::write_particles_vtu(config_.out_dir + "/blowup_last_good.vtu", all);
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

// Collective: rank 0 writes the fluid, the elements (each once: those whose centre lies in
// a rank's box) and the per-triangle loads of the mesh walls. In the elements' VTK the
// owner of a wall element is its wall's index, of a body element W - 1 + the atom's tag
// (W walls), the same whatever the number of ranks.
void FixSphAle::write_frame() {
  const std::string dir = config_.out_dir;
  const bool writer = comm->me == 0;
  // each element's mean load since the previous frame (its current load in the first)
  const std::vector<Vec3> mean = solver_->element_mean_loads();
  if (config_.write_vtk) {
    const sph_ale::Particles fluid = solver_->gathered_particles();
    const sph_ale::SurfaceElements& E = solver_->elements();
    const std::vector<char> owned = owned_elements();
    sph_ale::SurfaceElements mine;
    std::vector<double> mine_mean;  // 3 per element of `mine`, gathered in the same order
    for (std::size_t e = 0; e < E.size(); ++e) {
      if (!owned[e]) continue;
      int label = E.owner[e];
      if (label >= static_cast<int>(wall_owners_))
        label = static_cast<int>(wall_owners_) - 1 + static_cast<int>(tag_of_body_[label - wall_owners_]);
      mine.add(E.x[e], E.n[e], E.area[e], E.u[e], label);
      mine.pressure.back() = E.pressure[e];
      mine.pressure_shepard.back() = E.pressure_shepard[e];
      mine.force.back() = E.force[e];
      mine_mean.insert(mine_mean.end(), {mean[e].x(), mean[e].y(), mean[e].z()});
    }
    const sph_ale::SurfaceElements all = parallel() ? decomp_->gather(mine) : mine;
    if (parallel()) mine_mean = sph_ale::gather_to_root(world, mine_mean);
    if (writer) {
      std::vector<Vec3> all_mean(all.size());
      for (std::size_t e = 0; e < all.size(); ++e)
        all_mean[e] = Vec3(mine_mean[3 * e], mine_mean[3 * e + 1], mine_mean[3 * e + 2]);
      sph_ale::write_particles_vtu(dir + "/" + fluid_pvd_->next_frame(solver_->time()), fluid);
      fluid_pvd_->finish_frame();
      sph_ale::write_elements_vtp(dir + "/" + walls_pvd_->next_frame(solver_->time()), all, &all_mean);
      walls_pvd_->finish_frame();
    }
  }
  for (std::size_t k = 0; k < meshes_.size(); ++k) {
    const auto loads = meshes_.triangle_loads(k, solver_->elements());
    const auto loads_mean = meshes_.triangle_sums(k, mean);
    constexpr std::size_t kCols = 7;  // triangle id, load, mean load
    std::vector<double> rows;
    for (std::size_t j = 0; j < loads.size(); ++j)
      if (mesh_triangle_owned_[k][j])
        rows.insert(rows.end(), {double(mesh_triangle_ids_[k][j]), loads[j].x(), loads[j].y(), loads[j].z(),
                                 loads_mean[j].x(), loads_mean[j].y(), loads_mean[j].z()});
    rows = sph_ale::gather_to_root(world, rows);
    if (!writer) continue;
    sort_rows(rows, kCols);
    for (std::size_t r = 0; r < rows.size(); r += kCols) {
      mesh_csv_[k] << solver_->time() << "," << static_cast<long long>(rows[r]);
      for (std::size_t c = 1; c < kCols; ++c) mesh_csv_[k] << "," << rows[r + c];
      mesh_csv_[k] << "\n";
    }
    mesh_csv_[k].flush();
  }
  solver_->reset_element_impulse();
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
  // collective parts first: every rank takes part, rank 0 writes
  const sph_ale::FluidTotals tot = solver_->totals();
  // bodies: each once, from the rank that owns its atom (on one rank: every body, also
  // those whose atom is gone)
  std::unordered_set<long long> local_tags;
  for (int i = 0; i < atom->nlocal; ++i) local_tags.insert(atom->tag[i]);
  std::vector<double> body_rows;
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    if (parallel() && !local_tags.count(tag_of_body_[k])) continue;
    const Kinematics& kin = bodies_.kinematics(k);
    body_rows.insert(body_rows.end(), {double(tag_of_body_[k]), bodies_.active(k) ? 1.0 : 0.0, kin.x[0], kin.x[1],
                                       kin.x[2], loads_[k].force[0], loads_[k].force[1], loads_[k].force[2]});
  }
  body_rows = sph_ale::gather_to_root(world, body_rows);
  // walls: the sum over the elements each rank owns
  const sph_ale::SurfaceElements& E = solver_->elements();
  const std::vector<char> owned = owned_elements();
  std::vector<double> wall_force(3 * wall_owners_, 0.0);
  for (std::size_t e = 0; e < E.size(); ++e)
    if (owned[e] && E.owner[e] < static_cast<int>(wall_owners_))
      for (int d = 0; d < 3; ++d) wall_force[3 * E.owner[e] + d] += E.force[e][d];
  double penetration_depth = solver_->wall_penetration_max_depth();
  long long counts[5] = {static_cast<long long>(solver_->owned()), static_cast<long long>(removed_inside_bodies_),
                         static_cast<long long>(solver_->wall_penetrations()),
                         static_cast<long long>(solver_->trapped_particles_removed()),
                         static_cast<long long>(removed_inside_walls_)};
  double trapped_mass = solver_->trapped_mass_removed();
  MPI_Allreduce(MPI_IN_PLACE, wall_force.data(), static_cast<int>(wall_force.size()), MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(MPI_IN_PLACE, &penetration_depth, 1, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(MPI_IN_PLACE, counts, 5, MPI_LONG_LONG, MPI_SUM, world);
  MPI_Allreduce(MPI_IN_PLACE, &trapped_mass, 1, MPI_DOUBLE, MPI_SUM, world);
  const std::vector<sph_ale::OpenBoundaryTotals> open = solver_->open_boundary_totals();  // collective
  if (comm->me != 0) return;

  sort_rows(body_rows, 8);
  nlohmann::json bodies = nlohmann::json::array();
  for (std::size_t r = 0; r < body_rows.size(); r += 8) {
    nlohmann::json pos = nlohmann::json::array(), force = nlohmann::json::array();
    for (int d = 0; d < dim_; ++d) {
      pos.push_back(body_rows[r + 2 + d]);
      force.push_back(body_rows[r + 5 + d]);
    }
    bodies.push_back({{"tag", static_cast<long long>(body_rows[r])}, {"active", body_rows[r + 1] != 0.0},
                      {"position_m", pos}, {"fluid_force_N", force}});
  }
  nlohmann::json walls = nlohmann::json::object();
  for (std::size_t k = 0; k < wall_owners_; ++k) {
    nlohmann::json fj = nlohmann::json::array();
    for (int d = 0; d < dim_; ++d) fj.push_back(wall_force[3 * k + d]);
    walls[E.owner_names[k]] = {{"force_N", fj}};
  }
  nlohmann::json open_json = nlohmann::json::object();  // [[open_boundary]] entries of the scene
  for (const auto& o : open)
    open_json[o.name] = {{"kind", o.inflow ? "inflow" : "outflow"}, {"particles", o.particles}, {"mass_kg", o.mass}};
  const double psteps = double(counts[0]) * double(solver_->steps());
  nlohmann::json summary = {
      {"scene", settings_.scene_file.empty() ? "fix sph/ale" : settings_.scene_file},
      {"driver", "liggghts fix sph/ale"},
      {"dimension", dim_},
      {"dx", config_.dx},
      {"c0", solver_->eos().c0},
      {"cfl", config_.cfl},
      {"order", config_.order},
      {"particles", counts[0]},
      {"mpi_ranks", comm->nprocs},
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
        {"particle_mass_spread", sph_ale::particle_mass_spread_json(tot)},
        {"fluid_particles_removed_inside_bodies", counts[1]},
        {"fluid_particles_removed_inside_walls", counts[4]},
        {"wall_penetrations", counts[2]},
        {"wall_penetration_max_depth_m", penetration_depth},
        {"particles_removed_in_closing_films", counts[3]},  // numerics.constant_mass only
        {"mass_removed_in_closing_films_kg", trapped_mass},
        {"walls", walls},
        {"open_boundaries", open_json},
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

// fix ID group sph/ale keyword value ...  (keywords: fix_arguments.hpp, docs/liggghts.md)
//
// A thin adapter between LIGGGHTS and the in-process SPH-ALE fluid (DESIGN.md §5): it
// turns its arguments into the standalone scene configuration, makes each granular atom
// of its group a round body (sphere in 3D, disk in 2D) with surface elements, makes the
// named `fix mesh/surface` meshes fluid walls, and every `every` DEM steps advances the
// fluid to the DEM time with the bodies moving as LIGGGHTS moved them
// (coupling::PrescribedBodies). The fluid's mean force and torque over that interval are
// added to f and torque in post_force until the next coupling. No numerics here.
//
// Scope now: one MPI rank (the domain decomposition of the fluid is not written yet: the
// fix stops with an error under mpirun -np > 1). Mesh walls may move (fix move/mesh);
// their per-triangle fluid loads go to OUT/mesh_<ID>.csv at every frame.
#pragma once
#include <chrono>
#include <fstream>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "coupling/motion_group.hpp"
#include "coupling/prescribed_bodies.hpp"
#include "coupling/prescribed_meshes.hpp"
#include "fix.h"
#include "fix_arguments.hpp"
#include "sph_ale/solver.hpp"
#include "sph_ale/vtk_output.hpp"

namespace liggghts_sph {

class FixSphAle : public LAMMPS_NS::Fix {
 public:
  static constexpr const char* style_name = "sph/ale";

  FixSphAle(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
  ~FixSphAle() override;

  int setmask() override;
  void init() override;
  void setup(int vflag) override;
  void post_force(int vflag) override;
  void post_run() override;

 private:
  void build_fluid();
  sph_ale::SimConfig fluid_config();
  void add_mesh_walls(sph_ale::SurfaceElements& elements);
  std::vector<coupling::Triangle> mesh_triangles(std::size_t wall);
  // Atoms of the group <-> bodies: new atoms become bodies (fluid inside them removed),
  // atoms gone are deactivated. Returns the kinematics of every body now.
  std::vector<coupling::Kinematics> sync_bodies();
  void couple();
  void add_loads();
  void write_frame();
  void write_summary() const;
  [[noreturn]] void fail(const std::string& message);
  void info(const std::string& text) const;
  double dem_time() const;

  FixSettings settings_;
  int dim_ = 3;
  sph_ale::SimConfig config_;
  std::unique_ptr<sph_ale::Solver> solver_;
  coupling::PrescribedBodies bodies_;
  coupling::PrescribedMeshes meshes_;
  coupling::MotionGroup motion_;
  std::vector<bool> mesh_moving_;
  std::vector<std::ofstream> mesh_csv_;  // per-triangle fluid loads of each mesh wall, per frame
  std::unordered_map<long long, std::size_t> body_of_tag_;
  std::vector<long long> tag_of_body_;
  std::vector<coupling::BodyLoad> loads_;
  std::unique_ptr<sph_ale::PvdSeries> fluid_pvd_, walls_pvd_;
  double next_frame_time_ = 0.0;
  std::size_t removed_inside_bodies_ = 0;
  std::size_t couplings_ = 0;
  double fluid_wall_s_ = 0.0;
  std::chrono::steady_clock::time_point run_start_;
  double run_wall_s_ = 0.0;
};

}  // namespace liggghts_sph

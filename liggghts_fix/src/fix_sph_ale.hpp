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
// Under mpirun the fluid lives on LIGGGHTS' own sub-boxes (sph_ale::DomainDecomposition):
// each rank advances the fluid particles inside its sub-box (outer faces open), halo
// particles come from the neighbouring ranks each stage, the bodies on a rank are its own
// atoms and its ghost atoms (the ghost cutoff is raised to reach a sphere's surface within
// a kernel support of the sub-box), and the element pressure sums (eq. 4) of elements
// several ranks hold are completed between partner ranks (sph_ale::SharedElementSums), so
// the owner of an atom holds its complete load. Mesh walls may move (fix move/mesh; under
// mpirun a moving mesh is gathered whole at every coupling); their per-triangle fluid loads
// go to OUT/mesh_<ID>.csv at every frame.
#pragma once
#include <chrono>
#include <cstdint>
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
#include "sph_ale/domain_decomposition.hpp"
#include "sph_ale/shared_element_sums.hpp"
#include "sph_ale/solid_regions.hpp"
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
  void setup_pre_exchange() override;
  void setup(int vflag) override;
  void post_force(int vflag) override;
  void post_run() override;

 private:
  void build_fluid();
  void prepare_config();
  // MPI: the fluid on LIGGGHTS' sub-boxes; partners for the element sums.
  void decompose();
  void check_sub_box_unchanged();
  void update_element_keys();
  bool parallel() const { return decomp_ != nullptr; }
  // Elements whose centre lies in this rank's fluid box (each element counted once).
  std::vector<char> owned_elements() const;
  sph_ale::SimConfig fluid_config();
  void add_mesh_walls(sph_ale::SurfaceElements& elements);
  void add_if_solid(sph_ale::SolidRegions& solids, const std::vector<coupling::Triangle>& whole);
  // This rank's triangles of a mesh wall now (LIGGGHTS' local ones), normals into the fluid.
  std::vector<coupling::Triangle> mesh_triangles(std::size_t wall);
  std::vector<coupling::Triangle> gathered_mesh_triangles(std::size_t wall, std::vector<int>& ids);
  std::vector<char> triangles_owned(const std::vector<coupling::Triangle>& tris) const;
  // Atoms of the group <-> bodies: new atoms become bodies (fluid inside them removed),
  // atoms gone are deactivated. Returns the kinematics of every body now.
  std::vector<coupling::Kinematics> sync_bodies();
  void couple();
  void add_loads();
  void write_frame();
  void write_summary() const;
  [[noreturn]] void fail(const std::string& message);
  [[noreturn]] void fail_local(const std::string& message);
  void info(const std::string& text) const;
  double dem_time() const;

  FixSettings settings_;
  bool config_ready_ = false;
  int dim_ = 3;
  sph_ale::SimConfig config_;
  std::unique_ptr<sph_ale::Solver> solver_;
  coupling::PrescribedBodies bodies_;
  coupling::PrescribedMeshes meshes_;
  coupling::MotionGroup motion_;
  std::vector<bool> mesh_moving_;
  std::vector<std::ofstream> mesh_csv_;  // per-triangle fluid loads of each mesh wall, per frame
  std::unique_ptr<sph_ale::DomainDecomposition> decomp_;
  std::unique_ptr<sph_ale::SharedElementSums> shared_sums_;
  std::vector<std::uint64_t> element_keys_;  // global element identity (MPI)
  std::vector<char> element_skip_;            // deactivated body elements
  double sub_lo_[3] = {0, 0, 0}, sub_hi_[3] = {0, 0, 0};
  double body_radius_limit_ = 0.0;            // largest radius the ghost cutoff covers (MPI)
  std::size_t wall_owners_ = 0;               // element owners before the bodies
  std::vector<std::vector<int>> mesh_triangle_ids_;  // LIGGGHTS' triangle ids per mesh wall
  std::vector<std::vector<char>> mesh_triangle_owned_;  // centroid in this rank's box
  std::unordered_map<long long, std::size_t> body_of_tag_;
  std::vector<long long> tag_of_body_;
  std::vector<coupling::BodyLoad> loads_;
  std::unique_ptr<sph_ale::PvdSeries> fluid_pvd_, walls_pvd_;
  double next_frame_time_ = 0.0;
  std::size_t removed_inside_bodies_ = 0;
  std::size_t removed_inside_walls_ = 0;  // scene obstacles (rank 0's count) + closed mesh walls
  std::size_t couplings_ = 0;
  double fluid_wall_s_ = 0.0;
  std::chrono::steady_clock::time_point run_start_;
  double run_wall_s_ = 0.0;
};

}  // namespace liggghts_sph

// The arguments of `fix ID group sph/ale keyword value ...`, parsed into settings that
// map onto the standalone scene configuration (sph_ale/driver/scene.hpp): every fluid
// keyword becomes a scene override "section.key=value", so the fix and `sph-ale run`
// share one set of keys, defaults and checks. Pure C++ (no LIGGGHTS header) so that it is
// unit-tested on its own.
//
// Keywords (any order; those marked + may repeat):
//   scene FILE          standalone scene file (TOML) with the fluid: blocks, walls, keys
//   set KEY=VALUE  +    any scene key, as `sph-ale run --set` (e.g. numerics.t_end is
//                       ignored: LIGGGHTS' run length rules)
//   dx V | rho0 V | c0 V | cfl V | order N | h_over_dx V
//                       shortcuts for numerics.dx, fluid.rho0, fluid.c0, numerics.cfl,
//                       numerics.order, numerics.h_over_dx
//   block xlo xhi ylo yhi zlo zhi  +   a fluid block (LIGGGHTS region order; z ignored in 2D)
//   wall MESH-ID  +     a `fix mesh/surface` mesh as a fluid wall, normals (into the
//                       fluid) by the triangles' vertex order
//   wall_flip MESH-ID + the same with the normals flipped
//   every N             coupling interval in DEM steps (default 1: the fluid advances to
//                       the DEM time every step, sub-cycling when its own step is smaller)
//   out DIR             output directory (default sph_ale)
//   output_every N      DEM steps between fluid frames (default 0: the scene's
//                       output.interval of simulated time)
#pragma once
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace liggghts_sph {

struct FixArgumentError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct MeshWallArg {
  std::string mesh_id;
  bool flip = false;
};

struct FixSettings {
  std::string scene_file;                 // empty: none
  std::vector<std::string> overrides;     // "section.key=value", in the order given
  std::vector<std::array<double, 6>> blocks;  // xlo xhi ylo yhi zlo zhi
  std::vector<MeshWallArg> walls;
  long every = 1;
  std::string out_dir = "sph_ale";
  long output_every = 0;
};

// args are the keyword/value words after `fix ID group sph/ale`. Throws FixArgumentError
// with a one-line message naming the keyword and the value.
FixSettings parse_fix_arguments(const std::vector<std::string>& args);

// One line per keyword with its default, for the documentation and error hints.
std::string fix_keywords_help();

}  // namespace liggghts_sph

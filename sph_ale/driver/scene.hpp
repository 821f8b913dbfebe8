// Scene files of the standalone driver: TOML text -> validated Scene (fluid + bodies).
//
// The keys, their types, defaults, units and ranges are one table (scene_schema.hpp);
// describe_keys() prints it. Every problem found is thrown as a SceneError whose message
// is one line naming the file (and line:column where known), the key and the value.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "scene_schema.hpp"

namespace sph_ale::scene {

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads the TOML scene file at `path`, applies `overrides` ("section.key=value", value in
// TOML syntax: numerics.dx=0.01, output.vtk=false, fluid.gravity=[0,-9.81], and
// wall.0.velocity=[1,0] for the first [[wall]] entry; a string may be given bare:
// numerics.limiter=minmod), validates, and returns the configuration. Relative STL paths
// are resolved against the scene file's directory (also when given by an override).
// SimConfig::out_dir is left at its default (the driver sets it).
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// The same from a string. `base_dir` resolves relative paths; `source_name` names the
// text in error messages.
Scene parse_scene_string(const std::string& toml_text,
                             const std::vector<std::string>& overrides,
                             const std::string& base_dir, const std::string& source_name);

// Help text: every key with type, default, unit and a one-line description, by section.
std::string describe_keys();

}  // namespace sph_ale::scene

// The scene-file schema: one table of every section and key, read both by the scene reader
// (scene.cpp: unknown keys, types, ranges, choices, required keys, then the setter that
// writes the value into SimConfig) and by describe_keys() (the --help text). To add a key,
// add one row to the key table in scene_schema.cpp; to add a section (e.g. [[body]]), add
// one row to the section table and the rows of its keys. Checks that involve several keys
// (max > min, inside the domain, unique names, files) live in scene.cpp.
//
// No toml++ type appears here: toml++ is a private dependency of sph_ale_scene.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "coupling/body_spec.hpp"
#include "sph_ale/config.hpp"

namespace sph_ale::scene {

enum class ValueType {
  Integer,     // TOML integer (a float with an integral value is accepted)
  Number,      // TOML float or integer
  Boolean,
  String,
  Vector,      // array of `dimension` numbers, stored as Vec3 with z = 0 in 2D
  StringList,  // array of strings
  PointList,   // array of vectors
};

std::string_view type_name(ValueType type);

// A value read from the scene and checked against its key's type, range and choices.
struct Value {
  ValueType type = ValueType::Number;
  long long integer = 0;
  double number = 0.0;
  bool boolean = false;
  std::string string;
  Vec3 vector = Vec3::Zero();
  std::vector<std::string> strings;
  std::vector<Vec3> points;
};

// A scene: the fluid configuration and the rigid bodies (coupling).
struct Scene : SimConfig {
  coupling::BodiesConfig bodies;
};

// Where a setter writes: the configuration and, for a key of an array section
// ([[wall]], ...), the index of the entry (0 for plain sections).
struct Target {
  Scene& cfg;
  std::size_t index;
};
using Setter = void (*)(Target&, const Value&);

// A section: [name] (a table) or [[name]] (an array of tables). The top level is the
// section with the empty name.
struct SectionSpec {
  std::string_view name;
  bool array = false;
  std::size_t min_entries = 0;       // arrays: fewer entries is an error
  std::string_view discriminator;    // arrays: key whose value picks the variant ("type")
  std::string_view description;
  void (*resize)(Scene&, std::size_t) = nullptr;  // arrays: make room for the entries
};

struct KeySpec {
  std::string_view path;          // "dimension", "numerics.dx", "wall[].velocity"
  ValueType type = ValueType::Number;
  std::string_view default_text;  // as shown by describe_keys; "required" when required
  std::string_view unit;          // "" when dimensionless
  std::string_view description;
  bool required = false;
  std::optional<double> min{};    // numbers and integers
  bool min_exclusive = false;
  std::optional<double> max{};
  bool max_exclusive = false;
  std::vector<std::string_view> choices{};   // strings and string lists: allowed values
  std::vector<std::string_view> variants{};  // array sections with a discriminator: the
                                             // discriminator values this key applies to
                                             // (empty = all); `required` holds within them
  Setter set = nullptr;

  std::string_view section() const;  // "numerics", "wall", "" for top level
  std::string_view key() const;      // "dx", "velocity", "dimension"
};

const std::vector<SectionSpec>& sections();
const std::vector<KeySpec>& keys();

// Lookups; nullptr when absent.
const SectionSpec* find_section(std::string_view name);
const KeySpec* find_key(std::string_view section, std::string_view key);

// Human-readable constraint of a key ("> 0", ">= 1 and <= 3", "one of ...", "" if none).
std::string constraint_text(const KeySpec& spec);

}  // namespace sph_ale::scene

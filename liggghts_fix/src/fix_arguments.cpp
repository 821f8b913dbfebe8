#include "fix_arguments.hpp"

#include <cmath>
#include <cstdlib>
#include <map>

namespace liggghts_sph {

namespace {

struct Shortcut {
  const char* key;  // scene key it sets
  bool integer;
};

const std::map<std::string, Shortcut>& shortcuts() {
  static const std::map<std::string, Shortcut> m = {
      {"dx", {"numerics.dx", false}},       {"rho0", {"fluid.rho0", false}},
      {"c0", {"fluid.c0", false}},          {"cfl", {"numerics.cfl", false}},
      {"order", {"numerics.order", true}},  {"h_over_dx", {"numerics.h_over_dx", false}},
  };
  return m;
}

[[noreturn]] void fail(const std::string& msg) { throw FixArgumentError("fix sph/ale: " + msg); }

class Words {
 public:
  explicit Words(const std::vector<std::string>& w) : w_(w) {}
  bool done() const { return i_ >= w_.size(); }
  const std::string& next_keyword() { return w_[i_++]; }
  const std::string& value(const std::string& keyword, const char* what) {
    if (i_ >= w_.size()) fail("keyword '" + keyword + "' needs a value (" + what + ")");
    return w_[i_++];
  }
 private:
  const std::vector<std::string>& w_;
  std::size_t i_ = 0;
};

double number(const std::string& keyword, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    fail("keyword '" + keyword + "': '" + text + "' is not a finite number");
  return v;
}

long positive_integer(const std::string& keyword, const std::string& text, bool allow_zero) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0') fail("keyword '" + keyword + "': '" + text + "' is not an integer");
  if (v < 0 || (v == 0 && !allow_zero))
    fail("keyword '" + keyword + "': " + text + " must be " + (allow_zero ? ">= 0" : ">= 1"));
  return v;
}

}  // namespace

FixSettings parse_fix_arguments(const std::vector<std::string>& args) {
  FixSettings s;
  Words w(args);
  bool scene_given = false;
  while (!w.done()) {
    const std::string kw = w.next_keyword();
    if (kw == "scene") {
      if (scene_given) fail("keyword 'scene' given twice");
      scene_given = true;
      s.scene_file = w.value(kw, "a TOML scene file");
    } else if (kw == "set") {
      const std::string& kv = w.value(kw, "KEY=VALUE, e.g. numerics.cfl=0.4");
      if (kv.find('=') == std::string::npos || kv.front() == '=')
        fail("keyword 'set': '" + kv + "' is not KEY=VALUE (e.g. numerics.cfl=0.4)");
      s.overrides.push_back(kv);
    } else if (auto sc = shortcuts().find(kw); sc != shortcuts().end()) {
      const std::string& v = w.value(kw, sc->second.integer ? "an integer" : "a number");
      if (sc->second.integer) {
        s.overrides.push_back(std::string(sc->second.key) + "=" + std::to_string(positive_integer(kw, v, false)));
      } else {
        number(kw, v);  // the scene reader checks the range and names the key
        s.overrides.push_back(std::string(sc->second.key) + "=" + v);
      }
    } else if (kw == "block") {
      std::array<double, 6> b{};
      static const char* names[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
      for (int k = 0; k < 6; ++k) b[k] = number(kw, w.value(kw, names[k]));
      for (int d = 0; d < 3; ++d)
        if (!(b[2 * d + 1] > b[2 * d]))
          fail("keyword 'block': " + std::string(names[2 * d + 1]) + " must be greater than " +
               names[2 * d] + " (got " + std::to_string(b[2 * d]) + " " + std::to_string(b[2 * d + 1]) + ")");
      s.blocks.push_back(b);
    } else if (kw == "wall" || kw == "wall_flip") {
      s.walls.push_back({w.value(kw, "the ID of a fix mesh/surface"), kw == "wall_flip"});
    } else if (kw == "every") {
      s.every = positive_integer(kw, w.value(kw, "DEM steps per coupling"), false);
    } else if (kw == "out") {
      s.out_dir = w.value(kw, "an output directory");
      if (s.out_dir.empty()) fail("keyword 'out': empty directory name");
    } else if (kw == "output_every") {
      s.output_every = positive_integer(kw, w.value(kw, "DEM steps between frames"), true);
    } else {
      fail("unknown keyword '" + kw + "'; known: " + fix_keywords_help());
    }
  }
  for (std::size_t i = 0; i < s.walls.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (s.walls[i].mesh_id == s.walls[j].mesh_id) fail("mesh '" + s.walls[i].mesh_id + "' named twice as a wall");
  return s;
}

std::string fix_keywords_help() {
  return "scene FILE, set KEY=VALUE, dx, rho0, c0, cfl, order, h_over_dx, "
         "block xlo xhi ylo yhi zlo zhi, wall MESH-ID, wall_flip MESH-ID, every N (1), "
         "out DIR (sph_ale), output_every N (0 = scene output.interval)";
}

}  // namespace liggghts_sph

// Scene-file reader: the example scene, defaults, overrides, and one SceneError per kind of
// bad input, each naming the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "scene.hpp"
#include "scene_schema.hpp"

namespace fs = std::filesystem;
using sph_ale::Limiter;
using sph_ale::SimConfig;
using sph_ale::Vec3;
using sph_ale::WallSpec;
using sph_ale::scene::SceneError;

namespace {

const std::string kMinimal2D = R"(
[domain]
min = [0, 0]
max = [2, 1]

[numerics]
dx = 0.05

[[fluid_block]]
min = [0, 0]
max = [1, 0.5]
)";

const std::string kMinimal3D = R"(
dimension = 3
[domain]
min = [0, 0, 0]
max = [2, 1, 1]

[numerics]
dx = 0.05

[[fluid_block]]
min = [0, 0, 0]
max = [1, 0.5, 0.5]
)";

const std::string kBoxWall = R"(
[[wall]]
name = "tank"
type = "box"
min = [0, 0]
max = [2, 1]
)";

sph_ale::scene::Scene parse(const std::string& text, const std::vector<std::string>& overrides = {},
                const std::string& base_dir = ".") {
  return sph_ale::scene::parse_scene_string(text, overrides, base_dir, "scene.toml");
}

// The SceneError message of a bad scene; checks it is one line naming the source and
// containing every `needle`.
std::string expect_error(const std::string& text, const std::vector<std::string>& overrides,
                         std::initializer_list<std::string> needles,
                         const std::string& base_dir = ".") {
  try {
    parse(text, overrides, base_dir);
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_NE(msg.find("scene.toml"), std::string::npos) << msg;
    for (const std::string& n : needles) EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' not in: " << msg;
    return msg;
  }
  ADD_FAILURE() << "no SceneError for the scene:\n" << text;
  return {};
}

std::string vec_text(const Vec3& v) {
  std::ostringstream os;
  os << v.x() << "," << v.y() << "," << v.z();
  return os.str();
}

// Every field of a configuration, as text (to compare two configurations).
std::string dump(const SimConfig& c) {
  std::ostringstream os;
  os.precision(17);
  os << c.dimension << " " << vec_text(c.domain_min) << " " << vec_text(c.domain_max) << " "
     << c.rho0 << " " << c.c0 << " " << c.gamma << " " << vec_text(c.gravity) << " " << c.dx
     << " " << c.h_over_dx << " " << c.cfl << " " << c.force_cfl << " " << c.order << " "
     << static_cast<int>(c.limiter) << " " << c.t_end << " " << c.max_density_ratio << " "
     << c.threads << " " << c.out_dir << " " << c.output_interval << " " << c.write_vtk << " "
     << c.progress << "\n";
  for (const auto& b : c.blocks)
    os << "block " << vec_text(b.min) << " " << vec_text(b.max) << " " << vec_text(b.velocity)
       << " " << b.hydrostatic << "\n";
  for (const auto& w : c.walls) {
    os << "wall " << static_cast<int>(w.kind) << " " << w.name << " " << vec_text(w.min) << " "
       << vec_text(w.max) << " " << w.fluid_inside << " [";
    for (bool f : w.open_faces) os << f;
    os << "] [";
    for (const Vec3& p : w.points) os << vec_text(p) << ";";
    os << "] " << w.file << " " << w.scale << " " << vec_text(w.translate) << " "
       << vec_text(w.velocity) << "\n";
  }
  for (const auto& p : c.probes) os << "probe " << p.name << " " << vec_text(p.position) << "\n";
  os << "max_dt " << c.max_dt << " " << c.wall_min_pressure << "\n";
  return os.str();
}

std::string dump(const sph_ale::scene::Scene& s) {
  std::ostringstream os;
  os.precision(17);
  os << dump(static_cast<const SimConfig&>(s));
  for (const auto& b : s.bodies.bodies) {
    os << "body " << static_cast<int>(b.kind) << " " << b.name << " " << b.radius << " "
       << vec_text(b.size) << " " << b.file << " " << b.scale << " " << vec_text(b.translate)
       << " " << vec_text(b.position) << " " << b.angle_deg << " " << b.density << " " << b.mass
       << " " << vec_text(b.velocity) << " " << vec_text(b.angular_velocity) << " ["
       << b.locks.size() << "] " << b.restitution << " " << b.friction << " " << b.added_mass_coefficient
       << " " << b.release_time << " " << vec_text(b.stop_min) << " " << vec_text(b.stop_max) << "\n";
  }
  const auto& k = s.bodies.contact;
  os << "contact " << k.rest_speed << " " << k.iterations << " " << k.slop << "\n";
  return os.str();
}

// A scratch folder removed at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = fs::temp_directory_path() /
           ("sph_scene_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = path / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
};

const std::string kTetraStl = R"(solid tetra
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 0 1 0
 endloop
endfacet
facet normal 1 1 1
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 1
 endloop
endfacet
endsolid tetra
)";

std::string stl_scene(const std::string& file) {
  return kMinimal3D + "[[wall]]\ntype = \"stl\"\nfile = \"" + file + "\"\nscale = 0.5\ntranslate = [1, 0, 0]\n";
}

}  // namespace

// ---- good input -----------------------------------------------------------------------

TEST(Scene, DambreakExampleParses) {
  const fs::path example =
      fs::path(__FILE__).parent_path().parent_path().parent_path() / "examples/dambreak_2d/dambreak.toml";
  const SimConfig c = sph_ale::scene::load_scene(example.string());
  EXPECT_EQ(c.dimension, 2);
  EXPECT_EQ(c.domain_min, Vec3(-0.1, -0.1, 0.0));
  EXPECT_EQ(c.domain_max, Vec3(5.1, 3.1, 0.0));
  EXPECT_DOUBLE_EQ(c.rho0, 1000.0);
  EXPECT_DOUBLE_EQ(c.c0, 0.0);
  EXPECT_EQ(c.gravity, Vec3(0.0, -9.81, 0.0));
  EXPECT_DOUBLE_EQ(c.dx, 0.02);
  EXPECT_DOUBLE_EQ(c.t_end, 1.2);
  EXPECT_DOUBLE_EQ(c.output_interval, 0.05);
  ASSERT_EQ(c.blocks.size(), 1u);
  EXPECT_EQ(c.blocks[0].min, Vec3(0, 0, 0));
  EXPECT_EQ(c.blocks[0].max, Vec3(1, 2, 0));
  EXPECT_EQ(c.blocks[0].velocity, Vec3::Zero());
  EXPECT_TRUE(c.blocks[0].hydrostatic);
  ASSERT_EQ(c.walls.size(), 1u);
  EXPECT_EQ(c.walls[0].name, "tank");
  EXPECT_EQ(c.walls[0].kind, WallSpec::Kind::Box);
  EXPECT_EQ(c.walls[0].min, Vec3(0, 0, 0));
  EXPECT_EQ(c.walls[0].max, Vec3(5, 3, 0));
  EXPECT_TRUE(c.walls[0].fluid_inside);
  EXPECT_EQ(c.walls[0].open_faces, std::vector<bool>(6, false));
  EXPECT_TRUE(c.probes.empty());
  // not in the file: defaults
  EXPECT_DOUBLE_EQ(c.h_over_dx, 1.5);
  EXPECT_EQ(c.order, 2);
  EXPECT_EQ(c.limiter, Limiter::VanAlbada);
  EXPECT_EQ(c.out_dir, SimConfig{}.out_dir);
}

TEST(Scene, DefaultsFilled2D) {
  const SimConfig c = parse(kMinimal2D);
  const SimConfig d;
  EXPECT_EQ(c.dimension, 2);
  EXPECT_EQ(c.rho0, d.rho0);
  EXPECT_EQ(c.c0, 0.0);
  EXPECT_EQ(c.gamma, 7.0);
  EXPECT_EQ(c.gravity, Vec3(0, -9.81, 0));
  EXPECT_EQ(c.h_over_dx, 1.5);
  EXPECT_EQ(c.cfl, 0.6);
  EXPECT_EQ(c.force_cfl, 0.25);
  EXPECT_EQ(c.order, 2);
  EXPECT_EQ(c.limiter, Limiter::VanAlbada);
  EXPECT_EQ(c.t_end, 1.0);
  EXPECT_EQ(c.max_density_ratio, 0.2);
  EXPECT_EQ(c.threads, 0);
  EXPECT_EQ(c.output_interval, 0.05);
  EXPECT_TRUE(c.write_vtk);
  EXPECT_TRUE(c.progress);
  EXPECT_EQ(c.out_dir, d.out_dir);
  EXPECT_TRUE(c.walls.empty());
}

TEST(Scene, Defaults3DGravityAlongZ) {
  const SimConfig c = parse(kMinimal3D);
  EXPECT_EQ(c.dimension, 3);
  EXPECT_EQ(c.gravity, Vec3(0, 0, -9.81));
  EXPECT_EQ(c.blocks[0].max, Vec3(1, 0.5, 0.5));
  // an explicit gravity wins
  EXPECT_EQ(parse(kMinimal3D, {"fluid.gravity=[0,-1,0]"}).gravity, Vec3(0, -1, 0));
}

TEST(Scene, WallsProbesAndBlocks) {
  const SimConfig c = parse(kMinimal2D + R"(
[[fluid_block]]
min = [1.5, 0]
max = [2, 0.25]
velocity = [1, 0]
hydrostatic = false

[[wall]]
type = "box"
min = [0, 0]
max = [2, 1]
open_faces = ["+y"]
velocity = [0.5, 0]

[[wall]]
name = "wedge"
type = "polygon"
points = [[1, 0.6], [1.2, 0.8], [0.8, 0.8]]
fluid_inside = false

[[probe]]
name = "P1"
position = [2, 0.1]
)");
  ASSERT_EQ(c.blocks.size(), 2u);
  EXPECT_EQ(c.blocks[1].velocity, Vec3(1, 0, 0));
  EXPECT_FALSE(c.blocks[1].hydrostatic);
  ASSERT_EQ(c.walls.size(), 2u);
  EXPECT_EQ(c.walls[0].name, "wall0");
  EXPECT_EQ(c.walls[0].open_faces, std::vector<bool>({false, false, false, true, false, false}));
  EXPECT_EQ(c.walls[0].velocity, Vec3(0.5, 0, 0));
  EXPECT_EQ(c.walls[1].kind, WallSpec::Kind::Polygon);
  EXPECT_EQ(c.walls[1].name, "wedge");
  EXPECT_FALSE(c.walls[1].fluid_inside);
  ASSERT_EQ(c.walls[1].points.size(), 3u);
  EXPECT_EQ(c.walls[1].points[1], Vec3(1.2, 0.8, 0));
  ASSERT_EQ(c.probes.size(), 1u);
  EXPECT_EQ(c.probes[0].name, "P1");
  EXPECT_EQ(c.probes[0].position, Vec3(2, 0.1, 0));
}

TEST(Scene, IntegersAcceptedForNumbers) {
  const SimConfig c = parse(kMinimal2D, {"fluid.rho0=998", "numerics.t_end=2"});
  EXPECT_EQ(c.rho0, 998.0);
  EXPECT_EQ(c.t_end, 2.0);
  EXPECT_EQ(c.domain_max, Vec3(2, 1, 0));  // integer vector components
}

TEST(Scene, Overrides) {
  const SimConfig c =
      parse(kMinimal2D + kBoxWall,
            {"numerics.dx=0.01", "output.vtk=false", "fluid.gravity=[0,-9.81]",
             "wall.0.velocity=[1,0]", "numerics.limiter=minmod", "numerics.order = 1",
             "wall[0].name=\"box\"", "dimension=2"});
  EXPECT_EQ(c.dx, 0.01);
  EXPECT_FALSE(c.write_vtk);
  EXPECT_EQ(c.gravity, Vec3(0, -9.81, 0));
  EXPECT_EQ(c.walls[0].velocity, Vec3(1, 0, 0));
  EXPECT_EQ(c.walls[0].name, "box");
  EXPECT_EQ(c.limiter, Limiter::Minmod);
  EXPECT_EQ(c.order, 1);
  // a section absent from the file is created; index == count appends an entry
  const SimConfig d = parse(kMinimal2D, {"output.interval=0.1", "probe.0.name=p", "probe.0.position=[1,0.5]"});
  EXPECT_EQ(d.output_interval, 0.1);
  ASSERT_EQ(d.probes.size(), 1u);
  EXPECT_EQ(d.probes[0].position, Vec3(1, 0.5, 0));
}

TEST(Scene, EveryLimiterChoiceParses) {
  const auto* spec = sph_ale::scene::find_key("numerics", "limiter");
  ASSERT_NE(spec, nullptr);
  EXPECT_EQ(spec->choices.size(), 4u);
  for (std::string_view name : spec->choices) {
    Limiter expected;
    ASSERT_TRUE(sph_ale::parse_limiter(name, expected));
    EXPECT_EQ(parse(kMinimal2D, {"numerics.limiter=" + std::string(name)}).limiter, expected);
  }
}

// The default text of each key in the schema is what an absent key gives.
TEST(Scene, SchemaDefaultsMatchConfigDefaults) {
  const std::string base2d = kMinimal2D + kBoxWall + "[[probe]]\nname = \"p\"\nposition = [1, 0.5]\n";
  const std::string reference = dump(parse(base2d));
  TempDir dir;
  dir.write("tetra.stl", kTetraStl);
  const std::string base3d = kMinimal3D + "[[wall]]\ntype = \"stl\"\nfile = \"tetra.stl\"\n";
  const std::string reference3d = dump(parse(base3d, {}, dir.path.string()));
  const std::string base_body = base2d + "[[body]]\ntype = \"circle\"\nradius = 0.1\nposition = [1, 0.5]\ndensity = 500\n";
  const std::string reference_body = dump(parse(base_body));
  int checked = 0;
  for (const auto& k : sph_ale::scene::keys()) {
    const std::string_view d = k.default_text;
    if (k.section() == "body" && !k.required && d != "required" && d != "zero" && d.find('<') == std::string_view::npos &&
        (k.variants.empty() || std::find(k.variants.begin(), k.variants.end(), "circle") != k.variants.end())) {
      const std::string o = std::string(k.path).replace(std::string(k.path).find("[]"), 2, ".0") + "=" + std::string(d);
      SCOPED_TRACE(o);
      EXPECT_EQ(dump(parse(base_body, {o})), reference_body);
      ++checked;
      continue;
    }
    if (k.section() == "body") continue;  // stl/box-only body keys and required ones
    if (k.section() == "open_boundary") continue;  // every entry needs its required keys: below
    if (k.required || d == "zero" || d.find(" in ") != std::string_view::npos ||
        d.find('<') != std::string_view::npos)
      continue;  // not a TOML value
    std::string path(k.path);
    if (const auto b = path.find("[]"); b != std::string::npos) path.replace(b, 2, ".0");
    SCOPED_TRACE(path + "=" + std::string(d));
    const std::string o = path + "=" + std::string(d);
    if (k.variants.empty() || std::find(k.variants.begin(), k.variants.end(), "box") != k.variants.end())
      EXPECT_EQ(dump(parse(base2d, {o})), reference);
    else  // stl-only keys
      EXPECT_EQ(dump(parse(base3d, {o}, dir.path.string())), reference3d);
    ++checked;
  }
  EXPECT_GE(checked, 18);
  // the documented non-TOML defaults
  EXPECT_EQ(parse(kMinimal3D).gravity, Vec3(0, 0, -9.81));
  EXPECT_EQ(parse(kMinimal2D).gravity, Vec3(0, -9.81, 0));
  EXPECT_EQ(parse(kMinimal2D + kBoxWall, {"wall.0.name=\"wall0\""}).walls[0].name, "wall0");
}

// [[open_boundary]]: keys, the documented defaults (name open<i>, an inflow's level = the
// top of its rectangle along -g) and the checks of validate().
TEST(Scene, OpenBoundaryKeysAndDefaults) {
  const std::string inflow =
      "[[open_boundary]]\ntype = \"inflow\"\nmin = [0, 0]\nmax = [0, 0.4]\nnormal = \"+x\"\nspeed = 0.5\n";
  const std::string outflow =
      "[[open_boundary]]\nname = \"out\"\ntype = \"outflow\"\nmin = [1.5, 0]\nmax = [1.5, 0.9]\nnormal = \"-x\"\nlevel = 0.4\n";
  const SimConfig c = parse(kMinimal2D + inflow + outflow);
  ASSERT_EQ(c.open_boundaries.size(), 2u);
  const auto& in = c.open_boundaries[0];
  const auto& out = c.open_boundaries[1];
  EXPECT_EQ(in.kind, sph_ale::OpenBoundarySpec::Kind::Inflow);
  EXPECT_EQ(in.name, "open0");
  EXPECT_EQ(in.axis, 0);
  EXPECT_EQ(in.side, 1.0);
  EXPECT_EQ(in.speed, 0.5);
  EXPECT_DOUBLE_EQ(in.level, 0.4);  // default: the top
  EXPECT_EQ(out.kind, sph_ale::OpenBoundarySpec::Kind::Outflow);
  EXPECT_EQ(out.side, -1.0);
  EXPECT_EQ(out.level, 0.4);
  EXPECT_EQ(out.normal(), Vec3(-1, 0, 0));
  // an explicit inflow level is kept
  EXPECT_EQ(parse(kMinimal2D + inflow, {"open_boundary.0.level=0.3"}).open_boundaries[0].level, 0.3);
  // checks: each names the key
  auto message = [&](const std::string& text, const std::vector<std::string>& sets = {}) {
    try {
      parse(text, sets);
    } catch (const sph_ale::scene::SceneError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(kMinimal2D + inflow, {"open_boundary.0.max=[0.1,0.4]"}).find("open_boundary[0].max"), std::string::npos);
  EXPECT_NE(message(kMinimal2D + inflow, {"open_boundary.0.speed=0"}).find("open_boundary.0.speed"), std::string::npos);
  EXPECT_NE(message(kMinimal2D + outflow, {"open_boundary.0.normal=\"+z\""}).find("open_boundary[0].normal"), std::string::npos);
  EXPECT_NE(message(kMinimal2D + outflow + outflow).find("duplicate name"), std::string::npos);
  EXPECT_NE(message(kMinimal2D + kBoxWall + inflow, {"wall.0.name=\"open0\""}).find("duplicate name"), std::string::npos);
}

TEST(Scene, StlPathRelativeToSceneFile) {
  TempDir dir;
  fs::create_directories(dir.path / "meshes");
  dir.write("meshes/tetra.stl", kTetraStl);
  const fs::path scene = dir.write("scene.toml", stl_scene("meshes/tetra.stl"));
  const SimConfig c = sph_ale::scene::load_scene(scene.string());
  ASSERT_EQ(c.walls.size(), 1u);
  EXPECT_EQ(c.walls[0].kind, WallSpec::Kind::Stl);
  EXPECT_TRUE(fs::path(c.walls[0].file).is_absolute());
  EXPECT_TRUE(fs::equivalent(c.walls[0].file, dir.path / "meshes/tetra.stl"));
  EXPECT_EQ(c.walls[0].scale, 0.5);
  EXPECT_EQ(c.walls[0].translate, Vec3(1, 0, 0));
}

TEST(Scene, DescribeKeysListsEveryKey) {
  const std::string help = sph_ale::scene::describe_keys();
  for (const auto& k : sph_ale::scene::keys()) {
    EXPECT_NE(help.find(std::string(k.key())), std::string::npos) << k.path;
    EXPECT_NE(help.find(std::string(k.description)), std::string::npos) << k.path;
  }
  for (const auto& s : sph_ale::scene::sections()) {
    if (s.name.empty()) continue;
    EXPECT_NE(help.find((s.array ? "[[" : "[") + std::string(s.name)), std::string::npos) << s.name;
  }
  EXPECT_NE(help.find("kg/m^3"), std::string::npos);
  EXPECT_NE(help.find("\"vanalbada\""), std::string::npos);
}

// ---- bad input ------------------------------------------------------------------------

TEST(SceneErrors, UnknownKeySuggestsTheRightOne) {
  const std::string msg = expect_error(kMinimal2D + "[output]\nintervall = 0.1\n", {},
                                       {"unknown key 'output.intervall'", "output.interval"});
  EXPECT_NE(msg.find("scene.toml:"), std::string::npos);  // with line:column
  expect_error("dimesion = 2\n" + kMinimal2D, {}, {"dimesion", "'dimension'"});
  expect_error(kMinimal2D + "[numerical]\ndx = 1\n", {}, {"numerical", "[numerics]"});
  expect_error(kMinimal2D + "[fluid]\ndx = 0.1\n", {}, {"fluid.dx", "numerics.dx"});
  expect_error(kMinimal2D + kBoxWall + "velocty = [1, 0]\n", {}, {"wall[0].velocty", "wall[0].velocity"});
}

TEST(SceneErrors, WrongType) {
  expect_error(kMinimal2D, {"numerics.dx=\"abc\""}, {"numerics.dx", "expected a number", "string \"abc\""});
  expect_error(kMinimal2D, {"output.vtk=1"}, {"output.vtk", "integer 1"});
  expect_error(kMinimal2D, {"numerics.order=1.5"}, {"numerics.order", "integer"});
  expect_error(kMinimal2D, {"wall.0.type=3"}, {"wall[0].type", "expected a string, got integer 3"});
  expect_error("domain = 3\n" + kMinimal2D.substr(kMinimal2D.find("[numerics]")), {}, {"domain", "table"});
  expect_error(kMinimal2D + "[wall]\ntype = \"box\"\n", {}, {"wall", "[[wall]]"});
  expect_error(kMinimal2D, {"fluid.gravity=[0, \"down\"]"}, {"fluid.gravity", "component 1"});
  expect_error(kMinimal2D, {"fluid.rho0=nan"}, {"fluid.rho0", "finite"});
}

TEST(SceneErrors, DxNotPositiveOrMissing) {
  expect_error(kMinimal2D, {"numerics.dx=0"}, {"numerics.dx", "> 0"});
  expect_error(kMinimal2D, {"numerics.dx=-0.01"}, {"numerics.dx", "-0.01"});
  std::string no_dx = kMinimal2D;
  no_dx.erase(no_dx.find("dx = 0.05"), 9);
  expect_error(no_dx, {}, {"numerics.dx", "required"});
}

TEST(SceneErrors, OutOfRange) {
  expect_error(kMinimal2D, {"numerics.h_over_dx=4"}, {"numerics.h_over_dx", "<= 3"});
  expect_error(kMinimal2D, {"fluid.gamma=1"}, {"fluid.gamma", "> 1"});
  expect_error(kMinimal2D, {"dimension=4"}, {"dimension", "2 or 3"});
  expect_error(kMinimal2D, {"numerics.threads=-1"}, {"numerics.threads", ">= 0"});
  expect_error(kMinimal2D, {"fluid.c0=-1"}, {"fluid.c0"});
}

TEST(SceneErrors, FluidOutsideDomain) {
  expect_error(kMinimal2D, {"fluid_block.0.max=[2.5,0.5]"},
               {"fluid_block[0] extends outside the domain", "fluid_block[0].max.x = 2.5", "domain.max.x = 2.0"});
  expect_error(kMinimal2D, {"fluid_block.0.min=[0,-1]"}, {"fluid_block[0]", "min.y", "domain.min.y"});
  expect_error(kMinimal2D, {"fluid_block.0.max=[1,0]"}, {"fluid_block[0]", "max.y"});
  expect_error(kMinimal2D, {"fluid_block.1.min=[0.5,0]", "fluid_block.1.max=[1.5,0.5]"},
               {"fluid_block[1]", "overlaps fluid_block[0]"});
  expect_error(kMinimal2D, {"fluid_block.0.max=[1,0.01]"}, {"fluid_block[0]", "thinner than numerics.dx"});
  std::string no_block = kMinimal2D.substr(0, kMinimal2D.find("[[fluid_block]]"));
  expect_error(no_block, {}, {"[[fluid_block]]", "required"});
  expect_error(kMinimal2D, {"domain.max=[0,1]"}, {"domain.max", "max.x"});
}

TEST(SceneErrors, StlFileMissingOrMalformed) {
  TempDir dir;
  expect_error(stl_scene("missing.stl"), {}, {"wall[0].file", "missing.stl", "not found"}, dir.path.string());
  dir.write("bad.stl", "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0\nendsolid\n");
  expect_error(stl_scene("bad.stl"), {}, {"wall[0].file", "bad.stl"}, dir.path.string());
  // a missing file named with load_scene
  const fs::path scene = dir.write("scene.toml", stl_scene("nope/tetra.stl"));
  try {
    sph_ale::scene::load_scene(scene.string());
    ADD_FAILURE() << "no SceneError";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("nope/tetra.stl"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(scene.string()), std::string::npos) << e.what();
  }
  expect_error(kMinimal2D + "[[wall]]\ntype = \"stl\"\n", {}, {"wall[0].file", "required"});
}

TEST(SceneErrors, BadVectorLength) {
  expect_error(kMinimal2D, {"fluid.gravity=[0,0,-9.81]"}, {"fluid.gravity", "2 numbers", "3 components"});
  expect_error(kMinimal2D, {"dimension=3"}, {"domain.min", "3 numbers"});
  expect_error(kMinimal3D, {"wall.0.type=box", "wall.0.min=[0,0]", "wall.0.max=[1,1,1]"},
               {"wall[0].min", "3 numbers"});
  expect_error(kMinimal2D, {"fluid.gravity=-9.81"}, {"fluid.gravity", "vector"});
}

TEST(SceneErrors, UnknownLimiter) {
  expect_error(kMinimal2D, {"numerics.limiter=superbee"}, {"numerics.limiter", "superbee", "vanalbada"});
  expect_error(kMinimal2D, {"numerics.limiter=vanler"}, {"numerics.limiter", "did you mean \"vanleer\""});
}

TEST(SceneErrors, BadOverrideSyntax) {
  expect_error(kMinimal2D, {"numerics.dx"}, {"numerics.dx", "KEY=VALUE"});
  expect_error(kMinimal2D, {"=1"}, {"override '=1'"});
  expect_error(kMinimal2D, {"numerics.dx="}, {"numerics.dx", "not a TOML value"});
  expect_error(kMinimal2D, {"numerics.dx=1 2"}, {"numerics.dx"});
  expect_error(kMinimal2D, {"numerics..dx=1"}, {"numerics..dx", "malformed"});
  expect_error(kMinimal2D, {"numerics=1"}, {"numerics", "section"});
  expect_error(kMinimal2D + kBoxWall, {"wall.velocity=[1,0]"}, {"wall", "index", "wall.0.velocity"});
  expect_error(kMinimal2D + kBoxWall, {"wall.5.velocity=[1,0]"}, {"wall.5.velocity", "1 [[wall]]"});
  expect_error(kMinimal2D, {"fluid.rho0=1\nfluid.c0 = 3"}, {"fluid.rho0"});
}

TEST(SceneErrors, OverrideOfUnknownKey) {
  expect_error(kMinimal2D, {"numerics.dxx=0.01"}, {"unknown key 'numerics.dxx'", "'numerics.dx'"});
  expect_error(kMinimal2D, {"numeric.dx=0.01"}, {"unknown key 'numeric.dx'", "'numerics.dx'"});
  expect_error(kMinimal2D + kBoxWall, {"wall.0.colour=1"}, {"wall[0].colour"});
  expect_error(kMinimal2D, {"speed=3"}, {"speed"});
}

TEST(SceneErrors, OverrideValueErrorNamesTheOverride) {
  expect_error(kMinimal2D, {"numerics.cfl=-1"}, {"override 'numerics.cfl=-1'", "numerics.cfl", "> 0"});
}

TEST(SceneErrors, Walls) {
  expect_error(kMinimal2D + kBoxWall + kBoxWall, {}, {"wall[1].name", "duplicate", "tank"});
  expect_error(kMinimal2D + kBoxWall, {"wall.0.name=\"my tank\""}, {"wall[0].name", "invalid"});
  expect_error(kMinimal2D + kBoxWall, {"wall.0.type=cylinder"}, {"wall[0].type", "cylinder"});
  expect_error(kMinimal2D + kBoxWall, {"wall.0.points=[[0,0],[1,0],[0,1]]"}, {"wall[0].points", "\"polygon\""});
  expect_error(kMinimal2D + kBoxWall, {"wall.0.open_faces=[\"+z\"]"}, {"wall[0].open_faces", "2D"});
  expect_error(kMinimal2D + kBoxWall, {"wall.0.open_faces=[\"top\"]"}, {"wall[0].open_faces", "top"});
  expect_error(kMinimal2D + kBoxWall, {"wall.0.max=[0,1]"}, {"wall[0].max", "max.x"});
  expect_error(kMinimal2D + "[[wall]]\nname = \"w\"\n", {}, {"wall[0].type", "required"});
  expect_error(kMinimal2D + "[[wall]]\ntype = \"box\"\nmin = [0, 0]\n", {}, {"wall[0].max", "required", "box"});
  const std::string poly = kMinimal2D + "[[wall]]\ntype = \"polygon\"\n";
  expect_error(poly + "points = [[0,0],[1,0]]\n", {}, {"wall[0].points", "at least 3"});
  expect_error(poly + "points = [[0,0],[1,0],[1,0],[0,1]]\n", {}, {"wall[0].points", "repeats"});
  expect_error(poly + "points = [[0,0],[1,0],[0,1],[0,0]]\n", {}, {"wall[0].points", "first point"});
  expect_error(poly + "points = [[0,0],[1,0],[2,0]]\n", {}, {"wall[0].points", "zero area"});
  expect_error(poly + "points = [[0,0],[1,0,0],[0,1]]\n", {}, {"wall[0].points[1]", "2 numbers"});
  expect_error(kMinimal3D + "[[wall]]\ntype = \"polygon\"\npoints = [[0,0,0],[1,0,0],[0,1,0]]\n", {},
               {"wall[0].type", "2D only"});
  expect_error(kMinimal2D + "[[wall]]\ntype = \"stl\"\nfile = \"x.stl\"\n", {}, {"wall[0].type", "3D only"});
}

TEST(SceneErrors, Probes) {
  const std::string probe = "[[probe]]\nname = \"p\"\nposition = [1, 0.5]\n";
  expect_error(kMinimal2D + probe + probe, {}, {"probe[1].name", "duplicate"});
  expect_error(kMinimal2D + probe, {"probe.0.position=[3,0.5]"}, {"probe[0]", "outside the domain"});
  expect_error(kMinimal2D + "[[probe]]\nposition = [1, 0.5]\n", {}, {"probe[0].name", "required"});
}

TEST(SceneErrors, MalformedTomlReportsLineAndColumn) {
  expect_error(kMinimal2D + "[output]\ninterval = = 3\n", {}, {"scene.toml:13:12:", "TOML syntax error"});
}

TEST(SceneErrors, MissingSceneFile) {
  try {
    sph_ale::scene::load_scene("/nonexistent/dir/scene.toml");
    ADD_FAILURE() << "no SceneError";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/scene.toml"), std::string::npos) << e.what();
  }
}

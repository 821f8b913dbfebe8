// The scene-file schema table and the help text generated from it.
#include "scene_schema.hpp"

#include <algorithm>
#include <sstream>

#include "scene.hpp"

// The tables below use designated initializers and leave unnamed fields at their defaults,
// which GCC 12 reports under -Wextra.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace sph_ale::scene {

std::string_view type_name(ValueType type) {
  switch (type) {
    case ValueType::Integer: return "integer";
    case ValueType::Number: return "number";
    case ValueType::Boolean: return "boolean";
    case ValueType::String: return "string";
    case ValueType::Vector: return "vector";
    case ValueType::StringList: return "string list";
    case ValueType::PointList: return "point list";
  }
  return "?";
}

std::string_view KeySpec::section() const {
  const auto dot = path.rfind('.');
  if (dot == std::string_view::npos) return {};
  std::string_view s = path.substr(0, dot);
  if (s.ends_with("[]")) s.remove_suffix(2);
  return s;
}

std::string_view KeySpec::key() const {
  const auto dot = path.rfind('.');
  return dot == std::string_view::npos ? path : path.substr(dot + 1);
}

const std::vector<SectionSpec>& sections() {
  static const std::vector<SectionSpec> table = {
      {.name = "", .description = "top level"},
      {.name = "domain",
       .description = "simulation box; a particle leaving it stops the run"},
      {.name = "fluid", .description = "fluid properties (Tait equation of state)"},
      {.name = "numerics", .description = "discretisation and time stepping"},
      {.name = "output", .description = "what is written to the output directory"},
      {.name = "fluid_block",
       .array = true,
       .description = "zero or more (a scene without fluid needs bodies); a block filled with "
                      "particles on a lattice of spacing dx, less those inside an obstacle (a wall "
                      "with fluid_inside = false) or within dx/4 of it",
       .resize = [](Scene& c, std::size_t n) { c.blocks.resize(n); }},
      {.name = "wall",
       .array = true,
       .discriminator = "type",
       .description = "zero or more; a wall made of surface elements (normals into the fluid)",
       .resize = [](Scene& c, std::size_t n) { c.walls.resize(n); }},
      {.name = "body",
       .array = true,
       .discriminator = "type",
       .description = "zero or more; a rigid body moved by gravity, the fluid and contacts",
       .resize = [](Scene& c, std::size_t n) { c.bodies.bodies.resize(n); }},
      {.name = "contact", .description = "hard-sphere (impulse) contacts between bodies and walls"},
      {.name = "open_boundary",
       .array = true,
       .discriminator = "type",
       .description = "zero or more; an inflow or outflow: a flat axis-aligned rectangle (segment "
                      "in 2D) of surface elements; particles are created at an inflow and removed "
                      "behind an outflow",
       .resize = [](Scene& c, std::size_t n) { c.open_boundaries.resize(n); }},
      {.name = "probe",
       .array = true,
       .description = "zero or more; pressure sampled at a point",
       .resize = [](Scene& c, std::size_t n) { c.probes.resize(n); }},
  };
  return table;
}

const std::vector<KeySpec>& keys() {
  using T = ValueType;
  static const std::vector<KeySpec> table = {
      // top level
      {.path = "dimension", .type = T::Integer, .default_text = "2",
       .description = "spatial dimension (sets the length of every vector)",
       .min = 2, .max = 3,
       .set = [](Target& t, const Value& v) { t.cfg.dimension = static_cast<int>(v.integer); }},

      // [domain]
      {.path = "domain.min", .type = T::Vector, .default_text = "required", .unit = "m",
       .description = "lower corner", .required = true,
       .set = [](Target& t, const Value& v) { t.cfg.domain_min = v.vector; }},
      {.path = "domain.max", .type = T::Vector, .default_text = "required", .unit = "m",
       .description = "upper corner (greater than min in every component)", .required = true,
       .set = [](Target& t, const Value& v) { t.cfg.domain_max = v.vector; }},

      // [fluid]
      {.path = "fluid.rho0", .type = T::Number, .default_text = "1000", .unit = "kg/m^3",
       .description = "reference density", .min = 0.0, .min_exclusive = true,
       .set = [](Target& t, const Value& v) { t.cfg.rho0 = v.number; }},
      {.path = "fluid.c0", .type = T::Number, .default_text = "0", .unit = "m/s",
       .description = "numerical speed of sound; 0 = automatic, 20 sqrt(g H_max) of the "
                      "fluid blocks",
       .min = 0.0,
       .set = [](Target& t, const Value& v) { t.cfg.c0 = v.number; }},
      {.path = "fluid.gamma", .type = T::Number, .default_text = "7",
       .description = "Tait exponent", .min = 1.0, .min_exclusive = true,
       .set = [](Target& t, const Value& v) { t.cfg.gamma = v.number; }},
      {.path = "fluid.gravity", .type = T::Vector,
       .default_text = "[0, -9.81]", .unit = "m/s^2",
       .description = "gravitational acceleration (default [0, 0, -9.81] in 3D)",
       .set = [](Target& t, const Value& v) { t.cfg.gravity = v.vector; }},

      // [numerics]
      {.path = "numerics.dx", .type = T::Number, .default_text = "required", .unit = "m",
       .description = "initial particle spacing (also the surface-element size)",
       .required = true, .min = 0.0, .min_exclusive = true,
       .set = [](Target& t, const Value& v) { t.cfg.dx = v.number; }},
      {.path = "numerics.h_over_dx", .type = T::Number, .default_text = "1.5",
       .description = "smoothing length over dx (kernel support 2h)", .min = 1.0, .max = 3.0,
       .set = [](Target& t, const Value& v) { t.cfg.h_over_dx = v.number; }},
      {.path = "numerics.cfl", .type = T::Number, .default_text = "0.6",
       .description = "acoustic CFL number on h / (c + |u|)", .min = 0.0,
       .min_exclusive = true,
       .set = [](Target& t, const Value& v) { t.cfg.cfl = v.number; }},
      {.path = "numerics.force_cfl", .type = T::Number, .default_text = "0.25",
       .description = "body-force limit dt <= force_cfl sqrt(h / |a|)", .min = 0.0,
       .min_exclusive = true,
       .set = [](Target& t, const Value& v) { t.cfg.force_cfl = v.number; }},
      {.path = "numerics.neighbour_skin", .type = T::Number, .default_text = "0.1",
       .description = "skin of the candidate pairs, in kernel supports: the grid is rebuilt once a "
                      "particle has moved skin / 2 (0 = every stage); only the order of the sums "
                      "depends on it",
       .min = 0.0, .max = 1.0,
       .set = [](Target& t, const Value& v) { t.cfg.neighbour_skin = v.number; }},
      {.path = "numerics.wall_damping_limit", .type = T::Number, .default_text = "0",
       .description = "cap C on lambda dt of the walls' acoustic term rho c (u_w - u).n "
                      "(lambda = 2 c sum_b s_b W_b |T^-1|): scaled by min(1, C / (lambda cfl h / c0)); "
                      "0 = off; 1 raises the stable cfl from 1.0 to 1.3 (dam break)",
       .min = 0.0,
       .set = [](Target& t, const Value& v) { t.cfg.wall_damping_limit = v.number; }},
      {.path = "numerics.order", .type = T::Integer, .default_text = "2",
       .description = "spatial order: 1 = first order, 2 = MUSCL reconstruction", .min = 1,
       .max = 2,
       .set = [](Target& t, const Value& v) { t.cfg.order = static_cast<int>(v.integer); }},
      {.path = "numerics.limiter", .type = T::String, .default_text = "\"vanalbada\"",
       .description = "MUSCL slope limiter",
       .choices = {"none", "minmod", "vanleer", "vanalbada"},
       .set = [](Target& t, const Value& v) { parse_limiter(v.string, t.cfg.limiter); }},
      {.path = "numerics.t_end", .type = T::Number, .default_text = "1.0", .unit = "s",
       .description = "simulated time at which the run stops", .min = 0.0,
       .min_exclusive = true,
       .set = [](Target& t, const Value& v) { t.cfg.t_end = v.number; }},
      {.path = "numerics.max_density_ratio", .type = T::Number, .default_text = "0.2",
       .description = "|rho/rho0 - 1| above this is reported as a blow-up", .min = 0.0,
       .min_exclusive = true,
       .set = [](Target& t, const Value& v) { t.cfg.max_density_ratio = v.number; }},
      {.path = "numerics.wall_renormalisation", .type = T::Boolean, .default_text = "true",
       .description = "near walls, renormalise the pressure force so linear pressure fields "
                      "balance exactly (not exactly momentum-conservative near walls)",
       .set = [](Target& t, const Value& v) { t.cfg.wall_renormalisation = v.boolean; }},
      {.path = "numerics.free_surface_images", .type = T::Boolean, .default_text = "true",
       .description = "with the renormalisation: mirror images of the neighbours also at single "
                      "flat static walls within a kernel support of the free surface (tanks at "
                      "rest; see docs/validation.md for what it changes)",
       .set = [](Target& t, const Value& v) { t.cfg.free_surface_images = v.boolean; }},
      {.path = "numerics.film_pressure", .type = T::Boolean, .default_text = "true",
       .description = "dry body elements facing another solid within a kernel support carry "
                      "the pressure of the fluid around them (unresolved film; a force between "
                      "the two solids)",
       .set = [](Target& t, const Value& v) { t.cfg.film_pressure = v.boolean; }},
      {.path = "numerics.dry_body_elements", .type = T::Boolean, .default_text = "true",
       .description = "a body's surface elements take part in the boundary terms only where "
                      "fluid particles stand in front of them within 0.75-1.25 dx (faded); false: "
                      "every element within a particle's kernel support acts as a wall in contact",
       .set = [](Target& t, const Value& v) { t.cfg.dry_body_elements = v.boolean; }},
      {.path = "numerics.wall_gap_closure", .type = T::Number, .default_text = "0",
       .description = "coefficient kappa of the wall gap closure: fluid particles of the first "
                      "row that sit farther than dx/2 from a wall move towards it at up to kappa c0 "
                      "(ALE transport velocity); 0 = off", .min = 0.0,
       .set = [](Target& t, const Value& v) { t.cfg.wall_gap_closure = v.number; }},
      {.path = "numerics.particle_shifting", .type = T::Number, .default_text = "0",
       .description = "coefficient A of the particle shifting after each step, dr = -A h^2 grad C "
                      "(kernel-sum gradient, walls included), at most 0.05 h per step, none within a "
                      "kernel support of the free surface; mass and momentum unchanged; 0 = off "
                      "(docs/bodies.md: what it changes)", .min = 0.0,
       .set = [](Target& t, const Value& v) { t.cfg.particle_shifting = v.number; }},
      {.path = "numerics.constant_mass", .type = T::Boolean, .default_text = "false",
       .description = "keep every particle's mass: the Riemann interface velocity changes the "
                      "particle volumes instead (Zhang, Hu & Adams 2017); false = the ALE mass "
                      "fluxes of Vila 1999; not with numerics.wall_gap_closure",
       .set = [](Target& t, const Value& v) { t.cfg.constant_mass = v.boolean; }},
      {.path = "numerics.wall_min_pressure", .type = T::Number, .default_text = "-1e30", .unit = "Pa",
       .description = "lower bound of the wall pressure P* (walls do not pull below it); "
                      "-1e30 = off",
       .set = [](Target& t, const Value& v) { t.cfg.wall_min_pressure = v.number; }},
      {.path = "numerics.max_dt", .type = T::Number, .default_text = "0", .unit = "s",
       .description = "upper bound of the time step, 0 = none; required in scenes without fluid", .min = 0.0,
       .set = [](Target& t, const Value& v) { t.cfg.max_dt = v.number; }},
      {.path = "numerics.threads", .type = T::Integer, .default_text = "0",
       .description = "OpenMP threads; 0 = the OpenMP default", .min = 0,
       .set = [](Target& t, const Value& v) { t.cfg.threads = static_cast<int>(v.integer); }},

      // [output]
      {.path = "output.interval", .type = T::Number, .default_text = "0.05", .unit = "s",
       .description = "simulated time between VTK frames and CSV rows", .min = 0.0,
       .min_exclusive = true,
       .set = [](Target& t, const Value& v) { t.cfg.output_interval = v.number; }},
      {.path = "output.vtk", .type = T::Boolean, .default_text = "true",
       .description = "write VTK XML time series (.pvd, .vtu, .vtp)",
       .set = [](Target& t, const Value& v) { t.cfg.write_vtk = v.boolean; }},
      {.path = "output.progress", .type = T::Boolean, .default_text = "true",
       .description = "print a progress line with simulated time and ETA",
       .set = [](Target& t, const Value& v) { t.cfg.progress = v.boolean; }},

      // [[fluid_block]]
      {.path = "fluid_block[].min", .type = T::Vector, .default_text = "required", .unit = "m",
       .description = "lower corner (inside the domain)", .required = true,
       .set = [](Target& t, const Value& v) { t.cfg.blocks[t.index].min = v.vector; }},
      {.path = "fluid_block[].max", .type = T::Vector, .default_text = "required", .unit = "m",
       .description = "upper corner (inside the domain, greater than min)", .required = true,
       .set = [](Target& t, const Value& v) { t.cfg.blocks[t.index].max = v.vector; }},
      {.path = "fluid_block[].velocity", .type = T::Vector, .default_text = "zero",
       .unit = "m/s", .description = "initial velocity",
       .set = [](Target& t, const Value& v) { t.cfg.blocks[t.index].velocity = v.vector; }},
      {.path = "fluid_block[].hydrostatic", .type = T::Boolean, .default_text = "true",
       .description = "start from the hydrostatic pressure below the block's top (along -g)",
       .set = [](Target& t, const Value& v) { t.cfg.blocks[t.index].hydrostatic = v.boolean; }},

      // [[wall]]
      {.path = "wall[].type", .type = T::String, .default_text = "required",
       .description = "shape: box (2D/3D), polygon (2D), stl triangle mesh (3D)",
       .required = true, .choices = {"box", "polygon", "stl"},
       .set = [](Target& t, const Value& v) {
         auto& w = t.cfg.walls[t.index];
         w.kind = v.string == "polygon" ? WallSpec::Kind::Polygon
                  : v.string == "stl"   ? WallSpec::Kind::Stl
                                        : WallSpec::Kind::Box;
       }},
      {.path = "wall[].name", .type = T::String, .default_text = "\"wall<i>\"",
       .description = "unique name used in the output (letters, digits, _ - .)",
       .set = [](Target& t, const Value& v) { t.cfg.walls[t.index].name = v.string; }},
      {.path = "wall[].min", .type = T::Vector, .default_text = "required", .unit = "m",
       .description = "box: lower corner", .required = true, .variants = {"box"},
       .set = [](Target& t, const Value& v) { t.cfg.walls[t.index].min = v.vector; }},
      {.path = "wall[].max", .type = T::Vector, .default_text = "required", .unit = "m",
       .description = "box: upper corner (greater than min)", .required = true,
       .variants = {"box"},
       .set = [](Target& t, const Value& v) { t.cfg.walls[t.index].max = v.vector; }},
      {.path = "wall[].fluid_inside", .type = T::Boolean, .default_text = "true",
       .description = "box, polygon: fluid inside (a tank) or outside (an obstacle)",
       .variants = {"box", "polygon"},
       .set = [](Target& t, const Value& v) { t.cfg.walls[t.index].fluid_inside = v.boolean; }},
      {.path = "wall[].open_faces", .type = T::StringList, .default_text = "[]",
       .description = "box: faces left without surface elements (z faces in 3D only)",
       .choices = {"-x", "+x", "-y", "+y", "-z", "+z"}, .variants = {"box"},
       .set = [](Target& t, const Value& v) {
         static constexpr std::string_view faces[6] = {"-x", "+x", "-y", "+y", "-z", "+z"};
         auto& open = t.cfg.walls[t.index].open_faces;
         open.assign(6, false);
         for (const std::string& s : v.strings)
           for (int f = 0; f < 6; ++f)
             if (s == faces[f]) open[f] = true;
       }},
      {.path = "wall[].points", .type = T::PointList, .default_text = "required", .unit = "m",
       .description = "polygon: vertices [[x, y], ...], at least 3, no repeated neighbours",
       .required = true, .variants = {"polygon"},
       .set = [](Target& t, const Value& v) { t.cfg.walls[t.index].points = v.points; }},
      {.path = "wall[].file", .type = T::String, .default_text = "required",
       .description = "stl: STL file (ASCII or binary), relative to the scene file's folder",
       .required = true, .variants = {"stl"},
       .set = [](Target& t, const Value& v) { t.cfg.walls[t.index].file = v.string; }},
      {.path = "wall[].scale", .type = T::Number, .default_text = "1.0",
       .description = "stl: scale factor applied to the vertices", .min = 0.0,
       .min_exclusive = true, .variants = {"stl"},
       .set = [](Target& t, const Value& v) { t.cfg.walls[t.index].scale = v.number; }},
      {.path = "wall[].translate", .type = T::Vector, .default_text = "zero", .unit = "m",
       .description = "stl: translation applied after scaling", .variants = {"stl"},
       .set = [](Target& t, const Value& v) { t.cfg.walls[t.index].translate = v.vector; }},
      {.path = "wall[].velocity", .type = T::Vector, .default_text = "zero", .unit = "m/s",
       .description = "prescribed translation velocity of the wall",
       .set = [](Target& t, const Value& v) { t.cfg.walls[t.index].velocity = v.vector; }},

      // [[open_boundary]]
      {.path = "open_boundary[].type", .type = T::String, .default_text = "required",
       .description = "inflow (imposed normal velocity, particles created) or outflow (imposed "
                      "hydrostatic pressure, particles removed)",
       .required = true, .choices = {"inflow", "outflow"},
       .set = [](Target& t, const Value& v) {
         t.cfg.open_boundaries[t.index].kind =
             v.string == "outflow" ? OpenBoundarySpec::Kind::Outflow : OpenBoundarySpec::Kind::Inflow;
       }},
      {.path = "open_boundary[].name", .type = T::String, .default_text = "\"open<i>\"",
       .description = "unique name (also unique among walls and bodies) used in the output",
       .set = [](Target& t, const Value& v) { t.cfg.open_boundaries[t.index].name = v.string; }},
      {.path = "open_boundary[].min", .type = T::Vector, .default_text = "required", .unit = "m",
       .description = "lower corner of the rectangle (segment in 2D), inside the domain", .required = true,
       .set = [](Target& t, const Value& v) { t.cfg.open_boundaries[t.index].min = v.vector; }},
      {.path = "open_boundary[].max", .type = T::Vector, .default_text = "required", .unit = "m",
       .description = "upper corner; equal to min along the normal's axis, greater along the others",
       .required = true,
       .set = [](Target& t, const Value& v) { t.cfg.open_boundaries[t.index].max = v.vector; }},
      {.path = "open_boundary[].normal", .type = T::String, .default_text = "required",
       .description = "direction into the fluid", .required = true,
       .choices = {"+x", "-x", "+y", "-y", "+z", "-z"},
       .set = [](Target& t, const Value& v) {
         auto& o = t.cfg.open_boundaries[t.index];
         o.axis = v.string[1] - 'x';
         o.side = v.string[0] == '-' ? -1.0 : 1.0;
       }},
      {.path = "open_boundary[].speed", .type = T::Number, .default_text = "required", .unit = "m/s",
       .description = "inflow: velocity along the normal into the fluid", .required = true,
       .min = 0.0, .min_exclusive = true, .variants = {"inflow"},
       .set = [](Target& t, const Value& v) { t.cfg.open_boundaries[t.index].speed = v.number; }},
      {.path = "open_boundary[].level", .type = T::Number, .default_text = "see description", .unit = "m",
       .description = "height (along -g) of the free surface: outflow (required): the imposed "
                      "pressure rho0 |g| (level - height), zero above; inflow: the hydrostatic "
                      "pressure of the created particles (default: the rectangle's top)",
       .set = [](Target& t, const Value& v) { t.cfg.open_boundaries[t.index].level = v.number; }},

      {.path = "open_boundary[].absorbing", .type = T::Boolean, .default_text = "true",
       .description = "outflow: the imposed level follows outgoing long surface waves, level + "
                      "sqrt(H/g) (u_out - U), U the inflows' discharge over the outflows' wetted "
                      "area, so they leave instead of reflecting; false: the level stays fixed",
       .variants = {"outflow"},
       .set = [](Target& t, const Value& v) { t.cfg.open_boundaries[t.index].absorbing = v.boolean; }},

      // [[body]]
      {.path = "body[].type", .type = T::String, .default_text = "required",
       .description = "shape: circle, polygon (2D); sphere, stl closed mesh (3D); box (2D/3D)",
       .required = true, .choices = {"circle", "polygon", "sphere", "box", "stl"},
       .set = [](Target& t, const Value& v) {
         using K = coupling::BodySpec::Kind;
         auto& b = t.cfg.bodies.bodies[t.index];
         b.kind = v.string == "circle" ? K::Circle : v.string == "polygon" ? K::Polygon
                  : v.string == "sphere" ? K::Sphere : v.string == "box" ? K::Box : K::Stl;
       }},
      {.path = "body[].name", .type = T::String, .default_text = "\"body<i>\"",
       .description = "unique name (also unique among walls) used in the output",
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].name = v.string; }},
      {.path = "body[].radius", .type = T::Number, .default_text = "required", .unit = "m",
       .description = "radius", .required = true, .min = 0.0, .min_exclusive = true,
       .variants = {"circle", "sphere"},
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].radius = v.number; }},
      {.path = "body[].size", .type = T::Vector, .default_text = "required", .unit = "m",
       .description = "edge lengths", .required = true, .variants = {"box"},
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].size = v.vector; }},
      {.path = "body[].points", .type = T::PointList, .default_text = "required", .unit = "m",
       .description = "vertices at t = 0 in world coordinates (the centre of mass follows)",
       .required = true, .variants = {"polygon"},
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].points = v.points; }},
      {.path = "body[].file", .type = T::String, .default_text = "required",
       .description = "closed, outward-oriented STL mesh (world coordinates at t = 0)",
       .required = true, .variants = {"stl"},
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].file = v.string; }},
      {.path = "body[].scale", .type = T::Number, .default_text = "1.0",
       .description = "STL coordinates are multiplied by this", .min = 0.0, .min_exclusive = true,
       .variants = {"stl"},
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].scale = v.number; }},
      {.path = "body[].translate", .type = T::Vector, .default_text = "zero", .unit = "m",
       .description = "then added to the STL coordinates", .variants = {"stl"},
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].translate = v.vector; }},
      {.path = "body[].position", .type = T::Vector, .default_text = "required", .unit = "m",
       .description = "centre at t = 0", .required = true, .variants = {"circle", "sphere", "box"},
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].position = v.vector; }},
      {.path = "body[].angle_deg", .type = T::Number, .default_text = "0", .unit = "deg",
       .description = "initial rotation about z (about the centre of mass)",
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].angle_deg = v.number; }},
      {.path = "body[].density", .type = T::Number, .default_text = "required", .unit = "kg/m^3",
       .description = "exactly one of density and mass is required", .min = 0.0, .min_exclusive = true,
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].density = v.number; }},
      {.path = "body[].mass", .type = T::Number, .default_text = "required", .unit = "kg",
       .description = "exactly one of density and mass is required (kg per metre in 2D)", .min = 0.0,
       .min_exclusive = true,
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].mass = v.number; }},
      {.path = "body[].velocity", .type = T::Vector, .default_text = "zero", .unit = "m/s",
       .description = "initial velocity of the centre of mass",
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].velocity = v.vector; }},
      {.path = "body[].angular_velocity", .type = T::Number, .default_text = "0", .unit = "rad/s",
       .description = "initial rotation rate about z",
       .set = [](Target& t, const Value& v) {
         t.cfg.bodies.bodies[t.index].angular_velocity = Vec3(0.0, 0.0, v.number);
       }},
      {.path = "body[].locks", .type = T::StringList, .default_text = "[]",
       .description = "degrees of freedom held at their initial velocity (2D: x, y, rz)",
       .choices = {"x", "y", "z", "rx", "ry", "rz"},
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].locks = v.strings; }},
      {.path = "body[].restitution", .type = T::Number, .default_text = "0.8",
       .description = "normal coefficient of restitution of its contacts", .min = 0.0, .max = 1.0,
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].restitution = v.number; }},
      {.path = "body[].friction", .type = T::Number, .default_text = "0",
       .description = "Coulomb friction coefficient of its contacts", .min = 0.0,
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].friction = v.number; }},

      {.path = "body[].release_time", .type = T::Number, .default_text = "0", .unit = "s",
       .description = "held fixed (an immovable wall; its loads are reported) until this time, then "
                      "free with its velocity and angular_velocity (0 = free from the start)",
       .min = 0.0,
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].release_time = v.number; }},
      {.path = "body[].stop_min", .type = T::Vector, .default_text = "<unbounded>", .unit = "m",
       .description = "the run stops (status \"stopped\", exit 0) once the body's centre goes below "
                      "this in any component (e.g. a block drawn under a cover)",
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].stop_min = v.vector; }},
      {.path = "body[].stop_max", .type = T::Vector, .default_text = "<unbounded>", .unit = "m",
       .description = "the run stops (status \"stopped\", exit 0) once the body's centre goes above "
                      "this in any component",
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].stop_max = v.vector; }},
      {.path = "body[].added_mass_coefficient", .type = T::Number, .default_text = "0",
       .description = "added-mass stabilisation m_a = C rho0 V for light bodies (0 = off; ~1 for round bodies)",
       .min = 0.0,
       .set = [](Target& t, const Value& v) { t.cfg.bodies.bodies[t.index].added_mass_coefficient = v.number; }},

      // [contact]
      {.path = "contact.rest_speed", .type = T::Number, .default_text = "0", .unit = "m/s",
       .description = "impacts slower than this do not bounce; 0 = max(2|g|dt, sqrt(0.2|g|dx))",
       .min = 0.0,
       .set = [](Target& t, const Value& v) { t.cfg.bodies.contact.rest_speed = v.number; }},
      {.path = "contact.iterations", .type = T::Integer, .default_text = "20",
       .description = "sequential-impulse sweeps per step", .min = 1,
       .set = [](Target& t, const Value& v) { t.cfg.bodies.contact.iterations = static_cast<int>(v.integer); }},
      {.path = "contact.slop", .type = T::Number, .default_text = "0", .unit = "m",
       .description = "overlap left before positions are corrected; 0 = 1e-3 dx", .min = 0.0,
       .set = [](Target& t, const Value& v) { t.cfg.bodies.contact.slop = v.number; }},

      // [[probe]]
      {.path = "probe[].name", .type = T::String, .default_text = "required",
       .description = "unique name used in the output (letters, digits, _ - .)",
       .required = true,
       .set = [](Target& t, const Value& v) { t.cfg.probes[t.index].name = v.string; }},
      {.path = "probe[].position", .type = T::Vector, .default_text = "required", .unit = "m",
       .description = "sampling point (inside the domain)", .required = true,
       .set = [](Target& t, const Value& v) { t.cfg.probes[t.index].position = v.vector; }},
  };
  return table;
}

#pragma GCC diagnostic pop

const SectionSpec* find_section(std::string_view name) {
  for (const SectionSpec& s : sections())
    if (s.name == name) return &s;
  return nullptr;
}

const KeySpec* find_key(std::string_view section, std::string_view key) {
  for (const KeySpec& k : keys())
    if (k.section() == section && k.key() == key) return &k;
  return nullptr;
}

namespace {

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

std::string quoted_list(const std::vector<std::string_view>& items, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += sep;
    out += '"';
    out += items[i];
    out += '"';
  }
  return out;
}

}  // namespace

std::string constraint_text(const KeySpec& spec) {
  std::string out;
  if (spec.min && spec.max && spec.type == ValueType::Integer && *spec.max - *spec.min == 1.0)
    return number_text(*spec.min) + " or " + number_text(*spec.max);
  if (spec.min) out += (spec.min_exclusive ? "> " : ">= ") + number_text(*spec.min);
  if (spec.max) {
    if (!out.empty()) out += " and ";
    out += (spec.max_exclusive ? "< " : "<= ") + number_text(*spec.max);
  }
  if (!spec.choices.empty()) {
    out += spec.type == ValueType::StringList ? "each of " : "one of ";
    out += quoted_list(spec.choices, ", ");
  }
  return out;
}

std::string describe_keys() {
  std::size_t w_key = 3, w_type = 4, w_default = 7, w_unit = 4;
  for (const KeySpec& k : keys()) {
    w_key = std::max(w_key, k.key().size() + 2);
    w_type = std::max(w_type, type_name(k.type).size());
    w_default = std::max(w_default, std::min<std::size_t>(k.default_text.size(), 20));
    w_unit = std::max(w_unit, k.unit.size());
  }
  auto pad = [](std::string_view s, std::size_t w) {
    std::string out(s);
    out.resize(std::max(w, s.size()) + 2, ' ');
    return out;
  };

  std::ostringstream os;
  os << "Scene file keys (TOML). Vectors have 2 components in 2D and 3 in 3D; integers are\n"
        "accepted where numbers are expected. Override any key on the command line with\n"
        "--set KEY=VALUE, VALUE in TOML syntax (a string may be given without quotes), e.g.\n"
        "  --set numerics.dx=0.01  --set output.vtk=false  --set fluid.gravity=[0,-9.81]\n"
        "  --set wall.0.velocity=[1,0]   (key of the first [[wall]] entry; wall.N.type=...\n"
        "                                 with N = the number of walls adds one)\n";
  for (const SectionSpec& sec : sections()) {
    os << '\n';
    const bool top = sec.name.empty();
    if (top)
      os << "top level\n";
    else
      os << (sec.array ? "[[" : "[") << sec.name << (sec.array ? "]]" : "]") << "  "
         << sec.description << '\n';
    os << "  " << pad("key", w_key) << pad("type", w_type) << pad("default", w_default)
       << pad("unit", w_unit) << "description\n";
    for (const KeySpec& k : keys()) {
      if (k.section() != sec.name) continue;
      std::string desc(k.description);
      const std::string constraint = constraint_text(k);
      if (!constraint.empty()) desc += "; " + constraint;
      os << "  " << pad(k.key(), w_key) << pad(type_name(k.type), w_type)
         << pad(k.default_text, w_default) << pad(k.unit.empty() ? "-" : k.unit, w_unit) << desc
         << '\n';
    }
  }
  return os.str();
}

}  // namespace sph_ale::scene

// sph-ale: the standalone driver. `sph-ale run SCENE [--set key=value ...] [--out DIR]`
// runs a TOML scene; `sph-ale --help` lists every scene key with its default and unit.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "coupling/bodies_run.hpp"
#include "scene.hpp"
#include "sph_ale/domain_decomposition.hpp"
#include "sph_ale/simulation.hpp"

int main(int argc, char** argv) {
  CLI::App app{"sph-ale: SPH-ALE free-surface flow solver (weakly compressible, Riemann fluxes)"};
  app.require_subcommand(1);
  app.footer("\nScene keys (TOML; override any with --set section.key=value):\n" +
             sph_ale::scene::describe_keys());

  std::string scene_path, out_dir;
  std::vector<std::string> overrides;
  CLI::App* run = app.add_subcommand("run", "run a scene file");
  run->add_option("scene", scene_path, "scene file (TOML)")->required();
  run->add_option("--set", overrides, "override a scene key, e.g. --set numerics.dx=0.01")
      ->take_all()
      ->allow_extra_args(false);
  run->add_option("--out", out_dir, "output directory (default out/<scene name>)");
  CLI::App* keys = app.add_subcommand("keys", "print the scene keys with defaults and units");

  CLI11_PARSE(app, argc, argv);

  if (*keys) {
    std::cout << sph_ale::scene::describe_keys();
    return 0;
  }
  try {
    sph_ale::scene::Scene scene = sph_ale::scene::load_scene(scene_path, overrides);
    const std::string name = std::filesystem::path(scene_path).stem().string();
    scene.out_dir = out_dir.empty() ? "out/" + name : out_dir;
    coupling::BodiesRun bodies(scene.bodies);
    const sph_ale::SimConfig& config = scene;
    // under mpirun (sph_ale/domain_decomposition.hpp) every rank runs, rank 0 reports
    const sph_ale::RunOutcome outcome =
        sph_ale::run_simulation(config, scene_path, scene.bodies.bodies.empty() ? nullptr : &bodies);
    if (sph_ale::mpi_rank() == 0) {
      if (outcome.exit_code != 0) {
        std::cerr << "error: " << outcome.message << std::endl;
      } else {
        std::cerr << outcome.message << std::endl;
      }
    }
    sph_ale::mpi_finalize();
    return outcome.exit_code;
  } catch (const std::exception& e) {
    if (sph_ale::mpi_rank() == 0) std::cerr << "error: " << e.what() << std::endl;
    sph_ale::mpi_finalize();
    return 2;
  }
}

#include "sph_ale/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <iostream>
#include <nlohmann/json.hpp>

#include "sph_ale/domain_decomposition.hpp"
#include "sph_ale/thread_count.hpp"
#include "sph_ale/solver.hpp"
#include "sph_ale/vtk_output.hpp"

namespace sph_ale {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

nlohmann::json vec_json(const Vec3& v, int dim) {
  nlohmann::json a = nlohmann::json::array();
  for (int d = 0; d < dim; ++d) a.push_back(v[d]);
  return a;
}

// One CSV file written row by row; a disabled series (ranks other than 0) writes nothing.
class CsvSeries {
 public:
  CsvSeries(const std::string& path, const std::vector<std::string>& columns, bool enabled = true) {
    if (!enabled) return;
    out_.open(path);
    out_.precision(10);
    for (std::size_t k = 0; k < columns.size(); ++k) out_ << (k ? "," : "") << columns[k];
    out_ << "\n";
  }
  void row(const std::vector<double>& values) {
    if (!out_.is_open()) return;
    for (std::size_t k = 0; k < values.size(); ++k) out_ << (k ? "," : "") << values[k];
    out_ << "\n";
    out_.flush();
  }
 private:
  std::ofstream out_;
};

}  // namespace

nlohmann::json particle_mass_spread_json(const FluidTotals& totals) {
  return {{"std_over_mean", totals.mass_std_over_mean},
          {"min_over_mean", totals.mass_min_over_mean},
          {"max_over_mean", totals.mass_max_over_mean}};
}

RunOutcome run_simulation(const SimConfig& config, const std::string& scene_name,
                          RunExtension* ext) {
  const auto t_setup = Clock::now();
  Solver solver(config);  // throws on bad geometry before any output exists
  if (ext) ext->attach(solver);
  BoundaryMotion* motion = ext ? ext->motion() : nullptr;
  const SimConfig& cfg = solver.config();
  const int dim = cfg.dimension;

  // under mpirun: a regular grid of boxes over the domain, one per rank; rank 0 writes.
  // Bodies (the extension) are replicated on every rank: the element pressures are summed
  // over the ranks, so every rank computes the same loads and moves them the same way.
  std::unique_ptr<DomainDecomposition> decomp;
  if (mpi_launched()) {
    decomp = std::make_unique<DomainDecomposition>(
        MPI_COMM_WORLD, dim, DomainDecomposition::regular_grid(MPI_COMM_WORLD, dim, cfg.domain_min, cfg.domain_max),
        solver.kernel().support());
    solver.set_decomposition(decomp.get());
    // without a thread count the cores are shared among the ranks (thread_count.hpp)
    if (const int threads = threads_per_rank(cfg.threads, decomp->size()); threads > 0) omp_set_num_threads(threads);
  }
  const bool writer = !decomp || decomp->rank() == 0;
  const int ranks = decomp ? decomp->size() : 1;
  auto global_particles = [&]() {
    return decomp ? std::size_t(decomp->sum((long long)solver.owned())) : solver.particles().size();
  };

  const std::string dir = cfg.out_dir;
  if (writer) {
    fs::create_directories(cfg.out_dir);
    fs::remove(dir + "/summary.json");  // never leave a stale result beside a new run
  }

  std::vector<std::string> fluid_cols = {"t", "step", "dt", "kinetic_energy", "mass", "momentum_x",
                                         "momentum_y", "momentum_z", "front_x", "max_speed"};
  CsvSeries fluid_csv(dir + "/fluid.csv", fluid_cols, writer);
  std::vector<std::string> wall_cols = {"t"};
  for (const auto& name : solver.elements().owner_names)
    for (const char* c : {"_fx", "_fy", "_fz"}) wall_cols.push_back(name + c);
  // the mean force since the previous row (Solver::element_impulse over its span)
  for (const auto& name : solver.elements().owner_names)
    for (const char* c : {"_fx_mean", "_fy_mean", "_fz_mean"}) wall_cols.push_back(name + c);
  CsvSeries walls_csv(dir + "/walls.csv", wall_cols, writer);
  std::vector<std::string> probe_cols = {"t"};
  for (const auto& p : cfg.probes) probe_cols.push_back(p.name);
  CsvSeries probes_csv(dir + "/probes.csv", probe_cols, writer);
  // open boundaries: particles and mass passed so far (created at inflows, removed at outflows)
  std::vector<std::string> open_cols = {"t", "particles"};
  for (const auto& o : solver.open_boundaries())
    for (const char* c : {"_particles", "_mass"}) open_cols.push_back(o.name + c);
  CsvSeries open_csv(dir + "/open_boundaries.csv", open_cols, writer && !solver.open_boundaries().empty());
  PvdSeries fluid_pvd(dir, "fluid", "vtu"), walls_pvd(dir, "walls", "vtp");
  if (ext) ext->open(writer ? dir : std::string());

  solver.evaluate(motion);
  const FluidTotals initial = solver.totals();
  double last_dt = 0.0;
  std::vector<double> probe_max(cfg.probes.size(), -1e300), probe_tmax(cfg.probes.size(), 0.0);

  double last_frame_t = -1.0;
  auto write_frame = [&](bool vtk) {
    last_frame_t = solver.time();
    const FluidTotals tot = solver.totals();
    fluid_csv.row({solver.time(), double(solver.steps()), last_dt, tot.kinetic_energy, tot.mass,
                   tot.momentum.x(), tot.momentum.y(), tot.momentum.z(), tot.max_position.x(),
                   tot.max_speed});
    // the mean loads since the last frame (the loads themselves in the first frame)
    const SurfaceElements& E = solver.elements();
    const std::vector<Vec3> mean = solver.element_mean_loads();
    std::vector<double> wr = {solver.time()};
    for (const Vec3& f : E.owner_forces())
      for (int d = 0; d < 3; ++d) wr.push_back(f[d]);
    for (const Vec3& f : E.sum_by_owner(mean))
      for (int d = 0; d < 3; ++d) wr.push_back(f[d]);
    walls_csv.row(wr);
    std::vector<double> orow = {solver.time(), double(global_particles())};
    for (const auto& o : solver.open_boundary_totals()) {  // collective under MPI
      orow.push_back(double(o.particles));
      orow.push_back(o.mass);
    }
    open_csv.row(orow);
    if (vtk && cfg.write_vtk) {
      const Particles all = solver.gathered_particles();  // collective under MPI
      if (writer) {
        write_particles_vtu(dir + "/" + fluid_pvd.next_frame(solver.time()), all);
        fluid_pvd.finish_frame();
        write_elements_vtp(dir + "/" + walls_pvd.next_frame(solver.time()), solver.elements(), &mean);
        walls_pvd.finish_frame();
      }
    }
    solver.reset_element_impulse();
    if (ext) ext->write_frame(solver, dir, vtk && cfg.write_vtk);
  };
  auto sample_probes = [&]() {
    std::vector<double> pr = {solver.time()};
    for (std::size_t k = 0; k < cfg.probes.size(); ++k) {
      const double p = solver.probe_pressure(cfg.probes[k].position);
      pr.push_back(p);
      if (p > probe_max[k]) { probe_max[k] = p; probe_tmax[k] = solver.time(); }
    }
    if (!cfg.probes.empty()) probes_csv.row(pr);
  };

  write_frame(true);
  sample_probes();
  const double setup_s = seconds_since(t_setup);

  const auto t_run = Clock::now();
  auto last_progress = t_run;
  double next_output = cfg.output_interval;
  // probes sample more often than frames: 20 samples per output interval
  const double probe_interval = cfg.output_interval / 20.0;
  double next_probe = probe_interval;
  double dt_min = 1e300, dt_max = 0.0;
  bool warned_c0 = false;
  RunOutcome outcome;
  std::string status = "completed";
  nlohmann::json blowup_json;
  std::string stop_message;
  const double eps = 1e-12 * cfg.t_end;

  while (solver.time() < cfg.t_end - eps) {
    const double remaining = cfg.t_end - solver.time();
    last_dt = solver.step(0.0, cfg.max_dt > 0.0 ? std::min(cfg.max_dt, remaining) : remaining, motion);
    dt_min = std::min(dt_min, last_dt);
    dt_max = std::max(dt_max, last_dt);
    std::optional<BlowUp> bad = solver.check_state();
    if (!bad && ext)
      if (auto why = ext->check_state(solver)) {
        bad = BlowUp{};
        bad->step = solver.steps();
        bad->time = solver.time();
        bad->quantity = "body";
        bad->message = "blow-up at step " + std::to_string(solver.steps()) + " (t = " +
                       std::to_string(solver.time()) + " s): " + *why;
      }
    if (bad) {
      solver.restore_step_start(motion);
      status = "blow_up";
      outcome.exit_code = 3;
      outcome.message = bad->message + "; the last good state (step " +
                        std::to_string(bad->step - 1) + ") is in " + dir + "/blowup_last_good.vtu";
      const Particles all = solver.gathered_particles();
      if (writer) write_particles_vtu(dir + "/blowup_last_good.vtu", all);
      blowup_json = {{"step", bad->step}, {"time_s", bad->time}, {"particle", bad->particle},
                     {"quantity", bad->quantity}, {"value", bad->value}, {"message", bad->message}};
      break;
    }
    if (ext) ext->after_step(solver);
    if (!warned_c0 && solver.max_speed_seen() > 0 && solver.max_speed_seen() > 0.1 * cfg.c0) {
      warned_c0 = true;
      if (writer) std::cerr << "warning: speed " << solver.max_speed_seen() << " m/s exceeds c0/10 = "
                << 0.1 * cfg.c0 << " m/s at t = " << solver.time()
                << " s: density variations may exceed 1 % (raise fluid.c0)\n";
    }
    if (!cfg.probes.empty() && solver.time() >= next_probe - eps) {
      sample_probes();
      next_probe += probe_interval;
    }
    if (solver.time() >= next_output - eps || solver.time() >= cfg.t_end - eps) {
      write_frame(true);
      while (next_output <= solver.time() + eps) next_output += cfg.output_interval;
    }
    if (ext)
      if (auto why = ext->stop_reason(solver)) {
        if (last_frame_t != solver.time()) write_frame(true);  // the state it stopped at
        status = "stopped";
        stop_message = *why;
        break;
      }
    if (writer && cfg.progress && seconds_since(last_progress) > 5.0) {
      last_progress = Clock::now();
      const double el = seconds_since(t_run);
      const double frac = solver.time() / cfg.t_end;
      std::fprintf(stderr, "t = %.4g / %.4g s (%.0f %%), step %zu, dt %.3g s, elapsed %.0f s, ETA %.0f s\n",
                   solver.time(), cfg.t_end, 100 * frac, solver.steps(), last_dt, el,
                   frac > 0 ? el * (1 - frac) / frac : 0.0);
    }
  }
  const double wall_s = seconds_since(t_run);

  const FluidTotals fin = solver.totals();
  const std::size_t n_particles = global_particles();
  const double psteps = double(n_particles) * double(solver.steps());
  nlohmann::json metrics;
  metrics["front_x_m"] = fin.max_position.x();
  metrics["max_speed_m_s"] = fin.max_speed;
  metrics["max_speed_seen_m_s"] = solver.max_speed_seen();
  metrics["kinetic_energy_J"] = fin.kinetic_energy;
  {  // every rank counts its own particles' reflections (collective under MPI)
    long long penetrations = static_cast<long long>(solver.wall_penetrations());
    double depth = solver.wall_penetration_max_depth();
    if (decomp) {
      penetrations = decomp->sum(penetrations);
      depth = decomp->max(depth);
    }
    metrics["wall_penetrations"] = penetrations;
    metrics["wall_penetration_max_depth_m"] = depth;
  }
  if (cfg.constant_mass) {  // (collective under MPI: every rank reaches this)
    long long trapped = static_cast<long long>(solver.trapped_particles_removed());
    double trapped_mass = solver.trapped_mass_removed();
    if (decomp) {
      trapped = decomp->sum(trapped);
      decomp->sum(&trapped_mass, 1);
    }
    metrics["particles_removed_in_closing_films"] = trapped;
    metrics["mass_removed_in_closing_films_kg"] = trapped_mass;
  }
  metrics["mass_relative_change"] = initial.mass > 0 ? (fin.mass - initial.mass) / initial.mass : 0.0;
  metrics["particle_mass_spread"] = particle_mass_spread_json(fin);
  metrics["momentum_final"] = vec_json(fin.momentum, dim);
  nlohmann::json walls = nlohmann::json::object();
  const auto forces = solver.elements().owner_forces();
  for (std::size_t k = 0; k < forces.size(); ++k)
    walls[solver.elements().owner_names[k]] = {{"force_N", vec_json(forces[k], dim)}};
  metrics["walls"] = walls;
  nlohmann::json probes = nlohmann::json::object();
  for (std::size_t k = 0; k < cfg.probes.size(); ++k)
    probes[cfg.probes[k].name] = {{"pressure_final_Pa", solver.probe_pressure(cfg.probes[k].position)},
                                  {"pressure_max_Pa", probe_max[k]},
                                  {"time_of_max_s", probe_tmax[k]}};
  metrics["probes"] = probes;
  if (!solver.open_boundaries().empty()) {
    // mass balance: final = initial + created - removed, to round-off
    double created = 0.0, removed = 0.0;
    nlohmann::json open = nlohmann::json::object();
    const std::vector<OpenBoundaryTotals> totals = solver.open_boundary_totals();
    for (std::size_t k = 0; k < totals.size(); ++k) {
      const OpenBoundaryTotals& o = totals[k];
      (o.inflow ? created : removed) += o.mass;
      open[o.name] = {{"kind", o.inflow ? "inflow" : "outflow"}, {"particles", o.particles},
                      {"mass_kg", o.mass}, {"mean_mass_rate_kg_s", solver.time() > 0 ? o.mass / solver.time() : 0.0}};
      if (!o.inflow) open[o.name]["level_final_m"] = solver.open_boundary_level(k);
    }
    metrics["open_boundaries"] = open;
    metrics["mass_initial_kg"] = initial.mass;
    metrics["mass_final_kg"] = fin.mass;
    metrics["open_boundary_mass_balance_error"] =
        initial.mass > 0 ? (fin.mass - (initial.mass + created - removed)) / initial.mass : 0.0;
  }
  if (ext) metrics.update(ext->metrics(solver));

  nlohmann::json summary = {
      {"scene", scene_name},
      {"status", status},
      {"dimension", dim},
      {"dx", cfg.dx},
      {"h_over_dx", cfg.h_over_dx},
      {"c0", cfg.c0},
      {"cfl", cfg.cfl},
      {"order", cfg.order},
      {"particles", n_particles},
      {"fluid_particles_removed_inside_walls", solver.removed_inside_walls()},
      {"mpi_ranks", ranks},
      {"surface_elements", solver.elements().size()},
      {"steps", solver.steps()},
      {"neighbour_builds", solver.neighbour_builds()},
      {"simulated_time_s", solver.time()},
      {"dt_min_s", dt_min < 1e300 ? dt_min : 0.0},
      {"dt_max_s", dt_max},
      {"setup_s", setup_s},
      {"wall_s", wall_s},
      {"threads", omp_get_max_threads()},
      {"particle_steps_per_s", wall_s > 0 ? psteps / wall_s : 0.0},
      {"c0_warning", warned_c0},
      {"metrics", metrics},
  };
  if (!blowup_json.is_null()) summary["blow_up"] = blowup_json;
  if (!stop_message.empty()) summary["stop_reason"] = stop_message;
  if (writer) {
    std::ofstream out(dir + "/summary.json.tmp");
    out << summary.dump(2) << "\n";
  }
  if (writer) fs::rename(dir + "/summary.json.tmp", dir + "/summary.json");
  if (outcome.exit_code == 0)
    outcome.message = (stop_message.empty() ? "completed " : "stopped (" + stop_message + ") after ") +
                      std::to_string(solver.steps()) + " steps, t = " +
                      std::to_string(solver.time()) + " s, wall " + std::to_string(wall_s) +
                      " s; output in " + dir;
  return outcome;
}

}  // namespace sph_ale

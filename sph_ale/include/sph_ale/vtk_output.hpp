// VTK XML output through the VTK library: particles as .vtu (vertex cells) and surface
// elements as .vtp, each frame listed in a .pvd collection that ParaView opens as a time
// series. The .pvd is rewritten after every frame, so it is valid if a run stops early.
#pragma once
#include <string>
#include <vector>

#include "sph_ale/particles.hpp"
#include "sph_ale/surface_elements.hpp"

namespace sph_ale {

void write_particles_vtu(const std::string& path, const Particles& particles);
// With mean_force (one per element: the mean load since the last frame,
// Solver::element_impulse() / element_impulse_time()), the frame also holds force_mean and
// pressure_mean = -force_mean . n / area (the mean normal load per unit area).
void write_elements_vtp(const std::string& path, const SurfaceElements& elements,
                        const std::vector<Vec3>* mean_force = nullptr);

class PvdSeries {
 public:
  PvdSeries(std::string directory, std::string basename, std::string extension);
  // Returns the file name (relative to the directory) the caller should write frame to.
  std::string next_frame(double time);
  void finish_frame();  // rewrites the .pvd
 private:
  std::string directory_, basename_, extension_;
  std::vector<std::pair<double, std::string>> frames_;
};

}  // namespace sph_ale

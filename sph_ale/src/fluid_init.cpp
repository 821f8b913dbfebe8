#include "sph_ale/fluid_init.hpp"

#include <algorithm>
#include <cmath>

namespace sph_ale {

void fill_fluid_blocks(const SimConfig& config, const TaitEOS& eos, Particles& particles) {
  const double dx = config.dx;
  const int dim = config.dimension;
  const double volume = std::pow(dx, dim);
  const double g = config.gravity.norm();
  const Vec3 up = g > 0.0 ? Vec3(-config.gravity / g) : Vec3::Zero();
  for (const FluidBlockSpec& b : config.blocks) {
    int n[3] = {1, 1, 1};
    for (int d = 0; d < dim; ++d)
      n[d] = std::max(0, static_cast<int>(std::lround((b.max[d] - b.min[d]) / dx)));
    // free surface height: highest corner of the block along -g
    double surface = -1e300;
    for (int corner = 0; corner < 8; ++corner) {
      Vec3 c;
      for (int d = 0; d < 3; ++d) c[d] = (corner >> d & 1) ? b.max[d] : b.min[d];
      surface = std::max(surface, c.dot(up));
    }
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          Vec3 x(b.min.x() + (i + 0.5) * dx, b.min.y() + (j + 0.5) * dx,
                 dim == 3 ? b.min.z() + (k + 0.5) * dx : 0.0);
          const double p = b.hydrostatic ? config.rho0 * g * (surface - x.dot(up)) : 0.0;
          const double rho = eos.density(p);
          particles.add(x, volume, rho * volume, b.velocity);
        }
  }
}

}  // namespace sph_ale

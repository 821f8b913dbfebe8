#include "sph_ale/film_pressure.hpp"

#include <algorithm>
#include <cmath>

namespace sph_ale {

namespace {
double dryness(double weight) { return 1.0 - element_wetness(weight); }
}  // namespace

FilmPressureStats apply_film_pressure(SurfaceElements& E, const std::vector<double>& weight,
                                      const std::vector<double>& load_pressure, const CellGrid& grid,
                                      double support, double rho0, const Vec3& gravity,
                                      FilmPressureWorkspace& work) {
  FilmPressureStats stats;
  const std::size_t n = E.size();
  if (n == 0 || E.owner_is_body.size() != E.owner_names.size()) return stats;
  const auto is_body = [&](std::size_t b) { return E.owner_is_body[E.owner[b]] && E.area[b] > 0.0; };
  bool any_dry = false;
  for (std::size_t b = 0; b < n && !any_dry; ++b) any_dry = is_body(b) && dryness(weight[b]) > 0.0;
  if (!any_dry) return stats;
  // wetted elements of each body, grouped by owner (counting sort into reused arrays)
  const std::size_t owners = E.owner_names.size();
  auto& start = work.wet_start;
  auto& wet = work.wet;
  start.assign(owners + 1, 0);
  for (std::size_t b = 0; b < n; ++b)
    if (is_body(b) && dryness(weight[b]) == 0.0) ++start[E.owner[b] + 1];
  for (std::size_t o = 0; o < owners; ++o) start[o + 1] += start[o];
  wet.resize(start[owners]);
  {
    std::size_t* next = start.data();  // fill, then restore the starts below
    for (std::size_t b = 0; b < n; ++b)
      if (is_body(b) && dryness(weight[b]) == 0.0) wet[next[E.owner[b]]++] = b;
    for (std::size_t o = owners; o > 0; --o) start[o] = start[o - 1];
    start[0] = 0;
  }
  const double s2 = support * support;
  for (std::size_t b = 0; b < n; ++b) {
    const int owner = E.owner[b];
    if (!is_body(b) || start[owner] == start[owner + 1]) continue;
    const double d_b = dryness(weight[b]);
    if (d_b == 0.0) continue;
    // the facing wall element nearest to b
    std::size_t facing = n;
    double best = s2;
    grid.for_each_near(E.x[b], [&](std::size_t c) {
      if (E.owner_is_body[E.owner[c]] || E.open(c) || E.area[c] <= 0.0 || !surfaces_face(E.n[c], E.n[b])) return;
      const Vec3 r = E.x[c] - E.x[b];
      const double r2 = r.squaredNorm();
      // in front of b, or behind it by less than a quarter support (a resting contact
      // overlaps a little)
      if (r.dot(E.n[b]) <= -0.25 * support || r2 >= best) return;
      best = r2;
      facing = c;
    });
    if (facing == n) continue;
    // the pressure of the nearest wetted element of the body, carried to b
    std::size_t w = wet[start[owner]];
    double dw = (E.x[w] - E.x[b]).squaredNorm();
    for (std::size_t m = start[owner]; m < start[owner + 1]; ++m) {
      const double d = (E.x[wet[m]] - E.x[b]).squaredNorm();
      if (d < dw) { dw = d; w = wet[m]; }
    }
    const double p = std::max(0.0, E.pressure_shepard[w] + rho0 * gravity.dot(E.x[b] - E.x[w]));
    const double top_up = p - load_pressure[b];  // what the few particles there do not carry
    if (top_up <= 0.0) continue;
    const Vec3 f = -d_b * E.area[b] * top_up * E.n[b];
    E.force[b] += f;
    E.force[facing] -= f;
    ++stats.elements;
    stats.max_pressure = std::max(stats.max_pressure, p);
  }
  return stats;
}

}  // namespace sph_ale

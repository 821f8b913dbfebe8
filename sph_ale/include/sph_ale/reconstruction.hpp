// MUSCL reconstruction to the pair midpoint (van Leer 1979) with a slope limiter.
// For a pair (i, j) with separation r_ij = x_j - x_i the unlimited increment from i is
//   d_grad = grad f_i . r_ij / 2,   the centred increment is d_c = (f_j - f_i) / 2,
// and the reconstructed midpoint value is f_i + phi(d_grad, d_c). Every limiter returns
// d_c when d_grad == d_c, so linear fields (with exact gradients) are reproduced exactly.
#pragma once
#include <algorithm>
#include <cmath>
#include <string_view>

namespace sph_ale {

enum class Limiter { None, Minmod, VanLeer, VanAlbada };

inline double limited_increment(double d_grad, double d_c, Limiter limiter) {
  switch (limiter) {
    case Limiter::None:
      return d_grad;
    case Limiter::Minmod:
      if (d_grad * d_c <= 0.0) return 0.0;
      return std::abs(d_grad) < std::abs(d_c) ? d_grad : d_c;
    case Limiter::VanLeer: {
      const double prod = d_grad * d_c;
      if (prod <= 0.0) return 0.0;
      return 2.0 * prod / (d_grad + d_c);
    }
    case Limiter::VanAlbada: {
      const double prod = d_grad * d_c;
      if (prod <= 0.0) return 0.0;
      const double eps = 1e-300;
      return prod * (d_grad + d_c) / (d_grad * d_grad + d_c * d_c + eps);
    }
  }
  return d_grad;
}

inline bool parse_limiter(std::string_view name, Limiter& out) {
  if (name == "none") out = Limiter::None;
  else if (name == "minmod") out = Limiter::Minmod;
  else if (name == "vanleer") out = Limiter::VanLeer;
  else if (name == "vanalbada") out = Limiter::VanAlbada;
  else return false;
  return true;
}

}  // namespace sph_ale

// Wendland C2 kernel (Wendland 1995; Dehnen & Aly 2012), support radius 2h, q = r/h:
//   W(q) = alpha_d (1 - q/2)^4 (2q + 1),        0 <= q <= 2
//   alpha_2 = 7 / (4 pi h^2),  alpha_3 = 21 / (16 pi h^3)
//   dW/dr = -5 alpha_d q (1 - q/2)^3 / h
#pragma once
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sph_ale {

class WendlandC2 {
 public:
  WendlandC2(int dimension, double h) : h_(h), inv_h_(1.0 / h) {
    if (dimension == 2) {
      alpha_ = 7.0 / (4.0 * std::numbers::pi * h * h);
    } else if (dimension == 3) {
      alpha_ = 21.0 / (16.0 * std::numbers::pi * h * h * h);
    } else {
      throw std::invalid_argument("WendlandC2: dimension must be 2 or 3");
    }
  }
  double h() const { return h_; }
  double support() const { return 2.0 * h_; }

  double value(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    const double a = 1.0 - 0.5 * q;
    const double a2 = a * a;
    return alpha_ * a2 * a2 * (2.0 * q + 1.0);
  }
  // dW/dr (<= 0).
  double derivative(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    const double a = 1.0 - 0.5 * q;
    return -5.0 * alpha_ * q * a * a * a * inv_h_;
  }

 private:
  double h_, inv_h_, alpha_ = 0.0;
};

}  // namespace sph_ale

// Tait equation of state (eos.hpp): the gamma = 7 fast path of pressure_and_sound_speed
// (products instead of pow) agrees with pressure() and sound_speed() to round-off, the
// general path is used for other exponents, and density() inverts pressure().
#include <gtest/gtest.h>

#include <cmath>

#include "sph_ale/eos.hpp"

namespace {

void expect_consistent(const sph_ale::TaitEOS& eos) {
  for (double ratio = 0.9; ratio <= 1.1 + 1e-12; ratio += 0.0125) {
    const double rho = eos.rho0 * ratio;
    double p = 0.0, c = 0.0;
    eos.pressure_and_sound_speed(rho, p, c);
    // P is a difference of O(B) terms: compare on the scale of B
    EXPECT_NEAR(p, eos.pressure(rho), 1e-14 * eos.B()) << "rho " << rho;
    EXPECT_NEAR(c, eos.sound_speed(rho), 1e-14 * eos.c0) << "rho " << rho;
    EXPECT_NEAR(eos.density(p), rho, 1e-12 * rho) << "rho " << rho;
  }
}

TEST(TaitEOS, Gamma7FastPathMatchesPow) {
  sph_ale::TaitEOS eos;
  eos.c0 = 88.6;
  expect_consistent(eos);
  double p = 1.0, c = 0.0;
  eos.pressure_and_sound_speed(eos.rho0, p, c);
  EXPECT_EQ(p, 0.0);
  EXPECT_DOUBLE_EQ(c, eos.c0);
}

TEST(TaitEOS, OtherExponentsUseTheGeneralForm) {
  sph_ale::TaitEOS eos;
  eos.c0 = 40.0;
  eos.gamma = 1.4;
  expect_consistent(eos);
  double p = 0.0, c = 0.0;
  eos.pressure_and_sound_speed(1.05 * eos.rho0, p, c);
  EXPECT_NEAR(p, eos.B() * (std::pow(1.05, 1.4) - 1.0), 1e-12 * eos.B());
  EXPECT_NEAR(c, eos.c0 * std::pow(1.05, 0.2), 1e-12 * eos.c0);
}

}  // namespace

// A blow-up found in the fluid state after a step: where, when, which quantity, and a
// one-line message for the user.
#pragma once
#include <cstddef>
#include <string>

namespace sph_ale {

struct BlowUp {
  std::size_t step = 0;
  double time = 0.0;
  std::size_t particle = 0;
  std::string quantity;
  double value = 0.0;
  std::string message;
};

}  // namespace sph_ale

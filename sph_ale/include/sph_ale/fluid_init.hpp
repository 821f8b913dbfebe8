// Initial fluid: each block is filled with particles on a cell-centred lattice of spacing
// dx, volume dx^d. With `hydrostatic` the pressure is rho0 |g| (z_s - z) measured along
// gravity from the block's free surface z_s, and the density follows from the Tait EOS,
// so the column starts in (discrete) equilibrium.
#pragma once
#include "sph_ale/config.hpp"
#include "sph_ale/eos.hpp"
#include "sph_ale/particles.hpp"

namespace sph_ale {
void fill_fluid_blocks(const SimConfig& config, const TaitEOS& eos, Particles& particles);
}

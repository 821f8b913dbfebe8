// Registers the project's LIGGGHTS styles (fix sph/ale) in a Modify instance.
//
// LIGGGHTS 3.8 has no plugin loader and Modify::fix_map is private (DESIGN.md §5). Two
// facts make registration work with the stock library:
//   * an explicit template instantiation may name a private member, which yields a
//     standards-conforming pointer-to-member to Modify::fix_map (style_registry.cpp);
//   * the `clear` command rebuilds Modify, so the styles are added from an interposed
//     Modify::Modify(LAMMPS*) (modify_interposer.cpp) that calls the library's own
//     constructor (dlsym RTLD_NEXT) and then this function: every Modify has them.
#pragma once

namespace LAMMPS_NS {
class Modify;
}

namespace liggghts_sph {

void register_styles(LAMMPS_NS::Modify* modify);

}  // namespace liggghts_sph

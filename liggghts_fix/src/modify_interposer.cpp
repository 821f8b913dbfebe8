// Interposes LAMMPS_NS::Modify::Modify(LAMMPS*) (complete-object constructor, symbol
// _ZN9LAMMPS_NS6ModifyC1EPNS_6LAMMPSE) so that every Modify the library builds, the one
// of `new LAMMPS` and each one `clear` builds, gets the project's styles. Defined in the
// launcher executable (which exports it to libliggghts) and in the LD_PRELOAD library for
// the stock /usr/bin/liggghts. The library's own constructor is found with
// dlsym(RTLD_NEXT): the next definition after ours in the lookup order.
#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>

#include "style_registry.hpp"

namespace LAMMPS_NS {
class LAMMPS;
}

extern "C" void liggghts_sph_modify_ctor(LAMMPS_NS::Modify* self, LAMMPS_NS::LAMMPS* lmp)
    __asm__("_ZN9LAMMPS_NS6ModifyC1EPNS_6LAMMPSE");

extern "C" void liggghts_sph_modify_ctor(LAMMPS_NS::Modify* self, LAMMPS_NS::LAMMPS* lmp) {
  using Ctor = void (*)(LAMMPS_NS::Modify*, LAMMPS_NS::LAMMPS*);
  static Ctor library_ctor = [] {
    void* sym = dlsym(RTLD_NEXT, "_ZN9LAMMPS_NS6ModifyC1EPNS_6LAMMPSE");
    if (!sym) {
      std::fprintf(stderr, "liggghts-sph: LAMMPS_NS::Modify::Modify not found in libliggghts (%s)\n",
                   dlerror());
      std::abort();
    }
    return reinterpret_cast<Ctor>(sym);
  }();
  library_ctor(self, lmp);
  liggghts_sph::register_styles(self);
}

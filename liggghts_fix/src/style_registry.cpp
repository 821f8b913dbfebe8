#include "style_registry.hpp"

#include <map>
#include <string>

#include "fix_sph_ale.hpp"
#include "modify.h"

namespace {

using LAMMPS_NS::Fix;
using LAMMPS_NS::LAMMPS;
using LAMMPS_NS::Modify;
using FixCreatorFn = Fix* (*)(LAMMPS*, int, char**);
using FixMap = std::map<std::string, FixCreatorFn>;

// Access to the private Modify::fix_map through an explicit instantiation ([temp.explicit]
// allows naming private members there); get(FixMapTag) returns &Modify::fix_map.
struct FixMapTag {
  using type = FixMap* Modify::*;
  friend type get(FixMapTag);
};
template <typename Tag, typename Tag::type Member>
struct PrivateMember {
  friend typename Tag::type get(Tag) { return Member; }
};
template struct PrivateMember<FixMapTag, &Modify::fix_map>;

template <typename T>
Fix* create_fix(LAMMPS* lmp, int narg, char** arg) {
  return new T(lmp, narg, arg);
}

}  // namespace

namespace liggghts_sph {

void register_styles(Modify* modify) {
  FixMap* map = modify->*get(FixMapTag{});
  (*map)[FixSphAle::style_name] = &create_fix<FixSphAle>;
}

}  // namespace liggghts_sph

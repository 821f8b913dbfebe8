# The LIGGGHTS 3.8 adapter (Debian's libliggghts, not rebuilt): fix sph/ale, the style
# registration, the liggghts-sph launcher and an LD_PRELOAD library for /usr/bin/liggghts.
# The only place in the project that includes LIGGGHTS headers.
find_package(MPI REQUIRED COMPONENTS CXX)
find_library(LIGGGHTS_LIBRARY NAMES liggghts REQUIRED)
find_path(LIGGGHTS_INCLUDE_DIR NAMES lammps.h PATH_SUFFIXES liggghts REQUIRED)

# The fix's argument parser: no LIGGGHTS header, unit-tested on its own.
add_library(liggghts_sph_arguments STATIC src/fix_arguments.cpp)
target_include_directories(liggghts_sph_arguments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)

# The fix and the style registration.
add_library(liggghts_sph_fix STATIC src/fix_sph_ale.cpp src/style_registry.cpp)
target_include_directories(liggghts_sph_fix PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# LIGGGHTS headers as system headers: their warnings are not ours
target_include_directories(liggghts_sph_fix SYSTEM PUBLIC ${LIGGGHTS_INCLUDE_DIR})
target_link_libraries(liggghts_sph_fix PUBLIC liggghts_sph_arguments sph_ale_scene coupling sph_ale MPI::MPI_CXX ${LIGGGHTS_LIBRARY})

add_executable(liggghts-sph launcher/main.cpp src/modify_interposer.cpp)
target_link_libraries(liggghts-sph PRIVATE liggghts_sph_fix ${CMAKE_DL_LIBS})
# export the interposed Modify constructor to libliggghts
set_target_properties(liggghts-sph PROPERTIES ENABLE_EXPORTS ON)

# LD_PRELOAD=build/lib/libliggghts_sph_preload.so liggghts -in in.case
add_library(liggghts_sph_preload SHARED src/modify_interposer.cpp)
target_link_libraries(liggghts_sph_preload PRIVATE liggghts_sph_fix ${CMAKE_DL_LIBS})

# The standalone SPH-ALE library: links nothing else of the project.
file(GLOB SPH_ALE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sph_ale ${SPH_ALE_SOURCES})
target_include_directories(sph_ale PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(MPI REQUIRED COMPONENTS CXX)
target_link_libraries(sph_ale PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json MPI::MPI_CXX
                      PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML)

# Scene-file reader and the command-line driver (their own targets: they link coupling,
# the library above does not).
file(GLOB SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/driver/*.cpp)
list(FILTER SCENE_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
add_library(sph_ale_scene ${SCENE_SOURCES})
target_include_directories(sph_ale_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/driver)
target_link_libraries(sph_ale_scene PUBLIC sph_ale coupling PRIVATE PkgConfig::TOMLPP)

add_executable(sph-ale driver/main.cpp)
target_link_libraries(sph-ale PRIVATE sph_ale_scene coupling sph_ale CLI11::CLI11 nlohmann_json::nlohmann_json)

# C++ unit tests: one executable from every tests/unit/test_*.cpp (new files are picked up
# at the next build thanks to CONFIGURE_DEPENDS), each TEST registered with CTest.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB SPH_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(sph_unit_tests ${SPH_UNIT_TEST_SOURCES})
# Test-only helpers (e.g. exact_tait_riemann.hpp) live next to the tests.
target_include_directories(sph_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sph_unit_tests PRIVATE liggghts_sph_arguments sph_ale_scene coupling sph_ale GTest::gtest_main)

gtest_discover_tests(sph_unit_tests DISCOVERY_TIMEOUT 60)

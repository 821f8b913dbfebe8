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

# Tests that need several MPI ranks: their own executables, run by ctest under mpirun.
find_package(MPI REQUIRED COMPONENTS CXX)
add_executable(sph_mpi_unit_tests ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_shared_element_sums.cpp)
target_link_libraries(sph_mpi_unit_tests PRIVATE sph_ale GTest::gtest MPI::MPI_CXX)
add_test(NAME shared_element_sums_np3
         COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 3 ${MPIEXEC_PREFLAGS}
                 $<TARGET_FILE:sph_mpi_unit_tests> ${MPIEXEC_POSTFLAGS})
# as root (CI containers) and on machines with fewer cores than ranks
set(SPH_MPI_TEST_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
if(SPH_SANITIZE)
  # Open MPI 4.1 leaves its own allocations (MCA components, ompi_op_base_op_select) at
  # MPI_Finalize; LeakSanitizer reports them, mostly from unloaded components it cannot
  # name, so no suppression file can match them. The address and undefined-behaviour
  # checks stay on for this test; the leak check is on for every other one.
  list(APPEND SPH_MPI_TEST_ENV "ASAN_OPTIONS=detect_leaks=0")
endif()
set_tests_properties(shared_element_sums_np3 PROPERTIES ENVIRONMENT "${SPH_MPI_TEST_ENV}")

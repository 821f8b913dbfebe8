# Rigid bodies, their surface elements, hard-sphere contacts and the fluid-solid exchange.
# Depends on sph_ale only (no LIGGGHTS header, no scene-file code).
file(GLOB COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(coupling ${COUPLING_SOURCES})
target_include_directories(coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coupling PUBLIC sph_ale)

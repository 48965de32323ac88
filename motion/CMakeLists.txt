# crowdik::motion: the built-in walk cycle, clips played by a crowd, the crowd generator and the
# built-in terrains, which make a solver's inputs; the solvers never link it
# (docs/ARCHITECTURE.md).
add_library(crowdik_motion clip.cpp crowd.cpp crowd_inputs.cpp swing.cpp terrains.cpp)
add_library(crowdik::motion ALIAS crowdik_motion)
set_target_properties(crowdik_motion PROPERTIES EXPORT_NAME motion POSITION_INDEPENDENT_CODE ON)
target_include_directories(crowdik_motion PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# crowdik_fp: the same walk, to the bit, whether or not the compiler may fuse multiply-adds, so
# that the motion tests and pictures do not depend on the machine.
target_link_libraries(crowdik_motion PUBLIC crowdik_core
  PRIVATE $<BUILD_INTERFACE:crowdik_core_internal> $<BUILD_INTERFACE:crowdik_fp> $<BUILD_INTERFACE:crowdik_warnings>)

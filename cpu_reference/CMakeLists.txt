find_package(nlohmann_json REQUIRED)

# The default humanoid rig, embedded so that nothing is looked up at run time.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS rigs/humanoid.json)
file(READ rigs/humanoid.json CROWDIK_RIG_JSON)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/default_rig.h
     CONTENT "// Generated from cpu_reference/rigs/humanoid.json by CMake.\n#pragma once\ninline constexpr char kDefaultHumanoidRigJson[] = R\"crowdik_rig(@CROWDIK_RIG_JSON@)crowdik_rig\";\n"
     @ONLY)

# The rig model and its loader, the terrain, validation and the two CPU reference solvers.
add_library(crowdik_cpu src/chain_solver.cpp src/humanoid_solver.cpp src/rig.cpp src/terrain.cpp)
add_library(crowdik::cpu ALIAS crowdik_cpu)
set_target_properties(crowdik_cpu PROPERTIES EXPORT_NAME cpu POSITION_INDEPENDENT_CODE ON)
target_include_directories(crowdik_cpu PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(crowdik_cpu PUBLIC glm::glm Threads::Threads
  PRIVATE $<BUILD_INTERFACE:crowdik_fp> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
          $<BUILD_INTERFACE:crowdik_warnings>)

find_package(nlohmann_json REQUIRED)

# The default humanoid rig, embedded so that nothing is looked up at run time.
set(rig_json ${PROJECT_SOURCE_DIR}/rigs/humanoid.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${rig_json})
file(READ ${rig_json} CROWDIK_RIG_JSON)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/default_rig.h
     CONTENT "// Generated from rigs/humanoid.json by CMake.\n#pragma once\ninline constexpr char kDefaultHumanoidRigJson[] = R\"crowdik_rig(@CROWDIK_RIG_JSON@)crowdik_rig\";\n"
     @ONLY)

# crowdik::core, the model both solvers read: layout.h, the chain batch and its check, the limit
# builders, the rig and its loader, the terrain, the humanoid batch and its check, forward
# kinematics and the session, and the element-by-element comparison of two solves
# (compare.h: a device checked against the reference) (docs/ARCHITECTURE.md).
add_library(crowdik_core src/chain.cpp src/compare.cpp src/humanoid.cpp src/json_reader.cpp src/rig.cpp
  src/rig_check.cpp src/terrain.cpp)
add_library(crowdik::core ALIAS crowdik_core)
set_target_properties(crowdik_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)
target_include_directories(crowdik_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# crowdik_fp: forward kinematics and the terrain's sampling are the solvers' own arithmetic.
target_link_libraries(crowdik_core PUBLIC glm::glm
  PRIVATE $<BUILD_INTERFACE:crowdik_fp> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
          $<BUILD_INTERFACE:crowdik_warnings>)

# The model's internal helpers (float operations in the spec's order, validation, the terrain's
# sampling, forward kinematics, the thread split, the seeded generator), for the libraries built
# on it: never installed.
add_library(crowdik_core_internal INTERFACE)
target_include_directories(crowdik_core_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)

cmake_minimum_required(VERSION 3.25)
project(crowdik VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "FABRIK inverse kinematics for crowds: a Vulkan compute kernel and its CPU reference")

option(CROWDIK_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(CROWDIK_BUILD_BENCH "Build the benchmark" ${PROJECT_IS_TOP_LEVEL})
option(CROWDIK_BUILD_TOOLS "Build the crowdik command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(CROWDIK_WARNINGS_AS_ERRORS "Turn warnings into errors" OFF)
option(CROWDIK_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; scripts/dev.sh fuzz)" OFF)
option(CROWDIK_PYTHON "Build the Python package crowdik (python/; docs/PYTHON.md)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)  # before the targets: their install include directory uses it
find_package(glm REQUIRED)
find_package(Threads REQUIRED)

# Warnings for the project's own targets (never propagated to users).
add_library(crowdik_warnings INTERFACE)
target_compile_options(crowdik_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${CROWDIK_WARNINGS_AS_ERRORS}>:-Werror>
                       # Vulkan structs are written {VK_STRUCTURE_TYPE_...}, the rest zeroed.
                       -Wno-missing-field-initializers)

# CPU/GPU equivalence: lavapipe never fuses a*b+c into an FMA, so the C++ must not either.
# GCC contracts by default as soon as the target has FMA (-march=native on AVX2/AVX-512 hosts);
# -ffp-contract=off keeps every multiply and add separately rounded, as in the kernel. It is
# private to the targets whose arithmetic must match the kernel's (crowdik::core, crowdik::cpu, the tests): no
# installed header holds float code, so a user's build keeps its own flags.
add_library(crowdik_fp INTERFACE)
target_compile_options(crowdik_fp INTERFACE -ffp-contract=off)

if(CROWDIK_BUILD_TESTS)
  enable_testing()
endif()
# The rooms, each above the ones it links (docs/ARCHITECTURE.md): the model, the two solvers,
# the solvers' inputs, files in and out; then the programs.
add_subdirectory(core)
add_subdirectory(cpu_reference)
add_subdirectory(shaders)
add_subdirectory(host)
add_subdirectory(motion)
add_subdirectory(io)
if(CROWDIK_BUILD_BENCH OR CROWDIK_BUILD_TOOLS)
  add_subdirectory(draw)
endif()
if(CROWDIK_BUILD_TESTS OR CROWDIK_BUILD_BENCH OR CROWDIK_FUZZ)
  add_subdirectory(tests/support)
endif()
if(CROWDIK_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(CROWDIK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CROWDIK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(CROWDIK_PYTHON)
  add_subdirectory(python)
endif()
if(CROWDIK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# find_package(crowdik [COMPONENTS core cpu vk motion io]) for users: one export set per
# component (crowdik_<component>Targets.cmake), so that a user loads only the components asked
# for and their prerequisites, and needs only their packages (cmake/crowdikConfig.cmake.in lists
# them; tests/link configures a crowdik::cpu user with Vulkan, tinygltf and JSON disabled).
include(CMakePackageConfigHelpers)
set(crowdik_config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/crowdik)
set(crowdik_components core cpu vk motion io)  # each after the components it links
foreach(component IN LISTS crowdik_components)
  install(TARGETS crowdik_${component} EXPORT crowdik_${component})
  install(EXPORT crowdik_${component} NAMESPACE crowdik:: FILE crowdik_${component}Targets.cmake
          DESTINATION ${crowdik_config_dir})
endforeach()
install(DIRECTORY core/include/ cpu_reference/include/ host/include/ motion/include/ io/include/
        TYPE INCLUDE)
configure_file(cmake/crowdikConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/crowdikConfig.cmake @ONLY)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/crowdikConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/crowdikConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/crowdikConfigVersion.cmake DESTINATION ${crowdik_config_dir})

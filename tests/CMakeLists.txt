find_package(Catch2 2 REQUIRED)

# The suites' shared headers (test_support.h, the folders' *_support.h), included from tests/.
add_library(crowdik_test_headers INTERFACE)
target_include_directories(crowdik_test_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# Catch2's implementation, compiled once for both mains below (a static library: an object
# library's objects would reach only the targets that link it directly).
add_library(crowdik_catch STATIC catch_session.cpp)
target_link_libraries(crowdik_catch PUBLIC Catch2::Catch2)
add_library(crowdik_test_main OBJECT test_main.cpp)
target_link_libraries(crowdik_test_main PUBLIC crowdik_catch)
# The main of the executables that drive the kernels: --skip-without-vulkan makes a machine
# without a Vulkan device skip their tests (exit 77) instead of failing them.
add_library(crowdik_vk_test_main OBJECT vk_test_main.cpp)
target_link_libraries(crowdik_vk_test_main PUBLIC crowdik_catch crowdik::vk)
set(skip_without_vulkan --skip-without-vulkan)

# Tests mirror the sources: tests/cpu_reference for cpu_reference/, tests/host for host/.
add_executable(cpu_reference_tests
  cpu_reference/chain_solver_properties_test.cpp
  cpu_reference/chain_solver_orientation_pole_test.cpp
  cpu_reference/chain_solver_joint_limits_test.cpp
  cpu_reference/chain_solver_batch_validation_test.cpp
  cpu_reference/chain_solver_edge_cases_test.cpp
  cpu_reference/humanoid_rig_loading_test.cpp
  cpu_reference/humanoid_terrain_test.cpp
  cpu_reference/humanoid_grounding_test.cpp
  cpu_reference/humanoid_ground_state_test.cpp
  cpu_reference/humanoid_invalid_test.cpp
  cpu_reference/humanoid_arms_test.cpp
  cpu_reference/humanoid_bones_test.cpp
  cpu_reference/humanoid_world_to_local_test.cpp)
target_link_libraries(cpu_reference_tests PRIVATE crowdik_test_main crowdik_test_headers crowdik::cpu crowdik::motion
  crowdik_test_support crowdik_fp crowdik_warnings)
target_compile_definitions(cpu_reference_tests PRIVATE CROWDIK_RIG_DIR="${PROJECT_SOURCE_DIR}/rigs")
add_test(NAME cpu_properties COMMAND cpu_reference_tests "~[humanoid]")
add_test(NAME humanoid_edge_cases COMMAND cpu_reference_tests "[humanoid]")

add_executable(host_tests
  host/chain_solver_vk_equivalence_test.cpp
  host/vk_validation_layer_test.cpp
  host/vk_errors_test.cpp
  host/humanoid_vk_equivalence_test.cpp
  host/humanoid_vk_invalid_input_test.cpp
  host/humanoid_vk_motion_test.cpp
  host/humanoid_vk_characters_test.cpp
  host/humanoid_vk_limits_test.cpp
  host/humanoid_vk_walk.cpp
  host/humanoid_vk_support.cpp)
target_link_libraries(host_tests PRIVATE ${CMAKE_DL_LIBS} crowdik_vk_test_main crowdik_test_headers crowdik::cpu
  crowdik::vk crowdik::motion crowdik::io crowdik_test_support crowdik_fp crowdik_warnings)
target_compile_definitions(host_tests PRIVATE CROWDIK_RIG_DIR="${PROJECT_SOURCE_DIR}/rigs"
  CROWDIK_CHARACTER_DIR="${PROJECT_SOURCE_DIR}/scenes/characters")
add_test(NAME equivalence COMMAND host_tests ${skip_without_vulkan} "[equivalence]")
add_test(NAME vk_validation COMMAND host_tests ${skip_without_vulkan} "[validation]")
add_test(NAME vk_errors COMMAND host_tests ${skip_without_vulkan} "[errors]")
# The rig-shape cases apart from the others: each builds kernels for rigs of its own, and two
# processes keep both cores busy in the sanitizer run, where a kernel takes 11-35 s to build.
add_test(NAME humanoid_equivalence COMMAND host_tests ${skip_without_vulkan}
         "[humanoid-equivalence]~[rig-shapes]")
add_test(NAME humanoid_rig_shapes COMMAND host_tests ${skip_without_vulkan} "[rig-shapes]")
add_test(NAME humanoid_motion COMMAND host_tests ${skip_without_vulkan} "[motion]")
# The glTF test characters (scenes/characters) walked by both solvers.
add_test(NAME humanoid_characters COMMAND host_tests ${skip_without_vulkan} "[characters]")
set_tests_properties(equivalence vk_validation vk_errors humanoid_equivalence humanoid_rig_shapes
  humanoid_motion humanoid_characters PROPERTIES SKIP_RETURN_CODE 77)
# Without a Vulkan driver (the loader pointed at none) the kernels' tests say "skipped".
add_test(NAME skip_without_vulkan COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:host_tests>
         -P ${CMAKE_CURRENT_SOURCE_DIR}/skip_without_vulkan.cmake)
# The validation run must not pick up a user's layer settings file.
set_tests_properties(vk_validation PROPERTIES ENVIRONMENT "VK_LAYER_SETTINGS_PATH=/nonexistent")

# Files in and out (crowdik::io): the .glb read back with tinygltf, the BVH with a reader of the
# tests' own; scene files, PNG and mesh heightfields, glTF characters and their clips (their files
# edited as JSON in the tests), and clips played by a crowd (crowdik::motion, on those clips).
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
add_executable(io_tests io/crowd_glb_test.cpp io/crowd_glb_character_test.cpp io/bvh_test.cpp io/scene_test.cpp io/heightfield_png_test.cpp
  io/gltf_character_test.cpp io/gltf_clip_test.cpp motion/clip_test.cpp motion/crowd_test.cpp)
target_link_libraries(io_tests PRIVATE crowdik_test_main crowdik_test_headers crowdik::io crowdik::cpu
  crowdik::motion TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json crowdik_warnings)
target_compile_definitions(io_tests PRIVATE
  CROWDIK_CORPUS_DATA="${CMAKE_CURRENT_SOURCE_DIR}/corpus/data"
  CROWDIK_SCENE_DIR="${PROJECT_SOURCE_DIR}/scenes"
  CROWDIK_CHARACTER_DIR="${PROJECT_SOURCE_DIR}/scenes/characters")
add_test(NAME export_gltf COMMAND io_tests "[gltf]")
add_test(NAME export_bvh COMMAND io_tests "[bvh]")
# The crowd .glb with the tall character's own body as assimp reads it: one mesh and one skin per
# walker, each bound to that walker's joints; the Khronos validator's 0 errors and 0 warnings.
add_test(NAME export_gltf_assimp COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/assimp_crowd_glb.sh
         $<TARGET_FILE:io_tests> ${CMAKE_CURRENT_BINARY_DIR}/assimp_crowd_glb ${PROJECT_SOURCE_DIR})
# The crowd .glb with the tall character's own body posed by three.js's GLTFLoader in node: every
# walker's every joint within 1e-5 m of the solved pose at the first, a middle and the last frame.
add_test(NAME export_gltf_three COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/three_crowd_glb.sh
         $<TARGET_FILE:io_tests> ${CMAKE_CURRENT_BINARY_DIR}/three_crowd_glb ${PROJECT_SOURCE_DIR})
# A run's walker.bvh as three.js, assimp and the reader of bvh_test.cpp pose it (tests/web).
if(TARGET crowdik)
  add_test(NAME export_bvh_readers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bvh_readers.sh
           $<TARGET_FILE:crowdik> $<TARGET_FILE:io_tests> ${CMAKE_CURRENT_BINARY_DIR}/bvh_readers
           ${PROJECT_SOURCE_DIR})
  # A scene's .glb in parts (glb_per_file): each walker in them keyed as in the one .glb.
  add_test(NAME export_gltf_parts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/glb_parts.sh
           $<TARGET_FILE:crowdik> ${CMAKE_CURRENT_BINARY_DIR}/glb_parts ${PROJECT_SOURCE_DIR})
endif()
add_test(NAME import_scene COMMAND io_tests "[scene]")
add_test(NAME import_heightfield COMMAND io_tests "[heightfield]")
add_test(NAME import_character COMMAND io_tests "[character]")
add_test(NAME import_clip COMMAND io_tests "[clip]")
# Room to stand: the shipped scenes' walkers never within their spacing, areas too small refused.
add_test(NAME crowd_room COMMAND io_tests "[crowd]")

# The kernels' GLSL and the CPU reference's C++ define the same helper and stage names.
add_test(NAME mirror_names COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/mirror_names.cmake)

# Every include points down the rooms of docs/ARCHITECTURE.md, none climbs ("../"); the check
# itself catches both (its self-test).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layering.py ${PROJECT_SOURCE_DIR})
add_test(NAME layering_self_test COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layering.py --self-test)

# The C++ sources as clang-format writes them (.clang-format at the top).
find_program(CROWDIK_CLANG_FORMAT clang-format REQUIRED)
add_test(NAME format COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DCLANG_FORMAT=${CROWDIK_CLANG_FORMAT}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/format.cmake)

# The installed package as users see it: find_package and the README's code (package/), the
# installed headers' contracts (header_hygiene), linking beside an engine's own Vulkan (link/).
include(package/tests.cmake)
include(link/tests.cmake)
# The model's types as users write them (core/).
include(core/tests.cmake)
add_subdirectory(corpus)
include(io/security.cmake)
include(io/characters.cmake)
include(characters/tests.cmake)
include(cli/memory_limit.cmake)

# The longest first, so that no core idles at the end of a run: ctest starts the tests of a
# higher COST first (in a fresh tree, before it has timed them; CI's is fresh). Each cost is
# the test's seconds in CI's sanitizer run (CROWDIK_TEST_SCALE=0.25); for the tests that run in
# the release suite only (scripts/dev.sh), about twice their release seconds, as the others.
set_tests_properties(humanoid_rig_shapes PROPERTIES COST 300)
set_tests_properties(humanoid_motion PROPERTIES COST 142)
set_tests_properties(equivalence PROPERTIES COST 130)
set_tests_properties(humanoid_characters PROPERTIES COST 112)
set_tests_properties(humanoid_equivalence PROPERTIES COST 74)
set_tests_properties(vk_validation PROPERTIES COST 30)
set_tests_properties(find_package PROPERTIES COST 25)
set_tests_properties(crowd_room PROPERTIES COST 14)
if(TARGET crowdik)
  set_tests_properties(inspect_run_tall inspect_run_stocky PROPERTIES COST 25)
endif()
foreach(name IN LISTS CROWDIK_WILD_CHARACTERS)
  if(TEST inspect_run_wild_${name})
    set_tests_properties(inspect_run_wild_${name} PROPERTIES COST 25)
  endif()
endforeach()
if(TEST wild_characters_motion)
  set_tests_properties(wild_characters_motion PROPERTIES COST 187)
endif()

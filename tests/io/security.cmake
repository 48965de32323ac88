# Files from strangers (docs/SECURITY.md): what the readers open and what the writers write
# through, each case labelled security (ctest -L security).
add_executable(io_security_tests ${CMAKE_CURRENT_LIST_DIR}/gltf_files_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_files_test.cpp ${CMAKE_CURRENT_LIST_DIR}/full_disk_test.cpp)
target_link_libraries(io_security_tests PRIVATE crowdik_test_main crowdik::io crowdik::cpu
  crowdik::motion crowdik_warnings)
target_compile_definitions(io_security_tests PRIVATE
  CROWDIK_CHARACTER_DIR="${PROJECT_SOURCE_DIR}/scenes/characters"
  CROWDIK_SCENE_DIR="${PROJECT_SOURCE_DIR}/scenes")
add_test(NAME security_gltf_files COMMAND io_security_tests "[gltf-files]")
add_test(NAME security_scene_files COMMAND io_security_tests "[scene-files]")
add_test(NAME security_full_disk COMMAND io_security_tests "[full-disk]")
set_tests_properties(security_gltf_files security_scene_files security_full_disk
                     PROPERTIES LABELS security)
if(TARGET crowdik)
  add_test(NAME security_outputs COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/hostile_outputs.sh
           $<TARGET_FILE:crowdik> ${CMAKE_CURRENT_BINARY_DIR}/hostile_outputs)
  set_tests_properties(security_outputs PROPERTIES LABELS security)
endif()

# Files from strangers (docs/SECURITY.md): what the readers open and what the writers write
# through, each case labelled security (ctest -L security).
add_executable(io_security_tests ${CMAKE_CURRENT_LIST_DIR}/gltf_files_test.cpp)
target_link_libraries(io_security_tests PRIVATE crowdik_test_main crowdik::io crowdik_warnings)
target_compile_definitions(io_security_tests PRIVATE
  CROWDIK_CHARACTER_DIR="${PROJECT_SOURCE_DIR}/scenes/characters")
add_test(NAME security_gltf_files COMMAND io_security_tests "[gltf-files]")
set_tests_properties(security_gltf_files PROPERTIES LABELS security)

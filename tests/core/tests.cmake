# The model's types as users write them (defaults, output sizes, quaternion order), and the
# crowd animators' thread count.
add_executable(core_tests ${CMAKE_CURRENT_LIST_DIR}/user_types_test.cpp)
target_link_libraries(core_tests PRIVATE crowdik_test_main crowdik_test_headers crowdik::cpu
  crowdik::motion crowdik_fp crowdik_warnings)
add_test(NAME core_types COMMAND core_tests "[types]")
# No identity written w-last to glm's w-first constructor in the sources and the docs (the
# check's self-test: that one is caught).
add_test(NAME quat_order COMMAND Python3::Interpreter ${CMAKE_CURRENT_LIST_DIR}/quat_order.py
         ${PROJECT_SOURCE_DIR})
add_test(NAME quat_order_self_test COMMAND Python3::Interpreter
         ${CMAKE_CURRENT_LIST_DIR}/quat_order.py --self-test)
# The public entries that read a rig or a terrain check them before they index (rigs edited in
# code, terrains built by hand).
target_sources(core_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/entry_checks_test.cpp)
add_test(NAME security_entry_checks COMMAND core_tests "[entry-checks]")
set_tests_properties(security_entry_checks PROPERTIES LABELS security)
# Names and files from strangers' files (crowdik::io): BVH joint names one word each and unique,
# PNG heightfields refused by their structure (a wrong CRC, a size past the limit).
add_test(NAME security_bvh_names COMMAND io_tests "[bvh-names]")
add_test(NAME security_png_structure COMMAND io_tests "[png-structure]")
set_tests_properties(security_bvh_names security_png_structure PROPERTIES LABELS security)

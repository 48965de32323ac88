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

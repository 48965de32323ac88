# find_package(crowdik) from an installed tree, as a user's project does, with every C++ block of
# the README and of docs/API.md built and run (run.cmake).
add_test(NAME find_package COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR}
         -DREADME=${PROJECT_SOURCE_DIR}/README.md -DAPI_DOC=${PROJECT_SOURCE_DIR}/docs/API.md
         -DSOURCE=${CMAKE_CURRENT_LIST_DIR} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
         -DTEST_SUPPORT=$<TARGET_FILE:crowdik_test_support> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package
         # The consumer is built as this tree is (its compiler and flags: a sanitizer build's
         # libraries need the sanitizer's runtime).
         "-DCONSUMER_CXX=${CMAKE_CXX_COMPILER}" "-DCONSUMER_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
         -P ${CMAKE_CURRENT_LIST_DIR}/run.cmake)
# The installed headers' comments state contracts: no timings, measurements, work history or
# issue numbers, and every file they name exists; the self-test proves that each rule fires.
add_test(NAME header_hygiene COMMAND Python3::Interpreter ${CMAKE_CURRENT_LIST_DIR}/../header_hygiene.py ${PROJECT_SOURCE_DIR})
add_test(NAME header_hygiene_self_test COMMAND Python3::Interpreter ${CMAKE_CURRENT_LIST_DIR}/../header_hygiene.py --self-test)

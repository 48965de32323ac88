# Linking beside an engine: crowdik::vk with the system Vulkan loader, crowdik::cpu alone. Each
# check installs the build tree into a clean prefix of its own and builds this folder's consumer
# against it (run.cmake says what each one checks).
foreach(check link_beside_vulkan cpu_only_consumer)
  add_test(NAME ${check} COMMAND ${CMAKE_COMMAND} -DCHECK=${check} -DBUILD=${PROJECT_BINARY_DIR}
           -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DSOURCE=${CMAKE_CURRENT_LIST_DIR}
           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/link/${check}
           # The consumer is built as this tree is (a sanitizer build's libraries need the
           # sanitizer's runtime).
           "-DCONSUMER_CXX=${CMAKE_CXX_COMPILER}" "-DCONSUMER_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
           -P ${CMAKE_CURRENT_LIST_DIR}/run.cmake)
endforeach()

# The Vulkan backend under an address-space limit (tests/cli/vulkan_memory_limit.sh): one
# sentence saying out of memory, or a finished run; never a signal. Included by
# tests/CMakeLists.txt, where the crowdik program is built.
if(TARGET crowdik)
  # AddressSanitizer reserves terabytes of address space: under it no limit can be set.
  set(memory_limit_sanitized "")
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
    set(memory_limit_sanitized sanitized)
  endif()
  add_test(NAME cli_vulkan_memory_limit
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/vulkan_memory_limit.sh $<TARGET_FILE:crowdik>
                   ${CMAKE_CURRENT_BINARY_DIR}/memory_limit ${PROJECT_SOURCE_DIR}
                   ${memory_limit_sanitized})
  set_tests_properties(cli_vulkan_memory_limit PROPERTIES LABELS security SKIP_RETURN_CODE 77
                       TIMEOUT 900)
endif()

# host_tests --skip-without-vulkan with the Vulkan loader pointed at no driver must exit 77
# (ctest's skip code) and say why, not fail. Usage: cmake -DEXE=host_tests -P this-file
set(ENV{VK_ICD_FILENAMES} /nonexistent/icd.json)
set(ENV{VK_DRIVER_FILES} /nonexistent/icd.json)
execute_process(COMMAND ${EXE} --skip-without-vulkan "[errors]" RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "exit ${rc}: ${out}${err}")
if(NOT rc EQUAL 77 OR NOT out MATCHES "skipped: no Vulkan driver")
  message(FATAL_ERROR "expected exit 77 and \"skipped: no Vulkan driver ...\"")
endif()

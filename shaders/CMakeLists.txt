# Shaders are compiled at build time into SPIR-V headers in the build tree (never the source
# tree) and embedded in crowdik::vk, so nothing is looked up at run time.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
set(CROWDIK_SHADER_DIR ${CMAKE_CURRENT_BINARY_DIR}/include PARENT_SCOPE)
set(shared_sources chain_stages.glsl fabrik_math.glsl
    ${PROJECT_SOURCE_DIR}/cpu_reference/include/crowdik/layout.h)
set(spv_headers)
foreach(kernel chain_solver humanoid_solver)
  string(REPLACE "_" ";" words ${kernel})
  set(symbol k)
  foreach(word ${words})
    string(SUBSTRING ${word} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${word} 1 -1 rest)
    string(APPEND symbol ${first}${rest})
  endforeach()
  set(header ${CMAKE_CURRENT_BINARY_DIR}/include/${kernel}.spv.h)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/include
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.1 --quiet
            -I${PROJECT_SOURCE_DIR}/cpu_reference/include -I${CMAKE_CURRENT_SOURCE_DIR}
            --vn ${symbol}Spv -o ${header} ${CMAKE_CURRENT_SOURCE_DIR}/${kernel}.comp
    DEPENDS ${kernel}.comp ${shared_sources}
    COMMENT "glslangValidator ${kernel}.comp"
    VERBATIM)
  list(APPEND spv_headers ${header})
endforeach()
add_custom_target(crowdik_shaders DEPENDS ${spv_headers})

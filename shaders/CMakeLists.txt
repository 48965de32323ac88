# Shaders are compiled at build time into SPIR-V headers in the build tree (never the source
# tree) and embedded in crowdik::vk, so nothing is looked up at run time.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
set(CROWDIK_SHADER_DIR ${CMAKE_CURRENT_BINARY_DIR}/include PARENT_SCOPE)
set(spv_header ${CMAKE_CURRENT_BINARY_DIR}/include/chain_solver.spv.h)
add_custom_command(
  OUTPUT ${spv_header}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/include
  COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.1 --quiet
          -I${PROJECT_SOURCE_DIR}/cpu_reference/include -I${CMAKE_CURRENT_SOURCE_DIR}
          --vn kChainSolverSpv -o ${spv_header} ${CMAKE_CURRENT_SOURCE_DIR}/chain_solver.comp
  DEPENDS chain_solver.comp chain_stages.glsl fabrik_math.glsl ${PROJECT_SOURCE_DIR}/cpu_reference/include/crowdik/layout.h
  COMMENT "glslangValidator chain_solver.comp"
  VERBATIM)
add_custom_target(crowdik_shaders DEPENDS ${spv_header})

find_package(VulkanHeaders REQUIRED)

# volk: Debian's libvulkan-volk-dev ships its source (volk.h, volk.c) with no CMake config or
# pkg-config file, so the source is found on the include path and compiled here, outside the
# warnings target.
find_file(CROWDIK_VOLK_SOURCE volk.c PATH_SUFFIXES volk REQUIRED
          DOC "volk.c of libvulkan-volk-dev (or any volk source tree)")
add_library(crowdik_volk OBJECT ${CROWDIK_VOLK_SOURCE})
set_target_properties(crowdik_volk PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(crowdik_volk PUBLIC VK_NO_PROTOTYPES)
target_link_libraries(crowdik_volk PUBLIC Vulkan::Headers)

add_library(crowdik_vk src/context.cpp src/kernel.cpp src/chain_solver_vk.cpp src/humanoid_solver_vk.cpp
            $<TARGET_OBJECTS:crowdik_volk>)
add_library(crowdik::vk ALIAS crowdik_vk)
add_dependencies(crowdik_vk crowdik_shaders)
set_target_properties(crowdik_vk PROPERTIES EXPORT_NAME vk POSITION_INDEPENDENT_CODE ON)
target_include_directories(crowdik_vk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CROWDIK_SHADER_DIR})
target_compile_definitions(crowdik_vk PRIVATE VK_NO_PROTOTYPES)
target_link_libraries(crowdik_vk PUBLIC crowdik_core ${CMAKE_DL_LIBS}
  # parallel.h of the model: the host splits its large copies the same way.
  PRIVATE $<BUILD_INTERFACE:crowdik_core_internal> $<BUILD_INTERFACE:Vulkan::Headers> $<BUILD_INTERFACE:crowdik_warnings>)

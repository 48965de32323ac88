# tests/link's consumer, configured by run.cmake against an installed crowdik as a user's project
# would be. What it asks for and builds comes from run.cmake (lists written with commas):
#   COMPONENTS, OPTIONAL   find_package(crowdik REQUIRED COMPONENTS ... OPTIONAL_COMPONENTS ...)
#   EXPECT_TARGETS         the crowdik:: targets that must then exist; the others must not
#   PROGRAMS               consumer_cpu (crowdik::cpu alone), consumer_vk (crowdik::vk alone),
#                          beside_vulkan (crowdik::vk and the system loader, -lvulkan)
#   PACKAGE_SOURCES        tests/package, whose consumers and hand-made chains are reused
#   POISON                 a folder put first on the include path whose vulkan/, volk.h,
#                          tiny_gltf.h and nlohmann/ headers are #error: what a program includes
#                          through crowdik's headers must not need them
cmake_minimum_required(VERSION 3.25)
project(crowdik_link_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
foreach(list COMPONENTS OPTIONAL EXPECT_TARGETS PROGRAMS)
  string(REPLACE "," ";" ${list} "${${list}}")
endforeach()

find_package(crowdik REQUIRED COMPONENTS ${COMPONENTS} OPTIONAL_COMPONENTS ${OPTIONAL})
foreach(component core cpu vk motion io)
  if(component IN_LIST EXPECT_TARGETS AND NOT TARGET crowdik::${component})
    message(FATAL_ERROR "find_package(crowdik COMPONENTS ${COMPONENTS}) defined no crowdik::${component}")
  elseif(NOT component IN_LIST EXPECT_TARGETS AND TARGET crowdik::${component})
    message(FATAL_ERROR "find_package(crowdik COMPONENTS ${COMPONENTS}) defined crowdik::${component}, not asked for")
  endif()
endforeach()
foreach(component IN LISTS OPTIONAL)
  message(STATUS "crowdik_${component}_FOUND: ${crowdik_${component}_FOUND}")
endforeach()

set(consumer_cpu_sources ${PACKAGE_SOURCES}/consumer_cpu.cpp)
set(consumer_cpu_links crowdik::cpu)
set(consumer_vk_sources ${PACKAGE_SOURCES}/consumer.cpp)
set(consumer_vk_links crowdik::vk)
set(beside_vulkan_sources beside_vulkan.cpp)
set(beside_vulkan_links crowdik::vk vulkan)
foreach(program IN LISTS PROGRAMS)
  add_executable(${program} ${${program}_sources})
  target_link_libraries(${program} PRIVATE ${${program}_links})
  target_include_directories(${program} PRIVATE ${PACKAGE_SOURCES})
  if(POISON)
    target_include_directories(${program} BEFORE PRIVATE ${POISON})
  endif()
endforeach()

# ctest's link checks (cmake -DCHECK=<check> -DBUILD=<build tree> -DLIBDIR=<lib dir>
# -DSOURCE=<this folder> -DWORK=<scratch folder> -DCONSUMER_CXX=... -DCONSUMER_CXX_FLAGS=...
# -P run.cmake): install the build tree into a clean prefix under WORK, then configure, build and
# run this folder's consumer (CMakeLists.txt) against it, as a user's project would.
#
# CHECK=link_beside_vulkan: libcrowdik_vk.a defines and references no vk* or volk* symbol
# (volk's names carry crowdik's prefix, host/CMakeLists.txt); a program linking crowdik::vk and
# the system loader (-lvulkan) links, its loader calls reach the loader, and crowdik solves
# beside them; a program of crowdik::vk alone builds with the Vulkan packages disabled and the
# Vulkan headers made #error, and needs no libvulkan (crowdik opens the loader at run time).
#
# CHECK=cpu_only_consumer: find_package(crowdik COMPONENTS cpu) with tinygltf, Vulkan and JSON
# disabled and their headers made #error defines crowdik::core and crowdik::cpu only; its
# program builds, needs neither libvulkan nor libtinygltf, and solves. Asked for crowdik::io
# without tinygltf, find_package fails naming TinyGLTF (the disabling bites); an optional io is
# left out; an unknown component is refused.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)

# expect(<rc> <output> <what> [FAILS_WITH <regex>]): stops the check unless the step succeeded,
# or, with FAILS_WITH, unless it failed with a message matching <regex>.
function(expect rc output what)
  cmake_parse_arguments(PARSE_ARGV 3 arg "" "FAILS_WITH" "")
  if(arg_FAILS_WITH)
    if(rc EQUAL 0 OR NOT output MATCHES "${arg_FAILS_WITH}")
      message(FATAL_ERROR "${what}: expected to fail with \"${arg_FAILS_WITH}\", got (${rc}):\n${output}")
    endif()
    message("${what}: failed as expected (\"${arg_FAILS_WITH}\")")
  elseif(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${output}")
  else()
    message("${what}:\n${output}")
  endif()
endfunction()

execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
expect(${rc} "${out}" "install")

# The headers a consumer's program must be able to do without: each one is #error.
set(poison ${WORK}/poison)
foreach(header vulkan/vulkan.h vulkan/vulkan_core.h volk.h tiny_gltf.h nlohmann/json.hpp
               nlohmann/json_fwd.hpp)
  file(WRITE ${poison}/${header} "#error \"${header} included through crowdik's headers\"\n")
endforeach()

# consumer(<name> [FAILS_WITH <regex>] [PROGRAMS <program>] [ARGS <cmake -D...>]): configures
# the consumer into WORK/<name> (expected to fail with FAILS_WITH), builds the program. Lists
# in ARGS are written with commas.
function(consumer name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "FAILS_WITH" "PROGRAMS;ARGS")
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/${name}
                  -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
                  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CONSUMER_CXX}
                  "-DCMAKE_CXX_FLAGS=${CONSUMER_CXX_FLAGS}" -DPACKAGE_SOURCES=${SOURCE}/../package
                  -DPROGRAMS=${arg_PROGRAMS} ${arg_ARGS}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(arg_FAILS_WITH)
    expect(${rc} "${out}" "configure ${name}" FAILS_WITH "${arg_FAILS_WITH}")
    return()
  endif()
  expect(${rc} "${out}" "configure ${name}")
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK}/${name}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  expect(${rc} "${out}" "build ${name}")
endfunction()

# needs(<program> <regex> YES|NO): whether the program's dynamic section lists a library
# matching <regex> must be YES or NO.
function(needs program regex want)
  execute_process(COMMAND readelf -d ${program} RESULT_VARIABLE rc OUTPUT_VARIABLE dynamic
                  ERROR_VARIABLE dynamic)
  expect(${rc} "" "readelf -d ${program}")
  string(REGEX MATCHALL "\\(NEEDED\\)[^\n]*" needed "${dynamic}")
  if(NOT needed)
    message(FATAL_ERROR "readelf -d ${program}: no NEEDED entry:\n${dynamic}")
  endif()
  set(found NO)
  if(needed MATCHES "${regex}")
    set(found YES)
  endif()
  if(NOT found STREQUAL want)
    message(FATAL_ERROR "${program}: needs a library matching ${regex}: ${found}, expected ${want}:\n${needed}")
  endif()
  message("${program}: needs a library matching ${regex}: ${found}")
endfunction()

function(run_program program)
  execute_process(COMMAND ${program} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  expect(${rc} "${out}" "${program}")
endfunction()

set(no_vulkan -DCMAKE_DISABLE_FIND_PACKAGE_VulkanHeaders=ON -DCMAKE_DISABLE_FIND_PACKAGE_Vulkan=ON)
set(no_io_packages -DCMAKE_DISABLE_FIND_PACKAGE_TinyGLTF=ON -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON)

if(CHECK STREQUAL "link_beside_vulkan")
  set(library ${prefix}/${LIBDIR}/libcrowdik_vk.a)
  execute_process(COMMAND nm --format=posix ${library} RESULT_VARIABLE rc OUTPUT_VARIABLE symbols
                  ERROR_VARIABLE error)
  expect(${rc} "${error}" "nm ${library}")
  # posix format: "name type value size"; a global definition has an upper-case type, a
  # reference U.
  if(NOT symbols MATCHES "(^|\n)crowdik_volkInitialize T " OR NOT symbols MATCHES "(^|\n)crowdik_vkCreateInstance [BDS] ")
    message(FATAL_ERROR "${library}: no crowdik_volkInitialize or crowdik_vkCreateInstance defined: "
            "is volk renamed (host/CMakeLists.txt)?")
  endif()
  string(REGEX MATCHALL "(^|\n)(vk|volk)[A-Z][A-Za-z0-9_]* [A-TV-Z] " leaked "${symbols}")
  string(REGEX MATCHALL "(^|\n)(vk|volk)[A-Z][A-Za-z0-9_]* U " referenced "${symbols}")
  if(leaked OR referenced)
    message(FATAL_ERROR "${library} defines or references volk's names unprefixed, which a "
            "program's own Vulkan loader or volk would clash with:\n${leaked}\n${referenced}")
  endif()
  message("${library}: no vk* or volk* symbol defined or referenced")

  consumer(beside_vulkan PROGRAMS beside_vulkan ARGS -DCOMPONENTS=vk -DEXPECT_TARGETS=core,vk)
  needs(${WORK}/beside_vulkan/beside_vulkan "libvulkan" YES)
  run_program(${WORK}/beside_vulkan/beside_vulkan)

  consumer(vk_alone PROGRAMS consumer_vk ARGS -DCOMPONENTS=vk -DEXPECT_TARGETS=core,vk
           -DPOISON=${poison} ${no_vulkan})
  needs(${WORK}/vk_alone/consumer_vk "libvulkan" NO)
elseif(CHECK STREQUAL "cpu_only_consumer")
  consumer(cpu_only PROGRAMS consumer_cpu ARGS -DCOMPONENTS=cpu -DEXPECT_TARGETS=core,cpu
           -DPOISON=${poison} ${no_vulkan} ${no_io_packages})
  needs(${WORK}/cpu_only/consumer_cpu "vulkan|tinygltf" NO)
  run_program(${WORK}/cpu_only/consumer_cpu)

  consumer(io_without_tinygltf ARGS -DCOMPONENTS=io ${no_io_packages}
           FAILS_WITH "crowdik::io needs the package TinyGLTF, not found")
  # An optional io left out still loads its prerequisite motion, which needs no package.
  consumer(io_optional ARGS -DCOMPONENTS=cpu -DOPTIONAL=io -DEXPECT_TARGETS=core,cpu,motion
           ${no_io_packages})
  consumer(unknown_component ARGS -DCOMPONENTS=cpu,gpu FAILS_WITH "no component \"gpu\"")
else()
  message(FATAL_ERROR "CHECK=${CHECK}: expected link_beside_vulkan or cpu_only_consumer")
endif()

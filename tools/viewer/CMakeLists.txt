# The crowd viewer page (index.html, viewer.js): three.js (npm, pinned by package-lock.json)
# and viewer.js bundled by esbuild into one classic script, so that the page runs from disk with
# no server and no CDN. Built when `npm ci --prefix tools/viewer` has installed the packages
# (scripts/dev.sh does); `crowdik crowd --viewer` embeds the two files and writes them beside
# its .glb.
set(esbuild ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/.bin/esbuild)
if(NOT EXISTS ${esbuild})
  message(STATUS "crowdik viewer: not built (run: npm ci --prefix tools/viewer)")
  return()
endif()
set(CROWDIK_VIEWER_DIR ${CMAKE_CURRENT_BINARY_DIR}/page PARENT_SCOPE)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/page/viewer.js ${CMAKE_CURRENT_BINARY_DIR}/page/index.html
  COMMAND ${esbuild} ${CMAKE_CURRENT_SOURCE_DIR}/viewer.js --bundle --format=iife --minify
          --log-level=warning --outfile=${CMAKE_CURRENT_BINARY_DIR}/page/viewer.js
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/index.html
          ${CMAKE_CURRENT_BINARY_DIR}/page/index.html
  DEPENDS viewer.js index.html package-lock.json
  COMMENT "esbuild viewer.js"
  VERBATIM)
add_custom_target(crowdik_viewer DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/page/viewer.js
                                         ${CMAKE_CURRENT_BINARY_DIR}/page/index.html)

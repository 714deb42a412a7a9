# The clamber command line: thin subcommands over the libraries.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(clamber ${cli_sources})
target_link_libraries(clamber PRIVATE clamber_core clamber_fields clamber_geometry
  CLI11::CLI11 nlohmann_json::nlohmann_json)

# viewer.html's template (three.js and the player inlined) beside the binary, built by node +
# esbuild from viewer/ when tools/setup has installed its npm packages (docs/viewer.md).
# Without them clamber still builds; `clamber plan` then warns and skips viewer.html.
find_program(NODE_EXECUTABLE node)
set(viewer_modules ${PROJECT_SOURCE_DIR}/viewer/node_modules)
if(NODE_EXECUTABLE AND EXISTS ${viewer_modules}/esbuild AND EXISTS ${viewer_modules}/three)
  file(GLOB viewer_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/viewer/src/*.js)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/clamber-viewer.html
    COMMAND ${NODE_EXECUTABLE} ${PROJECT_SOURCE_DIR}/viewer/build.mjs ${CMAKE_CURRENT_BINARY_DIR}/clamber-viewer.html
    DEPENDS ${PROJECT_SOURCE_DIR}/viewer/build.mjs ${PROJECT_SOURCE_DIR}/viewer/page.html ${viewer_sources}
            ${PROJECT_SOURCE_DIR}/viewer/package-lock.json
    COMMENT "Bundling three.js and the player into clamber-viewer.html")
  add_custom_target(clamber_viewer ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/clamber-viewer.html)
  add_dependencies(clamber clamber_viewer)
else()
  message(WARNING "viewer/node_modules is missing (run tools/setup): clamber plan will not write viewer.html")
endif()

# The clamber command line: thin subcommands over the libraries.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(clamber ${cli_sources})
target_link_libraries(clamber PRIVATE clamber_core clamber_fields clamber_geometry
  CLI11::CLI11 nlohmann_json::nlohmann_json)

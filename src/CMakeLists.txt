# Character models, planner core, locomotion FSM, heuristics, smoothing, motion export.
file(GLOB_RECURSE core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(clamber_core STATIC ${core_sources})
target_include_directories(clamber_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(clamber_core
  PUBLIC clamber_fields clamber_geometry glm::glm
  PRIVATE nlohmann_json::nlohmann_json TBB::tbb TinyGLTF::TinyGLTF)

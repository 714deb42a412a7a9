# One GoogleTest executable per test file (*_test.cpp); each links all clamber libraries.
include(GoogleTest)
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE clamber_core clamber_fields clamber_geometry
    GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE
    CLAMBER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CLAMBER_BINARY="$<TARGET_FILE:clamber>")
  add_dependencies(${name} clamber)
  # outputs_test starts Chromium and Blender, which take both cores: its tests run alone, so
  # that the timing tests (Plan.HonoursItsTimeLimit) measure clamber rather than a browser.
  set(serial "")
  if(name STREQUAL "outputs_test")
    set(serial RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ${serial})
endforeach()

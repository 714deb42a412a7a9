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

# Scripts and suites outside GoogleTest, each run through CTest so CI counts them.
if(CLAMBER_BUILD_PYTHON)
  # The Python module (tests/python, pytest) and the batch command's end-to-end tests.
  add_test(NAME python_module
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  # release-only: an ASan-built module cannot load into Debian's (uninstrumented) python3.
  set_tests_properties(python_module PROPERTIES TIMEOUT 600 LABELS release-only ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CLAMBER_BINARY=$<TARGET_FILE:clamber>;CLAMBER_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
# find_package(clamber) from an outside project against a package installed to a temp prefix.
add_test(NAME install_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
# release-only: the outside project links the installed libraries without -fsanitize.
set_tests_properties(install_package PROPERTIES TIMEOUT 600 LABELS release-only)
# A one-node Slurm cluster on this machine runs a 2-task array (needs root, slurm-wlm, munge).
add_test(NAME slurm_array
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_array_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:clamber>)
set_tests_properties(slurm_array PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

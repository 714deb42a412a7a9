cmake_minimum_required(VERSION 3.20)
project(clamber VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# OpenVDB and Embree code is ~10x slower at -O0 and CGAL warns on Debug: default to Release.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CLAMBER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CLAMBER_BUILD_BENCH "Build the benchmarks" ON)
option(CLAMBER_BUILD_PYTHON "Build the Python module (build/python/clamber)" ON)
# Debian's interpreter is the one pybind11-dev and python3-numpy serve; a pyenv or venv
# python3 first on PATH would not see them. -DPython3_EXECUTABLE=... picks another.
if(CLAMBER_BUILD_PYTHON AND NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the clamber module")
endif()
# The static libraries also go into the Python module (a shared object) and other projects.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# TBB must be found before OpenVDB (BUILDING-NOTES: duplicate export-set targets otherwise).
find_package(TBB CONFIG REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_package(CGAL REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)  # CONFIG: CGAL ships a FindOpenMesh that fails here
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TinyGLTF REQUIRED)  # Debian libtinygltf-dev: a shared library, not header-only
find_package(PNG REQUIRED)       # libpng: --png slices, screenshot checks in the tests

add_compile_options(-Wall -Wextra)

# CLAMBER_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer, every report fatal
# (tools/test builds this in build-asan/ beside the Release build; docs/reliability.md).
option(CLAMBER_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(CLAMBER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

# One library per folder; dependencies point one way: tools -> src -> fields -> geometry.
add_subdirectory(geometry)
add_subdirectory(fields)
add_subdirectory(src)
add_subdirectory(tools)
# The libraries are position-independent (see above), which by default lets every global
# function be interposed at load time, so a call to one from its own file is never inlined
# (Contacts::anchor in ContactKinematics::satisfy). Nothing interposes clamber's functions.
foreach(library clamber_geometry clamber_fields clamber_core)
  target_compile_options(${library} PRIVATE -fno-semantic-interposition)
endforeach()
if(CLAMBER_BUILD_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/Install.cmake)

if(CLAMBER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(CLAMBER_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

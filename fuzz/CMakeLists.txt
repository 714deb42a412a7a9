# libFuzzer targets for every reader clamber has (docs/reliability.md). A separate build
# with clang, AddressSanitizer and UndefinedBehaviorSanitizer:
#   cmake -S fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-14
#   cmake --build build-fuzz
# Each target links only the readers' own sources (no OpenVDB, no CGAL), so the build
# takes about a minute. tools/test runs each target briefly; bench/fuzz_campaign.sh runs long.
cmake_minimum_required(VERSION 3.20)
project(clamber_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()

set(CLAMBER_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(OpenMesh CONFIG REQUIRED)
find_package(embree 3 REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_compile_options(${sanitizers} -fsanitize=fuzzer-no-link)
add_link_options(${sanitizers})

# The readers: mesh files, scene.json (with its grasp list), motion.json, CLI numbers.
add_library(clamber_readers STATIC
  ${CLAMBER_ROOT}/geometry/Mesh.cpp
  ${CLAMBER_ROOT}/geometry/InputFile.cpp
  ${CLAMBER_ROOT}/geometry/AtomicWrite.cpp
  ${CLAMBER_ROOT}/geometry/GraspTypes.cpp
  ${CLAMBER_ROOT}/geometry/PlaneFrame.cpp
  ${CLAMBER_ROOT}/geometry/MeshFrame.cpp
  ${CLAMBER_ROOT}/geometry/Collision.cpp
  ${CLAMBER_ROOT}/src/scene/Scene.cpp
  ${CLAMBER_ROOT}/src/motion/MotionIO.cpp
  ${CLAMBER_ROOT}/src/character/Skeleton.cpp
  ${CLAMBER_ROOT}/tools/CliUtil.cpp)
target_include_directories(clamber_readers PUBLIC ${CLAMBER_ROOT})
target_link_libraries(clamber_readers PUBLIC glm::glm nlohmann_json::nlohmann_json CLI11::CLI11
  OpenMeshCore embree)

function(clamber_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE clamber_readers)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE ${ARGN})
endfunction()

# One mesh target per format; PLY and STL twice, seeded with ASCII or binary files.
clamber_fuzzer(fuzz_obj        fuzz_mesh.cpp CLAMBER_FUZZ_EXTENSION="obj")
clamber_fuzzer(fuzz_off        fuzz_mesh.cpp CLAMBER_FUZZ_EXTENSION="off")
clamber_fuzzer(fuzz_ply_ascii  fuzz_mesh.cpp CLAMBER_FUZZ_EXTENSION="ply")
clamber_fuzzer(fuzz_ply_binary fuzz_mesh.cpp CLAMBER_FUZZ_EXTENSION="ply")
clamber_fuzzer(fuzz_stl_ascii  fuzz_mesh.cpp CLAMBER_FUZZ_EXTENSION="stl")
clamber_fuzzer(fuzz_stl_binary fuzz_mesh.cpp CLAMBER_FUZZ_EXTENSION="stl")
clamber_fuzzer(fuzz_scene      fuzz_scene.cpp)
clamber_fuzzer(fuzz_grasp_list fuzz_grasp_list.cpp)
clamber_fuzzer(fuzz_motion     fuzz_motion.cpp)
clamber_fuzzer(fuzz_cli_numbers fuzz_cli_numbers.cpp)

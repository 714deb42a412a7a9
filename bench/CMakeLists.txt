# Throughput benchmarks (Google Benchmark): run ./build/bench/<name>, not part of ctest.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE clamber_core clamber_fields clamber_geometry
    benchmark::benchmark TBB::tbb)
endforeach()

# Not a benchmark: whether the humanoid can stand at scenes' ends (docs/corpus3d.md).
add_executable(standing_check standing_check.cpp)
target_link_libraries(standing_check PRIVATE clamber_core clamber_fields clamber_geometry)

# Mesh I/O and validation (OpenMesh), collision (Embree), planar slices (CGAL), grasp extraction.
file(GLOB geometry_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(clamber_geometry STATIC ${geometry_sources})
target_include_directories(clamber_geometry PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(clamber_geometry
  PUBLIC glm::glm
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE OpenMeshCore OpenMeshTools embree CGAL::CGAL TBB::tbb PNG::PNG)

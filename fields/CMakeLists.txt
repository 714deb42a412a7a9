# Voxelisation, wavefront distance, potential and VDB export (OpenVDB).
file(GLOB fields_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(clamber_fields STATIC ${fields_sources})
target_include_directories(clamber_fields PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(clamber_fields
  PUBLIC clamber_geometry glm::glm
  PRIVATE OpenVDB::openvdb TBB::tbb)

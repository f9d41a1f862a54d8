# core: error types (and the known names a failed lookup lists), SI vectors, the progress line,
# stop requests (signals), atomic file writes and the code version; used by every library.
add_library(beltlab_core STATIC progress.cpp stop_request.cpp atomic_file.cpp)
target_include_directories(beltlab_core PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(beltlab_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
add_dependencies(beltlab_core beltlab_version)
if(TARGET beltlab_layering)
  add_dependencies(beltlab_core beltlab_layering)
endif()

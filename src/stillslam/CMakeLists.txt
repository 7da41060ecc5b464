# One library, one folder per pipeline stage; each folder adds its own sources.
add_library(stillslam STATIC)
target_include_directories(stillslam PUBLIC
  ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include)
target_include_directories(stillslam SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(stillslam
  PUBLIC Eigen3::Eigen ${OpenCV_LIBS} Ceres::ceres spdlog::spdlog fmt::fmt
         nlohmann_json::nlohmann_json TBB::tbb Threads::Threads stillslam_sanitizers
  PRIVATE stillslam_warnings)

foreach(stage util geometry camera settings io eval synth odometry enhance features semantics dynamics loop map persistence matching tracking mapping solve optimize system report benchmark dense viewer)
  add_subdirectory(${stage})
endforeach()

stillslam_unity_build(stillslam ${PROJECT_SOURCE_DIR}/src)

add_executable(stillslam_cli main.cpp run_command.cpp eval_command.cpp report_command.cpp synth_command.cpp detect_command.cpp vocab_command.cpp
  consistency_command.cpp bench_command.cpp dataset_settings.cpp view_command.cpp
  viewer_options.cpp blur_command.cpp)
set_target_properties(stillslam_cli PROPERTIES OUTPUT_NAME stillslam)
# The ThreadSanitizer build runs thread tests only, none of which start the CLI.
if(STILLSLAM_SANITIZE_THREAD)
  set_target_properties(stillslam_cli PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
target_link_libraries(stillslam_cli PRIVATE stillslam stillslam_warnings CLI11::CLI11)
stillslam_unity_build(stillslam_cli ${CMAKE_CURRENT_SOURCE_DIR})

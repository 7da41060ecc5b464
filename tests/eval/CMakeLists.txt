stillslam_add_test(eval_tests unit timestamp_index_test.cpp error_statistics_test.cpp
                   alignment_test.cpp ate_test.cpp rpe_test.cpp evaluation_json_test.cpp
                   tum_reference_test.cpp eval_command_test.cpp
                   trajectory_consistency_test.cpp keypoint_errors_test.cpp)
# The end-to-end tests run the CLI binary (no target when its label is not built).
if(TARGET eval_tests)
  add_dependencies(eval_tests stillslam_cli)
endif()

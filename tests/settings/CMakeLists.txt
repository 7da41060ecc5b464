stillslam_add_test(settings_tests unit settings_test.cpp settings_errors_test.cpp
                   dense_setting_keys_test.cpp portrait_setting_keys_test.cpp)
# Settings files in ORB-SLAM2/3 layouts that the tests read in place.
target_compile_definitions(settings_tests PRIVATE
  STILLSLAM_SETTINGS_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

stillslam_add_test(settings_tests unit settings_test.cpp settings_errors_test.cpp
                   dense_setting_keys_test.cpp portrait_setting_keys_test.cpp)

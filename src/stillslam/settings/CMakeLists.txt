target_sources(stillslam PRIVATE setting_value.cpp settings_registry.cpp settings.cpp
                                 semantic_setting_keys.cpp stereo_setting_keys.cpp
                                 enhance_setting_keys.cpp line_setting_keys.cpp
                                 monocular_setting_keys.cpp dense_setting_keys.cpp viewer_setting_keys.cpp
                                 report_setting_keys.cpp portrait_setting_keys.cpp)

target_sources(stillslam PRIVATE atomic_file.cpp byte_io.cpp json_file.cpp opencv_yaml.cpp termination_signals.cpp)

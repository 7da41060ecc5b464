target_sources(stillslam PRIVATE atomic_file.cpp byte_io.cpp json_file.cpp opencv_yaml.cpp process_memory.cpp
                                 run_length_mask.cpp termination_signals.cpp)

target_sources(stillslam PRIVATE atomic_file.cpp termination_signals.cpp)

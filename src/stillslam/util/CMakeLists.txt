target_sources(stillslam PRIVATE atomic_file.cpp)

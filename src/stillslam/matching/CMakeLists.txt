target_sources(stillslam PRIVATE landmark_matcher.cpp)

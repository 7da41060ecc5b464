target_sources(stillslam PRIVATE frame.cpp keyframe.cpp map_point.cpp map.cpp)

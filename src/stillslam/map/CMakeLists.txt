target_sources(stillslam PRIVATE atlas.cpp distinctive_descriptor.cpp frame.cpp keyframe.cpp landmark.cpp map_line.cpp
                                 map_point.cpp
                                 map.cpp)

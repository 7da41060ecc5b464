target_sources(stillslam PRIVATE so3.cpp se3.cpp plucker_line.cpp pose_interpolation.cpp)

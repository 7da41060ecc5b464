target_sources(stillslam PRIVATE pinhole_camera.cpp)

target_sources(stillslam PRIVATE depth_registration.cpp pinhole_camera.cpp)

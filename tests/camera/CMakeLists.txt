stillslam_add_test(camera_tests unit
  depth_registration_test.cpp
  pinhole_camera_test.cpp
  stereo_rectification_test.cpp)

stillslam_add_test(loop_tests unit
  binary_descriptor_test.cpp
  bow_vector_test.cpp
  bow_database_test.cpp
  vocabulary_training_test.cpp
  vocabulary_transform_test.cpp
  vocabulary_file_test.cpp
  vocabulary_images_test.cpp
  vocabulary_real_frames_test.cpp
  map_merger_test.cpp)

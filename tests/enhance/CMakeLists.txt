stillslam_add_test(enhance_tests unit blur_measure_test.cpp motion_blur_kernel_test.cpp
                   onnx_image_model_test.cpp exposure_blur_test.cpp
                   wiener_deconvolution_test.cpp motion_deblur_test.cpp
                   motion_trust_test.cpp cepstral_streak_test.cpp
                   streak_velocity_test.cpp)

target_sources(stillslam PRIVATE blur_measure.cpp motion_blur_kernel.cpp wiener_deconvolution.cpp
                                 motion_deblur.cpp frame_enhancer.cpp learned_deblur.cpp
                                 onnx_image_model.cpp exposure_blur.cpp median_depth.cpp
                                 blurred_sequence.cpp motion_trust.cpp cepstral_streak.cpp
                                 streak_velocity.cpp)

target_sources(stillslam PRIVATE blur_measure.cpp motion_blur_kernel.cpp wiener_deconvolution.cpp
                                 motion_deblur.cpp)

target_sources(stillslam PRIVATE triangulation.cpp fundamental_ransac.cpp homography_ransac.cpp
                                 two_view_reconstruction.cpp pnp_ransac.cpp
                                 rigid_ransac.cpp line_triangulation.cpp)

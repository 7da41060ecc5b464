target_sources(stillslam PRIVATE triangulation.cpp fundamental_ransac.cpp pnp_ransac.cpp
                                 rigid_ransac.cpp line_triangulation.cpp)

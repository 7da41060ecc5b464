find_package(octomap REQUIRED)
target_sources(stillslam PRIVATE dense_frame.cpp dense_map_builder.cpp keyframe_images.cpp
                                 free_space_check.cpp fusion_masks.cpp mask_spread.cpp occupancy_map.cpp people_in_map.cpp
                                 point_cloud_ply.cpp
                                 surface_colouring.cpp
                                 splat_renderer.cpp surface_index.cpp tsdf_surface.cpp)
target_include_directories(stillslam SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(stillslam PUBLIC ${OCTOMAP_LIBRARIES})

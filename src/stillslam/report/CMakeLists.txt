target_sources(stillslam PRIVATE svg_plot.cpp run_report.cpp keypoint_overlay.cpp
                                 frame_thumbnails.cpp report_scene.cpp thumbnail_strip.cpp html_text.cpp)

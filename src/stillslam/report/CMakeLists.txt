target_sources(stillslam PRIVATE svg_plot.cpp run_report.cpp keypoint_overlay.cpp)

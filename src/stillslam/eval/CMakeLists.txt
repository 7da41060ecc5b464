target_sources(stillslam PRIVATE timestamp_index.cpp error_statistics.cpp
                                 alignment.cpp ate.cpp rpe.cpp evaluation_json.cpp
                                 trajectory_consistency.cpp frame_pair_matches.cpp
                                 keypoint_errors.cpp)

stillslam_add_test(optimize_tests unit
  jacobian_test.cpp
  pose_optimizer_test.cpp
  bundle_adjuster_test.cpp
  line_bundle_adjustment_test.cpp
  pose_graph_optimizer_test.cpp
  sim3_pose_graph_test.cpp
  sim3_refinement_test.cpp
  point_line_pose_solver_test.cpp)

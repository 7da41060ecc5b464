target_sources(stillslam PRIVATE
  se3_manifold.cpp
  se3_jacobians.cpp
  reprojection_cost.cpp
  pose_optimizer.cpp
  bundle_adjuster.cpp
  pose_graph_optimizer.cpp
  pose_graph_solve.cpp
  sim3_pose_graph.cpp
  sim3_refinement.cpp
  line_manifold.cpp
  line_reprojection_cost.cpp
  point_line_weights.cpp
  point_line_pose_solver.cpp)

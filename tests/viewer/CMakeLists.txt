stillslam_add_test(viewer_tests unit snapshot_board_test.cpp snapshot_publisher_test.cpp recorded_run_test.cpp
                   viewer_server_test.cpp
                   THREADS "SnapshotBoard.*:ViewerServerTest.*")
# No target when its label is not built (STILLSLAM_TEST_LABELS).
if(TARGET viewer_tests)
  target_include_directories(viewer_tests SYSTEM PRIVATE ${STILLSLAM_HTTPLIB_INCLUDE_DIR})
endif()

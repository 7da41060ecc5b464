stillslam_add_test(mapping_tests unit global_bundle_adjustment_test.cpp local_bundle_adjustment_test.cpp
                   THREADS "GlobalBundleAdjustment.*")

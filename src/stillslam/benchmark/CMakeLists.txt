target_sources(stillslam PRIVATE bench_jobs.cpp bench_results.cpp job_runner.cpp)

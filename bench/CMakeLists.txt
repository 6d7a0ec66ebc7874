# Google Benchmark harness (issue 4): not part of ctest, run by hand.
find_package(benchmark REQUIRED)

# The frames are resampled the way tools/pcl_greenseg_bench does it (frame_resampler.h).
add_executable(bench_pipeline bench_pipeline.cpp ${PROJECT_SOURCE_DIR}/tools/frame_resampler.cpp
  ${PROJECT_SOURCE_DIR}/tools/naive_pcl_baseline.cpp)
target_include_directories(bench_pipeline PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(bench_pipeline PRIVATE pcl_greenseg benchmark::benchmark)
target_compile_options(bench_pipeline PRIVATE ${PCL_GREENSEG_WARNINGS})
target_compile_definitions(bench_pipeline PRIVATE
  PCL_GREENSEG_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# The samples are a separate project, built against an *installed* pcl_greenseg exactly as
# a user's project would be:
#   cmake -S samples -B build-samples -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.16)
# C as well as C++: Debian's VTK, found through PCL, needs MPI's C bindings.
project(pcl_greenseg_samples LANGUAGES C CXX)

find_package(pcl_greenseg REQUIRED)

add_executable(greenseg_pipeline_sample pipeline_sample.cpp)
target_link_libraries(greenseg_pipeline_sample PRIVATE pcl_greenseg::pcl_greenseg)

add_executable(greenseg_compose_stages compose_stages.cpp)
target_link_libraries(greenseg_compose_stages PRIVATE pcl_greenseg::pcl_greenseg)

# Shared parsing and I/O for the thin command-line tools.
add_library(pcl_greenseg_tool_common STATIC tool_arguments.cpp tool_inputs.cpp tool_outputs.cpp
  tool_batches.cpp stage_tool.cpp depth_source.cpp pose_source.cpp
  grid_options.cpp)
target_link_libraries(pcl_greenseg_tool_common PUBLIC pcl_greenseg)
target_compile_options(pcl_greenseg_tool_common PRIVATE ${PCL_GREENSEG_WARNINGS})
target_include_directories(pcl_greenseg_tool_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Targets are named tool_<name> (the library already owns the name pcl_greenseg); the
# executables keep the tool's name.
function(greenseg_add_tool name)
  add_executable(tool_${name} ${ARGN})
  set_target_properties(tool_${name} PROPERTIES OUTPUT_NAME ${name})
  target_link_libraries(tool_${name} PRIVATE pcl_greenseg_tool_common)
  target_compile_options(tool_${name} PRIVATE ${PCL_GREENSEG_WARNINGS})
  install(TARGETS tool_${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

greenseg_add_tool(pcl_greenseg pcl_greenseg.cpp)
greenseg_add_tool(pcl_greenseg_eval pcl_greenseg_eval.cpp)
target_link_libraries(tool_pcl_greenseg PRIVATE Threads::Threads)  # -threads
target_link_libraries(tool_pcl_greenseg_eval PRIVATE nlohmann_json::nlohmann_json)
greenseg_add_tool(pcl_greenseg_label_image pcl_greenseg_label_image.cpp)
greenseg_add_tool(pcl_greenseg_ground_plane pcl_greenseg_ground_plane.cpp)
greenseg_add_tool(pcl_greenseg_local_surface pcl_greenseg_local_surface.cpp)
greenseg_add_tool(pcl_greenseg_normal_consistency pcl_greenseg_normal_consistency.cpp)
greenseg_add_tool(pcl_greenseg_curvature pcl_greenseg_curvature.cpp)
greenseg_add_tool(pcl_greenseg_region_growing pcl_greenseg_region_growing.cpp)
greenseg_add_tool(pcl_greenseg_fuse pcl_greenseg_fuse.cpp)
greenseg_add_tool(pcl_greenseg_depth2pcd pcl_greenseg_depth2pcd.cpp)
greenseg_add_tool(pcl_greenseg_calibrate pcl_greenseg_calibrate.cpp)
greenseg_add_tool(pcl_greenseg_ground_truth pcl_greenseg_ground_truth.cpp)
target_link_libraries(tool_pcl_greenseg_ground_truth PRIVATE nlohmann_json::nlohmann_json)
greenseg_add_tool(pcl_greenseg_costmap pcl_greenseg_costmap.cpp)
greenseg_add_tool(pcl_greenseg_grid_eval pcl_greenseg_grid_eval.cpp)

# Benchmark table (issue 4): no Google Benchmark needed. bench_memory.cpp replaces malloc
# for this executable only (heap per frame), so it is compiled into it, not into a library.
greenseg_add_tool(pcl_greenseg_bench pcl_greenseg_bench.cpp bench_memory.cpp frame_resampler.cpp
  naive_pcl_baseline.cpp)
target_link_libraries(tool_pcl_greenseg_bench PRIVATE nlohmann_json::nlohmann_json pcl_greenseg_sim)
target_compile_definitions(tool_pcl_greenseg_bench PRIVATE
  PCL_GREENSEG_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
greenseg_add_tool(pcl_greenseg_simulate pcl_greenseg_simulate.cpp)
# Soak (issue 22): counts allocations with the same malloc replacement as the bench.
greenseg_add_tool(pcl_greenseg_soak pcl_greenseg_soak.cpp bench_memory.cpp)
target_link_libraries(tool_pcl_greenseg_soak PRIVATE pcl_greenseg_sim)
target_link_libraries(tool_pcl_greenseg_simulate PRIVATE pcl_greenseg_sim)

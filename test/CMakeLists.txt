include(GoogleTest)

# Every file a test reads is in the project's own data/ (data/README.md: provenance, licence):
# a clone passes its suite with nothing beside it.
set(PCL_GREENSEG_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/data")

function(greenseg_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pcl_greenseg GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${PCL_GREENSEG_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    PCL_GREENSEG_TEST_DATA_DIR="${PCL_GREENSEG_TEST_DATA_DIR}"
    PCL_GREENSEG_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

greenseg_add_test(test_labels test_labels.cpp)
greenseg_add_test(test_evaluation test_evaluation.cpp)
greenseg_add_test(test_disagreement test_disagreement.cpp)
greenseg_add_test(test_depth_band_evaluation test_depth_band_evaluation.cpp)
greenseg_add_test(test_eval_tool test_eval_tool.cpp)
if(TARGET tool_pcl_greenseg_eval)
  add_dependencies(test_eval_tool tool_pcl_greenseg_eval)
endif()
greenseg_add_test(test_range_filter test_range_filter.cpp)
greenseg_add_test(test_ground_plane_fitter test_ground_plane_fitter.cpp)
greenseg_add_test(test_local_surface_estimation test_local_surface_estimation.cpp)
greenseg_add_test(test_verification_filters test_verification_filters.cpp)
greenseg_add_test(test_region_growing_and_fusion test_region_growing_and_fusion.cpp)
greenseg_add_test(test_pipeline test_pipeline.cpp)
greenseg_add_test(test_pcd_io test_pcd_io.cpp)
greenseg_add_test(test_extrinsics test_extrinsics.cpp)
greenseg_add_test(test_tum_trajectory test_tum_trajectory.cpp)
greenseg_add_test(test_temporal_ground_truth test_temporal_ground_truth.cpp)
target_link_libraries(test_temporal_ground_truth PRIVATE nlohmann_json::nlohmann_json)
if(TARGET tool_pcl_greenseg_ground_truth)
  add_dependencies(test_temporal_ground_truth tool_pcl_greenseg_ground_truth)
endif()
greenseg_add_test(test_parameters_io test_parameters_io.cpp)

# A user's project: install the package, build samples/ against it, run both samples.
add_test(NAME samples_build_against_installed_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/samples_check
          -DCLOUD=${PCL_GREENSEG_TEST_DATA_DIR}/mosd_learn0_160x120.pcd
          -DTRANSFORM=0.004584,-0.600485,0.799623,0.000000,-0.999971,-0.007634,-0.000000,0.000000,0.006104,-0.799600,-0.600502,0.612619
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_samples.cmake)
set_tests_properties(samples_build_against_installed_package PROPERTIES TIMEOUT 1200)
greenseg_add_test(test_real_data test_real_data.cpp)
greenseg_add_test(test_tool_pcl_greenseg test_tool_pcl_greenseg.cpp)
if(TARGET tool_pcl_greenseg)
  add_dependencies(test_tool_pcl_greenseg tool_pcl_greenseg)
endif()
greenseg_add_test(test_process_heap test_process_heap.cpp)
greenseg_add_test(test_stage_tools test_stage_tools.cpp)
foreach(tool pcl_greenseg pcl_greenseg_ground_plane pcl_greenseg_local_surface
        pcl_greenseg_normal_consistency pcl_greenseg_curvature pcl_greenseg_region_growing
        pcl_greenseg_fuse)
  if(TARGET tool_${tool})
    add_dependencies(test_stage_tools tool_${tool})
  endif()
endforeach()
greenseg_add_test(test_camera_intrinsics test_camera_intrinsics.cpp)
greenseg_add_test(test_intrinsics_io test_intrinsics_io.cpp)
greenseg_add_test(test_depth_image_io test_depth_image_io.cpp)
target_link_libraries(test_depth_image_io PRIVATE PNG::PNG TIFF::TIFF)  # writes its own fixtures
greenseg_add_test(test_realsense_depth_adapter test_realsense_depth_adapter.cpp)
# RealSense .bag reading: the tests write their own small bags (BZ2 and LZ4 compressed) and
# compare the real recording's first depth frame with its PNG export (read with libpng).
find_package(PNG REQUIRED)
foreach(bag_test test_ros_bag_reader test_ros_messages test_realsense_bag)
  greenseg_add_test(${bag_test} ${bag_test}.cpp)
  target_link_libraries(${bag_test} PRIVATE BZip2::BZip2 ${LZ4_LIBRARY} PNG::PNG)
  target_include_directories(${bag_test} SYSTEM PRIVATE ${LZ4_INCLUDE_DIR})
endforeach()
greenseg_add_test(test_depth_tools test_depth_tools.cpp)
foreach(tool pcl_greenseg pcl_greenseg_depth2pcd)
  if(TARGET tool_${tool})
    add_dependencies(test_depth_tools tool_${tool})
  endif()
endforeach()
# The organized fast path against the kd-tree reference on bundled real frames (issue 4).
greenseg_add_test(test_organized_exactness test_organized_exactness.cpp)
# The organized fast path against the kd-tree reference on ray-cast depth images (issue 4).
greenseg_add_test(test_organized_path test_organized_path.cpp)
# The lattice path (-search lattice) against the exact organized path (issue 18).
greenseg_add_test(test_lattice_path test_lattice_path.cpp)
# The box path (-search box): depth-gated box sums against the exact organized path.
greenseg_add_test(test_box_path test_box_path.cpp)
# decimation > 1: the verification on a lattice of every S-th pixel (LabelUpsampler).
greenseg_add_test(test_decimation test_decimation.cpp)
greenseg_add_test(test_full_resolution test_full_resolution.cpp)
greenseg_add_test(test_sphere_row_moments test_sphere_row_moments.cpp)
# The voxel path (-search voxel) against the kd-tree reference (issue 18), and its
# fixed-radius search against brute force and FLANN.
greenseg_add_test(test_voxel_path test_voxel_path.cpp)
greenseg_add_test(test_centroid_grid test_centroid_grid.cpp)
# The field profile's additions (halo, plane components) on built scenes (issue 19).
greenseg_add_test(test_field_profile test_field_profile.cpp)
# The bounds that settle a label from a bracket of the sphere (issue 4).
greenseg_add_test(test_neighbourhood_bracket test_neighbourhood_bracket.cpp)
greenseg_add_test(test_sphere_tile_grid test_sphere_tile_grid.cpp)
greenseg_add_test(test_thread_team test_thread_team.cpp)
greenseg_add_test(test_column_scan test_column_scan.cpp)
greenseg_add_test(test_pcl_comparators test_pcl_comparators.cpp)
greenseg_add_test(test_mount_calibration test_mount_calibration.cpp)
if(TARGET tool_pcl_greenseg_calibrate)
  add_dependencies(test_mount_calibration tool_pcl_greenseg_calibrate)
endif()
# The five -method choices on one ray-cast scene (issue 5).
greenseg_add_test(test_methods test_methods.cpp)
# The greenhouse D435 simulator (issue 6): geometry, exact labels, artefacts, files, tool.
greenseg_add_test(test_simulator test_simulator.cpp)
target_link_libraries(test_simulator PRIVATE pcl_greenseg_sim)
foreach(tool pcl_greenseg pcl_greenseg_simulate)
  if(TARGET tool_${tool})
    add_dependencies(test_simulator tool_${tool})
  endif()
endforeach()
# pcl_greenseg_label_image: sensor view and -top_view colours (issue 6's pictures).
greenseg_add_test(test_label_image_tool test_label_image_tool.cpp)
if(TARGET tool_pcl_greenseg_label_image)
  add_dependencies(test_label_image_tool tool_pcl_greenseg_label_image)
endif()
# Batches lose nothing (issue 7): a bad frame, SIGINT / SIGTERM, -resume on folders and bags.
greenseg_add_test(test_batch_resume test_batch_resume.cpp)
target_link_libraries(test_batch_resume PRIVATE BZip2::BZip2 ${LZ4_LIBRARY})
target_include_directories(test_batch_resume SYSTEM PRIVATE ${LZ4_INCLUDE_DIR})
if(TARGET tool_pcl_greenseg)
  add_dependencies(test_batch_resume tool_pcl_greenseg)
endif()
greenseg_add_test(test_fuzz_regressions test_fuzz_regressions.cpp)
# Every hostile input of issue 7 against the tools (scripts/hostile_inputs.sh, docs/hostile_inputs.md).
set(hostile_tools_built TRUE)
foreach(tool pcl_greenseg pcl_greenseg_depth2pcd pcl_greenseg_eval pcl_greenseg_calibrate
        pcl_greenseg_simulate pcl_greenseg_ground_truth)
  if(NOT TARGET tool_${tool})
    set(hostile_tools_built FALSE)
  endif()
endforeach()
if(hostile_tools_built)
  add_test(NAME hostile_inputs
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/hostile_inputs.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(hostile_inputs PROPERTIES TIMEOUT 300)
endif()
greenseg_add_test(test_occupancy_grid test_occupancy_grid.cpp)
greenseg_add_test(test_costmap_tools test_costmap_tools.cpp)
foreach(tool pcl_greenseg pcl_greenseg_costmap pcl_greenseg_grid_eval)
  if(TARGET tool_${tool})
    add_dependencies(test_costmap_tools tool_${tool})
  endif()
endforeach()

# The Python module (python/, issue 21): pytest on the bundled frames, against the tools.
if(TARGET pcl_greenseg_python)
  add_test(NAME python_bindings
    COMMAND ${PCL_GREENSEG_PYTHON} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/test)
  set_tests_properties(python_bindings PROPERTIES
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PCL_GREENSEG_PYTHON_DIR};PCL_GREENSEG_DATA_DIR=${PCL_GREENSEG_TEST_DATA_DIR};PCL_GREENSEG_TOOLS_DIR=${PROJECT_BINARY_DIR}/tools"
    TIMEOUT 600)
endif()
greenseg_add_test(test_stream_faults test_stream_faults.cpp)

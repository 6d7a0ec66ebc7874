include(GoogleTest)

# Real data lives beside the checkout (../shared/data) on developer and CI machines;
# small fixtures copied into the project live in data/.
set(PCL_GREENSEG_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
get_filename_component(PCL_GREENSEG_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

function(greenseg_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pcl_greenseg GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${PCL_GREENSEG_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    PCL_GREENSEG_TEST_DATA_DIR="${PCL_GREENSEG_TEST_DATA_DIR}"
    PCL_GREENSEG_SHARED_DATA_DIR="${PCL_GREENSEG_SHARED_DATA_DIR}"
    PCL_GREENSEG_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

greenseg_add_test(test_labels test_labels.cpp)
greenseg_add_test(test_evaluation test_evaluation.cpp)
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
greenseg_add_test(test_parameters_io test_parameters_io.cpp)

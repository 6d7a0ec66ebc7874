# libFuzzer targets for every reader the project owns and for the pipeline (docs/fuzzing.md).
# Configure a build of its own with clang: scripts/fuzz.sh does it.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PCL_GREENSEG_BUILD_FUZZERS needs clang (libFuzzer): "
                      "CC=clang CXX=clang++ cmake ... -DPCL_GREENSEG_BUILD_FUZZERS=ON")
endif()

# The library is what is fuzzed: coverage-instrumented for libFuzzer and sanitized, with
# UBSan findings fatal so that libFuzzer stops on them and keeps the input.
set(PCL_GREENSEG_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                                 -fno-omit-frame-pointer)
target_compile_options(pcl_greenseg PRIVATE ${PCL_GREENSEG_FUZZ_SANITIZERS}
                                            -fsanitize=fuzzer-no-link)
target_link_options(pcl_greenseg PUBLIC -fsanitize=address,undefined)

set(PCL_GREENSEG_FUZZERS fuzz_depth_png fuzz_depth_tiff fuzz_intrinsics fuzz_extrinsics
                         fuzz_parameters fuzz_pcd fuzz_bag fuzz_bag_chunk fuzz_pipeline)
foreach(name ${PCL_GREENSEG_FUZZERS})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE pcl_greenseg)
  target_compile_options(${name} PRIVATE ${PCL_GREENSEG_WARNINGS} ${PCL_GREENSEG_FUZZ_SANITIZERS}
                                         -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
# The codec is internal to the library (src/io/bag_chunk_codec.h).
target_include_directories(fuzz_bag_chunk PRIVATE ${PROJECT_SOURCE_DIR}/src/io)
add_custom_target(fuzzers DEPENDS ${PCL_GREENSEG_FUZZERS})

# Writes the seed corpora (fuzz/corpus/) from the real data: not a fuzzer, run by hand.
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE pcl_greenseg PNG::PNG TIFF::TIFF BZip2::BZip2
                                              ${LZ4_LIBRARY})
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/test
                                                   ${PROJECT_SOURCE_DIR}/src/io)
target_compile_options(fuzz_make_seeds PRIVATE ${PCL_GREENSEG_WARNINGS})

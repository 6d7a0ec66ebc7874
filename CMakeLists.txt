cmake_minimum_required(VERSION 3.16)
# C is enabled on purpose: Debian's VTK config (pulled in by PCL) needs MPI's C
# bindings, and find_package(PCL) fails at generate time without it.
project(pcl_greenseg VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PCL_GREENSEG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PCL_GREENSEG_BUILD_TOOLS "Build the pcl_greenseg command-line tools" ON)
option(PCL_GREENSEG_BUILD_BENCHMARKS "Build the Google Benchmark harness (bench/)" ON)
option(PCL_GREENSEG_BUILD_PYTHON "Build the Python bindings when pybind11 and numpy are found" ON)
option(PCL_GREENSEG_WERROR "Treat compiler warnings as errors" OFF)
option(BUILD_SHARED_LIBS "Build libpcl_greenseg as a shared library" ON)

set(PCL_GREENSEG_PCL_COMPONENTS common io search kdtree features filters sample_consensus segmentation)
find_package(PCL 1.13 REQUIRED COMPONENTS ${PCL_GREENSEG_PCL_COMPONENTS})
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# 16-bit depth images (and colour images) of the depth adapter.
find_package(PNG REQUIRED)
find_package(TIFF REQUIRED)
# Decompression of RealSense .bag chunks (ROS bag 2.0: LZ4 frames or BZ2); Debian ships
# liblz4 without a CMake config, so it is found directly.
find_package(BZip2 REQUIRED)
find_path(LZ4_INCLUDE_DIR lz4frame.h)
find_library(LZ4_LIBRARY NAMES lz4)
if(NOT LZ4_INCLUDE_DIR OR NOT LZ4_LIBRARY)
  message(FATAL_ERROR "liblz4 not found (Debian: liblz4-dev)")
endif()

include(GNUInstallDirs)

set(PCL_GREENSEG_WARNINGS -Wall -Wextra -Wpedantic)
if(PCL_GREENSEG_WERROR)
  list(APPEND PCL_GREENSEG_WARNINGS -Werror)
endif()
# CI's second build (.ci/run): every target of this project (library, tools, tests)
# instrumented; PCL and the system libraries stay uninstrumented, which ASan allows.
option(PCL_GREENSEG_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
if(PCL_GREENSEG_SANITIZE)
  # gcc 12 reports maybe-uninitialized inside libstdc++ (<regex>, std::function) once
  # ASan's checks are inlined; the plain -Werror build keeps the warning.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops trusting glibc's 16-byte malloc alignment under __SANITIZE_ADDRESS__ and
  # switches to its offset "handmade" blocks; the uninstrumented PCL libraries allocate the
  # plain way, so a cloud from libpcl_io freed here would be an invalid free. Keep PCL's ABI.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# One library, its sources listed module by module (src/<module>/CMakeLists.txt), the way
# PCL's modules are laid out: the public headers of a module in include/pcl_greenseg/<module>/,
# its template bodies in <module>/impl/, private helpers beside their sources.
set(PCL_GREENSEG_MODULES common io filters features segmentation calibration evaluation mapping)
add_library(pcl_greenseg "")
foreach(module ${PCL_GREENSEG_MODULES})
  add_subdirectory(src/${module})
endforeach()
add_library(pcl_greenseg::pcl_greenseg ALIAS pcl_greenseg)
target_compile_features(pcl_greenseg PUBLIC cxx_std_17)
target_compile_options(pcl_greenseg PRIVATE ${PCL_GREENSEG_WARNINGS})
set_target_properties(pcl_greenseg PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(pcl_greenseg PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# PCL 1.13 exports its include dirs and definitions through variables, not targets.
target_include_directories(pcl_greenseg SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(pcl_greenseg
  PUBLIC pcl_common pcl_io pcl_search pcl_kdtree pcl_features pcl_filters
         pcl_sample_consensus pcl_segmentation Eigen3::Eigen
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
target_link_libraries(pcl_greenseg PRIVATE PNG::PNG TIFF::TIFF)
target_link_libraries(pcl_greenseg PRIVATE BZip2::BZip2 ${LZ4_LIBRARY})
target_include_directories(pcl_greenseg SYSTEM PRIVATE ${LZ4_INCLUDE_DIR})

# The greenhouse D435 simulator (docs/simulator.md), a library of its own on top of the core.
add_subdirectory(src/sim)

option(PCL_GREENSEG_BUILD_FUZZERS "Build the libFuzzer targets (fuzz/, clang only)" OFF)
if(PCL_GREENSEG_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(PCL_GREENSEG_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

if(PCL_GREENSEG_SANITIZE AND TARGET tool_pcl_greenseg_bench)
  # It replaces malloc itself (heap per frame), which cannot share ASan's allocator; no test
  # runs it.
  set_target_properties(tool_pcl_greenseg_bench PROPERTIES EXCLUDE_FROM_ALL ON)
  set_target_properties(tool_pcl_greenseg_soak PROPERTIES EXCLUDE_FROM_ALL ON)
endif()

if(PCL_GREENSEG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(PCL_GREENSEG_BUILD_PYTHON AND (PCL_GREENSEG_SANITIZE OR CMAKE_CXX_FLAGS MATCHES "-fsanitize"))
  # An instrumented module cannot be loaded into the uninstrumented python3.
  message(STATUS "pcl_greenseg: Python bindings skipped in a sanitizer build")
elseif(PCL_GREENSEG_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(PCL_GREENSEG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(test)
endif()

# ---- install + exported package ----------------------------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS pcl_greenseg EXPORT pcl_greensegTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/pcl_greenseg DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT pcl_greensegTargets NAMESPACE pcl_greenseg::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_greenseg)
configure_package_config_file(cmake/pcl_greensegConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_greensegConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_greenseg)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pcl_greensegConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pcl_greensegConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_greensegConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_greenseg)
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pcl_greenseg/config)

#!/usr/bin/env bash
# The tests that run threads (runThreads, ThreadTeam, -frame_threads on the ray-cast scene
# and on a real frame, pcl_greenseg -threads) under ThreadSanitizer, in their own build dir
# (default build-tsan/). Any report fails. .ci/tsan.supp silences PCL's libOpenNI2 only,
# which unlocks a destroyed mutex at exit.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-tsan}
"$root/.ci/configure.sh" "$build" "-DCMAKE_CXX_FLAGS=-fsanitize=thread" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread" "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread"
# gtest_discover_tests runs the test programs while building: TSan must be set up already.
export TSAN_OPTIONS="suppressions=$root/.ci/tsan.supp halt_on_error=1 second_deadlock_stack=1"
cmake --build "$build" -j "$(nproc)" --target test_thread_team test_organized_path \
  test_real_data test_batch_resume tool_pcl_greenseg
cd "$build"
ctest --output-on-failure -j "$(nproc)" \
  -R '^(RunThreads\.|ThreadTeam\.|OrganizedLocalSurfaceEstimation\.ThreadsGive|BoxLocalSurfaceEstimation\.TheSameOutputOnAny|RealData\.FrameThreads|BatchResume\.Threads)'

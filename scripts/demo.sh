#!/usr/bin/env bash
# The main job on bundled real data: builds pcl_greenseg, segments the bundled Kinect
# table-top frames (data/mosd, with their calibrated mounts) and scores them against
# their labels. Labelled clouds land in out/demo/ -- open them with
#   pcl_viewer out/demo/greenseg/learn0.pcd
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
"$root/scripts/build.sh"
out=$root/out/demo
data=$root/data/mosd
for method in base greenseg; do
  mkdir -p "$out/$method" "$out/$method-obstacles"
  echo "== $method =="
  "$build/tools/pcl_greenseg" -input_dir "$data" -output_dir "$out/$method" \
    -obstacles_dir "$out/$method-obstacles" -extrinsics_table "$data/extrinsics_calibrated.txt" \
    -method "$method"
  "$build/tools/pcl_greenseg_eval" -pred_dir "$out/$method" -truth_dir "$data" -truth_map mosd
done
echo "labelled clouds: $out/{base,greenseg}/*.pcd (pcl_viewer shows their colours)"

#!/usr/bin/env bash
# The main job on bundled real data: builds pcl_greenseg, segments the bundled Kinect
# frames -- two labelled table-top scenes (data/mosd, calibrated mounts), scored against
# their labels, and a floor scene (data/pcl_floor, mount estimated from its floor) -- with
# the base stage and with GreenSeg. Labelled clouds land in out/demo/; open them with
#   pcl_viewer out/demo/greenseg/learn0.pcd
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
"$root/scripts/build.sh"
out=$root/out/demo
# Start clean: the scored folders must hold only this run's mOSD frames.
rm -rf "$out"
tools=$build/tools
for method in base greenseg; do
  mkdir -p "$out/$method" "$out/$method-obstacles"
  echo "== $method =="
  "$tools/pcl_greenseg" -input_dir "$root/data/mosd" -output_dir "$out/$method" \
    -obstacles_dir "$out/$method-obstacles" -method "$method" \
    -extrinsics_table "$root/data/mosd/extrinsics_calibrated.txt"
  "$tools/pcl_greenseg_eval" -pred_dir "$out/$method" -truth_dir "$root/data/mosd" -truth_map mosd
  "$tools/pcl_greenseg" -input_dir "$root/data/pcl_floor" -output_dir "$out/$method" \
    -obstacles_dir "$out/$method-obstacles" -method "$method" \
    -extrinsics_table "$root/data/pcl_floor/extrinsics_estimated.txt"
done
# Depth images and a RealSense recording, straight into the pipeline.
mkdir -p "$out/depth"
"$tools/pcl_greenseg" -depth "$root/data/rgbd/tum_office_depth.png" \
  -intrinsics "$root/config/intrinsics_tum_fr1.json" \
  -extrinsics_file "$root/data/rgbd/tum_office.extrinsics.yaml" "$out/depth/tum_office.pcd"
"$tools/pcl_greenseg" -depth "$root/data/rgbd/nyu_dining_rawdepth.png" \
  -intrinsics "$root/config/intrinsics_nyu_crop.json" \
  -extrinsics_file "$root/data/rgbd/nyu_dining.extrinsics.yaml" "$out/depth/nyu_dining.pcd"
"$tools/pcl_greenseg" -bag "$root/data/realsense_d435/single_depth_color_640x480.bag" \
  -output_dir "$out/depth/d435" -extrinsics_file "$root/data/realsense_d435/extrinsics_paper_mount.yaml"
for name in tum_office nyu_dining; do
  "$tools/pcl_greenseg_label_image" "$out/depth/$name.pcd" "$out/${name}_greenseg.png" \
    -rgb "$root/data/rgbd/${name}_color.png"
done
for name in learn0 learn33 frame_20121214T142255.814212; do
  "$tools/pcl_greenseg_label_image" "$out/base/$name.pcd" "$out/greenseg/$name.pcd" \
    "$out/${name}_base_vs_greenseg.png"
done
echo "labelled clouds: $out/{base,greenseg}/*.pcd (pcl_viewer shows their colours);"
echo "label images: $out/*_base_vs_greenseg.png (Base | GreenSeg), $out/*_greenseg.png"

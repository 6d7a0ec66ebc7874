#!/usr/bin/env bash
# Every bundled real depth recording (data/) through the full pipeline, each with a stated
# mount, rendered as a label image next to its colour image:
#   out/depth_scenes/<scene>.png  (colour | GreenSeg labels)
# Mounts: TUM and NYU estimated from their floors (data/rgbd/*.extrinsics.yaml), the
# pcl_floor frame likewise (data/pcl_floor/extrinsics_estimated.txt), the D435 recording on
# the paper's mount (it shows no floor).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
tools=$build/tools
out=$root/out/depth_scenes
mkdir -p "$out"
scene() {  # name colour.png pcl_greenseg-arguments...
  local name=$1 color=$2
  shift 2
  "$tools/pcl_greenseg" "$@" "$out/$name.pcd"
  "$tools/pcl_greenseg_label_image" "$out/$name.pcd" "$out/$name.png" -rgb "$color"
}
scene tum_office "$root/data/rgbd/tum_office_color.png" \
  -depth "$root/data/rgbd/tum_office_depth.png" -intrinsics "$root/config/intrinsics_tum_fr1.json" \
  -extrinsics_file "$root/data/rgbd/tum_office.extrinsics.yaml"
scene nyu_dining "$root/data/rgbd/nyu_dining_color.png" \
  -depth "$root/data/rgbd/nyu_dining_rawdepth.png" -intrinsics "$root/config/intrinsics_nyu_crop.json" \
  -extrinsics_file "$root/data/rgbd/nyu_dining.extrinsics.yaml"
floor=$root/data/pcl_floor/tiff
scene pcl_floor_tiff "$floor/frame_20121214T142255.814212_rgb.tiff" \
  -depth "$floor/frame_20121214T142255.814212_depth.tiff" -intrinsics "$floor/intrinsics.xml" \
  -extrinsics 0,0,0.706,-3.9,46.3,0
"$tools/pcl_greenseg" -bag "$root/data/realsense_d435/single_depth_color_640x480.bag" \
  -output_dir "$out/d435" -extrinsics_file "$root/data/realsense_d435/extrinsics_paper_mount.yaml"
"$tools/pcl_greenseg_label_image" "$out/d435/frame_000000.pcd" "$out/d435.png" \
  -rgb "$root/data/realsense_d435/Color_0_0_rgb.png"
echo "label images: $out/*.png"

#!/usr/bin/env bash
# Runs every tool on the bundled real frames (and a short simulated sequence) and writes
# OUT/checksums.txt: the SHA-256 of every file the tools wrote and of every tool's standard
# output and error with its timings removed. Two builds whose lists are equal behave the same:
#   scripts/tool_outputs.sh out/before [BUILD]; ...; scripts/tool_outputs.sh out/after
#   diff out/before/checksums.txt out/after/checksums.txt
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: tool_outputs.sh OUT [BUILD]}
build=${2:-$root/build}
tools=$build/tools
data=$root/data
rm -rf "$out"
mkdir -p "$out/files"
cd "$out/files"

# One step: its stdout and stderr kept (timings and the run's own folder removed), a non-zero
# exit recorded rather than stopping the script (bad-input steps are part of the record).
step() {
  local name=$1
  shift
  local status=0
  "$@" >"../$name.stdout" 2>"../$name.stderr" || status=$?
  echo "exit $status" >>"../$name.stdout"
  sed -i -E -e "s#$out#OUT#g" -e 's/ms: .*$/ms: T/' -e 's/[0-9]+(\.[0-9]+)? ?(ms|s|Hz|fps|MiB|KiB)\b/T/g' \
    "../$name.stdout" "../$name.stderr"
}

mosd=(-extrinsics_table "$data/mosd/extrinsics_calibrated.txt")
for method in greenseg base column_scan sac_plane organized_multiplane; do
  step "mosd_$method" "$tools/pcl_greenseg" -input_dir "$data/mosd" -output_dir "mosd_$method" \
    -obstacles_dir "mosd_${method}_obstacles" -method "$method" "${mosd[@]}"
done
step mosd_paper "$tools/pcl_greenseg" -input_dir "$data/mosd" -output_dir mosd_paper \
  -profile paper "${mosd[@]}"
step mosd_field "$tools/pcl_greenseg" -input_dir "$data/mosd" -output_dir mosd_field \
  -profile field "${mosd[@]}"
step mosd_eval "$tools/pcl_greenseg_eval" -pred_dir mosd_greenseg -truth_dir "$data/mosd" \
  -truth_map mosd
step floor "$tools/pcl_greenseg" -input_dir "$data/pcl_floor" -output_dir floor \
  -extrinsics_table "$data/pcl_floor/extrinsics_estimated.txt"
step office "$tools/pcl_greenseg" "$data/pcl_office/office1.pcd" office.pcd -grid office_grid.yaml
step tum "$tools/pcl_greenseg" -depth "$data/rgbd/tum_office_depth.png" \
  -intrinsics "$root/config/intrinsics_tum_fr1.json" \
  -extrinsics_file "$data/rgbd/tum_office.extrinsics.yaml" tum.pcd
step tum_image "$tools/pcl_greenseg_label_image" tum.pcd tum.png -rgb "$data/rgbd/tum_office_color.png"
step bag "$tools/pcl_greenseg" -bag "$data/realsense_d435/single_depth_color_640x480.bag" \
  -output_dir bag -extrinsics_file "$data/realsense_d435/extrinsics_paper_mount.yaml"
step depth2pcd "$tools/pcl_greenseg_depth2pcd" -depth "$data/rgbd/nyu_dining_rawdepth.png" \
  -intrinsics "$root/config/intrinsics_nyu_crop.json" nyu.pcd
step depth2pcd_bag "$tools/pcl_greenseg_depth2pcd" \
  -bag "$data/realsense_d435/single_depth_color_640x480.bag" -output_dir bag_frames
step calibrate "$tools/pcl_greenseg_calibrate" "$data/mosd/learn0.pcd" -output calibrated.yaml \
  -height_guess 0.59 -pitch_guess 38.5

# The stages one tool at a time, on the plane the first stage prints.
learn0=(-extrinsics_file "$root/config/extrinsics_mosd_nominal.yaml")
step stage1 "$tools/pcl_greenseg_ground_plane" "$data/mosd/learn0.pcd" base.pcd "${learn0[@]}"
plane=$(grep -o -- '-plane [^ ]*' ../stage1.stdout | head -1 | cut -d' ' -f2)
step stage2 "$tools/pcl_greenseg_local_surface" base.pcd surface.pcd
step stage3 "$tools/pcl_greenseg_normal_consistency" surface.pcd rho.pcd -keep_organized
step stage4 "$tools/pcl_greenseg_curvature" rho.pcd kappa.pcd -keep_organized
step stage5 "$tools/pcl_greenseg_region_growing" kappa.pcd region.pcd -keep_organized \
  -plane "${plane:-0,0,1,0}"
step stage6 "$tools/pcl_greenseg_fuse" surface.pcd region.pcd fused.pcd
step stage_image "$tools/pcl_greenseg_label_image" base.pcd fused.pcd stages.png

# A short simulated sequence: truth, the paper's temporal truth, the costmap and its score.
step simulate "$tools/pcl_greenseg_simulate" -trajectory rows -solar 12 -frames 6 -seed 1 \
  -resolution 424x240 -output_dir sim
step sim_segment "$tools/pcl_greenseg" -input_dir sim -output_dir sim_labels \
  -extrinsics_file sim/extrinsics.yaml
step sim_base "$tools/pcl_greenseg" -input_dir sim -output_dir sim_base -method base \
  -extrinsics_file sim/extrinsics.yaml
step sim_eval "$tools/pcl_greenseg_eval" -pred_dir sim_labels -truth_dir sim
step ground_truth "$tools/pcl_greenseg_ground_truth" -input_dir sim_labels \
  -trajectory sim/base_trajectory.txt -output_dir temporal
step costmap "$tools/pcl_greenseg_costmap" -input_dir sim_labels \
  -trajectory sim/base_trajectory.txt -output_dir maps -png
step grid_eval "$tools/pcl_greenseg_grid_eval" -truth_dir sim -compare base=sim_base,greenseg=sim_labels

# Bad inputs: one line and a non-zero exit, recorded like the rest.
step missing "$tools/pcl_greenseg" no_such.pcd never.pcd
step bad_option "$tools/pcl_greenseg" "$data/mosd/learn0.pcd" never.pcd -rho_min 2

cd "$out"
find files -type f | LC_ALL=C sort | xargs sha256sum >checksums.txt
for f in *.stdout *.stderr; do sha256sum "$f"; done >>checksums.txt
echo "$(wc -l <checksums.txt) checksums in $out/checksums.txt"

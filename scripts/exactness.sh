#!/usr/bin/env bash
# Organized fast path vs kd-tree reference path on every real organized frame (issue 4): each frame goes through pcl_greenseg twice, -search organized and
# -search kdtree, with the same mount, and pcl_greenseg_eval compares the two label clouds
# (the kd-tree output as "truth", truth map greenseg: its label-0 points, never processed,
# are left out, so the agreement is over the valid points). The bar: agreement >= 99.5 % and
# ground IoU >= 0.995 on every frame.
#
#   scripts/exactness.sh [OUT_DIR] > table.md     (OUT_DIR default out/exactness)
#
# Prints one markdown table row per frame on stdout (progress on stderr); a frame that fails
# is reported in its row and the run goes on. Exit status 1 when a frame errors or misses the
# bar. OUT_DIR keeps both label clouds, the -json summaries and the eval output per frame.
# The mOSD frames carry their truth: their rows also say which path the truth sides with
# where the two differ, and a line under the table sums that over them.
# Frames: the mOSD frames of DATA (default the two in data/mosd; the full dataset and its
# mounts: scripts/mosd_dataset.sh) and every bundled real frame of data/ (pcl_floor and its
# TIFFs, office1, TUM, NYU, CAPE, the D435 bag and PNG). PCL_TEST (a checkout's test/ folder
# of https://github.com/PointCloudLibrary/pcl, which holds five_people.pcd) adds that frame.
# Env: BUILD (default build; BUILD_DIR is read too, as depth_scenes.sh does), DATA,
#      EXTRINSICS, PCL_TEST, CANDIDATE, REFERENCE, CANDIDATE_FLAGS, MIN_AGREEMENT, MIN_GROUND_IOU.
set -uo pipefail  # no -e: one failing frame must not end the run
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-${BUILD_DIR:-$root/build}}
source "$root/scripts/mosd_dataset.sh" "$root"
tools=$build/tools
out=${1:-$root/out/exactness}
mkdir -p "$out"
status=0

# The two bars of issue 4, as fractions.
min_agreement=${MIN_AGREEMENT:-0.995}
min_ground_iou=${MIN_GROUND_IOU:-0.995}
# The two -search paths compared: CANDIDATE against REFERENCE ("truth"). The lattice path's
# bars (issue 18): CANDIDATE=lattice REFERENCE=organized MIN_AGREEMENT=0.99 MIN_GROUND_IOU=0.99.
candidate=${CANDIDATE:-organized}
reference=${REFERENCE:-kdtree}
# More pcl_greenseg options for the candidate's runs alone, e.g. CANDIDATE_FLAGS="-decimation 2".
read -r -a candidate_flags <<<"${CANDIDATE_FLAGS:-}"

# A scalar of a compact one-line JSON object (pcl_greenseg -json): "key":value. The keys
# read here are unique in the summary ("total" only occurs in timings_ms).
json_value() {  # key line
  grep -o "\"$1\":[^,}]*" <<<"$2" | head -n 1 | cut -d: -f2 | tr -d '"'
}

# Milliseconds, rounded: run-to-run noise is larger than a millisecond anyway.
ms() { [ -n "$1" ] && printf '%.0f' "$1"; }

# The line of a tool's stderr that says what went wrong.
first_error() { grep -m 1 error "$1" || tail -n 1 "$1"; }

# The paper's mount (0.4 m forward, 0.5 m up, 30 deg down), for scenes with no known mount.
paper_mount=0.4,0,0.5,0,30,0
# pcl_floor: the mount estimated from the first frame's floor, as 12 numbers for -transform
# (the same camera recorded the two following frames 0.25 s and 0.5 s later).
floor_table=$root/data/pcl_floor/extrinsics_estimated.txt
floor_transform=$(awk '$1 == "frame_20121214T142255.814212.pcd" {
  printf "%s", $2; for (i = 3; i <= 13; ++i) printf ",%s", $i }' "$floor_table")

echo "| frame | mount | valid points | agreement % | ground IoU | $candidate exact_points | $candidate ms | $reference ms | result |"
echo "|---|---|---|---|---|---|---|---|---|"

# Frames with truth labels (the mOSD frames: their input's label field) also say which path
# the truth sides with where the two differ (pcl_greenseg_eval -versus): agreement with a
# reference measures the distance to it, not which is right. truth_pcd is set around their
# frame calls; the sums over those frames are printed after the table.
truth_pcd=""
truth_frames=0 truth_candidate=0 truth_reference=0 truth_neither=0
missed_candidate=0 missed_reference=0

# The five counts of pcl_greenseg_eval's -versus report, read from its text: where the two
# differ, the truth with the candidate, with the reference, with neither; then the truth
# obstacles the candidate alone, the reference alone calls ground.
#   arbitrate candidate.pcd reference.pcd truth.pcd eval-output-file
arbitrate() {
  "$tools/pcl_greenseg_eval" "$1" "$3" -truth_map mosd -versus "$2" >"$4" 2>&1 || return 1
  awk '/^where they differ/ { gsub(/[(),]/, ""); n = 0
         for (i = 1; i <= NF; ++i) if ($i == "at") { ++n; c[n] = $(i + 1) } }
       /^truth obstacles called ground/ { gsub(/,/, ""); a = $(NF - 4); b = $NF }
       END { if (n != 3) exit 1; print c[1], c[2], c[3], a, b }' "$4"
}

# Compares one frame's two outputs and prints its row.
#   row name mount organized.pcd kdtree.pcd organized-json-line kdtree-json-line
row() {
  local name=$1 mount=$2 org_pcd=$3 kd_pcd=$4 org_json=$5 kd_json=$6
  local base=$out/$name
  mkdir -p "$(dirname "$base")"
  local search plane valid org_valid exact org_ms kd_ms stages=""
  search=$(json_value search "$org_json")
  plane=$(json_value found "$kd_json")
  valid=$(json_value valid_points "$kd_json")
  org_valid=$(json_value valid_points "$org_json")
  exact=$(json_value exact_points "$org_json")
  org_ms=$(ms "$(json_value total "$org_json")")
  kd_ms=$(ms "$(json_value total "$kd_json")")
  # The verification stages' counts of both paths: they may differ where the labels do not
  # (a point that fails rho on one path and kappa on the other is rejected either way).
  local key org_count kd_count
  for key in rho_candidates kappa_candidates region; do
    org_count=$(json_value "$key" "$org_json")
    kd_count=$(json_value "$key" "$kd_json")
    [ "$org_count" = "$kd_count" ] || stages="$stages; $key $org_count ($candidate) vs $kd_count"
  done
  if ! "$tools/pcl_greenseg_eval" "$org_pcd" "$kd_pcd" -truth_map greenseg \
    -csv "$base.eval.csv" >"$base.eval.txt" 2>"$base.eval.err"; then
    echo "| $name | $mount | $valid | | | $exact | $org_ms | $kd_ms | error: $(first_error "$base.eval.err") |"
    status=1
    return
  fi
  # The micro-averaged "all" block of one frame is that frame; column 9 is the ground IoU,
  # 10 the agreement, 3-5 the ground tp, fp, fn.
  # "agreement: 0.999959 (169962 of 169969 evaluated points ...)": the disagreeing count.
  local disagree
  disagree=$(awk '/^agreement:/ { gsub(/\(/, ""); print $5 - $3 }' "$base.eval.txt")
  local verdict
  verdict=$(awk -F, -v search="$search" -v plane="$plane" -v valid="$valid" \
    -v other="$org_valid" -v disagree="$disagree" -v candidate="$candidate" -v min_a="$min_agreement" \
    -v min_iou="$min_ground_iou" '
    $1 == "all" && $2 == "ground" {
      agreement = $10; iou = $9; ground = $3 + $5; ground_org = $3 + $4
      a = (agreement == "nan") ? "n/a" : sprintf("%.4f", 100 * agreement)
      pass = agreement != "nan" && agreement + 0 >= min_a + 0
      note = disagree " points disagree"
      if (iou == "nan") {
        i = "n/a"
        note = note "; no ground in either path: they agree trivially"
      } else {
        i = sprintf("%.6f", iou)
        if (iou + 0 < min_iou + 0) pass = 0
        note = note sprintf("; ground %d (reference), %d (candidate)", ground, ground_org)
      }
      if (plane == "false" && search == "") {
        # No plane within max_incline: no verification, both paths stop after Eqs. 1-8.
        note = note "; no plane found: verification not run on either path"
      } else if (search != candidate) {
        pass = 0
        note = note "; " candidate " run took \"" search "\""
      }
      if (valid != other) { pass = 0; note = note "; candidate valid points: " other }
      printf "%s|%s|%s|%s\n", a, i, pass ? "pass" : "FAIL", note
    }' "$base.eval.csv")
  local agreement iou pass note
  IFS='|' read -r agreement iou pass note <<<"$verdict"
  [ "$pass" = pass ] || status=1
  if [ -n "$truth_pcd" ]; then
    local counts c r n mc mr
    if counts=$(arbitrate "$org_pcd" "$kd_pcd" "$truth_pcd" "$base.truth.txt"); then
      read -r c r n mc mr <<<"$counts"
      note="$note; truth sides with $candidate at $c, $reference at $r, neither at $n"
      note="$note; obstacles called ground by $candidate alone $mc, $reference alone $mr"
      truth_frames=$((truth_frames + 1)) truth_candidate=$((truth_candidate + c))
      truth_reference=$((truth_reference + r)) truth_neither=$((truth_neither + n))
      missed_candidate=$((missed_candidate + mc)) missed_reference=$((missed_reference + mr))
    else
      note="$note; truth comparison failed: $(first_error "$base.truth.txt")"
      status=1
    fi
  fi
  echo "| $name | $mount | $valid | $agreement | $iou | $exact | $org_ms | $kd_ms | $pass: $note$stages |"
}

# One input with one output file: both runs, then its row.
#   frame name mount pcl_greenseg-input-arguments...
frame() {
  local name=$1 mount=$2
  shift 2
  local base=$out/$name
  mkdir -p "$(dirname "$base")"
  echo "[exactness] $name" >&2
  for search in "$candidate" "$reference"; do
    local extra=()
    [ "$search" = "$candidate" ] && extra=("${candidate_flags[@]}")
    if ! "$tools/pcl_greenseg" "$@" "$base.$search.pcd" -search "$search" "${extra[@]}" -json \
      >"$base.$search.json" 2>"$base.$search.err"; then
      echo "| $name | $mount | | | | | | | error ($search): $(first_error "$base.$search.err") |"
      status=1
      return
    fi
  done
  row "$name" "$mount" "$base.$candidate.pcd" "$base.$reference.pcd" \
    "$(tail -n 1 "$base.$candidate.json")" "$(tail -n 1 "$base.$reference.json")"
}

# A recording: both runs write every frame into a folder, one JSON line per frame in frame
# order; one row per frame.
#   recording name mount pcl_greenseg-input-arguments...
recording() {
  local name=$1 mount=$2
  shift 2
  local base=$out/$name
  mkdir -p "$(dirname "$base")"
  echo "[exactness] $name" >&2
  for search in "$candidate" "$reference"; do
    rm -rf "$base.$search"
    local extra=()
    [ "$search" = "$candidate" ] && extra=("${candidate_flags[@]}")
    if ! "$tools/pcl_greenseg" "$@" -output_dir "$base.$search" -search "$search" "${extra[@]}" -json \
      >"$base.$search.json" 2>"$base.$search.err"; then
      echo "| $name | $mount | | | | | | | error ($search): $(first_error "$base.$search.err") |"
      status=1
      return
    fi
  done
  local k=0 pcd
  for pcd in "$base.$candidate"/*.pcd; do
    k=$((k + 1))
    local frame_name
    frame_name=$(basename "$pcd" .pcd)
    row "$name/$frame_name" "$mount" "$pcd" "$base.$reference/$frame_name.pcd" \
      "$(sed -n "${k}p" "$base.$candidate.json")" "$(sed -n "${k}p" "$base.$reference.json")"
  done
}

for pcd in $(printf '%s\n' "$data"/learn*.pcd | sort -V); do
  truth_pcd=$pcd
  frame "$(basename "$pcd" .pcd)" "calibrated ($(basename "$extrinsics"))" \
    "$pcd" -extrinsics_table "$extrinsics"
done
truth_pcd=""

floor=$root/data/pcl_floor
frame pcl_floor/frame_20121214T142255.814212 "estimated from its floor (extrinsics_estimated.txt)" \
  "$floor/frame_20121214T142255.814212.pcd" -extrinsics_table "$floor_table"
for stem in frame_20121214T142256.068683 frame_20121214T142256.332395; do
  frame "pcl_floor/$stem" "the first frame's (extrinsics_estimated.txt; same camera, 0.25/0.5 s later)" \
    "$floor/sequence/$stem.pcd" -transform "$floor_transform"
done
# five_people: the floor plane PCL's own people-detection test sets for this cloud
# (test/people: ground_coeffs -0.0103586, 0.997011, 0.0765573, -1.26614 in the optical
# frame), as a mount: 1.266 m up, 4.4 deg down. Its floor starts about 2.3 m away, so at the
# Table 2 range (3 m) almost none is in view; a second run keeps 6 m.
if [[ -n ${PCL_TEST:-} ]]; then
  five_people=0.000795,-0.076553,0.997065,0,-0.999946,-0.010389,0,0,0.010359,-0.997011,-0.076557,1.266140
  frame pcl_floor/five_people "PCL people test's floor plane (1.27 m, 4.4 deg down)" \
    "$PCL_TEST/five_people.pcd" -transform "$five_people"
  frame pcl_floor/five_people_6m "same, -max_distance_filtered 6 (floor in range)" \
    "$PCL_TEST/five_people.pcd" -transform "$five_people" -max_distance_filtered 6
fi
# office1: levelled on its dominant plane within max_incline (base stage, refit until the
# plane is level): 0.867 m up, 3.6 deg down. The pcl_floor mount (46 deg down) finds 14
# ground points here.
office1=-0.002190,-0.062773,0.998025,0,-0.999231,-0.038935,-0.004642,0,0.039150,-0.997268,-0.062639,0.867179
frame pcl_floor/office1 "levelled on its floor here (0.867 m, 3.6 deg down)" \
  "$root/data/pcl_office/office1.pcd" -transform "$office1"
frame pcl_floor/tiff_frame_20121214T142255.814212 "0.706 m, 46.3 deg down, roll -3.9 (as depth_scenes.sh)" \
  -depth "$floor/tiff/frame_20121214T142255.814212_depth.tiff" \
  -intrinsics "$floor/tiff/intrinsics.xml" -extrinsics 0,0,0.706,-3.9,46.3,0

rgbd=$root/data/rgbd
frame tum_office "estimated from its floor (data/rgbd/tum_office.extrinsics.yaml)" \
  -depth "$rgbd/tum_office_depth.png" -intrinsics "$root/config/intrinsics_tum_fr1.json" \
  -extrinsics_file "$root/data/rgbd/tum_office.extrinsics.yaml"
frame nyu_dining "estimated from its floor (data/rgbd/nyu_dining.extrinsics.yaml)" \
  -depth "$rgbd/nyu_dining_rawdepth.png" -intrinsics "$root/config/intrinsics_nyu_crop.json" \
  -extrinsics_file "$root/data/rgbd/nyu_dining.extrinsics.yaml"
# CAPE: no mount known, and none we tried levels its floor (README); the paper's.
frame cape_tunnel "paper's mount $paper_mount (own mount unknown)" \
  -depth "$rgbd/cape_tunnel_depth.png" -intrinsics "$root/config/intrinsics_cape_ir.json" \
  -extrinsics "$paper_mount"

d435=$root/data/realsense_d435
recording d435_bag "paper's mount (data/realsense_d435/extrinsics_paper_mount.yaml)" \
  -bag "$d435/single_depth_color_640x480.bag" \
  -extrinsics_file "$root/data/realsense_d435/extrinsics_paper_mount.yaml"
frame d435_png "paper's mount (data/realsense_d435/extrinsics_paper_mount.yaml)" \
  -depth "$d435/Depth_0_0_z16.png" -intrinsics "$root/config/intrinsics_d435_640x480.json" \
  -extrinsics_file "$root/data/realsense_d435/extrinsics_paper_mount.yaml"

if [ "$truth_frames" -gt 0 ]; then
  differing=$((truth_candidate + truth_reference + truth_neither))
  echo
  awk -v f="$truth_frames" -v c="$truth_candidate" -v r="$truth_reference" -v n="$truth_neither" \
    -v d="$differing" -v mc="$missed_candidate" -v mr="$missed_reference" \
    -v cn="$candidate" -v rn="$reference" 'BEGIN {
      printf "On the %d frames with truth, where the two paths differ (%d points) the truth sides with %s at %d (%.1f %%), with %s at %d (%.1f %%), with neither at %d; truth obstacles called ground by %s alone: %d, by %s alone: %d.\n",
        f, d, cn, c, d ? 100 * c / d : 0, rn, r, d ? 100 * r / d : 0, n, cn, mc, rn, mr }'
fi
exit $status

#!/usr/bin/env bash
# The comparison of issue 5: every method of `pcl_greenseg -method` over the labelled mOSD
# learn frames, in two mount settings, scored with the paper's metrics (Eqs. 22-25,
# micro-averaged over frames) and printed in the layout of the paper's Tables 3-6.
#
#   scripts/compare_methods.sh OUT_DIR
#
# Settings: "calibrated" (extrinsics_calibrated.txt, one fitted mount per frame) and
# "nominal" (one mount for every frame: 0.59 m, 38.5 deg down, no roll; several degrees of
# mount error, like a robot on uneven ground). Writes OUT_DIR/<setting>/<method>/ (labels),
# <method>.jsonl (pcl_greenseg -json: times), per_frame.csv and tables.md, and prints the
# tables. Env: BUILD (default build), DATA (the mOSD frames; default the two in data/mosd),
# EXTRINSICS, METHODS. Where the full dataset comes from: scripts/mosd_dataset.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$here/build}
source "$here/scripts/mosd_dataset.sh" "$here"
out=${1:?usage: compare_methods.sh OUT_DIR}
# column_scan_shipped = column_scan with the package's own defaults (0.05 m, 0.4 m, 15 deg, 2 m)
methods=${METHODS:-column_scan column_scan_shipped base greenseg sac_plane organized_multiplane}
export OMP_NUM_THREADS=1  # every figure single-threaded (PCL parts may use OpenMP)
nominal="0,-0.622515,0.782608,0,-1,0,0,0,0,-0.782608,-0.622515,0.59"

# The paper's Base column is its baseline, the column scan, when it is among the methods.
base=column_scan
[[ " $methods " == *" column_scan "* ]] || base=${methods%% *}
ours=greenseg
[[ " $methods " == *" greenseg "* ]] || ours=${methods##* }

for tool in pcl_greenseg pcl_greenseg_eval; do
  [[ -x $build/tools/$tool ]] || { echo "compare_methods.sh: build first ($build/tools/$tool)" >&2; exit 1; }
done

for setting in calibrated nominal; do
  if [[ $setting == calibrated ]]; then
    mount=(-extrinsics_table "$extrinsics")
  else
    mount=(-transform "$nominal")
  fi
  dir=$out/$setting
  rm -rf "$dir"
  mkdir -p "$dir"
  spec=""
  for method in $methods; do
    echo "[$setting] $method" >&2
    if [[ $method == column_scan_shipped ]]; then
      how=(-method column_scan -column_scan_defaults shipped)
    else
      how=(-method "$method")
    fi
    "$build/tools/pcl_greenseg" -input_dir "$data" -output_dir "$dir/$method" "${how[@]}" \
      "${mount[@]}" -json > "$dir/$method.jsonl" 2> "$dir/$method.log"
    spec+="${spec:+,}$method=$dir/$method:$dir/$method.jsonl"
  done
  {
    echo "## $setting mount ($(ls "$data"/*.pcd | wc -l) mOSD learn frames)"
    echo
    "$build/tools/pcl_greenseg_eval" -compare "$spec" -truth_dir "$data" -truth_map mosd \
      -base "$base" -ours "$ours" -csv "$dir/per_frame.csv"
    echo
    if [[ " $methods " == *" base "* && $ours == greenseg ]]; then
      echo "Ablation, the base stage alone against GreenSeg:"
      echo
      "$build/tools/pcl_greenseg_eval" -compare "$spec" -truth_dir "$data" -truth_map mosd \
        -base base -ours greenseg | sed -n '/^| class k/,/^| \*\*Improvement/p'
      echo
    fi
  } > "$dir/tables.md"
  cat "$dir/tables.md"
done

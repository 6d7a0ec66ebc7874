#!/usr/bin/env bash
# Segments the labelled mOSD learn frames and scores them against their labels
# (support plane = ground, objects = obstacle; Eqs. 22-25, micro-averaged over frames).
#
#   scripts/evaluate_mosd.sh OUT_DIR [pcl_greenseg options...]
#
# Env: BUILD (default build), DATA (the mOSD frames; default the two in data/mosd),
#      EXTRINSICS (default: the calibrated mounts of all 45 learn frames). Where the full
#      dataset comes from, and the defaults: scripts/mosd_dataset.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$here/build}
source "$here/scripts/mosd_dataset.sh" "$here"
out=${1:?usage: evaluate_mosd.sh OUT_DIR [pcl_greenseg options...]}
shift
mkdir -p "$out/labels"
"$build/tools/pcl_greenseg" -input_dir "$data" -output_dir "$out/labels" \
  -extrinsics_table "$extrinsics" -json "$@" > "$out/summaries.jsonl"
"$build/tools/pcl_greenseg_eval" -pred_dir "$out/labels" -truth_dir "$data" -truth_map mosd \
  -csv "$out/per_frame.csv" -json > "$out/scores.json"
"$build/tools/pcl_greenseg_eval" -pred_dir "$out/labels" -truth_dir "$data" -truth_map mosd

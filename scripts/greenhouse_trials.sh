#!/usr/bin/env bash
# The paper's greenhouse study (Tables 3-6), on the simulator: 4 trajectories x 4 solar
# scenarios, each method scored against (a) the simulator's exact truth and (b) the paper's
# temporal-consistency ground truth (Sec. 4.4.1, built from GreenSeg's labels as the paper
# builds it from its algorithm's), micro-averaged over the four solar runs of a trajectory.
#
#   scripts/greenhouse_trials.sh OUT_DIR
#
# Env: BUILD (default build), FRAMES (per run, default 20), SEED (default 1),
#      RESOLUTION (default 848x480), METHODS (default "column_scan base greenseg
#      greenseg_step"; greenseg_step = greenseg with -max_step 0.02, greenseg_field = greenseg
#      with -profile field, column_scan_shipped = the column scan with its package's defaults), and pcl_greenseg flags for every method in
#      GREENSEG_FLAGS.
# Writes OUT_DIR/runs/<trajectory>_<solar>/{sim,labels/<method>,temporal}, OUT_DIR/tables.md
# and one frame's pictures per trajectory in OUT_DIR/pictures.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$here/build}
out=${1:?usage: greenhouse_trials.sh OUT_DIR}
frames=${FRAMES:-20}
seed=${SEED:-1}
resolution=${RESOLUTION:-848x480}
methods=${METHODS:-column_scan base greenseg greenseg_step}
read -r -a greenseg_flags <<< "${GREENSEG_FLAGS:-}"
export OMP_NUM_THREADS=1
trajectories="corridor rows turn change"
solars="8 10 12 14"
tools=$build/tools
for tool in pcl_greenseg_simulate pcl_greenseg pcl_greenseg_eval pcl_greenseg_ground_truth \
  pcl_greenseg_label_image pcl_greenseg_grid_eval pcl_greenseg_costmap; do
  [[ -x $tools/$tool ]] || { echo "greenhouse_trials.sh: build first ($tools/$tool)" >&2; exit 1; }
done
rm -rf "$out"
mkdir -p "$out/runs" "$out/pooled" "$out/pictures"

for trajectory in $trajectories; do
  for solar in $solars; do
    run=$out/runs/${trajectory}_$solar
    echo "[$trajectory $solar:00] simulate, segment, temporal truth" >&2
    "$tools/pcl_greenseg_simulate" -trajectory "$trajectory" -solar "$solar" -frames "$frames" \
      -seed "$seed" -resolution "$resolution" -output_dir "$run/sim" > "$run.simulate.log"
    for method in $methods; do
      case $method in
        greenseg_step) how=(-method greenseg -max_step 0.02) ;;
        greenseg_field) how=(-method greenseg -profile field) ;;
        column_scan_shipped) how=(-method column_scan -column_scan_defaults shipped) ;;
        *) how=(-method "$method") ;;
      esac
      "$tools/pcl_greenseg" -input_dir "$run/sim" -output_dir "$run/labels/$method" "${how[@]}" \
        -extrinsics_file "$run/sim/extrinsics.yaml" "${greenseg_flags[@]}" \
        -json > "$run/$method.jsonl" 2> "$run/$method.log"
    done
    "$tools/pcl_greenseg_ground_truth" -input_dir "$run/labels/greenseg" \
      -trajectory "$run/sim/base_trajectory.txt" -output_dir "$run/temporal" \
      > "$run/temporal.log"
    # Pool the four solar runs of a trajectory (names prefixed with the scenario).
    for kind in sim temporal $(printf 'labels/%s ' $methods); do
      mkdir -p "$out/pooled/$trajectory/$kind"
      for f in "$run/$kind"/frame_*.pcd; do
        ln -s "$(realpath "$f")" "$out/pooled/$trajectory/$kind/s$(printf %02d "$solar")_$(basename "$f")"
      done
    done
  done
done

spec() {  # name=dir:times for every method of a trajectory
  local trajectory=$1 s=""
  for method in $methods; do
    cat "$out"/runs/"${trajectory}"_*/"$method".jsonl > "$out/pooled/$trajectory/$method.jsonl"
    s+="${s:+,}$method=$out/pooled/$trajectory/labels/$method:$out/pooled/$trajectory/$method.jsonl"
  done
  echo "$s"
}

grid_spec() {  # name=dir for every method of a trajectory
  local trajectory=$1 s=""
  for method in $methods; do s+="${s:+,}$method=$out/pooled/$trajectory/labels/$method"; done
  echo "$s"
}

{
  echo "# Greenhouse trials: $frames frames per run, $resolution, seed $seed, 4 solar scenarios per trajectory"
  echo
  for trajectory in $trajectories; do
    s=$(spec "$trajectory")
    echo "## $trajectory"
    echo
    echo "Against the simulator's exact truth:"
    echo
    "$tools/pcl_greenseg_eval" -compare "$s" -truth_dir "$out/pooled/$trajectory/sim" \
      -truth_map greenseg -base column_scan -ours greenseg -csv "$out/pooled/$trajectory/exact.csv"
    echo
    echo "Against the temporal ground truth (Sec. 4.4.1, from GreenSeg's labels):"
    echo
    "$tools/pcl_greenseg_eval" -compare "$s" -truth_dir "$out/pooled/$trajectory/temporal" \
      -truth_map greenseg -base column_scan -ours greenseg -csv "$out/pooled/$trajectory/temporal.csv"
    echo
    # Coverage: GreenSeg-labelled points that receive a temporal truth; accuracy: the exact
    # truth scored against the temporal one on the points it defines (recall of class k =
    # the share of temporal-k points that really are k).
    # The grid a planner drives on (0.05 m, 10 m x 10 m around the robot, one frame each),
    # against the grid of the exact labels on the same points.
    echo "Occupancy grids against the grid of the exact truth (pcl_greenseg_grid_eval):"
    echo
    "$tools/pcl_greenseg_grid_eval" -truth_dir "$out/pooled/$trajectory/sim" \
      -compare "$(grid_spec "$trajectory")"
    echo
    echo "The temporal ground truth itself, against the exact truth:"
    echo
    echo '```'
    grep -h "^total" "$out"/runs/"${trajectory}"_*/temporal.log | sed 's/^/coverage /'
    "$tools/pcl_greenseg_eval" -pred_dir "$out/pooled/$trajectory/sim" \
      -truth_dir "$out/pooled/$trajectory/temporal" -truth_map greenseg |
      sed -n '1,7p;/^points:/p;/^agreement:/p'
    echo '```'
    echo
  done
} > "$out/tables.md"

# One frame per trajectory at 12:00: truth | column scan | GreenSeg in the camera's view.
for trajectory in $trajectories; do
  run=$out/runs/${trajectory}_12
  frame=frame_$(printf %06d $((frames / 2))).pcd
  "$tools/pcl_greenseg_label_image" "$run/sim/$frame" "$run/labels/column_scan/$frame" \
    "$run/labels/greenseg/$frame" "$out/pictures/${trajectory}_view.png" > /dev/null
  # From above: GreenSeg | truth | column scan, all on GreenSeg's base_link points.
  "$tools/pcl_greenseg_label_image" "$run/labels/greenseg/$frame" "$run/sim/$frame" \
    "$run/labels/column_scan/$frame" "$out/pictures/${trajectory}_top.png" \
    -top_view 0,6,-3,3,0.02 > /dev/null
done
# The rolling costmap of GreenSeg's labels along each 12:00 run (the last frame's map).
for trajectory in $trajectories; do
  run=$out/runs/${trajectory}_12
  "$tools/pcl_greenseg_costmap" -input_dir "$run/labels/greenseg" \
    -trajectory "$run/sim/base_trajectory.txt" -output_dir "$run/costmap" -png > /dev/null
done
cat "$out/tables.md"

#!/usr/bin/env bash
# Every bad input of issue 7 against the tools, end to end: builds each input in a temporary
# folder, runs the tool on it and checks the rules every run must keep:
#   - no signal ends it (exit status < 128),
#   - a failure is a non-zero exit with exactly one "<tool>: error: ..." line on stderr,
#   - no partial output: on failure no output file at all, on success a complete PCD
#     (or text file); never a leftover temporary (*.tmp.<pid>) anywhere in the output folder.
# Prints a Markdown table (one row per input) and exits 1 when any row breaks a rule.
#
#   scripts/hostile_inputs.sh [BUILD_DIR]      (default: build; the tools in BUILD_DIR/tools)
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-${BUILD_DIR:-$root/build}}
bin=$build/tools
data=$root/data
for tool in pcl_greenseg pcl_greenseg_depth2pcd pcl_greenseg_eval pcl_greenseg_calibrate \
  pcl_greenseg_simulate pcl_greenseg_ground_truth; do
  [[ -x $bin/$tool ]] || { echo "hostile_inputs.sh: $bin/$tool is not built" >&2; exit 2; }
done

work=$(mktemp -d /tmp/pcl_greenseg_hostile.XXXXXX)
cleanup() {
  local m
  for m in "$work"/out_*; do mountpoint -q "$m" 2>/dev/null && umount "$m"; done
  chmod -R u+rwX "$work" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
in=$work/in
mkdir -p "$in"

# ---- inputs ---------------------------------------------------------------------------
pcd=$data/mosd_learn0_160x120.pcd           # organized 160x120, binary_compressed
T=0.004584,-0.600485,0.799623,0.000000,-0.999971,-0.007634,-0.000000,0.000000,0.006104,-0.799600,-0.600502,0.612619
bag=$data/realsense_d435/single_depth_color_640x480.bag
png=$data/rgbd/tum_office_depth.png
color_png=$data/rgbd/tum_office_color.png   # 8-bit RGB
K=$root/config/intrinsics_tum_fr1.json
tiff=$data/pcl_floor/tiff/frame_20121214T142255.814212_depth.tiff
tiff_k=$data/pcl_floor/tiff/intrinsics.xml
for file in "$pcd" "$bag" "$png" "$color_png" "$K" "$tiff" "$tiff_k"; do
  [[ -f $file ]] || { echo "hostile_inputs.sh: missing data file $file" >&2; exit 2; }
done

half() { head -c $(($(stat -c %s "$1") / 2)) "$1" >"$2"; }
# Overwrites `count` bytes at `offset` with 0x5a (deterministic corruption).
stamp() { printf '%*s' "$3" '' | tr ' ' 'Z' | dd of="$1" bs=1 seek="$2" conv=notrunc status=none; }

: >"$in/empty.pcd"
mkdir -p "$in/dir.pcd"
cp "$pcd" "$in/noperm.pcd" && chmod 000 "$in/noperm.pcd"
half "$pcd" "$in/truncated.pcd"
cp "$pcd" "$in/corrupt.pcd" && stamp "$in/corrupt.pcd" 2000 64   # inside the LZF data
# 10^9 points claimed by a header in front of 12 bytes.
printf 'VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000000000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1000000000\nDATA binary\n012345678901' >"$in/huge.pcd"
printf 'VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n' >"$in/noxyz.pcd"
printf 'VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 10\nHEIGHT 10\nPOINTS 50\nDATA ascii\n' >"$in/wrongsize.pcd"
for _ in $(seq 50); do echo "0 0 0" >>"$in/wrongsize.pcd"; done
{
  printf 'VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 200\nHEIGHT 1\nPOINTS 200\nDATA ascii\n'
  for _ in $(seq 200); do echo "nan nan nan"; done
} >"$in/nan.pcd"
{
  printf 'VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n'
  echo "inf 0 0"; echo "1e38 -1e38 1e38"; echo "1 1 -inf"
} >"$in/inf.pcd"
dd if="$bag" of="$in/random.pcd" bs=4096 skip=100 count=1 status=none   # LZ4 bytes: noise
half "$png" "$in/truncated.png"
half "$tiff" "$in/truncated.tiff"
half "$bag" "$in/truncated.bag"
head -c $(($(stat -c %s "$bag") * 4 / 5)) "$bag" >"$in/cut80.bag"   # inside the second chunk
# The recording's first chunk (offset 4117, 747730 bytes) holds depth frame 0, the second one
# frame 1: damage in the second keeps frame 0.
cp "$bag" "$in/corrupt_lz4.bag" && stamp "$in/corrupt_lz4.bag" 900000 256
printf '{"width": 320, "height": 240, "fx": 260, "fy": 260, "cx": 160, "cy": 120}\n' >"$in/k_320x240.json"
printf 'matrix: [2, 0, 0, 0,  0, 2, 0, 0,  0, 0, 2, 0.5]\n' >"$in/scaled.yaml"
printf 'max_surface_height: -1\n' >"$in/params_range.yaml"
printf 'max_surface_height: [1, 2\n' >"$in/params_syntax.yaml"
printf 'no_such_key: 3\n' >"$in/scene_bad.yaml"
mkdir -p "$in/nan_dir" && cp "$in/nan.pcd" "$in/nan_dir/a.pcd"
printf '0 0 0 0 0 0 0 1\n' >"$in/one_pose.txt"
if [[ $(id -u) -eq 0 ]]; then as_root=1; else as_root=0; fi
mkdir -p "$in/readonly" && chmod 555 "$in/readonly"
# A real full disk (ENOSPC, not ulimit's EFBIG): a tiny tmpfs per row, where mount is allowed.
can_mount=0
mkdir -p "$work/probe"
if mount -t tmpfs -o size=16k tmpfs "$work/probe" 2>/dev/null; then
  can_mount=1
  umount "$work/probe"
fi

# A binary_compressed PCD (what the tools write) is complete when its size is the header,
# the two uint32 sizes and the compressed bytes the first of them announces.
complete_pcd() {
  local f=$1 header
  header=$(head -c 4096 "$f" | grep -a -m1 -b '^DATA ' | cut -d: -f1) || return 1
  local line
  line=$(head -c 4096 "$f" | grep -a -m1 '^DATA ')
  [[ -n $header ]] || return 1
  local start=$((header + ${#line} + 1))
  [[ $line == "DATA binary_compressed" ]] || return 0   # other kinds: the header suffices
  local compressed
  compressed=$(od -An -tu4 -j "$start" -N4 "$f" | tr -d ' ')
  [[ -n $compressed ]] && (($(stat -c %s "$f") == start + 8 + compressed))
}

# row EXPECT NAME TOOL ARGS... runs one tool on one bad input. EXPECT: fail (must exit
# non-zero and leave no output file), any (exit 0 with complete outputs, or a clean failure
# without output), batch (like any, but a failing batch may keep the complete outputs of the
# frames before the damage). @OUT@ in ARGS is an output file, @DIR@ an output folder, both in
# a fresh folder of the row; FSIZE=<KiB> before row sets ulimit -f for the tool alone.
# Rows run in parallel (HOSTILE_JOBS, default nproc); each writes its table line to a file.
run_row() {
  local id=$1 expect=$2 name=$3 tool=$4
  shift 4
  local out=$work/out_$id log=$work/log_$id
  mkdir -p "$out" "$log"
  [[ -n ${TMPFS:-} ]] && mount -t tmpfs -o "size=$TMPFS" tmpfs "$out"
  local args=() a
  for a in "$@"; do
    a=${a//@DIR@/$out}
    args+=("${a//@OUT@/$out/result.pcd}")
  done
  local limit=${FSIZE:-unlimited} started=$EPOCHREALTIME
  # stderr through a pipe: the file-size limit applies to the tool's files, not to the capture.
  (
    ulimit -f "$limit"
    exec "$bin/$tool" "${args[@]}" 2>&1 >"$log/stdout" </dev/null
  ) | cat >"$log/stderr"
  local status=${PIPESTATUS[0]}
  [[ -n ${HOSTILE_TIMES:-} ]] && echo "row $id ($name, $tool): $(echo "$EPOCHREALTIME - $started" | bc) s" >&2
  local verdict=ok problems=()
  ((status >= 128)) && problems+=("signal $((status - 128))")
  [[ $expect == fail && $status -eq 0 ]] && problems+=("exit 0")
  local errors message
  errors=$(grep -ac "^$tool: error: " "$log/stderr")
  message=$(grep -a -m1 "^$tool: error: " "$log/stderr" | sed "s|$work|\$T|g; s|$root|\$ROOT|g")
  if ((status != 0)); then
    ((errors == 1)) || problems+=("$errors error lines")
  fi
  LC_ALL=C grep -aq '[^[:print:]]' "$log/stderr" && problems+=("control bytes on stderr")
  # Under ASan / UBSan a crash or a leak is an exit code and a report, not a signal.
  grep -aq 'Sanitizer\|runtime error:' "$log/stderr" && problems+=("sanitizer report")
  local left=() f temps=0
  mapfile -t left < <(find "$out" -type f)
  local files=${#left[@]}
  for f in "${left[@]}"; do
    if [[ $f == *.tmp.* ]]; then
      temps=$((temps + 1))
    elif [[ $f == *.pcd ]]; then
      complete_pcd "$f" || problems+=("${f##*/} is not a complete PCD")
    fi
  done
  ((temps == 0)) || problems+=("$temps temporary files left")
  if ((status != 0)) && [[ $expect != batch ]]; then
    ((files == 0)) || problems+=("$files output files after a failure")
  fi
  if ((status == 0)); then
    message="(exit 0, $files files: $(tail -n1 "$log/stdout" | sed "s|$work|\$T|g" | cut -c1-80))"
  elif ((files > 0)); then
    message="$message ($files files left)"
  fi
  if ((${#problems[@]} > 0)); then
    verdict="**VIOLATION**: $(IFS=';'; echo "${problems[*]}")"
    {
      echo "--- stderr of \"$name\" ($tool):"
      head -n 5 "$log/stderr"
    } >"$work/violation_$id"
  fi
  echo "| $name | $tool | $status | ${message//|/\\|} | $verdict |" >"$work/row_$id"
  [[ -n ${TMPFS:-} ]] && umount "$out"
  return 0
}
# A row on a full disk: a tmpfs of `size` as the row's output folder.
full_disk_row() {
  local size=$1
  shift
  if ((can_mount)); then
    TMPFS=$size row "$@"
  else
    skip "$2" "$3" "no tmpfs: mount is not permitted here (the ulimit -f rows cover the write path)"
  fi
}
rows=0
jobs_max=${HOSTILE_JOBS:-$(nproc)}
row() {
  local id
  id=$(printf '%03d' "$rows")
  rows=$((rows + 1))
  while (($(jobs -rp | wc -l) >= jobs_max)); do wait -n; done
  run_row "$id" "$@" &
}
skip() {
  local id
  id=$(printf '%03d' "$rows")
  rows=$((rows + 1))
  echo "| $1 | $2 | - | $3 | skipped |" >"$work/row_$id"
}

# ---- pcl_greenseg on PCD files ---------------------------------------------------------------
row fail "missing file" pcl_greenseg "$in/missing.pcd" @OUT@
row fail "empty file" pcl_greenseg "$in/empty.pcd" @OUT@
row fail "directory instead of file" pcl_greenseg "$in/dir.pcd" @OUT@
if ((as_root)); then
  skip "no read permission (chmod 000)" pcl_greenseg "running as root: chmod 000 does not deny reads"
else
  row fail "no read permission (chmod 000)" pcl_greenseg "$in/noperm.pcd" @OUT@
fi
row fail "truncated PCD (cut in half)" pcl_greenseg "$in/truncated.pcd" @OUT@
row fail "corrupt compression (binary_compressed, 64 bytes overwritten)" pcl_greenseg "$in/corrupt.pcd" @OUT@
row fail "header claims 10^9 points" pcl_greenseg "$in/huge.pcd" @OUT@
row fail "random bytes" pcl_greenseg "$in/random.pcd" @OUT@
row fail "no x y z fields" pcl_greenseg "$in/noxyz.pcd" @OUT@
row fail "WIDTH x HEIGHT != POINTS" pcl_greenseg "$in/wrongsize.pcd" @OUT@
row any "NaN-only cloud" pcl_greenseg "$in/nan.pcd" @OUT@
row any "Inf and 1e38 coordinates" pcl_greenseg "$in/inf.pcd" @OUT@
row any "camera upside down (roll 180 deg)" pcl_greenseg "$pcd" @OUT@ -extrinsics 0,0,0.6,180,38,0
row fail "extrinsics not a rotation (-transform 2 R)" pcl_greenseg "$pcd" @OUT@ -transform 2,0,0,0,0,2,0,0,0,0,2,0.5
row fail "extrinsics file not a rotation (scaled matrix)" pcl_greenseg "$pcd" @OUT@ -extrinsics_file "$in/scaled.yaml"
row fail "parameter out of range (-max_surface_height -1)" pcl_greenseg "$pcd" @OUT@ -max_surface_height -1
row fail "parameter not a number (-r_neighbors abc)" pcl_greenseg "$pcd" @OUT@ -r_neighbors abc
row fail "parameter file out of range" pcl_greenseg "$pcd" @OUT@ -config "$in/params_range.yaml"
row fail "parameter file bad YAML" pcl_greenseg "$pcd" @OUT@ -config "$in/params_syntax.yaml"
row any "parameter file empty (YAML: no keys, all defaults)" pcl_greenseg "$pcd" @OUT@ -config "$in/empty.pcd" -transform "$T"
row fail "parameter file is a directory" pcl_greenseg "$pcd" @OUT@ -config "$in/dir.pcd"
row fail "output path under a file (/etc/passwd/x.pcd)" pcl_greenseg "$pcd" /etc/passwd/x.pcd -transform "$T"
row fail "output folder missing" pcl_greenseg "$pcd" @DIR@/no/such/x.pcd -transform "$T"
if ((as_root)); then
  skip "output folder read-only (chmod 555)" pcl_greenseg "running as root: chmod 555 does not deny writes"
else
  row fail "output folder read-only (chmod 555)" pcl_greenseg "$pcd" "$in/readonly/x.pcd" -transform "$T"
fi
FSIZE=8 row fail "disk full (ulimit -f 8: 8 KiB)" pcl_greenseg "$pcd" @OUT@ -transform "$T"
FSIZE=8 row fail "disk full, obstacle cloud" pcl_greenseg "$pcd" @OUT@ -transform "$T" -obstacles @DIR@/obstacles.pcd
full_disk_row 32k fail "disk full (tmpfs of 32 KiB)" pcl_greenseg "$pcd" @OUT@ -transform "$T"
full_disk_row 64k batch "bag: disk full (tmpfs of 64 KiB: one frame fits)" pcl_greenseg -bag "$bag" -output_dir @DIR@ -stride 8
row fail "batch: folder holds only a NaN cloud, output not writable" pcl_greenseg -input_dir "$in/nan_dir" -output_dir /etc/passwd/x
row fail "batch: input folder missing" pcl_greenseg -input_dir "$in/missing" -output_dir @DIR@
row fail "batch: -output_dir is -input_dir" pcl_greenseg -input_dir "$in/nan_dir" -output_dir "$in/nan_dir"

# ---- pcl_greenseg on depth images and bags ----------------------------------------------------
row fail "depth: missing file" pcl_greenseg -depth "$in/missing.png" -intrinsics "$K" @OUT@
row fail "depth: empty file" pcl_greenseg -depth "$in/empty.pcd" -intrinsics "$K" @OUT@
row fail "depth: directory" pcl_greenseg -depth "$in/dir.pcd" -intrinsics "$K" @OUT@
row fail "depth: truncated PNG" pcl_greenseg -depth "$in/truncated.png" -intrinsics "$K" @OUT@
row fail "depth: truncated TIFF" pcl_greenseg -depth "$in/truncated.tiff" -intrinsics "$tiff_k" @OUT@
row fail "depth: 8-bit PNG as depth" pcl_greenseg -depth "$color_png" -intrinsics "$K" @OUT@
row fail "depth: image 640x480, intrinsics 320x240" pcl_greenseg -depth "$png" -intrinsics "$in/k_320x240.json" @OUT@
row fail "depth: intrinsics file is a PCD" pcl_greenseg -depth "$png" -intrinsics "$pcd" @OUT@
row fail "bag: missing file" pcl_greenseg -bag "$in/missing.bag" -output_dir @DIR@
row fail "bag: empty file" pcl_greenseg -bag "$in/empty.pcd" -output_dir @DIR@
row fail "bag: a PCD file" pcl_greenseg -bag "$pcd" -output_dir @DIR@
row batch "bag: truncated (cut in half)" pcl_greenseg -bag "$in/truncated.bag" -output_dir @DIR@ -stride 4
row batch "bag: cut at 80 % (in the second chunk)" pcl_greenseg -bag "$in/cut80.bag" -output_dir @DIR@ -stride 4
row batch "bag: corrupt LZ4 chunk (256 bytes overwritten)" pcl_greenseg -bag "$in/corrupt_lz4.bag" -output_dir @DIR@ -stride 4
row any "bag: no ground in view (D435 wall corner, paper mount)" pcl_greenseg -bag "$bag" -output_dir @DIR@ -stride 4 -extrinsics_file "$data/realsense_d435/extrinsics_paper_mount.yaml"
row fail "bag: output folder under a file" pcl_greenseg -bag "$bag" -output_dir /etc/passwd/x -stride 4
FSIZE=8 row fail "bag: disk full (ulimit -f 8)" pcl_greenseg -bag "$bag" -output_dir @DIR@ -stride 4

# ---- pcl_greenseg_depth2pcd ---------------------------------------------------------------------
row fail "missing depth image" pcl_greenseg_depth2pcd -depth "$in/missing.png" -intrinsics "$K" @OUT@
row fail "truncated PNG" pcl_greenseg_depth2pcd -depth "$in/truncated.png" -intrinsics "$K" @OUT@
row fail "8-bit PNG as depth" pcl_greenseg_depth2pcd -depth "$color_png" -intrinsics "$K" @OUT@
row fail "wrong size (image vs intrinsics)" pcl_greenseg_depth2pcd -depth "$png" -intrinsics "$in/k_320x240.json" @OUT@
row fail "missing intrinsics" pcl_greenseg_depth2pcd -depth "$png" -intrinsics "$in/missing.json" @OUT@
row batch "truncated bag" pcl_greenseg_depth2pcd -bag "$in/truncated.bag" -output_dir @DIR@
row batch "corrupt LZ4 chunk" pcl_greenseg_depth2pcd -bag "$in/corrupt_lz4.bag" -output_dir @DIR@
row fail "extrinsics not a rotation" pcl_greenseg_depth2pcd -depth "$png" -intrinsics "$K" @OUT@ -transform 2,0,0,0,0,2,0,0,0,0,2,0.5
row fail "output path under a file" pcl_greenseg_depth2pcd -depth "$png" -intrinsics "$K" /etc/passwd/x.pcd
full_disk_row 32k fail "disk full (tmpfs of 32 KiB)" pcl_greenseg_depth2pcd -depth "$png" -intrinsics "$K" @OUT@
FSIZE=8 row fail "disk full (ulimit -f 8)" pcl_greenseg_depth2pcd -depth "$png" -intrinsics "$K" @OUT@

# ---- pcl_greenseg_eval ----------------------------------------------------------------------------
row fail "missing prediction" pcl_greenseg_eval "$in/missing.pcd" "$pcd"
row fail "empty truth" pcl_greenseg_eval "$pcd" "$in/empty.pcd"
row fail "truncated truth" pcl_greenseg_eval "$pcd" "$in/truncated.pcd"
row fail "header claims 10^9 points" pcl_greenseg_eval "$in/huge.pcd" "$pcd"
row fail "clouds of different sizes" pcl_greenseg_eval "$in/nan.pcd" "$pcd"
row fail "-csv under a file" pcl_greenseg_eval "$pcd" "$pcd" -truth_map mosd -label_scheme reference -csv /etc/passwd/x.csv
FSIZE=0 row fail "-csv, disk full (ulimit -f 0)" pcl_greenseg_eval "$pcd" "$pcd" -truth_map mosd -label_scheme reference -csv @DIR@/s.csv

# ---- pcl_greenseg_calibrate -----------------------------------------------------------------------
row fail "missing frame" pcl_greenseg_calibrate "$in/missing.pcd" -output @DIR@/m.yaml
row fail "NaN-only cloud" pcl_greenseg_calibrate "$in/nan.pcd" -output @DIR@/m.yaml
row fail "no ground in view (D435 wall corner)" pcl_greenseg_calibrate -bag "$bag" -frames 1 -stride 4 -output @DIR@/m.yaml
row fail "truncated bag" pcl_greenseg_calibrate -bag "$in/truncated.bag" -stride 4 -output @DIR@/m.yaml
row fail "guess out of range (-height_guess -1)" pcl_greenseg_calibrate "$pcd" -height_guess -1 -output @DIR@/m.yaml
row fail "output under a file" pcl_greenseg_calibrate "$pcd" -height_guess 0.59 -pitch_guess 38.5 -output /etc/passwd/m.yaml
FSIZE=0 row fail "disk full (ulimit -f 0)" pcl_greenseg_calibrate "$pcd" -height_guess 0.59 -pitch_guess 38.5 -output @DIR@/m.yaml

# ---- pcl_greenseg_simulate -scene -------------------------------------------------------------------
row fail "-scene missing" pcl_greenseg_simulate -scene "$in/missing.yaml" -output_dir @DIR@ -frames 1 -resolution 640x480
row any "-scene empty file (YAML: no keys, all defaults)" pcl_greenseg_simulate -scene "$in/empty.pcd" -output_dir @DIR@ -frames 1 -resolution 640x480
row fail "-scene directory" pcl_greenseg_simulate -scene "$in/dir.pcd" -output_dir @DIR@ -frames 1 -resolution 640x480
row fail "-scene unknown key" pcl_greenseg_simulate -scene "$in/scene_bad.yaml" -output_dir @DIR@ -frames 1 -resolution 640x480
row fail "-scene a PCD file" pcl_greenseg_simulate -scene "$pcd" -output_dir @DIR@ -frames 1 -resolution 640x480
row fail "-frames out of range (-1)" pcl_greenseg_simulate -output_dir @DIR@ -frames -1
row fail "output folder under a file" pcl_greenseg_simulate -output_dir /etc/passwd/x -frames 1 -resolution 640x480
FSIZE=64 row batch "disk full (ulimit -f 64)" pcl_greenseg_simulate -output_dir @DIR@ -frames 2 -resolution 640x480

# ---- pcl_greenseg_ground_truth ----------------------------------------------------------------------
row fail "input folder missing" pcl_greenseg_ground_truth -input_dir "$in/missing" -trajectory "$in/one_pose.txt" -output_dir @DIR@
row fail "trajectory missing" pcl_greenseg_ground_truth -input_dir "$in/nan_dir" -trajectory "$in/missing.txt" -output_dir @DIR@
row fail "trajectory is a PCD" pcl_greenseg_ground_truth -input_dir "$in/nan_dir" -trajectory "$pcd" -output_dir @DIR@
row fail "-voxel out of range (0)" pcl_greenseg_ground_truth -input_dir "$in/nan_dir" -trajectory "$in/one_pose.txt" -output_dir @DIR@ -voxel 0
row any "NaN-only cloud" pcl_greenseg_ground_truth -input_dir "$in/nan_dir" -trajectory "$in/one_pose.txt" -output_dir @DIR@
row fail "output folder under a file" pcl_greenseg_ground_truth -input_dir "$in/nan_dir" -trajectory "$in/one_pose.txt" -output_dir /etc/passwd/x

# ---- the table -----------------------------------------------------------------------------------
wait
echo "| input | tool | exit | message (first error line; \$T = the temporary folder) | rules |"
echo "|---|---|---|---|---|"
cat "$work"/row_*
violations=$(find "$work" -maxdepth 1 -name 'violation_*' | wc -l)
echo
echo "$rows runs, $violations violations"
if ((violations > 0)); then
  cat "$work"/violation_*
  exit 1
fi
exit 0

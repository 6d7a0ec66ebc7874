#!/usr/bin/env bash
# Mount calibration on the labelled mOSD learn frames: every frame's mount estimated from its
# table top (pcl_greenseg_calibrate -table, starting from the nominal mount), compared with
# the calibrated mounts fitted to the labelled table points, then GreenSeg scored with each of
# three mounts: the estimated table, the calibrated table and the nominal mount for every frame
# (with Table 2 defaults, and again without Eq. 2's d_min).
#
#   scripts/calibrate_mosd.sh [OUT_DIR] [pcl_greenseg_calibrate options...]
#                                                          (OUT_DIR default out/calibrate_mosd)
#
# Prints markdown on stdout (progress on stderr): the per-frame table, its worst and mean
# errors, and the scores of the three mounts. OUT_DIR keeps extrinsics_estimated.txt (a
# drop-in for EXTRINSICS= of evaluate_mosd.sh), extrinsics_nominal.txt, estimates.jsonl and
# one evaluate_mosd.sh folder (eval_<mount>_<variant>) per mount and variant.
# Env: BUILD (default build), DATA (the mOSD frames; default the two in data/mosd),
# EXTRINSICS (the calibrated mounts compared with). Full dataset: scripts/mosd_dataset.sh.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$root/build}
source "$root/scripts/mosd_dataset.sh" "$root"
out=${1:-$root/out/calibrate_mosd}
shift || true
mkdir -p "$out"

# The nominal mount of the mOSD README: 0.59 m above the table, 38.5 deg down, no roll.
nominal_height=0.59
nominal_pitch=38.5
calibrated=$extrinsics
estimated=$out/extrinsics_estimated.txt
nominal=$out/extrinsics_nominal.txt

echo "calibrating every frame of $data" >&2
"$build/tools/pcl_greenseg_calibrate" -input_dir "$data" -table "$estimated" \
  -height_guess $nominal_height -pitch_guess $nominal_pitch -roll_guess 0 -json "$@" \
  >"$out/estimates.jsonl"

# The nominal table: one line per frame of the estimated table, the same matrix on each.
nominal_matrix=$(grep -v '^#' "$root/config/extrinsics_mosd_nominal.yaml" | tr -d '[],' |
  sed 's/matrix://' | tr -s ' \n' ' ')
{
  echo "# the nominal mOSD mount (config/extrinsics_mosd_nominal.yaml) for every frame"
  awk -v m="$nominal_matrix" '!/^#/ && NF == 13 { sub(/ +$/, "", m); print $1 m }' "$estimated"
} >"$nominal"

# Height, pitch and roll of a table line [R|t] built by fromXyzRpy with yaw 0: up in the
# optical frame is the third row of R, (-cos p sin r, -cos p cos r, -sin p); height is tz.
mount_awk='
  function asin(x) { return atan2(x, sqrt(1 - x * x)) }
  function deg(a) { return a * 45 / atan2(1, 1) }
  function mount(line, m,   f) {
    split(line, f, " ")
    m["h"] = f[13]; m["p"] = deg(asin(-f[12])); m["r"] = deg(atan2(-f[10], -f[11]))
  }
  function abs(x) { return x < 0 ? -x : x }
'
echo "## Per-frame mounts (estimated from the nominal guess vs calibrated)"
echo
echo "| frame | floor points | rms mm | height mm (est / cal) | height error mm | pitch deg (est / cal) | pitch error deg | roll deg (est / cal) | roll error deg |"
echo "|---|---|---|---|---|---|---|---|---|"
# estimates.jsonl gives the floor points and rms per frame, in the table's order.
paste -d '\t' <(grep -o '"floor_points":[0-9]*' "$out/estimates.jsonl" | cut -d: -f2) \
  <(grep -o '"rms_m":[^,]*' "$out/estimates.jsonl" | cut -d: -f2) \
  <(grep -v '^#' "$estimated") |
  awk -F '\t' -v cal="$calibrated" "$mount_awk"'
    BEGIN { while ((getline line < cal) > 0) if (line !~ /^#/) { split(line, f, " "); c[f[1]] = line } }
    {
      split($3, f, " "); name = f[1]
      if (!(name in c)) { print "no calibrated mount for " name > "/dev/stderr"; exit 1 }
      mount($3, e); mount(c[name], k)
      dh = 1000 * (e["h"] - k["h"]); dp = e["p"] - k["p"]; dr = e["r"] - k["r"]
      printf "| %s | %d | %.2f | %.1f / %.1f | %+.1f | %.3f / %.3f | %+.3f | %.3f / %.3f | %+.3f |\n",
        name, $1, 1000 * $2, 1000 * e["h"], 1000 * k["h"], dh, e["p"], k["p"], dp, e["r"], k["r"], dr
      n++; sh += abs(dh); sp += abs(dp); sr += abs(dr)
      if (abs(dh) > wh) wh = abs(dh); if (abs(dp) > wp) wp = abs(dp); if (abs(dr) > wr) wr = abs(dr)
    }
    END {
      printf "| **mean abs** (%d frames) | | | | %.1f | | %.3f | | %.3f |\n", n, sh / n, sp / n, sr / n
      printf "| **worst** | | | | %.1f | | %.3f | | %.3f |\n", wh, wp, wr
    }'
echo

# The three mounts through scripts/evaluate_mosd.sh, once with Table 2 defaults and once
# without Eq. 2's d_min: the mount moves the d_min circle over the table (points inside it are
# label 0, never ground), which has nothing to do with how well the plane is found.
for variant in defaults no_dmin; do
  if [ $variant = defaults ]; then
    options=()
    echo "## GreenSeg with each mount (scripts/evaluate_mosd.sh, Table 2 defaults, micro-averaged)"
  else
    options=(-radial_min_distance 0)
    echo "## The same without Eq. 2's d_min (-radial_min_distance 0)"
  fi
  echo
  echo "| mount | ground IoU | obstacle IoU | mean IoU | missed obstacles (object points labelled ground) | table points never processed (label 0) |"
  echo "|---|---|---|---|---|---|"
  for mount in estimated calibrated nominal; do
    case $mount in
      estimated) table=$estimated ;;
      calibrated) table=$calibrated ;;
      nominal) table=$nominal ;;
    esac
    echo "scoring GreenSeg with the $mount mounts ($variant)" >&2
    result=$out/eval_${mount}_$variant
    BUILD=$build DATA=$data EXTRINSICS=$table "$root/scripts/evaluate_mosd.sh" "$result" \
      "${options[@]}" >"$result.txt" 2>"$result.log"
    # The first "ground"/"obstacle"/"mean" lines are the class table; the confusion matrix
    # repeats the names further down (its ground row's first column is the label-0 count).
    awk -v mount="$mount" '
      $1 == "ground" && !g { ground = $5; g = 1; next }
      $1 == "ground" && g { unknown = $2 }
      $1 == "obstacle" && !o { obstacle = $5; o = 1 }
      $1 == "mean" && !m { mean = $5; m = 1 }
      /^missed obstacle rate:/ { missed = $4 }
      END { printf "| %s | %.4f | %.4f | %.4f | %.2f %% | %d |\n", mount, ground, obstacle, mean, 100 * missed, unknown }
    ' "$result.txt"
  done
  echo
done

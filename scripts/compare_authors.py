#!/usr/bin/env python3
"""pcl_greenseg against the authors' Python ros2_greenseg on the same frames, in one process
and one run, on one core (each implementation streams all frames, one after the other): per-frame time of a stream (the frames after each one's first) and
of the first frame, and the labels of both against the frames' own (mOSD: 1-9 the support
plane = ground, >= 20 objects = obstacle; or the simulator's exact labels).

    taskset -c 0 env PYTHONPATH=build/python python3 scripts/compare_authors.py \\
        --authors ROS2_GREENSEG --data MOSD_LEARN [--frames 10] [--sizes 640x480,320x240]
    ... --data sim/turn_12 --extrinsics_file sim/turn_12/extrinsics.yaml --truth_map greenseg \
        --sizes 848x480      (a pcl_greenseg_simulate run)

--authors is a checkout of https://github.com/FerCanAra/ros2_greenseg (its greenseg/core.py
is imported from there; nothing of it is in this repository). --data holds organized .pcd
frames in the camera's optical frame and extrinsics_calibrated_all.txt (one line per file:
name r00 r01 r02 tx r10 r11 r12 ty r20 r21 r22 tz), the layout of scripts/mosd_dataset.sh.
320x240 is every second row and column of each frame, given to both as their input.

What each side is given and timed, from the same float32 points of a frame:
- the authors' organized variant (greenseg_organized, their default path, normal_decimation
  2, Table 2 thresholds, seed_band 0.5) as their node feeds it: float64 points with the
  camera-depth limits of Eq. 2 applied (NaN outside), moved to base_link by their
  transform_points (Eq. 1), and fx of the image; the filter, the transform and the call are
  timed;
- pcl_greenseg's Pipeline.segment on the camera-frame points with the same mount (Eqs. 1-21,
  both range filters, the result's arrays): the exact organized path (the default),
  `search="box", decimation=2`, and `realtime=True` (the tools' -realtime: that with the
  boundary test and two rejecting box passes); the Python call is timed, binding
  included (the Pipeline reuses the buffers of freed results), and the C++ pipeline's own time
  (result.timings["total"], what pcl_greenseg -json reports) is printed beside it.
The process keeps Python's own heap, as the authors' node runs; --prepare_heap gives it,
before the frames are read, the heap every pcl_greenseg tool prepares (gs.prepare_heap():
freed buffers stay for the next frame), which serves both sides: their numpy temporaries
then stop paying fresh pages every frame too.
"""
import argparse
import os
import statistics
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")  # numpy's BLAS on one core, as the bar asks
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import pcl_greenseg as gs  # noqa: E402

# The authors' labels (0 ground, 1 obstacle, 2 above, 3 noise, 255 not processed) in ours.
THEIRS_TO_OURS = np.zeros(256, dtype=np.uint8)
THEIRS_TO_OURS[[0, 1, 2, 3]] = [1, 2, 3, 4]


def read_mounts(path):
    mounts = {}
    with open(path) as table:
        for line in table:
            fields = line.split()
            if len(fields) != 13 or fields[0].startswith("#"):
                continue
            matrix = np.eye(4)
            matrix[:3, :] = np.array([float(v) for v in fields[1:]]).reshape(3, 4)
            mounts[fields[0]] = matrix
    return mounts


def focal_length(points):
    """fx of the pixel grid, u = fx x / z + cx fitted by least squares (not timed)."""
    h, w, _ = points.shape
    u = np.broadcast_to(np.arange(w, dtype=np.float64), (h, w))
    z = points[..., 2].astype(np.float64)
    ok = np.isfinite(z) & (z > 0)
    a = np.column_stack((points[..., 0][ok] / z[ok], np.ones(int(ok.sum()))))
    fx, _ = np.linalg.lstsq(a, u[ok], rcond=None)[0]
    return float(fx)


def run_theirs(core, prm, points, mount, fx):
    start = time.perf_counter()
    p = points.astype(np.float64)
    z = p[..., 2]
    keep = np.isfinite(z) & (z > 0.0) & (z >= prm.min_depth) & (z <= prm.max_depth)
    p = np.where(keep[..., None], p, np.nan)
    z_cam = np.where(keep, z, np.nan)
    h, w, _ = p.shape
    base = core.transform_points(p.reshape(-1, 3), mount[:3, :3], mount[:3, 3]).reshape(h, w, 3)
    result = core.greenseg_organized(base, z_cam, fx, prm)
    ms = (time.perf_counter() - start) * 1e3
    return ms, THEIRS_TO_OURS[result.label_image(fill=255)]


def run_ours(pipeline, points, mount):
    """(the Python call's ms, the C++ pipeline's own ms, the labels)."""
    start = time.perf_counter()
    result = pipeline.segment(points, extrinsics=mount)
    labels = result.labels
    return (time.perf_counter() - start) * 1e3, result.timings["total"], np.array(labels)


def scores(confusion):
    """Mean IoU over ground and obstacle, and the missed-obstacle rate, of a pooled 5x5
    confusion matrix (rows truth, columns predicted; truth unknown ignored)."""
    c = np.asarray(confusion, dtype=np.float64)
    ious = []
    for k in (1, 2):
        tp = c[k, k]
        ious.append(tp / (c[k, :].sum() + c[1:, k].sum() - tp))
    return float(np.mean(ious)), float(c[2, 1] / c[2, :].sum())


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--authors", required=True, help="checkout of ros2_greenseg")
    parser.add_argument("--data", required=True, help="frames and extrinsics_calibrated_all.txt")
    parser.add_argument("--extrinsics_file", help="one mount for every frame (a YAML of the "
                        "tools' -extrinsics_file) instead of the folder's table")
    parser.add_argument("--truth_map", default="mosd", help="how the frames' labels read "
                        "(pcl_greenseg_eval -truth_map: mosd, greenseg for the simulator's)")
    parser.add_argument("--frames", type=int, default=10)
    parser.add_argument("--sizes", default="640x480,320x240")
    parser.add_argument("--prepare_heap", action="store_true",
                        help="gs.prepare_heap() first: the tools' heap, for both sides")
    args = parser.parse_args()
    if args.prepare_heap:
        gs.prepare_heap()
    sys.path.insert(0, os.path.abspath(args.authors))
    from greenseg import core  # the authors' module, from their checkout

    if args.extrinsics_file:
        mount = gs.load_extrinsics(args.extrinsics_file)
        names = sorted(n for n in os.listdir(args.data) if n.endswith(".pcd"))
        mounts = {n: mount for n in names}
    else:
        mounts = read_mounts(os.path.join(args.data, "extrinsics_calibrated_all.txt"))
        names = sorted((n for n in os.listdir(args.data) if n.endswith(".pcd") and n in mounts),
                       key=lambda n: (len(n), n))
    names = names[: args.frames]
    if len(names) < 2:
        sys.exit(f"compare_authors: {args.data} has fewer than two frames with a mount")
    frames = [(n, *gs.read_pcd(os.path.join(args.data, n)), mounts[n]) for n in names]

    print(f"{len(frames)} frames of {args.data} ({names[0]} ...), one process, "
          f"os.sched_getaffinity = {sorted(os.sched_getaffinity(0))}, "
          f"heap: {'prepared (gs.prepare_heap())' if args.prepare_heap else 'Python default'}")
    print("| size | implementation | stream ms (median; range) | first frame ms | x the authors "
          "| pipeline alone, ms (x the authors) | mean IoU (ground, obstacle) | missed obstacles |")
    print("|---|---|---|---|---|---|---|---|")
    for size in args.sizes.split(","):
        width, height = (int(v) for v in size.split("x"))
        step = frames[0][1].shape[1] // width
        prm = core.GreenSegParams()
        # A Pipeline keeps its buffers from frame to frame (a stream); each frame brings its
        # own mount.
        sides = {
            "ros2_greenseg, organized variant": None,
            "pcl_greenseg, exact organized path (default)": gs.Pipeline(),
            "pcl_greenseg, -search box -decimation 2": gs.Pipeline(search="box", decimation=2),
            "pcl_greenseg, -realtime": gs.Pipeline(realtime=True),
        }
        times = {name: [] for name in sides}
        inside = {name: [] for name in sides}  # pcl_greenseg: the pipeline without the binding
        confusion = {name: np.zeros((5, 5), dtype=np.int64) for name in sides}
        inputs = []
        for _, points, truth, mount in frames:
            points = np.ascontiguousarray(points[::step, ::step])
            inputs.append((points, np.ascontiguousarray(truth[::step, ::step]), mount,
                           focal_length(points)))
        # Each implementation streams the frames in turn, as it would on a robot: interleaved
        # frame by frame, each would start from caches the other two had just filled.
        for side, pipeline in sides.items():
            for points, truth, mount, fx in inputs:
                if pipeline is None:
                    ms, labels = run_theirs(core, prm, points, mount, fx)
                else:
                    ms, pipeline_ms, labels = run_ours(pipeline, points, mount)
                    inside[side].append(pipeline_ms)
                times[side].append(ms)
                confusion[side] += np.asarray(
                    gs.evaluate(labels, truth, truth_map=args.truth_map)["confusion"],
                    dtype=np.int64)
        theirs = statistics.median(times["ros2_greenseg, organized variant"][1:])
        for side in sides:
            stream = times[side][1:]
            median = statistics.median(stream)
            mean_iou, missed = scores(confusion[side])
            alone = "-"
            if inside[side]:
                cpp = statistics.median(inside[side][1:])
                alone = f"{cpp:.1f} ({theirs / cpp:.1f}x)"
            print(f"| {width}x{height} | {side} | {median:.1f} ({min(stream):.1f}-{max(stream):.1f})"
                  f" | {times[side][0]:.1f} | {theirs / median:.1f}x | {alone} | {mean_iou:.4f} | "
                  f"{100 * missed:.2f} % |")


if __name__ == "__main__":
    main()

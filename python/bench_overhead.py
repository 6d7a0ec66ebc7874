#!/usr/bin/env python3
"""The binding's overhead on a 640x480 frame: wall time of Pipeline.segment() (numpy in,
arrays out) against the C++ pipeline's own time for the same call (result.timings["total"]),
median over the frames after the first, one thread.

    PYTHONPATH=build/python python3 python/bench_overhead.py [frames]
"""
import os
import statistics
import sys
import time

import numpy as np

import pcl_greenseg as gs

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MOUNT = np.array([[0.004584, -0.600485, 0.799623, 0.000000],
                  [-0.999971, -0.007634, -0.000000, 0.000000],
                  [0.006104, -0.799600, -0.600502, 0.612619]])


def main():
    frames = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    points, _ = gs.read_pcd(os.path.join(ROOT, "data", "mosd", "learn0.pcd"))
    for profile in ("paper", "field"):
        pipeline = gs.Pipeline(extrinsics=MOUNT, profile=profile)
        walls, inside = [], []
        for k in range(frames + 1):
            start = time.perf_counter()
            result = pipeline.segment(points)
            labels = result.labels  # what a user reads: part of the cost
            wall = (time.perf_counter() - start) * 1e3
            if k > 0:
                walls.append(wall)
                inside.append(result.timings["total"])
            del labels
        wall, cpp = statistics.median(walls), statistics.median(inside)
        print(f"{profile}: Python call {wall:.2f} ms, C++ pipeline {cpp:.2f} ms, binding "
              f"{wall - cpp:.2f} ms = {100 * (wall - cpp) / wall:.1f} % of the frame "
              f"({frames} frames after the first, 640x480)")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Segments one bundled mOSD frame from numpy and shows it with matplotlib: the table
(ground) green, the objects (obstacle) purple, no data grey. Saves the picture with -o.

    PYTHONPATH=build/python python3 samples/segment_numpy.py [-o picture.png]
"""
import argparse
import os

import matplotlib

import numpy as np

import pcl_greenseg as gs

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FRAME = os.path.join(ROOT, "data", "mosd", "learn0.pcd")
# learn0's calibrated mount (data/mosd/extrinsics_calibrated.txt): camera -> base_link [R|t].
MOUNT = np.array([[0.004584, -0.600485, 0.799623, 0.000000],
                  [-0.999971, -0.007634, -0.000000, 0.000000],
                  [0.006104, -0.799600, -0.600502, 0.612619]])
COLOURS = np.array([[90, 90, 90], [0, 200, 0], [160, 32, 240], [0, 220, 220], [255, 140, 0]],
                   np.uint8)  # unknown, ground, obstacle, above, noise (the tools' colours)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", help="save the picture instead of showing it")
    parser.add_argument("--profile", default="field", choices=["paper", "field"])
    args = parser.parse_args()
    if args.output:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    points, truth = gs.read_pcd(FRAME)  # (480, 640, 3) float32, camera frame
    result = gs.segment(points, MOUNT, profile=args.profile)
    scores = gs.evaluate(result.labels, truth, truth_map="mosd")
    print(result.summary())
    print(f"ground IoU {scores['ground']['iou']:.4f}  obstacle IoU {scores['obstacle']['iou']:.4f}"
          f"  missed obstacles {100 * scores['missed_obstacles']:.2f} %")

    figure, (left, right) = plt.subplots(1, 2, figsize=(12, 4.8))
    left.imshow(COLOURS[result.labels])
    left.set_title(f"labels (-profile {args.profile}), {result.timings['total']:.0f} ms")
    kappa = np.where(result.labels == gs.UNKNOWN, np.nan, result.kappa)
    shown = right.imshow(kappa, vmin=0.0, vmax=0.1, cmap="viridis")
    right.set_title("kappa (Eq. 15) of the base ground")
    figure.colorbar(shown, ax=right, fraction=0.035)
    for axis in (left, right):
        axis.set_axis_off()
    figure.tight_layout()
    if args.output:
        figure.savefig(args.output, dpi=80)
    else:
        plt.show()


if __name__ == "__main__":
    main()

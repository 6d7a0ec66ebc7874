"""The Python module against the C++ tools on the bundled real frames (data/), its zero-copy
views, and its refusal of bad arrays. Run by ctest (python_bindings) with PYTHONPATH set to
the build's python/ folder and PCL_GREENSEG_DATA_DIR / PCL_GREENSEG_TOOLS_DIR set."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import pcl_greenseg as gs

DATA = os.environ["PCL_GREENSEG_DATA_DIR"]
TOOLS = os.environ["PCL_GREENSEG_TOOLS_DIR"]
LEARN0 = os.path.join(DATA, "mosd", "learn0.pcd")
BAG = os.path.join(DATA, "realsense_d435", "single_depth_color_640x480.bag")
PAPER_MOUNT = os.path.join(DATA, "realsense_d435", "extrinsics_paper_mount.yaml")


def learn0_transform():
    with open(os.path.join(DATA, "mosd", "extrinsics_calibrated.txt")) as lines:
        for line in lines:
            if line.startswith("learn0.pcd"):
                return np.array([float(v) for v in line.split()[1:]]).reshape(3, 4)
    raise AssertionError("learn0.pcd has no line in extrinsics_calibrated.txt")


def tool(*args):
    run = subprocess.run([os.path.join(TOOLS, args[0]), *args[1:]], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return run.stdout


@pytest.fixture(scope="module")
def learn0():
    points, truth = gs.read_pcd(LEARN0)
    return points, truth, learn0_transform()


@pytest.mark.parametrize("profile", ["paper", "field"])
def test_labels_match_the_tool_on_a_real_frame(tmp_path, learn0, profile):
    points, _, transform = learn0
    out = tmp_path / "out.pcd"
    tool("pcl_greenseg", LEARN0, str(out), "-transform", ",".join(f"{v:.6f}" for v in transform.ravel()),
         "-profile", profile)
    _, tool_labels = gs.read_pcd(str(out))
    result = gs.segment(points, transform, profile=profile)
    assert result.labels.shape == (480, 640)
    assert np.array_equal(result.labels, tool_labels.astype(np.uint8))
    assert result.plane_found


def test_keyword_parameters_are_the_tools_flags(tmp_path, learn0):
    points, _, transform = learn0
    out = tmp_path / "out.pcd"
    tool("pcl_greenseg", LEARN0, str(out), "-transform", ",".join(f"{v:.6f}" for v in transform.ravel()),
         "-max_step", "0.02", "-kappa_max", "0.04")
    _, tool_labels = gs.read_pcd(str(out))
    result = gs.Pipeline(extrinsics=transform, max_step=0.02, kappa_max=0.04).segment(points)
    assert np.array_equal(result.labels, tool_labels.astype(np.uint8))
    default = gs.segment(points, transform)
    assert not np.array_equal(result.labels, default.labels)


def test_realtime_is_the_tools_realtime_and_keywords_go_on_top(tmp_path, learn0):
    points, _, transform = learn0
    out = tmp_path / "out.pcd"
    tool("pcl_greenseg", LEARN0, str(out), "-transform", ",".join(f"{v:.6f}" for v in transform.ravel()),
         "-realtime")
    _, tool_labels = gs.read_pcd(str(out))
    fast = gs.Pipeline(extrinsics=transform, realtime=True)
    assert "decimation: 2" in fast.parameters and "search: box" in fast.parameters
    result = fast.segment(points)
    assert "upsampling" in result.timings  # decimated
    assert np.array_equal(result.labels, tool_labels.astype(np.uint8))
    full = gs.Pipeline(extrinsics=transform, realtime=True, decimation=1)
    assert "decimation: 1" in full.parameters and "search: box" in full.parameters
    assert "decimation: 1" in gs.Pipeline(realtime=False).parameters


def test_numpy_scalars_are_keyword_values_like_python_numbers(learn0):
    points, _, transform = learn0
    python = gs.Pipeline(extrinsics=transform, kappa_max=0.0625, n_neighbors=40,
                         max_step=0.02).segment(points).labels.copy()
    numpy = gs.Pipeline(extrinsics=transform, kappa_max=np.float32(0.0625),
                        n_neighbors=np.int64(40), max_step=np.float64(0.02))
    assert np.array_equal(numpy.segment(points).labels, python)
    assert not np.array_equal(python, gs.segment(points, transform).labels)
    with pytest.raises(gs.Error, match="must be numbers"):
        gs.segment(points, max_step=[0.02])


def test_a_pipeline_gives_the_same_labels_every_frame(learn0):
    points, _, transform = learn0
    pipeline = gs.Pipeline(extrinsics=transform)
    first = pipeline.segment(points).labels.copy()
    for _ in range(2):
        assert np.array_equal(pipeline.segment(points).labels, first)


def test_a_stream_reuses_the_buffers_of_freed_results_and_never_of_held_ones(learn0):
    points, _, transform = learn0
    pipeline = gs.Pipeline(extrinsics=transform, realtime=True)
    address = lambda array: array.__array_interface__["data"][0]
    held = pipeline.segment(points)
    held_labels, held_normals = held.labels, held.normals.copy()
    # Another frame: learn0 with its upper half missing.
    half = points.copy()
    half[:240] = np.nan
    freed = pipeline.segment(half)
    freed_address = address(freed.points)
    assert freed_address != address(held.points)
    assert not np.array_equal(freed.labels, held_labels)
    del freed  # its buffers go back to the pipeline
    reused = pipeline.segment(points)
    assert address(reused.points) == freed_address
    assert np.array_equal(reused.labels, held_labels)
    # The held result and its arrays are untouched by the frames after it.
    assert np.array_equal(held.labels, held_labels)
    np.testing.assert_array_equal(held.normals, held_normals)
    # While a result's array lives, the result is not freed and its buffers are not reused.
    view = reused.labels
    del reused
    other = pipeline.segment(half)
    assert address(other.points) != address(view.base.points)
    assert np.array_equal(view, held_labels)


def test_threads_sharing_a_pipeline_get_each_frame_right(learn0):
    import threading
    points, _, transform = learn0
    half = points.copy()
    half[:240] = np.nan
    expected = {}
    for name, frame in (("full", points), ("half", half)):
        expected[name] = gs.Pipeline(extrinsics=transform, realtime=True).segment(frame).labels.copy()
    assert not np.array_equal(expected["full"], expected["half"])
    shared = gs.Pipeline(extrinsics=transform, realtime=True)
    wrong = []

    def stream(name, frame):
        for _ in range(6):
            if not np.array_equal(shared.segment(frame).labels, expected[name]):
                wrong.append(name)

    threads = [threading.Thread(target=stream, args=(n, f)) for n, f in (("full", points), ("half", half))]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert wrong == []


def test_prepare_heap_and_prefault_change_no_label_and_can_be_turned_off(tmp_path, learn0):
    # In a process of its own: the heap settings are the whole process's.
    points, _, transform = learn0
    np.save(tmp_path / "points.npy", points)
    np.save(tmp_path / "transform.npy", transform)
    script = (
        "import sys, numpy as np, pcl_greenseg as gs\n"
        "advised = gs.prepare_heap()\n"
        "assert isinstance(advised, bool)\n"
        "p = np.load(sys.argv[1]); t = np.load(sys.argv[2])\n"
        "pipeline = gs.Pipeline(extrinsics=t)\n"
        "prefaulted = pipeline.prefault(p.shape[0] * p.shape[1])\n"
        "np.save(sys.argv[3], pipeline.segment(p).labels)\n"
        "print(advised, prefaulted >= 300 * p.shape[0] * p.shape[1])\n")
    outputs = {}
    for plain in ("0", "1"):
        out = tmp_path / f"labels_{plain}.npy"
        env = dict(os.environ, PCL_GREENSEG_PLAIN_HEAP=plain)
        run = subprocess.run([sys.executable, "-c", script, str(tmp_path / "points.npy"),
                              str(tmp_path / "transform.npy"), str(out)],
                             capture_output=True, text=True, env=env)
        assert run.returncode == 0, run.stderr
        outputs[plain] = run.stdout.strip()
    assert outputs["1"] == "False False"  # PCL_GREENSEG_PLAIN_HEAP=1: nothing is changed
    assert outputs["0"].endswith(" True")  # the exact path's first frame, its input's copy
    expected = gs.Pipeline(extrinsics=transform).segment(points).labels
    for plain in ("0", "1"):
        assert np.array_equal(np.load(tmp_path / f"labels_{plain}.npy"), expected)


def test_a_mount_given_with_a_frame_holds_for_the_next_ones(learn0):
    points, _, transform = learn0
    # The points in base_link and the labels, as a pipeline built with that mount gives them.
    def outcome(result):
        return result.points.copy(), result.labels.copy()

    def same(a, b):
        return np.array_equal(a[0], b[0], equal_nan=True) and np.array_equal(a[1], b[1])

    alone = outcome(gs.Pipeline(extrinsics=transform).segment(points))
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    nominal = gs.load_extrinsics(os.path.join(root, "config", "extrinsics_mosd_nominal.yaml"))
    pipeline = gs.Pipeline(extrinsics=nominal)
    assert not same(outcome(pipeline.segment(points)), alone)  # the mounts differ
    assert same(outcome(pipeline.segment(points, extrinsics=transform)), alone)
    assert same(outcome(pipeline.segment(points)), alone)
    with pytest.raises(gs.Error, match="finite"):
        pipeline.segment(points, extrinsics=np.full((4, 4), np.nan))
    assert same(outcome(pipeline.segment(points)), alone)  # the bad mount not taken


def test_unorganized_float64_input(learn0):
    points, _, transform = learn0
    flat = points.reshape(-1, 3).astype(np.float64)
    flat = np.ascontiguousarray(flat[np.isfinite(flat).all(axis=1)])
    result = gs.segment(flat, transform)
    assert result.labels.shape == (flat.shape[0],)
    assert result.points.shape == (flat.shape[0], 3)
    assert (result.labels == gs.GROUND).sum() > 0.5 * flat.shape[0]


def test_arrays_are_views_of_the_result(learn0):
    points, _, transform = learn0
    result = gs.segment(points, transform)
    for name in ("labels", "points", "normals", "kappa", "rho", "neighbours"):
        array = getattr(result, name)
        assert array.base is result, name
        assert not array.flags.writeable, name
    assert result.labels.dtype == np.uint8
    assert result.rho.dtype == np.float32 and result.rho.shape == (480, 640)
    assert result.normals.shape == (480, 640, 3)
    labels = result.labels
    del result  # the array keeps the result alive
    assert labels.sum() > 0
    assert set(gs.segment(points, transform).timings) >= {"ground_plane", "total"}


def test_evaluate_gives_the_scores_of_pcl_greenseg_eval(tmp_path, learn0):
    points, truth, transform = learn0
    out = tmp_path / "out.pcd"
    tool("pcl_greenseg", LEARN0, str(out), "-transform", ",".join(f"{v:.6f}" for v in transform.ravel()))
    report = json.loads(tool("pcl_greenseg_eval", str(out), LEARN0, "-truth_map", "mosd", "-json"))
    scores = gs.evaluate(gs.segment(points, transform).labels, truth, truth_map="mosd")
    for name in ("ground", "obstacle"):
        for key in ("precision", "recall", "f1", "iou", "support"):
            assert scores[name][key] == report["classes"][name][key], (name, key)
    for key in ("precision", "recall", "f1", "iou"):
        assert scores["mean"][key] == report["mean"][key], key
    assert scores["missed_obstacles"] == report["missed_obstacle_rate"]
    assert scores["points"] == report["points"]
    assert scores["confusion"].tolist() == report["confusion_matrix"]["rows"]


def test_compare_gives_the_counts_of_pcl_greenseg_eval_versus(tmp_path, learn0):
    points, truth, transform = learn0
    fast, exact = tmp_path / "fast.pcd", tmp_path / "exact.pcd"
    mount = ",".join(f"{v:.6f}" for v in transform.ravel())
    tool("pcl_greenseg", LEARN0, str(fast), "-transform", mount, "-realtime")
    tool("pcl_greenseg", LEARN0, str(exact), "-transform", mount)
    report = json.loads(tool("pcl_greenseg_eval", str(fast), LEARN0, "-truth_map", "mosd",
                             "-versus", str(exact), "-json"))["versus"]
    _, fast_labels = gs.read_pcd(str(fast))
    _, exact_labels = gs.read_pcd(str(exact))
    counts = gs.compare(fast_labels, exact_labels, truth, truth_map="mosd")
    assert counts["differing"] > 0
    assert counts["compared"] == report["compared"]
    assert counts["differing"] == report["differing"]
    assert counts["first_right"] == report["prediction_right"]
    assert counts["second_right"] == report["versus_right"]
    assert counts["neither_right"] == report["neither_right"]
    assert counts["missed_by_first_only"] == report["obstacles_missed_by_prediction_only"]
    assert counts["missed_by_second_only"] == report["obstacles_missed_by_versus_only"]
    assert counts["agreement"] == pytest.approx(report["agreement"])
    swapped = gs.compare(exact_labels, fast_labels, truth, truth_map="mosd")
    assert swapped["first_right"] == counts["second_right"]
    with pytest.raises(gs.Error, match="the two labellings"):
        gs.compare(fast_labels, exact_labels[:10], truth, truth_map="mosd")


def test_bag_frames_through_the_depth_adapter_match_the_tool(tmp_path):
    tool("pcl_greenseg", "-bag", BAG, "-output_dir", str(tmp_path), "-extrinsics_file", PAPER_MOUNT)
    reader = gs.BagReader(BAG)
    mount = gs.load_extrinsics(PAPER_MOUNT)
    pipeline = gs.Pipeline(extrinsics=mount)
    frames = 0
    for index, stamp, depth in reader:
        assert depth.dtype == np.uint16 and depth.shape == (480, 640)
        assert depth.base is not None  # the frame's own buffer, not a copy
        result = pipeline.segment_depth(depth, reader.intrinsics)
        _, tool_labels = gs.read_pcd(str(tmp_path / f"frame_{index:06d}.pcd"))
        assert np.array_equal(result.labels, tool_labels.astype(np.uint8))
        assert stamp > 0
        frames += 1
    assert frames == 2


def test_depth_image_with_intrinsics_as_a_dict():
    depth = gs.load_depth_image(os.path.join(DATA, "realsense_d435", "Depth_0_0_z16.png"))
    k = gs.BagReader(BAG).intrinsics
    as_dict = {"width": k.width, "height": k.height, "fx": k.fx, "fy": k.fy, "cx": k.cx, "cy": k.cy}
    a = gs.segment_depth(depth, as_dict, gs.load_extrinsics(PAPER_MOUNT))
    b = gs.segment_depth(depth, k, gs.load_extrinsics(PAPER_MOUNT))
    assert np.array_equal(a.labels, b.labels)
    wrong = dict(as_dict, width=320)
    with pytest.raises(gs.Error, match="does not match"):
        gs.segment_depth(depth, wrong)


@pytest.mark.parametrize("bad, message", [
    (np.zeros((10, 3), np.int32), "float32 or float64"),
    (np.zeros((10, 2), np.float32), "shape"),
    (np.zeros((4, 5, 3, 1), np.float32), "shape"),
    (np.asfortranarray(np.zeros((10, 3), np.float32)), "C-contiguous"),
    (np.zeros((10, 6), np.float32)[:, ::2], "C-contiguous"),
])
def test_bad_point_arrays_raise(bad, message):
    with pytest.raises(gs.Error, match=message):
        gs.segment(bad)


@pytest.mark.parametrize("matrix, message", [
    (np.full((4, 4), np.nan), "finite"),
    (np.eye(3), "4x4 or 3x4"),
    (np.diag([2.0, 1.0, 1.0, 1.0]), "rotation"),
    (np.vstack([np.eye(4)[:3], [1, 0, 0, 1]]), "last row"),
])
def test_bad_extrinsics_raise(matrix, message):
    with pytest.raises(gs.Error, match=message):
        gs.segment(np.zeros((10, 3), np.float32), matrix)


def test_bad_parameters_and_inputs_raise_with_the_tools_messages():
    points = np.zeros((10, 3), np.float32)
    with pytest.raises(gs.Error, match="unknown parameter 'bogus'"):
        gs.segment(points, bogus=1)
    with pytest.raises(gs.Error, match="kappa_max"):
        gs.segment(points, kappa_max=-1.0)
    with pytest.raises(gs.Error, match="profile"):
        gs.segment(points, profile="fast")
    with pytest.raises(gs.Error, match="method"):
        gs.segment(points, method="magic")
    with pytest.raises(gs.Error, match="uint16"):
        gs.segment_depth(np.zeros((4, 4), np.float32), {"width": 4, "height": 4, "fx": 1, "fy": 1,
                                                        "cx": 2, "cy": 2})
    with pytest.raises(gs.Error):
        gs.read_pcd("/nonexistent.pcd")
    with pytest.raises(gs.Error):
        gs.BagReader("/nonexistent.bag")
    with pytest.raises(gs.Error, match="points"):
        gs.evaluate(np.zeros(3, np.uint8), np.zeros(4, np.uint8))


def test_degenerate_clouds_do_not_crash():
    empty = gs.segment(np.zeros((0, 3), np.float32))
    assert empty.labels.shape == (0,)
    for name in ("points", "normals", "kappa", "rho", "neighbours"):
        assert getattr(empty, name).size == 0, name
    nan = gs.segment(np.full((48, 64, 3), np.nan, np.float32))
    assert nan.labels.shape == (48, 64) and not nan.labels.any()
    assert not nan.plane_found

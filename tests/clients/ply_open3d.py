#!/usr/bin/env python3
"""peel's .ply read by Open3D, a PLY reader that is not ours: the points at
their coordinates (z = 0) and the edges as a line set, on the in-memory and
the streaming path. Exit 77 (CTest: skipped) where Open3D is not installed.

usage: /usr/bin/python3 tests/clients/ply_open3d.py PEEL_BINARY SCRATCH_DIR
"""
import pathlib
import subprocess
import sys

try:
    import numpy as np
    import open3d as o3d
except ImportError as e:
    print(f"skipped: {e} (tools/setup.sh installs python3-open3d)")
    sys.exit(77)


def run(*args):
    subprocess.run(list(args), check=True)


def main():
    peel, scratch = sys.argv[1], pathlib.Path(sys.argv[2])
    scratch.mkdir(parents=True, exist_ok=True)
    prefix = scratch / "open3d_scene"
    run(peel, "generate", "mixed", "--points", "5000", "--seed", "3", "--outliers", "0.1", "-q", "-o", str(prefix))
    points = np.loadtxt(f"{prefix}.xy")
    for options in ([], ["--stream"]):
        ply, edges = scratch / "open3d_out.ply", scratch / "open3d_out.edges"
        run(peel, "reconstruct", f"{prefix}.xy", "-q", "-o", str(ply), *options)
        run(peel, "reconstruct", f"{prefix}.xy", "-q", "-o", str(edges), *options)
        cloud = o3d.io.read_point_cloud(str(ply))
        xyz = np.asarray(cloud.points)
        assert xyz.shape == (len(points), 3), xyz.shape
        assert np.array_equal(xyz[:, :2], points), "Open3D reads other coordinates"
        assert not xyz[:, 2].any(), "z is not 0"
        lines = np.asarray(o3d.io.read_line_set(str(ply)).lines)
        expected = np.loadtxt(edges, dtype=np.int64).reshape(-1, 2)
        assert np.array_equal(lines, expected), f"Open3D reads {len(lines)} lines, expected {len(expected)}"
        print(f"open3d {o3d.__version__} {options or ['in memory']}: {len(xyz)} points, {len(lines)} lines as written")


if __name__ == "__main__":
    main()

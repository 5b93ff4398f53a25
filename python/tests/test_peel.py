"""The Python module against the CLI: the same edges and bytes on generated scenes
(shuffled, outliers, noise, every option), dtype and shape handling, zero-copy, threads
and errors. Run by CTest with PYTHONPATH=build/python and PEEL_BINARY set."""
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import peel

PEEL = os.environ.get("PEEL_BINARY", str(pathlib.Path(__file__).resolve().parents[2] / "build" / "bin" / "peel"))


def cli(tmp_path, points, *options, ext="edges"):
    """The bytes `peel reconstruct` writes for these points and options."""
    xy, out = tmp_path / "in.xy", tmp_path / f"out.{ext}"
    np.savetxt(xy, points, fmt="%.17g")
    subprocess.run([PEEL, "reconstruct", str(xy), "-q", "-o", str(out), *options], check=True)
    return out.read_bytes()


def edges_text(edges):
    return "".join(f"{a} {b}\n" for a, b in edges).encode()


SCENES = [("mixed", 4000, 1, 0.0, 0.0), ("mixed", 4000, 2, 0.0, 0.3), ("circles", 4000, 3, 2.0, 0.0),
          ("lattice", 4000, 4, 0.0, 0.1), ("figure8", 3000, 5, 0.0, 0.0)]
OPTIONS = [({}, []), ({"tiles": 1}, ["--tiles", "1"]), ({"mu": "auto"}, ["--mu", "auto"]),
           ({"mu": "4x", "refine": False}, ["--mu", "4x", "--no-refine"]), ({"theta": "auto"}, ["--theta", "auto"]),
           ({"drop_chains": True}, ["--drop-chains"]), ({"jump_ratio": 6}, ["--jump-ratio", "6"]),
           ({"mu": "auto", "keep_uncovered": True}, ["--mu", "auto", "--keep-uncovered"]),
           ({"tile_points": 512, "threads": 1}, ["--tile-points", "512", "--threads", "1"])]


@pytest.mark.parametrize("scene", SCENES, ids=lambda s: f"{s[0]}-{s[2]}")
@pytest.mark.parametrize("options", OPTIONS, ids=lambda o: " ".join(o[1]) or "plain")
def test_edges_are_the_cli_edges(tmp_path, scene, options):
    points, _ = peel.generate(*scene)
    kwargs, flags = options
    assert edges_text(peel.reconstruct(points, **kwargs).edges) == cli(tmp_path, points, *flags)


def test_shuffled_input_gives_the_same_geometry(tmp_path):
    points, _ = peel.generate("mixed", 5000, 7, outliers=0.1)
    order = np.random.default_rng(1).permutation(len(points))
    a = peel.reconstruct(points).edges
    b = peel.reconstruct(points[order]).edges
    as_coords = lambda pts, e: sorted(tuple(sorted((tuple(pts[i]), tuple(pts[j])))) for i, j in e)
    assert as_coords(points, a) == as_coords(points[order], b)


@pytest.mark.parametrize("ext", ["geojson", "csv", "wkt", "ply", "obj", "svg"])
def test_write_and_to_geojson_are_the_cli_bytes(tmp_path, ext):
    points, _ = peel.generate("circles", 4000, 2, noise=2.0)
    r = peel.reconstruct(points, mu="auto")
    r.write(str(tmp_path / f"py.{ext}"))
    assert (tmp_path / f"py.{ext}").read_bytes() == cli(tmp_path, points, "--mu", "auto", ext=ext)
    if ext == "geojson":
        assert r.to_geojson().encode() == (tmp_path / "py.geojson").read_bytes()
        assert r.__geo_interface__ == json.loads(r.to_geojson())


def test_curves_isolated_and_stats(tmp_path):
    points, _ = peel.generate("mixed", 4000, 3, outliers=0.05)
    r = peel.reconstruct(points)
    closed = [c for c in r.curves if c["kind"] == "closed"]
    assert closed and all(c["depth"] >= 0 for c in closed)
    for c in closed:
        if c["depth"] > 0:
            assert r.curves[c["parent"]]["depth"] == c["depth"] - 1
    assert all(c["parent"] is None and c["depth"] is None for c in r.curves if c["kind"] == "open")
    on_curves = sum(len(c["ids"]) for c in r.curves)
    assert on_curves + len(r.isolated) == len(points)
    counts = r.stats["counts"]
    assert counts["output_edges"] == len(r.edges) and counts["isolated_points"] == len(r.isolated)
    assert "total" in r.stats["seconds"] and "noise_detected" in r.stats["noise_and_crossings"]


def test_ids_components_faces_and_junctions_match_the_geojson():
    points, _ = peel.generate("figure8", 6000, 3)
    r = peel.reconstruct(points, theta="auto")
    assert [c["id"] for c in r.curves] == list(range(len(r.curves)))
    assert {c["kind"] for c in r.curves} >= {"loop"}
    features = json.loads(r.to_geojson())["features"]
    by_id = {f["id"]: f for f in features}
    for c in r.curves:
        if c["kind"] == "loop":
            assert by_id[c["id"]]["properties"]["kind"] == "loop"
            assert by_id[c["id"]]["properties"]["component"] == c["component"]
    assert r.faces and len(r.junctions) > 0
    for face in r.faces:
        f = by_id[face["id"]]
        assert f["properties"]["kind"] == "face" and f["properties"]["holes"] == len(face["holes"])
        assert [list(points[i]) for i in face["shell"]] == f["geometry"]["coordinates"][0][:-1]
    junction = next(f for f in features if f["properties"]["kind"] == "junction")
    assert junction["geometry"]["coordinates"] == [list(points[i]) for i in r.junctions]


def test_pictures_take_the_cli_sizes(tmp_path):
    points, _ = peel.generate("mixed", 3000, 2)
    r = peel.reconstruct(points)
    r.write(str(tmp_path / "py.png"), size="320x200")
    assert (tmp_path / "py.png").read_bytes() == cli(tmp_path, points, "--size", "320x200", ext="png")
    with pytest.raises(ValueError):
        r.write(str(tmp_path / "bad.png"), size="0x0")
    with pytest.raises(TypeError):
        peel.reconstruct(points, size="320x200")


def test_dtypes_and_shapes():
    points, _ = peel.generate("mixed", 3000, 4)
    r = peel.reconstruct(points)
    assert r.points is points  # a C-contiguous float64 (N, 2) array is read in place
    three = np.column_stack([points, np.arange(len(points))])
    assert np.array_equal(peel.reconstruct(three).edges, r.edges)
    assert peel.reconstruct(three).points is not three
    fortran = np.asfortranarray(points)
    assert np.array_equal(peel.reconstruct(fortran).edges, r.edges)
    assert np.array_equal(peel.reconstruct(points[::1].copy()).edges, r.edges)
    single = points.astype(np.float32)
    assert np.array_equal(peel.reconstruct(single).edges, peel.reconstruct(single.astype(np.float64)).edges)
    assert np.array_equal(peel.reconstruct(points.tolist()).edges, r.edges)
    assert len(peel.reconstruct(np.zeros((0, 2))).edges) == 0


def test_threads_give_the_same_edges():
    points, _ = peel.generate("mixed", 20000, 6, outliers=0.1)
    one = peel.reconstruct(points, threads=1).edges
    assert np.array_equal(peel.reconstruct(points, threads=2).edges, one)
    assert np.array_equal(peel.reconstruct(points, tiles=1).edges, one)


def test_errors_carry_the_cli_messages(tmp_path):
    points, _ = peel.generate("mixed", 1000, 1)
    with pytest.raises(ValueError, match=r'--mu: expected a non-negative number, Nx or auto, got "bad"'):
        peel.reconstruct(points, mu="bad")
    with pytest.raises(ValueError, match="--jump-ratio"):
        peel.reconstruct(points, jump_ratio=0.5)
    with pytest.raises(TypeError, match="unexpected keyword argument 'output'"):
        peel.reconstruct(points, output="x.edges")
    with pytest.raises(ValueError, match=r"shape \(N, 2\) or \(N, 3\)"):
        peel.reconstruct(np.zeros((5, 4)))
    with pytest.raises(ValueError, match="dtype"):
        peel.reconstruct(np.array([["a", "b"]]))
    with pytest.raises(OSError, match="cannot open"):
        peel.read_points(str(tmp_path / "missing.xy"))
    bad = tmp_path / "bad.xy"
    bad.write_text("1 2\n3 4\n5 oops\n")
    with pytest.raises(OSError, match=r"bad.xy:3: "):
        peel.read_points(str(bad))
    with pytest.raises(ValueError):
        peel.reconstruct(points).write(str(tmp_path / "x.unknown"))
    with pytest.raises(ValueError, match="beyond the points"):
        peel.evaluate(points[:10], np.array([[0, 20]]), np.array([[0, 1]]))


def test_read_points_generate_and_evaluate_match_the_cli(tmp_path):
    prefix = tmp_path / "scene"
    subprocess.run([PEEL, "generate", "mixed", "--points", "3000", "--seed", "9", "--outliers", "0.1", "-q",
                    "-o", str(prefix)], check=True)
    points, truth = peel.generate("mixed", 3000, 9, outliers=0.1)
    assert np.array_equal(peel.read_points(f"{prefix}.xy"), points)
    assert np.array_equal(peel.read_points([f"{prefix}.xy", f"{prefix}.xy"]), np.vstack([points, points]))
    assert edges_text(truth) == pathlib.Path(f"{prefix}.edges").read_bytes()
    r = peel.reconstruct(points)
    (tmp_path / "r.edges").write_bytes(edges_text(r.edges))
    want = json.loads(subprocess.run([PEEL, "evaluate", "-p", f"{prefix}.xy", "-t", f"{prefix}.edges",
                                      str(tmp_path / "r.edges"), "--json"], check=True, capture_output=True,
                                     text=True).stdout)
    got = peel.evaluate(points, truth, r.edges)
    assert got["edges"] == want["edges"]
    assert got["distance"]["hausdorff"] == want["distance"]["hausdorff"]
    assert got["topology"] == {k: want["topology"][k] for k in ("truth", "result")}


def test_shapely_takes_the_features():
    shapely = pytest.importorskip("shapely.geometry")
    points, _ = peel.generate("nested", 4000, 2)
    r = peel.reconstruct(points)
    shapes = [shapely.shape(f["geometry"]) for f in r.__geo_interface__["features"]]
    polygons = [s for s in shapes if s.geom_type == "Polygon"]
    assert polygons and all(p.is_valid for p in polygons)
    assert any(len(p.interiors) > 0 for p in polygons)


def test_ctrl_c_interrupts_a_run():
    import signal
    import threading
    points, _ = peel.generate("mixed", 2000000, 1)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        peel.reconstruct(points, tile_points=2048)
    timer.join()


@pytest.mark.parametrize("options", [({"mu": "auto"}, ["--mu", "auto"]), ({"mu": "3x"}, ["--mu", "3x"]),
                                     ({"mu": "3x", "keep_uncovered": True, "tiles": 1},
                                      ["--mu", "3x", "--keep-uncovered", "--tiles", "1"])],
                         ids=lambda o: " ".join(o[1]))
def test_simplify_is_the_cli_simplify(tmp_path, options):
    points, _ = peel.generate("circles", 4000, 3, noise=2.0)
    kwargs, flags = options
    s = peel.simplify(points, **kwargs)
    xy, out = tmp_path / "in.xy", tmp_path / "out.txt"
    np.savetxt(xy, points, fmt="%.17g")
    subprocess.run([PEEL, "simplify", str(xy), "-q", "-o", str(out), *flags], check=True)
    rows = [line.split() for line in out.read_text().splitlines()[1:]]
    assert [int(r[2]) for r in rows if r[3] == "centre"] == s["centres"].tolist()
    dropped = set(s["removed"].tolist()) | set(s["duplicates"].tolist())
    assert [int(r[2]) for r in rows] == [i for i in range(len(points)) if i not in dropped]
    assert s["mu"] > 0
    assert (s["mu_choice"] != "") == (kwargs["mu"] == "auto")
    with pytest.raises(ValueError, match="needs mu"):
        peel.simplify(points)
    with pytest.raises(TypeError, match="unexpected keyword argument 'theta'"):
        peel.simplify(points, mu="auto", theta="auto")

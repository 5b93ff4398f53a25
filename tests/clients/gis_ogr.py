#!/usr/bin/env python3
"""peel's GIS outputs read back by GDAL's own ogr2ogr and ogrinfo: every layer of
.gpkg, .shp, .fgb and an ogr:DRIVER output (SQLite) holds the features of peel's
.geojson (same geometry, same properties), on the in-memory and the streaming
path, with refined curves and with the faces, loops and junctions of --theta;
every feature keeps its id (the GeoJSON's feature id, the GeoPackage FID, the
"id" field, the .csv curve with its parent and component columns); the --crs is in every layer, and in the GeoJSON
only when asked; a .ply written with --crs names it, and outputs made from it
carry it. Exit 77 (CTest: skipped) where peel or the machine has no GDAL.

usage: /usr/bin/python3 tests/clients/gis_ogr.py PEEL_BINARY SCRATCH_DIR
"""
import csv
import json
import math
import pathlib
import shutil
import subprocess
import sys

CRS = "EPSG:25832"
LAYERS = {"polygon": "polygons", "open": "open_curves", "isolated": "isolated_points"}


def run(*args):
    return subprocess.run([str(a) for a in args], check=True, capture_output=True, text=True).stdout


def ogr_features(path, layer):
    """The features of one layer as GDAL reads them, through ogr2ogr's GeoJSON (17 significant digits)."""
    text = run("ogr2ogr", "-preserve_fid", "-f", "GeoJSON", "-lco", "RFC7946=NO", "-lco", "SIGNIFICANT_FIGURES=17", "/vsistdout/", path, layer)
    return json.loads(text)["features"]


def rings_of(geometry):
    """Every ring or line of a geometry as a canonical tuple: a ring starts at its least vertex,
    in either direction (Shapefile stores outer rings clockwise), a line in its first direction."""
    kind, coords = geometry["type"], geometry["coordinates"]
    if kind == "MultiPoint":
        return [tuple(sorted(tuple(p) for p in coords))]
    if kind == "LineString":
        line = [tuple(p) for p in coords]
        return [tuple(min(line, line[::-1]))]
    canonical = []
    for ring in coords:
        ring = [tuple(p) for p in ring[:-1]]
        candidates = []
        for r in (ring, ring[::-1]):
            k = r.index(min(r))
            candidates.append(tuple(r[k:] + r[:k]))
        canonical.append(min(candidates))
    return [canonical[0]] + sorted(canonical[1:])


def key_of(feature):
    return (feature["properties"]["kind"], tuple(rings_of(feature["geometry"])))


def close(a, b, exact):
    if a is None or b is None:
        return a == b
    return a == b if exact else math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9)


def check_same(path, expected, exact, driver_layers, keeps_fids=False):
    """The features of every layer of path equal expected (peel's GeoJSON features), ids included."""
    got = []
    for layer in driver_layers:
        got += ogr_features(path, layer)
    assert len(got) == len(expected), f"{path}: {len(got)} features, the GeoJSON has {len(expected)}"
    by_key = {key_of(f): f for f in expected}
    for f in got:
        k = key_of(f)
        assert k in by_key, f"{path}: a {f['properties']['kind']} feature the GeoJSON does not have"
        want = by_key[k]["properties"]
        have = f["properties"]
        assert have["id"] == by_key[k]["id"], f"{path}: id {have['id']} != {by_key[k]['id']}"
        if keeps_fids:
            assert f["id"] == by_key[k]["id"], f"{path}: FID {f['id']} != {by_key[k]['id']}"
        for name in ("points", "holes", "component"):
            assert have.get(name) == want.get(name), f"{path}: {name} {have.get(name)} != {want.get(name)}"
        for name in ("length", "area"):
            assert close(have[name], want[name], exact), f"{path}: {name} {have[name]} != {want[name]}"


def check_csv_ids(csv_path, features):
    """The .csv numbers curves as the GeoJSON numbers its features: the rows of curve k are the
    outer ring or line of feature k, holes name it as parent, isolated points follow the curves."""
    rows = {}
    with open(csv_path, newline="") as f:
        for row in csv.DictReader(f):
            rows.setdefault(int(row["curve"]), []).append(row)
    for feature in features:
        kind, fid = feature["properties"]["kind"], feature["id"]
        coords = feature["geometry"]["coordinates"]
        if kind in ("polygon", "open", "loop"):
            line = coords[0][:-1] if kind == "polygon" else coords
            mine = [[float(r["x"]), float(r["y"])] for r in rows[fid]]
            assert mine == line, f"{csv_path}: curve {fid} is not feature {fid}"
            assert {r["component"] for r in rows[fid]} == {str(feature["properties"]["component"])}
            holes = [k for k, rs in rows.items() if rs[0]["kind"] == "hole" and rs[0]["parent"] == str(fid)]
            assert len(holes) == feature["properties"].get("holes", 0), f"{csv_path}: holes of {fid}"
        elif kind == "isolated":
            first = min(k for k, rs in rows.items() if rs[0]["kind"] == "isolated")
            assert first == fid, f"{csv_path}: isolated points start at {first}, the feature says {fid}"
        elif kind == "junction":
            marked = {(float(r["x"]), float(r["y"])) for rs in rows.values() for r in rs if r["junction"] == "1"}
            assert marked == {tuple(p) for p in coords}, f"{csv_path}: junction marks"


def check_crs(path, layer):
    info = run("ogrinfo", "-so", path, layer)
    assert 'ID["EPSG",25832]' in info, f"{path}: layer {layer} does not carry {CRS}"


def main():
    peel, scratch = sys.argv[1], pathlib.Path(sys.argv[2])
    if not shutil.which("ogr2ogr"):
        print("skipped: no ogr2ogr (tools/setup.sh installs gdal-bin)")
        sys.exit(77)
    scratch.mkdir(parents=True, exist_ok=True)
    prefix = scratch / "gis_scene"
    run(peel, "generate", "mixed", "--points", "6000", "--seed", "3", "--outliers", "0.1", "-q", "-o", prefix)
    probe = subprocess.run([peel, "reconstruct", f"{prefix}.xy", "-q", "-o", scratch / "probe.gpkg"],
                           capture_output=True, text=True)
    if probe.returncode != 0 and "without GDAL" in probe.stderr:
        print("skipped: peel was built without GDAL")
        sys.exit(77)
    noisy = scratch / "gis_noisy"
    run(peel, "generate", "circles", "--points", "6000", "--seed", "2", "--noise", "2", "-q", "-o", noisy)
    crossing = scratch / "gis_crossing"
    run(peel, "generate", "figure8", "--points", "6000", "--seed", "3", "-q", "-o", crossing)
    cases = [(prefix, [], {"polygon"}), (prefix, ["--stream"], {"polygon"}), (noisy, ["--mu", "auto"], {"polygon"}),
             (crossing, ["--theta", "auto"], {"face", "loop", "junction"})]
    for scene, options, needed in cases:
        reference = scratch / "gis_reference.geojson"
        run(peel, "reconstruct", f"{scene}.xy", "-q", "-o", reference, *options)
        expected = json.loads(reference.read_text())["features"]
        assert "crs" not in json.loads(reference.read_text()), "a GeoJSON without --crs names a CRS"
        kinds = {f["properties"]["kind"] for f in expected}
        assert kinds >= needed, kinds
        # GDAL takes the GeoJSON's feature ids as its FIDs.
        assert [f["id"] for f in ogr_features(reference, "gis_reference")] == [f["id"] for f in expected]
        table = scratch / "gis_reference.csv"
        run(peel, "reconstruct", f"{scene}.xy", "-q", "-o", table, *options)
        check_csv_ids(table, expected)
        for name, fmt, exact in (("gpkg", [], True), ("fgb", [], True), ("shp", [], False),
                                 ("sqlite", ["--format", "ogr:SQLite"], True)):
            out = scratch / f"gis_out.{name}"
            run(peel, "reconstruct", f"{scene}.xy", "-q", "-o", out, "--crs", CRS, *fmt, *options)
            if name == "fgb":
                layers = ["curves"]
            elif name == "shp":
                layers = ["gis_out", "gis_out_open", "gis_out_isolated"]
            else:
                layers = list(LAYERS.values())
            paths = [scratch / f"{layer}.shp" for layer in layers] if name == "shp" else [out] * len(layers)
            got = []
            for path, layer in zip(paths, layers):
                check_crs(path, layer)
                got.append((path, layer))
            if name == "shp":
                all_features = []
                for path, layer in got:
                    all_features += ogr_features(path, layer)
                assert len(all_features) == len(expected), (name, len(all_features), len(expected))
                for path, layer in got:
                    kind = {"gis_out": ("polygon", "face"), "gis_out_open": ("open", "loop"),
                            "gis_out_isolated": ("isolated", "junction")}[layer]
                    check_same(path, [f for f in expected if f["properties"]["kind"] in kind], exact, [layer])
            else:
                check_same(out, expected, exact, layers, keeps_fids=name in ("gpkg", "sqlite"))
        print(f"{scene.name} {' '.join(options) or '(in memory)'}: {len(expected)} features in every format")
    with_crs = scratch / "gis_crs.geojson"
    run(peel, "reconstruct", f"{prefix}.xy", "-q", "-o", with_crs, "--crs", CRS)
    named = json.loads(with_crs.read_text())["crs"]["properties"]["name"]
    assert named == "urn:ogc:def:crs:EPSG::25832", named
    info = run("ogrinfo", "-so", "-al", with_crs)
    assert '    ID["EPSG",25832]]' in info.split("Layer SRS WKT:")[1], "GDAL reads another CRS from the GeoJSON"
    # The CRS travels with the points: a .ply written with --crs names it, and outputs made from it carry it.
    ply, carried = scratch / "gis_crs.ply", scratch / "gis_carried.gpkg"
    run(peel, "reconstruct", f"{prefix}.xy", "-q", "-o", ply, "--crs", CRS)
    assert b"\ncomment crs EPSG:25832\n" in ply.read_bytes()[:1024], "the .ply does not name its CRS"
    for options in ([], ["--stream"]):
        run(peel, "reconstruct", ply, "-q", "-o", carried, *options)
        check_crs(carried, "polygons")
    print("ok")


if __name__ == "__main__":
    main()

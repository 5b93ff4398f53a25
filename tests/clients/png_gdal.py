#!/usr/bin/env python3
"""peel's .png read back by GDAL's PNG driver, a reader that is not ours:
`gdalinfo -json -stats` sees a PNG of the asked size, one palette band, the
curve colours in its colour table and pixels of every curve kind; the osgeo
bindings read the same pixels from the in-memory and the streaming run, and a
`--size W` picture as wide as asked. Exit 77 (CTest: skipped) where the machine
has no gdalinfo or no GDAL Python bindings.

usage: /usr/bin/python3 tests/clients/png_gdal.py PEEL_BINARY SCRATCH_DIR
"""
import collections
import json
import pathlib
import shutil
import subprocess
import sys

# The colours peel draws curves in (as its .svg): outer boundaries, holes, open curves.
COLOURS = {"outer": (0x1C, 0x3F, 0x94), "hole": (0xF0, 0x7F, 0x0A), "open": (0x1F, 0x9A, 0x3E)}


def run(*args):
    return subprocess.run([str(a) for a in args], check=True, capture_output=True, text=True).stdout


def pixels(gdal, path):
    """The band's palette indices and the colour table, through the osgeo bindings."""
    ds = gdal.Open(str(path))
    assert ds.GetDriver().ShortName == "PNG", ds.GetDriver().ShortName
    band = ds.GetRasterBand(1)
    table = band.GetColorTable()
    colours = [table.GetColorEntry(i)[:3] for i in range(table.GetCount())]
    return ds.RasterXSize, ds.RasterYSize, band.ReadRaster(), colours


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    peel, scratch = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    try:
        from osgeo import gdal
    except ImportError:
        print("skipped: no GDAL Python bindings (python3-gdal)")
        sys.exit(77)
    if shutil.which("gdalinfo") is None:
        print("skipped: no gdalinfo (gdal-bin)")
        sys.exit(77)
    gdal.UseExceptions()
    shutil.rmtree(scratch, ignore_errors=True)
    scratch.mkdir(parents=True)
    run(peel, "generate", "mixed", "--points", "20000", "--seed", "9", "--outliers", "0.05", "-q", "-o", scratch / "scene")
    memory, streamed = scratch / "memory.png", scratch / "streamed.png"
    run(peel, "reconstruct", scratch / "scene.xy", "-o", memory, "--size", "900x700", "-q")
    run(peel, "reconstruct", scratch / "scene.xy", "-o", streamed, "--size", "900x700", "--stream",
        "--block-points", "3000", "-q")

    info = json.loads(run("gdalinfo", "-json", "-stats", memory))
    assert info["driverShortName"] == "PNG", info["driverShortName"]
    assert info["size"] == [900, 700], info["size"]
    assert len(info["bands"]) == 1, len(info["bands"])
    band = info["bands"][0]
    assert band["type"] == "Byte" and band["colorInterpretation"] == "Palette", band
    assert band["minimum"] == 0, band["minimum"]  # white: the background
    entries = [tuple(e[:3]) for e in band["colorTable"]["entries"]]
    assert entries[0] == (255, 255, 255), entries[0]
    for kind, colour in COLOURS.items():
        assert colour in entries, f"no {kind} colour {colour} in the colour table"
    assert band["maximum"] >= entries.index(COLOURS["open"]), band["maximum"]

    width, height, data, colours = pixels(gdal, memory)
    assert (width, height) == (900, 700)
    counts = collections.Counter(data)
    for kind, colour in COLOURS.items():
        assert counts[colours.index(colour)] > 100, f"{kind}: {counts[colours.index(colour)]} pixels"
    assert pixels(gdal, streamed)[2] == data, "the streaming run's pixels differ from the in-memory run's"
    assert streamed.read_bytes() == memory.read_bytes(), "the streaming run's bytes differ"

    # 40 % outliers: more isolated points than the picture marks, left to the density shade.
    run(peel, "generate", "mixed", "--points", "100000", "--seed", "9", "--outliers", "0.4", "-q", "-o", scratch / "noisy")
    shaded = scratch / "shaded.png"
    run(peel, "reconstruct", scratch / "noisy.xy", "-o", shaded, "--size", "400x300", "-q", "--stream")
    stats = json.loads(run("gdalinfo", "-json", "-stats", shaded))["bands"][0]
    assert stats["minimum"] == 0 and stats["maximum"] > 200, stats
    _, _, shade, colours = pixels(gdal, shaded)
    greys = sum(n for i, n in collections.Counter(shade).items()
                if i != 0 and len(set(colours[i])) == 1 and colours[i] != (0x33, 0x33, 0x33))
    assert greys > 500, f"density shade: {greys} pixels"

    auto = scratch / "auto.png"
    run(peel, "reconstruct", scratch / "scene.xy", "-o", auto, "--size", "300", "-q")
    w, h, _, _ = pixels(gdal, auto)
    assert w == 300 and 75 <= h <= 600, (w, h)
    print(f"GDAL reads peel's .png: {width}x{height}, {len(counts)} colours used, stream == memory")


if __name__ == "__main__":
    main()

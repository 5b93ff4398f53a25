#!/usr/bin/env python3
"""Noise bands under --mu auto: topology and distance to the clean curve, coarse and refined.

For circles and mixed scenes with a noise band of half-width 0.5-4 sample spacings (`peel
generate --noise`; the same seed with --noise 0 gives the clean samples at the same ids, whose
truth polyline is the clean curve), at two densities, peel runs `--mu auto` twice: with the
refined curve (the default) and with `--no-refine` (the polygon through the centres), and once
plain. Each output's curves are read from its .csv (the refined vertices there), and scored:
closed curves recovered (a truth ring followed by exactly one output ring: every sampled vertex of
it nearest that ring, within the band and 2 spacings, its length 0.5-2x the ring's), fragments (open curves and
isolated points), and the two-sided Hausdorff and the mean distance to the clean curve, in mean
sample spacings (noise.py's distance code). Writes bench/results/refine.{csv,md,svg} and, into the
default results folder, the table between the bench:refine markers of docs/noise.md.

usage: python3 bench/refine.py [--quick] [--results DIR] [--peel PATH] [--jobs N]
"""

import argparse
import csv
import pathlib
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor

sys.dont_write_bytecode = True
sys.path.insert(0, str(pathlib.Path(__file__).parent))
from noise import SegmentGrid, mean_edge_length, one_sided, read_edges, read_xy  # noqa: E402
from benchlib import replace_doc_section, write_rows_csv  # noqa: E402
from svgplot import line_plot_svg  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"
RUNS = [("plain", []), ("mu auto, coarse", ["--mu", "auto", "--no-refine"]), ("mu auto, refined", ["--mu", "auto"])]
FULL = {"scenes": ["circles", "mixed"], "bands": [0.5, 1.0, 2.0, 3.0, 4.0], "points": [10_000, 40_000], "seeds": [1, 2]}
QUICK = {"scenes": ["circles"], "bands": [1.0, 3.0], "points": [10_000], "seeds": [1]}


def curves_of(csv_path):
    """Output curves from peel's .csv: (kind, [(x, y), ...]) per curve, isolated points as one entry each."""
    curves = {}
    with open(csv_path) as f:
        for row in csv.DictReader(f):
            key = (row["curve"], row["kind"])
            curves.setdefault(key, []).append((float(row["x"]), float(row["y"])))
    return [(kind, pts) for (_, kind), pts in curves.items()]


def segments(curves):
    segs = []
    for kind, pts in curves:
        if kind == "isolated":
            continue
        closed = kind in ("outer", "hole")
        for i in range(len(pts) if closed else len(pts) - 1):
            a, b = pts[i], pts[(i + 1) % len(pts)]
            segs.append((*a, *b))
    return segs


def nearest_segment(grid, px, py, reach):
    """Index of the grid's segment nearest to (px, py) within reach, or None."""
    cand = grid.candidates(px - reach, py - reach, px + reach, py + reach)
    best, best_j = reach * reach, None
    for j in cand:
        qx, qy, ex, ey, inv = grid.segs[j]
        u = min(1.0, max(0.0, ((px - qx) * ex + (py - qy) * ey) * inv))
        wx, wy = qx + u * ex - px, qy + u * ey - py
        d = wx * wx + wy * wy
        if d <= best:
            best, best_j = d, j
    return best_j


def curve_length(pts, closed):
    n = len(pts)
    return sum(((pts[(i + 1) % n][0] - pts[i][0]) ** 2 + (pts[(i + 1) % n][1] - pts[i][1]) ** 2) ** 0.5
               for i in range(n if closed else n - 1))


def recovered_rings(truth_curves, out_curves, spacing, band):
    """Truth rings followed by exactly one output closed curve: every sampled vertex of the curve
    nearest that ring (within band + 2 spacings) and a length within 0.5-2x the ring's."""
    rings = [pts for kind, pts in truth_curves if kind in ("outer", "hole")]
    segs, ring_of = [], []
    for r, pts in enumerate(rings):
        for i in range(len(pts)):
            segs.append((*pts[i], *pts[(i + 1) % len(pts)]))
            ring_of.append(r)
    grid = SegmentGrid(segs, spacing)
    reach = (band + 2) * spacing
    followers = [0] * len(rings)
    for kind, pts in out_curves:
        if kind not in ("outer", "hole"):
            continue
        owners = {nearest_segment(grid, *pts[k * len(pts) // 8], reach) for k in range(8)}
        if None in owners or len({ring_of[j] for j in owners}) != 1:
            continue
        r = ring_of[owners.pop()]
        if 0.5 <= curve_length(pts, True) / curve_length(rings[r], True) <= 2.0:
            followers[r] += 1
    return sum(1 for f in followers if f == 1), len(rings)


def score(job):
    """Topology and distances of one output against the clean curve."""
    clean_xy, truth, clean_csv, out_csv, spacing, band = job
    ref = read_xy(clean_xy)
    ref_segs = [(*ref[a], *ref[b]) for a, b in read_edges(truth)]
    curves = curves_of(out_csv)
    recovered, rings = recovered_rings(curves_of(clean_csv), curves, spacing, band)
    fragments = sum(1 for kind, _ in curves if kind in ("open", "isolated"))
    segs = segments(curves)
    row = {"truth_rings": rings, "rings_recovered": recovered, "fragments": fragments}
    if not segs:
        return {**row, "hausdorff": float("inf"), "mean": float("inf")}
    step, reach = spacing / 4, 2 * spacing
    o_max, o_mean = one_sided(segs, SegmentGrid(ref_segs, spacing), step, reach)
    t_max, t_mean = one_sided(ref_segs, SegmentGrid(segs, spacing), step, reach)
    return {**row, "hausdorff": max(o_max, t_max) / spacing, "mean": (o_mean + t_mean) / 2 / spacing}


def run(cmd):
    proc = subprocess.run(cmd, stderr=subprocess.PIPE)
    if proc.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{proc.stderr.decode()}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="one scene, two bands (under a minute)")
    ap.add_argument("--results", default=str(RESULTS))
    ap.add_argument("--peel", default=str(ROOT / "build" / "bin" / "peel"))
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    cfg = QUICK if args.quick else FULL
    results = pathlib.Path(args.results)
    results.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    rows, jobs = [], []
    with tempfile.TemporaryDirectory() as tmp, ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for scene in cfg["scenes"]:
            for n in cfg["points"]:
                for seed in cfg["seeds"]:
                    clean = f"{tmp}/{scene}-{n}-{seed}-clean"
                    run([args.peel, "generate", scene, "--points", str(n), "--seed", str(seed), "-q", "-o", clean])
                    ref, truth = read_xy(clean + ".xy"), read_edges(clean + ".edges")
                    spacing = mean_edge_length(ref, truth)
                    run([args.peel, "reconstruct", clean + ".xy", "-o", clean + ".csv", "-q"])  # exact on clean input
                    for band in cfg["bands"]:
                        noisy = f"{tmp}/{scene}-{n}-{seed}-{band}"
                        run([args.peel, "generate", scene, "--points", str(n), "--seed", str(seed), "--noise",
                             str(band), "-q", "--no-truth", "-o", noisy])
                        for name, options in RUNS:
                            out = f"{noisy}-{name.replace(' ', '_').replace(',', '')}.csv"
                            t = time.perf_counter()
                            run([args.peel, "reconstruct", noisy + ".xy", "-o", out, "-q", *options])
                            rows.append({"scene": scene, "points": n, "seed": seed, "band": band, "run": name,
                                         "seconds": round(time.perf_counter() - t, 3)})
                            jobs.append(pool.submit(score, (clean + ".xy", clean + ".edges", clean + ".csv", out,
                                                            spacing, band)))
        for row, job in zip(rows, jobs):
            row.update({k: (round(v, 4) if isinstance(v, float) else v) for k, v in job.result().items()})
    write_outputs(rows, results, cfg, time.perf_counter() - t0)


def write_outputs(rows, results, cfg, seconds):
    write_rows_csv(results / "refine.csv", rows)
    lines = [f"`python3 bench/refine.py{'' if cfg is FULL else ' --quick'}` ({seconds:.0f} s). Per band half-width "
             "(in sample spacings) and run, over every scene, density and seed: truth rings recovered (each followed "
             "by exactly one output ring, within the band and 2 spacings, of 0.5-2x its length), fragments (open curves and isolated points), median two-sided Hausdorff and median mean "
             "distance to the clean curve (in mean sample spacings).", "",
             "| band | run | rings recovered | fragments | median Hausdorff | median mean distance |",
             "|---|---|---|---|---|---|"]
    series = {}
    for band in cfg["bands"]:
        for name, _ in RUNS:
            sel = [r for r in rows if r["band"] == band and r["run"] == name]
            rec, truth = sum(r["rings_recovered"] for r in sel), sum(r["truth_rings"] for r in sel)
            frags = sum(r["fragments"] for r in sel)
            med = lambda key: sorted(r[key] for r in sel)[len(sel) // 2]  # noqa: E731
            lines.append(f"| {band:g} | {name} | {rec} / {truth} ({100 * rec / truth:.1f} %) | {frags} | "
                         f"{med('hausdorff'):.2f} | {med('mean'):.3f} |")
            series.setdefault(name, []).append((band, med("hausdorff")))
    (results / "refine.md").write_text("\n".join(lines) + "\n")
    if results == RESULTS:
        replace_doc_section("refine", "\n".join(lines))
    (results / "refine.svg").write_text(line_plot_svg(
        "Noise bands: median Hausdorff to the clean curve", "band half-width (spacings)",
        "Hausdorff (spacings)", list(series.items()), ymax=12))
    print("\n".join(lines))


if __name__ == "__main__":
    main()

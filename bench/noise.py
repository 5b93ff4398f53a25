#!/usr/bin/env python3
"""Noise and self-intersection benchmark: crossings vs theta, error vs noise, the noise verdict.

1. Crossings: figure-eight scenes (clean, and with a noise band of 1 spacing under --mu auto),
   --theta 1.0, 1.2, ..., 3.0 and auto. A true figure-eight (a component of the truth edges)
   is *restored* when the output edges between its points form one connected component with
   no vertex of degree 1.
2. Error vs noise: circles and mixed scenes. The noise-band experiment varies --noise (the
   band half-width in sample spacings); the noise-level experiment keeps the band fixed and
   varies the fraction of curve samples that are noisy. Each runs without mu, with --mu auto
   and with fixed --mu Nx. The error is the two-sided Hausdorff distance and the mean distance
   between the output edges and the noise-free curves, in mean sample spacings.
3. The noise verdict: the flower fraction (dense flower vertices / dense vertices) of clean
   scenes, outlier scenes, noise bands and noise levels, against kNoiseFlowerFraction, and the
   mu that --mu auto chose.

The noise-free curve: the generator draws noise from a random stream of its own, so the same
scene with --noise 0 and the same seed has the same samples at the same ids, only not displaced;
its truth polyline is the reference curve (checked on every scene: identical truth edges, every
displacement within the band). The noise level is emulated the same way: the curve samples of a
random subset take their noisy position, the others their clean one (the generator itself has
no such option). Distances: points along every segment at spacing/4 (trapezoid weights for the
mean), nearest segment through a uniform grid.

Writes bench/results/noise.{csv,md}, noise_crossings.svg, noise_error.svg, noise_verdict.svg and
refreshes the docs section between the bench:noise markers. --quick (a minute or two) writes into
a temporary folder instead and leaves docs/noise.md alone. The full run: about 23 minutes on 2 busy cores.

usage: python3 bench/noise.py [--quick] [--results DIR] [--jobs N] [--peel PATH]
                              [--save-raw FILE.json] [--replot FILE.json]
"""

import argparse
import csv
import json
import math
import os
import pathlib
import random
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor

sys.dont_write_bytecode = True  # no bench/__pycache__ (the pool's workers import this file too)
sys.path.insert(0, str(pathlib.Path(__file__).parent))
from benchlib import replace_doc_section  # noqa: E402
from svgplot import bar_plot_svg, line_plot, line_plot_svg, write_grid  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"
FLOWER_THRESHOLD = 0.025        # kNoiseFlowerFraction in engine/pipeline/reconstruct.cpp
SAME_SIDE_THRESHOLD = 0.10      # kNoiseSameSideFraction in engine/pipeline/reconstruct.cpp
THETAS = [1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.4, 2.6, 2.8, 3.0]  # 2.8, 3.0: past the paper's 1-2
MUS = ["none", "auto", "2x", "4x", "8x", "16x", "24x"]

FULL = {"crossing_points": 30_000, "crossing_seeds": [1, 2, 3, 4, 5], "points": 10_000, "seed": 1,
        "bands": [0.0, 0.25, 0.5, 1.0, 2.0, 3.0, 4.0], "level_band": 2.0, "levels": [0.1, 0.25, 0.5, 0.75, 1.0],
        "outliers": [0.2, 0.4, 0.6, 0.8], "clean": ["circles", "nested", "arcs", "mixed", "lattice", "figure8"]}
QUICK = {"crossing_points": 10_000, "crossing_seeds": [1, 2], "points": 4_000, "seed": 1,
         "bands": [0.0, 0.5, 2.0, 4.0], "level_band": 2.0, "levels": [0.25, 0.5, 1.0],
         "outliers": [0.2, 0.6], "clean": ["circles", "mixed", "figure8"]}


# ---------------------------------------------------------------- files and runs

def read_xy(path):
    pts = []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            parts = line.replace(",", " ").split()
            try:
                pts.append((float(parts[0]), float(parts[1])))
            except ValueError:
                continue  # header
    return pts


def read_edges(path):
    out = []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 2 and parts[0][0].isdigit():
                out.append((int(parts[0]), int(parts[1])))
    return out


def write_xy(path, pts):
    with open(path, "w") as f:
        f.write("".join(f"{x!r} {y!r}\n" for x, y in pts))


class Peel:
    def __init__(self, peel, tmp):
        self.peel, self.tmp, self.runs, self.seconds = peel, tmp, 0, 0.0

    def generate(self, scene, n, seed, noise=0.0, outliers=0.0):
        prefix = os.path.join(self.tmp, f"{scene}-n{n}-s{seed}-z{noise:g}-o{outliers:g}")
        if not os.path.exists(prefix + ".xy"):
            subprocess.run([self.peel, "generate", scene, "--points", str(n), "--seed", str(seed), "--noise",
                            str(noise), "--outliers", str(outliers), "-o", prefix, "-q"], check=True)
        return prefix

    def reconstruct(self, xy, mu=None, theta=None):
        """Runs peel on xy; returns (output edges, report)."""
        tag = f"mu{mu}-th{theta}".replace(".", "_")
        out, rep = f"{xy}.{tag}.edges", f"{xy}.{tag}.json"
        cmd = [self.peel, "reconstruct", xy, "-o", out, "--report", rep, "-q"]
        if mu not in (None, "none"):
            cmd += ["--mu", mu]
        if theta is not None:
            cmd += ["--theta", str(theta)]
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, stderr=subprocess.PIPE)
        self.seconds += time.perf_counter() - t0
        self.runs += 1
        if proc.returncode != 0:
            sys.exit(f"failed: {' '.join(cmd)}\n{proc.stderr.decode()}")
        with open(rep) as f:
            report = json.load(f)
        return out, report


def noise_facts(report):
    nc = report["noise_and_crossings"]
    dense = nc["dense_vertices"]
    frac = nc["dense_flower_vertices"] / dense if dense else 0.0
    same = nc["dense_same_side_vertices"] / dense if dense else 0.0
    ms = nc["median_spacing"]
    mu = nc["mu"]
    return {"flower_fraction": frac, "same_side_fraction": same, "noise_detected": bool(nc["noise_detected"]),
            "median_spacing": ms, "mu": mu, "mu_over_median": mu / ms if ms else 0.0,
            "simplified_away": nc["simplified_away"], "centres": nc["centres"]}


# ---------------------------------------------------------------- graph helpers

class DSU:
    def __init__(self):
        self.parent = {}

    def find(self, a):
        p = self.parent
        root = a
        while p.setdefault(root, root) != root:
            root = p[root]
        while p[a] != root:
            p[a], a = root, p[a]
        return root

    def union(self, a, b):
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self.parent[ra] = rb


def truth_labels(n, truth):
    """Component label of every point under the truth edges (-1: not on a curve)."""
    dsu = DSU()
    for a, b in truth:
        dsu.union(a, b)
    label, ids = [-1] * n, {}
    for p in list(dsu.parent):
        label[p] = ids.setdefault(dsu.find(p), len(ids))
    return label, len(ids)


def crossing_stats(n, truth, out_edges):
    """Per true curve: restored (one component, no degree-1 vertex), has a junction, coverage."""
    label, count = truth_labels(n, truth)
    dsu, degree, between = DSU(), {}, 0
    for a, b in out_edges:
        between += label[a] < 0 or label[a] != label[b]
        if label[a] >= 0 and label[a] == label[b]:
            dsu.union(a, b)
            degree[a] = degree.get(a, 0) + 1
            degree[b] = degree.get(b, 0) + 1
    roots = [set() for _ in range(count)]
    ends, junction, touched = [0] * count, [False] * count, [0] * count
    for p, d in degree.items():
        c = label[p]
        roots[c].add(dsu.find(p))
        touched[c] += 1
        ends[c] += d == 1
        junction[c] |= d >= 3
    size = [0] * count
    for lab in label:
        if lab >= 0:
            size[lab] += 1
    restored = sum(1 for c in range(count) if len(roots[c]) == 1 and ends[c] == 0)
    return {"curves": count, "restored": restored, "with_junction": sum(junction),
            "coverage": sum(touched) / max(1, sum(size)), "between_curves": between}


# ---------------------------------------------------------------- distances

class SegmentGrid:
    """Segments binned into a uniform grid of cell size h (a segment in every cell of its box), and
    into a coarse grid of cell size 8h for the far queries."""

    def __init__(self, segs, h):
        self.h, self.segs, self.k = h, [], 1 << 21
        self.cells, self.coarse, self.H = {}, {}, 8 * h
        for ax, ay, bx, by in segs:
            dx, dy = bx - ax, by - ay
            l2 = dx * dx + dy * dy
            self.segs.append((ax, ay, dx, dy, 1.0 / l2 if l2 > 0 else 0.0))
        self._bin(self.cells, h, segs)
        self._bin(self.coarse, self.H, segs)
        xs = [c // self.k for c in self.coarse]
        ys = [c % self.k for c in self.coarse]
        self.box = (min(xs), max(xs), min(ys), max(ys)) if xs else (0, 0, 0, 0)

    def _bin(self, cells, h, segs):
        k = self.k
        for j, (ax, ay, bx, by) in enumerate(segs):
            for ix in range(int(min(ax, bx) // h), int(max(ax, bx) // h) + 1):
                for iy in range(int(min(ay, by) // h), int(max(ay, by) // h) + 1):
                    cells.setdefault(ix * k + iy, []).append(j)

    def candidates(self, x0, y0, x1, y1):
        h, k, cells, out = self.h, self.k, self.cells, set()
        for ix in range(int(x0 // h), int(x1 // h) + 1):
            for iy in range(int(y0 // h), int(y1 // h) + 1):
                c = cells.get(ix * k + iy)
                if c:
                    out.update(c)
        return out

    def nearest2(self, px, py, cand):
        best = math.inf
        segs = self.segs
        for j in cand:
            qx, qy, ex, ey, inv = segs[j]
            u = ((px - qx) * ex + (py - qy) * ey) * inv
            if u < 0.0:
                u = 0.0
            elif u > 1.0:
                u = 1.0
            wx, wy = qx + u * ex - px, qy + u * ey - py
            d = wx * wx + wy * wy
            if d < best:
                best = d
        return best

    def ring_search(self, px, py):
        """Exact nearest squared distance by growing rings of coarse cells: after rings 0..r every
        segment not seen is at least r * H away."""
        H, k, cells = self.H, self.k, self.coarse
        ix, iy = int(px // H), int(py // H)
        x0, x1, y0, y1 = self.box
        reach = max(abs(ix - x0), abs(ix - x1), abs(iy - y0), abs(iy - y1))
        best, r = math.inf, 0
        while r <= reach:
            ring = set()
            for x in range(ix - r, ix + r + 1):
                for y in (iy - r, iy + r) if r else (iy,):
                    c = cells.get(x * k + y)
                    if c:
                        ring.update(c)
            if r:
                for y in range(iy - r + 1, iy + r):
                    for x in (ix - r, ix + r):
                        c = cells.get(x * k + y)
                        if c:
                            ring.update(c)
            if ring:
                best = min(best, self.nearest2(px, py, ring))
            if best <= (r * H) ** 2:
                break
            r += 1
        return best


def one_sided(segs, grid, step, reach):
    """(max, length-weighted mean) of the distance from points along segs to the grid's segments."""
    worst, total, length = 0.0, 0.0, 0.0
    reach2 = reach * reach
    at_vertex = {}  # a vertex's distance, shared by its two segments
    for ax, ay, bx, by in segs:
        dx, dy = bx - ax, by - ay
        seg_len = math.hypot(dx, dy)
        m = max(1, math.ceil(seg_len / step))
        cand = grid.candidates(min(ax, bx) - reach, min(ay, by) - reach, max(ax, bx) + reach, max(ay, by) + reach)
        w = seg_len / m
        for i in range(m + 1):
            t = i / m
            px, py = ax + t * dx, ay + t * dy
            d = at_vertex.get((px, py)) if i in (0, m) else None
            if d is None:
                d2 = grid.nearest2(px, py, cand) if cand else math.inf
                if d2 > reach2:
                    d2 = grid.ring_search(px, py)
                d = math.sqrt(d2)
                if i in (0, m):
                    at_vertex[(px, py)] = d
            if d > worst:
                worst = d
            total += d * (w * 0.5 if i in (0, m) else w)
        length += seg_len
    return worst, (total / length if length else math.inf)


_REFERENCES = {}  # per worker process: the reference segments and their grid, by truth file


def distance_job(args):
    """Hausdorff and mean distances between output edges and the reference polyline, in spacings."""
    ref_xy, truth_path, out_xy, out_edges_path, spacing = args
    if truth_path not in _REFERENCES:
        ref = read_xy(ref_xy)
        segs = [(*ref[a], *ref[b]) for a, b in read_edges(truth_path)]
        _REFERENCES[truth_path] = (segs, SegmentGrid(segs, spacing))
    ref_segs, ref_grid = _REFERENCES[truth_path]
    pts = read_xy(out_xy)
    out_segs = [(*pts[a], *pts[b]) for a, b in read_edges(out_edges_path)]
    if not out_segs:
        return {"hausdorff": math.inf, "mean": math.inf, "out_to_true_max": math.inf,
                "true_to_out_max": math.inf, "out_to_true_mean": math.inf, "true_to_out_mean": math.inf}
    step, reach = spacing / 4, 2 * spacing
    out_grid = SegmentGrid(out_segs, spacing)
    o_max, o_mean = one_sided(out_segs, ref_grid, step, reach)
    t_max, t_mean = one_sided(ref_segs, out_grid, step, reach)
    s = spacing
    return {"hausdorff": max(o_max, t_max) / s, "mean": (o_mean + t_mean) / 2 / s,
            "out_to_true_max": o_max / s, "true_to_out_max": t_max / s,
            "out_to_true_mean": o_mean / s, "true_to_out_mean": t_mean / s}


def mean_edge_length(pts, edges):
    return sum(math.dist(pts[a], pts[b]) for a, b in edges) / len(edges)


# ---------------------------------------------------------------- experiments

def crossings(peel, cfg, log):
    rows = []
    variants = [("clean", 0.0, None), ("noise 1, mu auto", 1.0, "auto")]
    for variant, noise, mu in variants:
        for seed in cfg["crossing_seeds"]:
            prefix = peel.generate("figure8", cfg["crossing_points"], seed, noise)
            truth = read_edges(prefix + ".edges")
            n = len(read_xy(prefix + ".xy"))
            for theta in [None] + THETAS + ["auto"]:
                out, rep = peel.reconstruct(prefix + ".xy", mu, theta)
                st = crossing_stats(n, truth, read_edges(out))
                nc = rep["noise_and_crossings"]
                rows.append({"experiment": "crossings", "scene": "figure8", "variant": variant, "seed": seed,
                             "points": n, "noise": noise, "mu_setting": mu or "none",
                             "theta_setting": "off" if theta is None else str(theta),
                             "theta_used": nc["theta"], "curves": st["curves"], "restored": st["restored"],
                             "restored_fraction": st["restored"] / st["curves"],
                             "with_junction": st["with_junction"], "coverage": round(st["coverage"], 4),
                             "between_curve_edges": st["between_curves"],
                             "junctions": nc["junctions"], "loose_ends": nc["loose_ends"],
                             "crossing_edges": nc["crossing_edges"], "curve_ends": nc["curve_ends"],
                             **noise_facts(rep)})
            log(f"crossings {variant} seed {seed}: auto theta {rows[-1]['theta_used']:.3f}, restored "
                f"{rows[-1]['restored']}/{rows[-1]['curves']}")
    return rows


def check_layout(clean_prefix, noisy_prefix, band, spacing):
    """Same truth edges; every noisy sample within the band (in spacings) of its clean twin."""
    same = read_edges(clean_prefix + ".edges") == read_edges(noisy_prefix + ".edges")
    clean, noisy = read_xy(clean_prefix + ".xy"), read_xy(noisy_prefix + ".xy")
    worst = max(math.dist(p, q) for p, q in zip(clean, noisy)) / spacing
    return same and len(clean) == len(noisy) and worst <= band * 1.01, worst  # 1 %: chord vs arc spacing


def noise_runs(peel, cfg, log, pool):
    """The band and level experiments: peel runs here, distances in a process pool meanwhile."""
    rows, futures, checks = [], [], []
    n, seed = cfg["points"], cfg["seed"]
    for scene in ["circles", "mixed"]:
        clean = peel.generate(scene, n, seed, 0.0)
        clean_pts = read_xy(clean + ".xy")
        truth = read_edges(clean + ".edges")
        spacing = mean_edge_length(clean_pts, truth)
        inputs = []  # (experiment, band, level, xy)
        for band in cfg["bands"]:
            noisy = peel.generate(scene, n, seed, band)
            if band > 0:
                ok, worst = check_layout(clean, noisy, band, spacing)
                checks.append((scene, band, ok, worst))
            inputs.append(("band", band, 1.0 if band > 0 else 0.0, noisy + ".xy"))
        band = cfg["level_band"]
        noisy = peel.generate(scene, n, seed, band)
        noisy_pts = read_xy(noisy + ".xy")
        on_curve = sorted({p for e in truth for p in e})
        for level in cfg["levels"]:
            if level >= 1.0:
                continue  # the band experiment's run at this band
            chosen = set(random.Random(1000 * seed + round(level * 100)).sample(on_curve, round(level * len(on_curve))))
            mixed = [noisy_pts[i] if i in chosen else clean_pts[i] for i in range(len(clean_pts))]
            xy = os.path.join(peel.tmp, f"{scene}-level{level:g}.xy")
            write_xy(xy, mixed)
            inputs.append(("level", band, level, xy))
        for experiment, band, level, xy in inputs:
            for mu in MUS:
                out, rep = peel.reconstruct(xy, mu)
                row = {"experiment": experiment, "scene": scene, "seed": seed, "points": n, "noise": band,
                       "noisy_fraction": level, "mu_setting": mu, "spacing": round(spacing, 4),
                       "output_edges": rep["counts"]["output_edges"], **noise_facts(rep)}
                nc = rep["noise_and_crossings"]
                kept = rep["counts"]["vertices"] - nc["simplified_away"]
                row["retained_flower_fraction"] = nc["retained_flower_vertices"] / kept if kept else 0.0
                rows.append(row)
                futures.append(pool.submit(distance_job, (clean + ".xy", clean + ".edges", xy, out, spacing)))
        log(f"noise {scene}: {len(inputs) * len(MUS)} runs, spacing {spacing:.3f}")
    return rows, futures, checks


def collect_distances(rows, futures, cfg, log):
    for row, fut in zip(rows, futures):
        row.update({k: round(v, 4) for k, v in fut.result().items()})
    log(f"distances: {len(futures)} done")
    # the band run at level_band also counts as the level experiment's 100 % point
    extra = [dict(r, experiment="level") for r in rows
             if r["experiment"] == "band" and r["noise"] == cfg["level_band"] and 1.0 in cfg["levels"]]
    return rows + extra


def verdict_runs(peel, cfg, log):
    rows = []
    n, seed = cfg["points"], cfg["seed"]
    cases = [("clean", s, 0.0) for s in cfg["clean"]]
    cases += [("outliers", s, f) for s in ["circles", "mixed"] for f in cfg["outliers"]]
    for group, scene, outliers in cases:
        prefix = peel.generate(scene, n, seed, 0.0, outliers)
        _, rep = peel.reconstruct(prefix + ".xy", "auto")
        rows.append({"experiment": "verdict", "group": group, "scene": scene, "seed": seed, "points": n,
                     "noise": 0.0, "outliers": outliers, "mu_setting": "auto", **noise_facts(rep)})
    log(f"verdict: {len(rows)} scenes")
    return rows


# ---------------------------------------------------------------- summaries

def mean(xs):
    xs = list(xs)
    return sum(xs) / len(xs) if xs else float("nan")


def crossing_summary(rows):
    """Per variant and theta setting: restored fraction over all curves, mean junctions and loose ends."""
    out = []
    for variant in dict.fromkeys(r["variant"] for r in rows):
        for th in dict.fromkeys(r["theta_setting"] for r in rows):
            sel = [r for r in rows if r["variant"] == variant and r["theta_setting"] == th]
            if not sel:
                continue
            out.append({"variant": variant, "theta": th, "runs": len(sel),
                        "curves": sum(r["curves"] for r in sel), "restored": sum(r["restored"] for r in sel),
                        "fraction": sum(r["restored"] for r in sel) / sum(r["curves"] for r in sel),
                        "min_fraction": min(r["restored_fraction"] for r in sel),
                        "junction_fraction": sum(r["with_junction"] for r in sel) / sum(r["curves"] for r in sel),
                        "junctions": mean(r["junctions"] for r in sel), "loose_ends": mean(r["loose_ends"] for r in sel),
                        "between": mean(r["between_curve_edges"] for r in sel),
                        "theta_used": mean(r["theta_used"] for r in sel),
                        "theta_used_range": (min(r["theta_used"] for r in sel), max(r["theta_used"] for r in sel))})
    return out


def fmt(v, digits=2):
    if v is None:
        return ""
    if isinstance(v, float):
        return "inf" if math.isinf(v) else f"{v:.{digits}f}"
    return str(v)


def write_outputs(crows, nrows, vrows, checks, cfg, cmd, runtime, peel, results=RESULTS):
    results.mkdir(parents=True, exist_ok=True)
    if not any(r["experiment"] == "level" and r["noisy_fraction"] == 0 for r in nrows):
        # the clean run is the level experiment's 0 % point
        nrows = nrows + [dict(r, experiment="level", noise=cfg["level_band"]) for r in nrows
                         if r["experiment"] == "band" and r["noise"] == 0]
    rows = crows + nrows + vrows
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with open(results / "noise.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (round(v, 6) if isinstance(v, float) and not math.isinf(v) else v) for k, v in r.items()})

    md, readme = [], []
    # 1. crossings
    cs = crossing_summary(crows)
    md += ["### Crossings vs ϑ", "",
           f"figure8 scenes, {len(cfg['crossing_seeds'])} seeds × {cfg['crossing_points']:,} points "
           f"({crows[0]['curves']} figure-eights a scene). *Restored*: the output edges between a true "
           "figure-eight's points form one component with no vertex of degree 1. *Between curves*: output edges "
           "joining two different true curves (wrong joins; the restored count cannot see them).", "",
           "| input | ϑ | restored | of | fraction | worst seed | with junction | junctions/run | loose ends/run | "
           "between curves/run | ϑ used |",
           "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for s in cs:
        lo, hi = s["theta_used_range"]
        used = f"{lo:.2f}–{hi:.2f}" if s["theta"] == "auto" else ""
        md.append(f"| {s['variant']} | {s['theta']} | {s['restored']} | {s['curves']} | {100 * s['fraction']:.1f} % | "
                  f"{100 * s['min_fraction']:.1f} % | {100 * s['junction_fraction']:.1f} % | {s['junctions']:.1f} | "
                  f"{s['loose_ends']:.1f} | {s['between']:.1f} | {used} |")
    head = ["| input | ϑ auto: restored | ϑ chosen | best fixed ϑ: restored | loose ends/run (auto / best) | "
            "edges between curves/run (auto / best) |", "|---|---:|---|---:|---|---|"]
    readme += ["Crossings (figure8, restored figure-eights):", ""] + head
    for variant in dict.fromkeys(s["variant"] for s in cs):
        sel = [s for s in cs if s["variant"] == variant]
        auto = next(s for s in sel if s["theta"] == "auto")
        fixed = [s for s in sel if s["theta"] not in ("auto", "off")]
        best = max(fixed, key=lambda s: (s["fraction"], -s["loose_ends"]))
        lo, hi = auto["theta_used_range"]
        readme.append(f"| {variant} | {100 * auto['fraction']:.1f} % | {lo:.2f}–{hi:.2f} | "
                      f"{100 * best['fraction']:.1f} % (ϑ {best['theta']}) | {auto['loose_ends']:.1f} / "
                      f"{best['loose_ends']:.1f} | {auto['between']:.1f} / {best['between']:.1f} |")
    series, marks = [], []
    for variant in dict.fromkeys(s["variant"] for s in cs):
        sel = [s for s in cs if s["variant"] == variant]
        series.append((variant, [(float(s["theta"]), 100 * s["fraction"]) for s in sel
                                 if s["theta"] not in ("auto", "off")]))
        auto = next(s for s in sel if s["theta"] == "auto")
        marks.append((f"auto ({variant})", auto["theta_used"], 100 * auto["fraction"]))
    line_plot(results / "noise_crossings.svg", "figure-eights restored vs ϑ (◇ = --theta auto at its mean ϑ)",
              "ϑ", "restored figure-eights, %", series, marks=marks, hlines=[("95 % target", 95.0)], ymax=105)

    # 2. error vs noise
    md += ["", "### Error vs noise", "",
           f"circles and mixed scenes, {cfg['points']:,} points, seed {cfg['seed']}. Error: two-sided Hausdorff "
           "distance (H) and mean distance (mean of the two one-sided length-weighted means) between the output "
           "edges and the noise-free curves, in mean sample spacings. `none`: no μ; `Nx`: N × the median "
           "nearest-neighbour spacing; auto's choice as a multiple of that spacing in the last column.", "",
           "Layout check (same seed, --noise 0 vs --noise X): " +
           ", ".join(f"{sc} {b:g}: {'ok' if ok else 'FAILED'} (max shift {w:.2f})" for sc, b, ok, w in checks), ""]
    for experiment, xkey, xname in [("band", "noise", "band ±"), ("level", "noisy_fraction", "noisy")]:
        if experiment == "level":
            md += [f"Noise level: band ±{cfg['level_band']:g} spacings, a fraction of the curve samples noisy "
                   "(emulated: clean and noisy scenes of the same layout mixed point by point).", ""]
        for metric in ["hausdorff", "mean"]:
            md += [f"{'Hausdorff' if metric == 'hausdorff' else 'Mean'} error, {experiment} experiment:", "",
                   f"| scene | {xname} | " + " | ".join(MUS) + " | best fixed | auto μ/median |",
                   "|---|---:|" + "---:|" * (len(MUS) + 2)]
            for scene in ["circles", "mixed"]:
                for x in sorted({r[xkey] for r in nrows if r["experiment"] == experiment}):
                    sel = {r["mu_setting"]: r for r in nrows if r["experiment"] == experiment
                           and r["scene"] == scene and r[xkey] == x}
                    fixed = [m for m in MUS if m not in ("none", "auto")]
                    best = min(fixed, key=lambda m: sel[m][metric])
                    md.append(f"| {scene} | {x:g} | " + " | ".join(fmt(sel[m][metric]) for m in MUS) +
                              f" | {best} | {sel['auto']['mu_over_median']:.1f} |")
            md.append("")
    fixed = [m for m in MUS if m not in ("none", "auto")]
    md += ["Why auto chose its μ: `--mu auto` tries 2, 3, 4, 6, 8, 12, 16, 24, 32 × the median spacing and keeps "
           "the first whose retained points have flowers on under 1 % of them (kCleanFlowerFraction). The retained "
           "flower fraction at the fixed μ of this run:", "",
           "| scene | experiment | band ± | noisy | " + " | ".join(fixed) + " | auto chose |",
           "|---|---|---:|---:|" + "---:|" * (len(fixed) + 1)]
    for scene in ["circles", "mixed"]:
        for r in nrows:
            if r["scene"] != scene or r["mu_setting"] != "auto" or (r["experiment"] == "level" and
                                                                     r["noisy_fraction"] in (0.0, 1.0)):
                continue
            sel = {q["mu_setting"]: q for q in nrows if q["scene"] == scene and q["experiment"] == r["experiment"]
                   and q["noise"] == r["noise"] and q["noisy_fraction"] == r["noisy_fraction"]}
            chosen = f"{r['mu_over_median']:.0f}x" if r["mu"] > 0 else "off (not noisy)"
            md.append(f"| {scene} | {r['experiment']} | {r['noise']:g} | {r['noisy_fraction']:g} | " +
                      " | ".join(f"{100 * sel[m]['retained_flower_fraction']:.2f} %" for m in fixed) + f" | {chosen} |")
    md.append("")
    for experiment, xkey, xname in [("band", "noise", "band ±"), ("level", "noisy_fraction", "noisy")]:
        what = ("noise band experiment" if experiment == "band" else
                f"noise level experiment, band ±{cfg['level_band']:g}")
        readme += ["", f"Error vs noise, {what}, {cfg['points']:,} points: Hausdorff / mean distance to the "
                   "noise-free curves, in mean sample spacings.", "",
                   f"| scene | {xname} | no μ | μ auto | auto chose | best fixed μ, Hausdorff | best fixed μ, mean |",
                   "|---|---:|---:|---:|---|---|---|"]
        fixed = [m for m in MUS if m not in ("none", "auto")]
        for scene in ["circles", "mixed"]:
            for x in sorted({r[xkey] for r in nrows if r["experiment"] == experiment}):
                sel = {r["mu_setting"]: r for r in nrows if r["experiment"] == experiment and r["scene"] == scene
                       and r[xkey] == x}
                bh = min(fixed, key=lambda m: sel[m]["hausdorff"])
                bm = min(fixed, key=lambda m: sel[m]["mean"])
                a = sel["auto"]
                chosen = f"{a['mu_over_median']:.0f}x" if a["mu"] > 0 else "off"
                readme.append(f"| {scene} | {x:g} | {fmt(sel['none']['hausdorff'])} / {fmt(sel['none']['mean'])} | "
                              f"{fmt(a['hausdorff'])} / {fmt(a['mean'])} | {chosen} | "
                              f"{fmt(sel[bh]['hausdorff'])} ({bh}) | {fmt(sel[bm]['mean'])} ({bm}) |")
    panels = []
    for experiment, xkey, xlabel in [("band", "noise", "noise band half-width, spacings"),
                                     ("level", "noisy_fraction", f"fraction of samples noisy (band ±{cfg['level_band']:g})")]:
        for metric, mname in [("hausdorff", "Hausdorff"), ("mean", "mean")]:
            for scene in ["circles", "mixed"]:
                series = []
                for mu in MUS:
                    pts = sorted((r[xkey], r[metric]) for r in nrows if r["experiment"] == experiment
                                 and r["scene"] == scene and r["mu_setting"] == mu and not math.isinf(r[metric]))
                    series.append((f"μ {mu}", pts))
                panels.append(line_plot_svg(f"{scene}: {mname} error, noise {experiment}", xlabel,
                                            f"{mname} distance, spacings", series))
    write_grid(results / "noise_error.svg", panels, columns=2)

    # 3. verdict
    vlist = [(f"{r['scene']} clean" if r["group"] == "clean" else f"{r['scene']} {100 * r['outliers']:.0f} % outliers",
              r, 0 if r["group"] == "clean" else 1) for r in vrows]
    for scene in ["circles", "mixed"]:
        for r in nrows:
            if r["scene"] == scene and r["mu_setting"] == "auto" and r["experiment"] == "band" and r["noise"] > 0:
                vlist.append((f"{scene} band ±{r['noise']:g}", r, 2))
        for r in nrows:
            if (r["scene"] == scene and r["mu_setting"] == "auto" and r["experiment"] == "level"
                    and 0.0 < r["noisy_fraction"] < 1.0):
                vlist.append((f"{scene} {100 * r['noisy_fraction']:.0f} % noisy (±{r['noise']:g})", r, 3))
    md += ["### Noise verdict", "",
           f"Flower fraction = dense flower vertices / dense vertices of the input; noise is detected at "
           f"≥ {100 * FLOWER_THRESHOLD:g} % (kNoiseFlowerFraction). μ auto: the μ `--mu auto` chose, as a "
           "multiple of the median nearest-neighbour spacing (0: not noisy, no simplification). The lattice scene "
           "holds a block of all integer points (5 % of its points), a 2-D patch whose inner vertices all have "
           "flowers, so it reads as noisy by construction.", "",
           "| input | flower fraction | noise detected | μ auto / median spacing | simplified away |",
           "|---|---:|---|---:|---:|"]
    for name, r, _ in vlist:
        md.append(f"| {name} | {100 * r['flower_fraction']:.3f} % | {'yes' if r['noise_detected'] else 'no'} | "
                  f"{r['mu_over_median']:.1f} | {r['simplified_away']:,} |")
    groups, same_groups = {}, {}
    for name, r, g in vlist:
        groups.setdefault(g, []).append(r["flower_fraction"])
        same_groups.setdefault(g, []).append(r["same_side_fraction"])
    gname = ["clean scenes", "outlier scenes", "noise bands", "noise levels"]
    wrong = [name for name, r, g in vlist if r["noise_detected"] != (g >= 2)]
    readme += ["", f"Noise verdict (at least {100 * FLOWER_THRESHOLD:g} % flowers and {100 * SAME_SIDE_THRESHOLD:g} % "
               "same-side vertices among at least 200 dense ones). Flower fraction: " +
               "; ".join(f"{gname[g]} {100 * min(v):.2f}–{100 * max(v):.2f} %" for g, v in sorted(groups.items())) +
               ". Same-side fraction: " +
               "; ".join(f"{gname[g]} {100 * min(v):.2f}–{100 * max(v):.2f} %" for g, v in sorted(same_groups.items())) +
               (f". Verdict differs from the kind of input (noisy = band or level) for: {', '.join(wrong)}."
                if wrong else ". Every input judged by its kind.")]
    bar_svg = bar_plot_svg("flower fraction of the input (dense flower vertices / dense vertices)",
                           "flower fraction, %  (blue clean, orange outliers, green noise band, red noise level)",
                           [(name, 100 * r["flower_fraction"], g) for name, r, g in vlist],
                           threshold=100 * FLOWER_THRESHOLD, threshold_label=f"verdict {100 * FLOWER_THRESHOLD:g} %")
    with open(results / "noise_verdict.svg", "w") as f:
        f.write(bar_svg + "\n")
    same_svg = bar_plot_svg("same-side fraction of the input (dense vertices whose nearest two lie < 90° apart)",
                            "same-side fraction, %  (blue clean, orange outliers, green noise band, red noise level)",
                            [(name, 100 * r["same_side_fraction"], g) for name, r, g in vlist],
                            threshold=100 * SAME_SIDE_THRESHOLD,
                            threshold_label=f"verdict {100 * SAME_SIDE_THRESHOLD:g} %")
    with open(results / "noise_verdict_same_side.svg", "w") as f:
        f.write(same_svg + "\n")

    intro = (f"`{cmd}` on this machine ({os.cpu_count()} cores), Release build, {peel.runs} peel runs, "
             f"{runtime:.0f} s in all.")
    (results / "noise.md").write_text("## Noise and crossings\n\n" + intro + "\n\n" + "\n".join(md) + "\n")
    return intro + "\n\n" + "\n".join(readme)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true",
                    help="fewer, smaller scenes; results into a temporary folder (or --results), docs/noise.md alone")
    ap.add_argument("--results", help="folder for the CSV, tables and plots (default: bench/results)")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), help="processes for the distances")
    ap.add_argument("--peel", default=str(ROOT / "build" / "bin" / "peel"))
    ap.add_argument("--save-raw", metavar="FILE.json", help="also keep the measurements (for --replot)")
    ap.add_argument("--replot", metavar="FILE.json", help="rewrite tables and plots from saved measurements")
    args = ap.parse_args()
    cfg = QUICK if args.quick else FULL
    cmd = "python3 bench/noise.py" + (" --quick" if args.quick else "")
    results = pathlib.Path(args.results) if args.results else (
        pathlib.Path(tempfile.gettempdir()) / "peel-noise-quick" if args.quick else RESULTS)
    if args.replot:
        raw = json.loads(pathlib.Path(args.replot).read_text())
        peel = Peel(args.peel, None)
        peel.runs = raw["runs"]
        body = write_outputs(raw["crows"], raw["nrows"], raw["vrows"], raw["checks"], raw["cfg"], raw["cmd"],
                             raw["runtime"], peel, results)
        print(body)
        if raw["cmd"] == "python3 bench/noise.py" and results == RESULTS:
            replace_doc_section("noise", body)
        return
    t0 = time.perf_counter()

    def log(msg):
        print(f"[{time.perf_counter() - t0:6.1f} s] {msg}", flush=True)

    with tempfile.TemporaryDirectory() as tmp, ProcessPoolExecutor(max_workers=args.jobs) as pool:
        peel = Peel(args.peel, tmp)
        nrows, futures, checks = noise_runs(peel, cfg, log, pool)  # distances run while the rest goes on
        crows = crossings(peel, cfg, log)
        vrows = verdict_runs(peel, cfg, log)
        nrows = collect_distances(nrows, futures, cfg, log)
    runtime = time.perf_counter() - t0
    log(f"{peel.runs} peel runs, {peel.seconds:.1f} s in peel")
    if args.save_raw:
        pathlib.Path(args.save_raw).write_text(json.dumps({"crows": crows, "nrows": nrows, "vrows": vrows,
                                                           "checks": checks, "cfg": cfg, "cmd": cmd,
                                                           "runtime": runtime, "runs": peel.runs}))
    body = write_outputs(crows, nrows, vrows, checks, cfg, cmd, runtime, peel, results)
    print(body)
    print(f"results in {results}")
    if not args.quick and results == RESULTS:
        replace_doc_section("noise", body)


if __name__ == "__main__":
    main()

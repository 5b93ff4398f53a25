#!/usr/bin/env python3
"""Quality benchmark: peel against CGAL's optimal-transport reconstruction (OTR) and alpha shapes.

Inputs with ground truth: generated scenes (sampling density, outliers 20/40/60 % as in the
paper's figure 18, noise band width and noise level as in figures 20-21, figure-eights) and the
cubic Bezier curves of ../shared/benchmark-data/sampling2d/data/*.svg, sampled here at several
densities and noise levels. Every input runs through peel, OTR and the alpha shape, and every
result is scored with `peel evaluate --json`. The authors' figure inputs (no truth) only get
pictures. Writes bench/results/quality.{csv,md}, picture sheets bench/results/quality-*.svg and
refreshes the docs section between the bench:quality markers.

usage: python3 bench/quality.py [--quick] [--peel PATH] [--peers PATH] [--peel-args EXP=ARGS ...]
       python3 bench/quality.py --smoke [--peel PATH]     (the CTest check of peel evaluate)
"""

import argparse
import json
import math
import os
import pathlib
import random
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True  # no bench/__pycache__
sys.path.insert(0, str(pathlib.Path(__file__).parent))
from benchlib import replace_doc_section, write_rows_csv  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / "bench" / "results"
DATA = ROOT.parent / "shared" / "benchmark-data"
SVG_DIR = DATA / "sampling2d" / "data"
PEEL_INPUTS = DATA / "peeling_the_longest" / "Reconstruct" / "Input_Files"
CRAWL_INPUTS = DATA / "crawl_through_neighbors" / "Input_Files"
NOISE_INPUTS = DATA / "peeling_the_longest" / "Noise_Removal" / "Input_Files"
AUTHORS = [PEEL_INPUTS / f for f in ("Figure16.txt", "Figure10.txt", "Figure15.txt", "Figure14k.txt", "Figure17h.txt",
                                     "Figure18a.txt", "Figure18b.txt", "Figure18c.txt")] + \
          [NOISE_INPUTS / f for f in ("Figure20a.txt", "Figure20b.txt", "Figure20c.txt", "Figure21a.txt",
                                      "Figure21b.txt")] + [CRAWL_INPUTS / f for f in ("Fig1.txt", "Fig7.txt")]
# The authors' inputs with outliers, by the paper's captions (figures 14k-l, 15, the last row of 17, 18).
OUTLIER_INPUTS = {"Figure14k.txt", "Figure14l.txt", "Figure15.txt", "Figure17h.txt", "Figure18a.txt",
                  "Figure18b.txt", "Figure18c.txt"}
METHODS = ("peel", "otr", "alpha")
# The outlier experiment at scale runs peel alone (OTR takes minutes at 10^5 points, and the peers are
# tuned per input on the small scenes already).
AT_SCALE = "outliers at scale, peel --drop-chains"
SCALE_POINTS = 100000
OTR_KEEP = "0.5,0.35,0.25,0.15,0.1"
# Noise bands scored against the clean curve (peel generate --noise writes the noise-free points): band
# half-widths in sample spacings, densities, scenes. The targets of issue 19 cover bands 0.5-2.
CLEAN_BANDS = (0.5, 1.0, 2.0, 3.0)
CLEAN_POINTS = (2000, 6000)
CLEAN_SCENES = ("circles", "mixed")


# ---- running the tools -------------------------------------------------------------------

def run(cmd):
    """Runs cmd; returns (stdout, seconds). Exits with its stderr on failure."""
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"failed ({proc.returncode}): {' '.join(map(str, cmd))}\n{proc.stderr}")
    return proc.stdout, time.perf_counter() - t0


def peel_options(peel):
    """The options `peel reconstruct --help` lists."""
    out, _ = run([peel, "reconstruct", "--help"])
    return set(re.findall(r"--[a-z][a-z-]*", out))


def resolve_peel_args(wanted, available):
    """The wanted extra peel arguments that this peel has; the note says what was left out."""
    args, missing = [], []
    words = shlex.split(wanted)
    i = 0
    while i < len(words):
        opt = words[i]
        has_value = i + 1 < len(words) and not words[i + 1].startswith("--")
        if opt in available:
            args += words[i:i + 2] if has_value else [opt]
        else:
            missing.append(opt)
        i += 2 if has_value else 1
    note = " ".join(args) if args else "plain"
    if missing:
        note += f" ({', '.join(missing)} not in this peel)"
    return args, note


def evaluate(peel, xy, truth, result, clean=None):
    extra = ["--clean", clean] if clean else []
    out, _ = run([peel, "evaluate", "--points", xy, "--truth", truth, result, "--json"] + extra)
    return json.loads(out)


# ---- scenes --------------------------------------------------------------------------------

def read_xy(path):
    pts = []
    for line in pathlib.Path(path).read_text().replace("\r", "\n").splitlines():
        f = line.replace(",", " ").split()
        if len(f) >= 2:
            try:
                pts.append((float(f[0]), float(f[1])))
            except ValueError:
                pass  # a header line
    return pts


def read_edges(path):
    return [tuple(map(int, line.split()[:2])) for line in pathlib.Path(path).read_text().splitlines() if line.strip()]


def write_scene(prefix, pts, edges):
    with open(prefix + ".xy", "w") as f:
        f.writelines(f"{x!r} {y!r}\n" for x, y in pts)
    with open(prefix + ".edges", "w") as f:
        f.writelines(f"{min(a, b)} {max(a, b)}\n" for a, b in sorted(edges))


SVG_TOKEN = re.compile(r"[MmLlHhVvCcSsZz]|[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def svg_subpaths(d):
    """Parses an SVG path (M L H V C S Z, absolute and relative) into subpaths of cubic pieces."""
    tokens = SVG_TOKEN.findall(d)
    subpaths, pieces, closed = [], [], False
    cur = start = (0.0, 0.0)
    last_ctrl, cmd, i = None, None, 0

    def num():
        nonlocal i
        i += 1
        return float(tokens[i - 1])

    def flush():
        if pieces:
            subpaths.append((pieces[:], closed))

    while i < len(tokens):
        if tokens[i].isalpha():
            cmd = tokens[i]
            i += 1
            if cmd in "Zz":
                if math.dist(cur, start) > 0:
                    pieces.append((cur, cur, start, start))
                closed = True
                flush()
                pieces, closed, cur = [], False, start
                continue
        rel = cmd.islower()
        ox, oy = cur if rel else (0.0, 0.0)
        c = cmd.upper()
        if c == "M":
            flush()
            pieces, closed = [], False
            cur = start = (ox + num(), oy + num())
            cmd = "l" if rel else "L"  # further pairs are line-tos
        elif c in "LHV":
            x = ox + num() if c == "L" else ((cur[0] if rel else 0.0) + num() if c == "H" else cur[0])
            y = oy + num() if c == "L" else ((cur[1] if rel else 0.0) + num() if c == "V" else cur[1])
            pieces.append((cur, cur, (x, y), (x, y)))
            cur, last_ctrl = (x, y), None
        elif c == "C":
            p1 = (ox + num(), oy + num())
            p2 = (ox + num(), oy + num())
            p3 = (ox + num(), oy + num())
            pieces.append((cur, p1, p2, p3))
            cur, last_ctrl = p3, p2
        elif c == "S":
            p1 = (2 * cur[0] - last_ctrl[0], 2 * cur[1] - last_ctrl[1]) if last_ctrl else cur
            p2 = (ox + num(), oy + num())
            p3 = (ox + num(), oy + num())
            pieces.append((cur, p1, p2, p3))
            cur, last_ctrl = p3, p2
        else:
            raise ValueError(f"unsupported SVG path command {cmd}")
    flush()
    return subpaths


def bezier(p, t):
    u = 1 - t
    return tuple(u ** 3 * p[0][k] + 3 * u * u * t * p[1][k] + 3 * u * t * t * p[2][k] + t ** 3 * p[3][k] for k in (0, 1))


def dense_polyline(pieces, steps=48):
    pts = [pieces[0][0]]
    for p in pieces:
        pts += [bezier(p, j / steps) for j in range(1, steps + 1)]
    return pts


def resample(poly, spacing, closed):
    """Points every `spacing` of arc length along poly (ends included for open curves)."""
    cum = [0.0]
    for a, b in zip(poly, poly[1:]):
        cum.append(cum[-1] + math.dist(a, b))
    total = cum[-1]
    n = max(3 if closed else 2, round(total / spacing) + (0 if closed else 1))
    step = total / (n if closed else n - 1)
    out, j = [], 0
    for k in range(n):
        s = k * step
        while j + 1 < len(cum) - 1 and cum[j + 1] < s:
            j += 1
        seg = cum[j + 1] - cum[j]
        t = (s - cum[j]) / seg if seg > 0 else 0.0
        out.append((poly[j][0] + t * (poly[j + 1][0] - poly[j][0]), poly[j][1] + t * (poly[j + 1][1] - poly[j][1])))
    return out


def svg_scene(svg, points, noise, seed):
    """Samples every path of an SVG to about `points` points with a uniform noise disc of radius
    noise x spacing; open-curve ends within half a spacing of an earlier sample share it."""
    text = pathlib.Path(svg).read_text()
    polys = []
    for d in re.findall(r'\sd="([^"]*)"', text):
        for pieces, closed in svg_subpaths(d):
            polys.append((dense_polyline(pieces), closed))
    total = sum(sum(math.dist(a, b) for a, b in zip(p, p[1:])) for p, _ in polys)
    spacing = total / points
    rng = random.Random(seed)
    pts, edges = [], []
    for poly, closed in sorted(polys, key=lambda pc: not pc[1]):
        samples = resample(poly, spacing, closed)
        ids = []
        for k, (x, y) in enumerate(samples):
            end = not closed and k in (0, len(samples) - 1)
            near = min(range(len(pts)), key=lambda i: math.dist(pts[i], (x, y)), default=None) if end else None
            if near is not None and math.dist(pts[near], (x, y)) < 0.5 * spacing:
                ids.append(near)
                continue
            r, a = noise * spacing * math.sqrt(rng.random()), rng.uniform(0, 2 * math.pi)
            pts.append((x + r * math.cos(a), -(y + r * math.sin(a))))  # SVG y points down
            ids.append(len(pts) - 1)
        pairs = list(zip(ids, ids[1:])) + ([(ids[-1], ids[0])] if closed else [])
        edges += [(a, b) for a, b in pairs if a != b]
    return pts, sorted(set((min(a, b), max(a, b)) for a, b in edges))


# ---- experiments ---------------------------------------------------------------------------

def experiments(quick):
    """(experiment, level, scene label, how to make it, extra peel arguments) for every input with truth."""
    gen = []
    for n in ((600, 2400) if quick else (500, 1000, 2000, 4000)):
        gen.append(("generated density", f"n={n}", f"mixed n={n}", ("generate", "mixed", n, 0.0, 0.0, 1), ""))
    for f in ((0.4,) if quick else (0.2, 0.4, 0.6)):
        for seed in ((1,) if quick else (1, 2)):
            n = round(1500 / (1 - f))
            gen.append(("outliers", f"{round(f * 100)}%", f"mixed {round(f * 100)}% outliers seed {seed}",
                        ("generate", "mixed", n, 0.0, f, seed), ""))
            gen.append(("outliers, peel --drop-chains", f"{round(f * 100)}%",
                        f"mixed {round(f * 100)}% outliers seed {seed} (chains dropped)",
                        ("generate", "mixed", n, 0.0, f, seed), "--drop-chains"))
    for f in (() if quick else (0.2, 0.4, 0.6)):
        gen.append((AT_SCALE, f"{round(f * 100)}%", f"mixed {round(f * 100)}% outliers, {SCALE_POINTS} curve points",
                    ("generate", "mixed", round(SCALE_POINTS / (1 - f)), 0.0, f, 3), "--drop-chains"))
    for band in ((1.0,) if quick else (0.5, 1.0, 2.0, 3.0)):
        gen.append(("noise band", f"band {band}", f"circles band {band}", ("generate", "circles", 2000, band, 0.0, 1),
                    "--mu auto"))
        gen.append(("noise band, plain peel", f"band {band}", f"circles band {band} (plain)",
                    ("generate", "circles", 2000, band, 0.0, 1), ""))
        gen.append(("noise band, peel --jump-ratio 6", f"band {band}", f"circles band {band} (jumps dropped)",
                    ("generate", "circles", 2000, band, 0.0, 1), "--jump-ratio 6"))
    for mult in (() if quick else (1, 2, 4)):
        gen.append(("noise level", f"{mult}x points", f"circles band 2, {1000 * mult} points",
                    ("generate", "circles", 1000 * mult, 2.0, 0.0, 1), "--mu auto"))
        gen.append(("noise level, peel --jump-ratio 6", f"{mult}x points",
                    f"circles band 2, {1000 * mult} points (jumps dropped)",
                    ("generate", "circles", 1000 * mult, 2.0, 0.0, 1), "--jump-ratio 6"))
    for n in ((2000,) if quick else (1000, 3000)):
        gen.append(("figure-eight", f"n={n}", f"figure8 n={n}", ("generate", "figure8", n, 0.0, 0.0, 1), "--theta auto"))
    # The parameter-free candidate: peel --auto beside the experiments it must not lose (clean) and win (noise,
    # outliers, crossings) on.
    for n in ((600,) if quick else (1000, 4000)):
        gen.append(("peel --auto, clean", f"n={n}", f"mixed n={n} (auto)", ("generate", "mixed", n, 0.0, 0.0, 1),
                    "--auto"))
    for f in ((0.4,) if quick else (0.2, 0.4, 0.6)):
        n = round(1500 / (1 - f))
        gen.append(("peel --auto, outliers", f"{round(f * 100)}%", f"mixed {round(f * 100)}% outliers seed 1 (auto)",
                    ("generate", "mixed", n, 0.0, f, 1), "--auto"))
    for band in ((1.0,) if quick else (0.5, 1.0, 2.0, 3.0)):
        gen.append(("peel --auto, noise band", f"band {band}", f"circles band {band} (auto)",
                    ("generate", "circles", 2000, band, 0.0, 1), "--auto"))
    for n in ((2000,) if quick else (1000, 3000)):
        gen.append(("peel --auto, figure-eight", f"n={n}", f"figure8 n={n} (auto)", ("generate", "figure8", n, 0.0, 0.0, 1),
                    "--auto"))
    svgs = sorted(SVG_DIR.glob("*.svg")) if SVG_DIR.is_dir() else []
    if quick:
        svgs = [s for s in svgs if s.stem in ("simple", "Fishi", "f2")]
    for n in ((300, 1200) if quick else (200, 400, 800, 1600)):
        for svg in svgs:
            gen.append(("sampling2d density", f"n={n}", f"{svg.stem} n={n}", ("svg", str(svg), n, 0.0, 0.0, 1), ""))
            gen.append(("peel --auto, sampling2d density", f"n={n}", f"{svg.stem} n={n} (auto)",
                        ("svg", str(svg), n, 0.0, 0.0, 1), "--auto"))
    for noise in ((0.5,) if quick else (0.25, 0.5, 1.0)):
        for svg in svgs:
            gen.append(("sampling2d noise", f"noise {noise}", f"{svg.stem} n=1200 noise {noise}",
                        ("svg", str(svg), 1200, noise, 0.0, 1), "--mu auto"))
            gen.append(("sampling2d noise, plain peel", f"noise {noise}", f"{svg.stem} n=1200 noise {noise} (plain)",
                        ("svg", str(svg), 1200, noise, 0.0, 1), ""))
            gen.append(("sampling2d noise, peel --jump-ratio 6", f"noise {noise}",
                        f"{svg.stem} n=1200 noise {noise} (jumps dropped)", ("svg", str(svg), 1200, noise, 0.0, 1),
                        "--jump-ratio 6"))
    return gen


def make_input(tmp, index, how):
    prefix = os.path.join(tmp, f"in{index}")
    if how[0] == "generate":
        _, kind, n, noise, outliers, seed = how
        run([ARGS.peel, "generate", kind, "--points", str(n), "--noise", str(noise), "--outliers", str(outliers),
             "--seed", str(seed), "-o", prefix, "-q"])
    else:
        _, svg, n, noise, _, seed = how
        write_scene(prefix, *svg_scene(svg, n, noise, seed))
    return prefix


def run_methods(prefix, peel_args, truth, peers=True):
    """Runs peel, OTR and the alpha shape (peers) on prefix.xy; returns {method: (edges path, seconds, params)}."""
    out = {}
    _, secs = run([ARGS.peel, "reconstruct", prefix + ".xy", "-o", prefix + ".peel.edges", "-q"] + peel_args)
    out["peel"] = (prefix + ".peel.edges", secs, "")
    for m in (("otr", "alpha") if peers else ()):
        cmd = [ARGS.peers, m, prefix + ".xy", "-o", f"{prefix}.{m}.edges"]
        if m == "otr":
            cmd += ["--keep", OTR_KEEP if truth else "0.2"]
        if truth:
            cmd += ["--truth", prefix + ".edges"]
        line, secs = run(cmd)
        params = json.loads(line)
        for k in ("method", "edges", "seconds"):
            params.pop(k)
        out[m] = (f"{prefix}.{m}.edges", secs, " ".join(f"{k}={v}" for k, v in params.items()))
    return out


def row_of(exp, level, label, n, method, secs, params, note, e):
    med = e["distance"]["median_truth_edge"] or 1.0
    rel = lambda v: None if v is None else round(v / med, 4)  # noqa: E731
    t, r = e["topology"]["truth"], e["topology"]["result"]
    row = {"experiment": exp, "level": level, "scene": label, "points": n, "method": method, "seconds": round(secs, 3),
           "params": params, "peel_args": note if method == "peel" else "",
           "precision": round(e["edges"]["precision"], 4), "recall": round(e["edges"]["recall"], 4),
           "f1": round(e["edges"]["f1"], 4), "hausdorff_rel": rel(e["distance"]["hausdorff"]),
           "rms_rel": rel(e["distance"]["rms"]),
           "result_to_truth_rms_rel": rel(e["distance"]["result_to_truth"]["rms"]),
           "truth_to_result_rms_rel": rel(e["distance"]["truth_to_result"]["rms"]),
           "hausdorff": e["distance"]["hausdorff"], "rms": e["distance"]["rms"], "median_truth_edge": med}
    for k in ("components", "closed", "open", "holes", "junctions", "crossings"):
        row[f"truth_{k}"], row[f"found_{k}"] = t[k], r[k]
    return row


def sweep(tmp, available):
    rows, pictures = [], {}
    for index, (exp, level, label, how, default_args) in enumerate(experiments(ARGS.quick)):
        args, note = resolve_peel_args(ARGS.extra.get(exp, default_args), available)
        prefix = make_input(tmp, index, how)
        n = len(read_xy(prefix + ".xy"))
        results = run_methods(prefix, args, True, peers=exp != AT_SCALE)
        for method, (edges, secs, params) in results.items():
            e = evaluate(ARGS.peel, prefix + ".xy", prefix + ".edges", edges)
            rows.append(row_of(exp, level, label, n, method, secs, params, note, e))
        print(f"{exp:>18} | {label:<34} | " + " | ".join(
            f"{r['method']} F1 {r['f1']:.3f} RMS {r['rms_rel']}" for r in rows[-len(results):]), flush=True)
        if exp == AT_SCALE:
            continue  # too many points for a picture
        if exp not in pictures or label in PICTURE_LABELS:
            pictures[exp] = (label, prefix, {m: v[0] for m, v in results.items()})
    return rows, pictures


def clean_experiments(quick):
    """(scene, points, band) of the noise bands scored against the clean curve."""
    for scene in (CLEAN_SCENES[:1] if quick else CLEAN_SCENES):
        for n in (CLEAN_POINTS[:1] if quick else CLEAN_POINTS):
            for band in ((1.0,) if quick else CLEAN_BANDS):
                yield scene, n, band


def clean_row(scene, n, band, method, secs, params, e):
    """One noise-band result against the clean curve; distances in units of the band's half-width h."""
    h = e["rings"]["band"] or 1.0
    t, r = e["topology"]["truth"], e["topology"]["result"]
    return {"scene": scene, "points": n, "band": band, "method": method, "seconds": round(secs, 3), "params": params,
            "rings": e["rings"]["rings"], "recovered": e["rings"]["recovered"], "fragments": e["rings"]["fragments"],
            "hausdorff_h": None if e["distance"]["hausdorff"] is None else round(e["distance"]["hausdorff"] / h, 4),
            "rms_h": None if e["distance"]["rms"] is None else round(e["distance"]["rms"] / h, 4),
            "h": h, "truth_closed": t["closed"], "found_closed": r["closed"]}


def clean_sweep(tmp, available):
    """Noise bands: peel --mu auto (its refined curves, read from its .csv), OTR and the alpha shape (tuned against
    the noisy truth), all scored by peel evaluate --clean against the noise-free curve."""
    rows = []
    args, _ = resolve_peel_args("--mu auto", available)
    for k, (scene, n, band) in enumerate(clean_experiments(ARGS.quick)):
        prefix = make_input(tmp, f"clean{k}", ("generate", scene, n, band, 0.0, 1))
        results = run_methods(prefix, args, True)
        _, secs = run([ARGS.peel, "reconstruct", prefix + ".xy", "-o", prefix + ".peel.csv", "-q"] + args)
        results["peel"] = (prefix + ".peel.csv", secs, " ".join(args))
        for method, (result, secs, params) in results.items():
            e = evaluate(ARGS.peel, prefix + ".xy", prefix + ".edges", result, clean=prefix + ".clean.xy")
            rows.append(clean_row(scene, n, band, method, secs, params, e))
        print(f"{'clean noise band':>18} | {scene} n={n} band {band:<5} | " + " | ".join(
            f"{r['method']} rings {r['recovered']}/{r['rings']} frag {r['fragments']} H/h {r['hausdorff_h']}"
            for r in rows[-len(results):]), flush=True)
    return rows


def grouped(rows, key):
    """(group, {method: its rows}) for each distinct key(row), in the order groups first appear."""
    for k in dict.fromkeys(key(r) for r in rows):
        yield k, {m: [r for r in rows if key(r) == k and r["method"] == m] for m in METHODS}


def per_method(by, how):
    """how(rows) for peel, OTR and the alpha shape, joined by slashes ("—" where a method has none)."""
    return " / ".join(how(by[m]) if by[m] else "—" for m in METHODS)


def clean_table(rows):
    """Per band and density: rings recovered, fragments per ring, median Hausdorff and RMS in h, per method."""
    lines = ["| band ± (spacings) | points | inputs | rings recovered peel / OTR / α | fragments per ring "
             "peel / OTR / α | median Hausdorff / h peel / OTR / α | median RMS / h peel / OTR / α |",
             "|---:|---:|---:|---|---|---|---|"]
    for (band, n), by in grouped(rows, lambda r: (r["band"], r["points"])):
        over = lambda how: per_method(by, how)  # noqa: E731
        rings = over(lambda rs: f"{100 * sum(r['recovered'] for r in rs) / max(1, sum(r['rings'] for r in rs)):.0f} %")
        frag = over(lambda rs: fmt(sum(r["fragments"] for r in rs) / max(1, sum(r["rings"] for r in rs)), 2))
        hd = over(lambda rs: fmt(median(r["hausdorff_h"] for r in rs), 2))
        rms = over(lambda rs: fmt(median(r["rms_h"] for r in rs), 3))
        lines.append(f"| {band:g} | {n} | {len(by['peel'])} | {rings} | {frag} | {hd} | {rms} |")
    return "\n".join(lines)


PICTURE_LABELS = {"mixed n=1000", "mixed 40% outliers seed 1", "circles band 2.0", "figure8 n=1000", "Frog2 n=800",
                  "Croco n=1200 noise 0.5", "mixed n=600", "circles band 1.0", "figure8 n=2000", "Fishi n=300",
                  "f2 n=1200 noise 0.5"}


def author_args(path):
    """The peel arguments for one of the authors' inputs: --mu auto on the noise figures, --theta auto else."""
    return "--mu auto" if "Noise" in str(path) else "--theta auto"


def run_drop_chains(prefix, args, available):
    """peel with --drop-chains added to args on prefix.xy; returns the edges path (None without the option)."""
    extra, _ = resolve_peel_args("--drop-chains", available)
    if not extra:
        return None
    out = prefix + ".peel-dc.edges"
    run([ARGS.peel, "reconstruct", prefix + ".xy", "-o", out, "-q"] + args + extra)
    return out


def authors(tmp, available):
    """Pictures of the authors' figure inputs (no truth): peel, OTR (keep 0.2), alpha (optimal alpha), and
    peel --drop-chains on the inputs with outliers."""
    rows = []
    for k, path in enumerate(p for p in AUTHORS if p.exists()):
        prefix = os.path.join(tmp, f"authors{k}")
        write_scene(prefix, read_xy(path), [])
        args, _ = resolve_peel_args(author_args(path), available)
        results = run_methods(prefix, args, False)
        edges = {m: v[0] for m, v in results.items()}
        if path.name in OUTLIER_INPUTS:
            edges["peel-dc"] = run_drop_chains(prefix, args, available)
        rows.append((f"{path.parent.parent.name}/{path.name}", prefix, edges))
        if ARGS.quick and k >= 2:
            break
    return rows


def all_authors(tmp, available):
    """peel on every one of the authors' public inputs (the Peel and Crawl folders): (label, prefix, edges) with
    the --drop-chains result too where the input has outliers or the filter changes the output."""
    files = [p for folder in (PEEL_INPUTS, NOISE_INPUTS, CRAWL_INPUTS) if folder.is_dir()
             for p in sorted(folder.glob("*.txt"), key=lambda f: (len(f.stem), f.stem))]
    rows = []
    for k, path in enumerate(files):
        pts = read_xy(path)
        if len(pts) < 3:
            continue
        prefix = os.path.join(tmp, f"all{k}")
        write_scene(prefix, pts, [])
        args, note = resolve_peel_args(author_args(path), available)
        run([ARGS.peel, "reconstruct", prefix + ".xy", "-o", prefix + ".peel.edges", "-q"] + args)
        edges = {"peel": prefix + ".peel.edges"}
        dc = run_drop_chains(prefix, args, available)
        changed = dc and pathlib.Path(dc).read_text() != pathlib.Path(edges["peel"]).read_text()
        if dc and (path.name in OUTLIER_INPUTS and path.parent == PEEL_INPUTS or changed):
            edges["peel-dc"] = dc
        folder = {CRAWL_INPUTS: "crawl", NOISE_INPUTS: "peel-noise"}.get(path.parent, "peel")
        rows.append((f"{folder}/{path.stem} {note}", prefix, edges))
    return rows


# ---- pictures --------------------------------------------------------------------------------

def chains(edges):
    """Splits an edge list into polylines (vertex id lists)."""
    adj = {}
    for a, b in edges:
        adj.setdefault(a, []).append(b)
        adj.setdefault(b, []).append(a)
    used, out = set(), []

    def walk(v, w):
        line = [v]
        while True:
            used.add((min(v, w), max(v, w)))
            line.append(w)
            if len(adj[w]) != 2:
                return line
            nxt = [u for u in adj[w] if (min(w, u), max(w, u)) not in used]
            if not nxt:
                return line
            v, w = w, nxt[0]

    for v in adj:
        if len(adj[v]) != 2:
            for w in adj[v]:
                if (min(v, w), max(v, w)) not in used:
                    out.append(walk(v, w))
    for a, b in edges:
        if (min(a, b), max(a, b)) not in used:
            out.append(walk(a, b))
    return out


def panel(pts, edges, x0, y0, size, colour, show_points):
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    lo_x, lo_y = min(xs), min(ys)
    span = max(max(xs) - lo_x, max(ys) - lo_y) or 1.0
    f = lambda i: (f"{x0 + 6 + (pts[i][0] - lo_x) / span * (size - 12):.1f}",  # noqa: E731
                   f"{y0 + size - 6 - (pts[i][1] - lo_y) / span * (size - 12):.1f}")
    out = [f'<rect x="{x0}" y="{y0}" width="{size}" height="{size}" fill="none" stroke="#ccc"/>']
    if show_points:
        step = max(1, len(pts) // 900)  # subsampled: the sheets stay small
        dots = "".join("M{} {}h1v1h-1z".format(*f(i)) for i in range(0, len(pts), step))
        out.append(f'<path d="{dots}" fill="#333"/>')
    else:
        d = "".join("M" + "L".join(" ".join(f(i)) for i in line) for line in chains(edges))
        out.append(f'<path d="{d}" fill="none" stroke="{colour}" stroke-width="1"/>')
    return out


def sheet(path, title, rows):
    """rows: (label, prefix, {method: edges path}); columns input | peel | OTR | alpha shape, and
    peel --drop-chains where a row has it."""
    size, head = 230, 40
    columns = (("peel", "#1f4e9c"), ("otr", "#2a9d4b"), ("alpha", "#d9711c"), ("peel-dc", "#6a3d9a"))
    heads = ["input (subsampled)", "peel", "OTR (CGAL)", "alpha shape (CGAL)", "peel --drop-chains"]
    ncols = 5 if any(edges.get("peel-dc") for _, _, edges in rows) else 4
    w, h = ncols * (size + 10) + 10, head + len(rows) * (size + 22)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
           f'<rect width="{w}" height="{h}" fill="white"/>', f'<text x="10" y="18" font-size="15">{title}</text>']
    for c, name in enumerate(heads[:ncols]):
        out.append(f'<text x="{10 + c * (size + 10) + size / 2}" y="34" text-anchor="middle">{name}</text>')
    for r, (label, prefix, edges) in enumerate(rows):
        y = head + r * (size + 22)
        pts = read_xy(prefix + ".xy")
        out.append(f'<text x="10" y="{y + 13}">{label}</text>')
        out += panel(pts, [], 10, y + 18, size, "", True)
        for c, (m, colour) in enumerate(columns[:ncols - 1]):
            if edges.get(m):
                out += panel(pts, read_edges(edges[m]), 10 + (c + 1) * (size + 10), y + 18, size, colour, False)
    out.append("</svg>")
    pathlib.Path(path).write_text("\n".join(out) + "\n")
    to_png(path)


def grid_sheet(path, title, rows, per_row=8):
    """A compact sheet of peel panels, per_row to a line: each input's peel result, and its
    --drop-chains result (purple) in the next panel where the row has one."""
    size, head = 150, 30
    panels = [(label, prefix, m, edges[m]) for label, prefix, edges in rows for m in ("peel", "peel-dc") if m in edges]
    lines = (len(panels) + per_row - 1) // per_row
    w, h = per_row * (size + 8) + 8, head + lines * (size + 20)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="10">',
           f'<rect width="{w}" height="{h}" fill="white"/>', f'<text x="8" y="18" font-size="14">{title}</text>']
    for k, (label, prefix, m, edges) in enumerate(panels):
        x, y = 8 + (k % per_row) * (size + 8), head + (k // per_row) * (size + 20)
        name = label.split(" ")[0] + (" --drop-chains" if m == "peel-dc" else "")
        out.append(f'<text x="{x}" y="{y + 11}">{name}</text>')
        out += panel(read_xy(prefix + ".xy"), read_edges(edges), x, y + 14, size,
                     "#6a3d9a" if m == "peel-dc" else "#1f4e9c", False)
    out.append("</svg>")
    pathlib.Path(path).write_text("\n".join(out) + "\n")
    to_png(path)


def to_png(svg):
    """Writes a PNG beside the SVG with rsvg-convert; says so when the tool is missing."""
    tool = shutil.which("rsvg-convert")
    if not tool:
        print(f"note: rsvg-convert not found, no PNG for {svg}", flush=True)
        return
    run([tool, "-b", "white", "-o", str(svg)[:-4] + ".png", str(svg)])


# ---- tables ----------------------------------------------------------------------------------

def fmt(v, digits=3):
    if v is None:
        return "inf"
    return f"{v:.{digits}f}"


def detail_table(rows):
    lines = ["| experiment | scene | points | method | peel args / parameters | precision | recall | F1 | "
             "Hausdorff | RMS | closed true/found | open true/found | holes true/found | junctions true/found | "
             "crossings true/found | s |",
             "|---|---|---:|---|---|---:|---:|---:|---:|---:|---|---|---|---|---|---:|"]
    for r in rows:
        lines.append(
            f"| {r['experiment']} | {r['scene']} | {r['points']} | {r['method']} | "
            f"{r['peel_args'] if r['method'] == 'peel' else r['params']} | {fmt(r['precision'])} | "
            f"{fmt(r['recall'])} | {fmt(r['f1'])} | {fmt(r['hausdorff_rel'], 2)} | {fmt(r['rms_rel'], 3)} | "
            + " | ".join(f"{r['truth_' + k]}/{r['found_' + k]}" for k in ("closed", "open", "holes", "junctions",
                                                                           "crossings"))
            + f" | {r['seconds']:.2f} |")
    return "\n".join(lines)


def median(vals):
    vals = sorted(math.inf if v is None else v for v in vals)
    m = len(vals) // 2
    return vals[m] if len(vals) % 2 else (vals[m - 1] + vals[m]) / 2


def summary_table(rows):
    lines = ["| experiment | level | inputs | peel args | mean F1 peel / OTR / α | peel precision / recall (min-max) | "
             "median RMS peel / OTR / α | median Hausdorff peel / OTR / α | closed-curve count right, peel / OTR / α |",
             "|---|---|---:|---|---|---|---|---|---|"]
    for (exp, level), by in grouped(rows, lambda r: (r["experiment"], r["level"])):
        note = "; ".join(sorted({r["peel_args"] for r in by["peel"]}))
        over = lambda how: per_method(by, how)  # noqa: E731
        f1 = over(lambda rs: fmt(sum(r["f1"] for r in rs) / len(rs)))
        span = lambda k: fmt(min(r[k] for r in by["peel"]), 4) + (  # noqa: E731
            "" if len(by["peel"]) < 2 else "-" + fmt(max(r[k] for r in by["peel"]), 4))
        pr = f"{span('precision')} / {span('recall')}"
        rms = over(lambda rs: fmt(median(r["rms_rel"] for r in rs), 3))
        hd = over(lambda rs: fmt(median(r["hausdorff_rel"] for r in rs), 2))
        ok = over(lambda rs: str(sum(r["found_closed"] == r["truth_closed"] for r in rs)))
        lines.append(f"| {exp} | {level} | {len(by['peel'])} | {note} | {f1} | {pr} | {rms} | {hd} | "
                     f"{ok} of {len(by['peel'])} |")
    return "\n".join(lines)


def write_outputs(rows, cmd):
    RESULTS.mkdir(parents=True, exist_ok=True)
    write_rows_csv(RESULTS / "quality.csv", rows)
    legend = (f"`{cmd}`. Distances are in units of the median truth edge length (the sample spacing); "
              "F1 is the mean edge F1 (edges as unordered id pairs). OTR output vertices are relocated "
              "points snapped to the nearest input id, so OTR edges rarely equal truth edges: compare it on "
              "the distances. OTR's vertex budget (fraction of the input kept) and the alpha shape's alpha "
              "and mode are tuned against the truth per input (an oracle advantage peel does not get); "
              "peel runs with the arguments shown, untuned. Truth: `peel generate`'s curves; for sampling2d, "
              "every SVG path sampled at uniform arc length (open-path ends within half a spacing of an earlier "
              "sample share it), noise a uniform disc of radius noise x spacing. With noise the truth is the "
              "polyline through the noisy samples, which favours interpolating methods over smoothing ones (OTR). "
              "OTR picks collapses from random samples seeded by CGAL from the clock: its numbers vary a little "
              f"from run to run; peel and the alpha shape are deterministic. The rows \"{AT_SCALE}\" run peel alone "
              f"(— for the peers) on `mixed` scenes of {SCALE_POINTS} curve points, where outliers lie within a "
              "spacing of the curves far more often than among the 1500 curve points of the rows above.")
    summary = summary_table(rows)
    md = ["# Quality benchmark", "", legend, "", "## Summary", "", summary, "", "## Every input", "",
          detail_table(rows), "", "Pictures (SVG, and PNG beside each when rsvg-convert is there): "
          "`quality-synthetic.svg` (inputs with truth), `quality-authors.svg` (the authors' figure inputs, no "
          "truth: OTR keeps 20 % of the vertices, the alpha shape uses find_optimal_alpha(1); peel --drop-chains "
          "on the inputs with outliers), `quality-authors-all.svg` (peel on every input of the Peel and Crawl "
          "folders, with --drop-chains on the inputs with outliers and wherever it changes the output)."]
    (RESULTS / "quality.md").write_text("\n".join(md) + "\n")
    return legend, summary


def write_clean_outputs(rows, cmd):
    """bench/results/quality_noise.{csv,md}; returns the docs text (legend and table)."""
    write_rows_csv(RESULTS / "quality_noise.csv", rows)
    text = (f"`{cmd}`: closed curves in a noise band of half-width h (`peel generate --noise`, in sample spacings; "
            "uniform across the band), scored by `peel evaluate --clean` against the noise-free curve. A ring is "
            "recovered when exactly one closed output curve follows it (8 of its vertices nearest that ring, within "
            "h + 2 spacings, its length 0.5-2x the ring's); fragments are open output curves. Distances are "
            "two-sided, in units of h. peel runs `--mu auto` and is scored on its refined curves (its .csv); OTR and "
            "the alpha shape are tuned per input against the noisy truth polyline (an oracle advantage). Targets "
            "(bands 0.5-2): 97 % of the rings, at most 3 % fragments, median Hausdorff at most 0.5 h.\n\n"
            + clean_table(rows))
    (RESULTS / "quality_noise.md").write_text("# Noise bands against the clean curve\n\n" + text + "\n")
    return text


# ---- the CTest smoke check -----------------------------------------------------------------

def smoke():
    """peel evaluate on a tiny generated scene: the truth scores 1/1/0, one edge less scores (n-1)/n;
    and the SVG path parser on hand-made paths."""
    with tempfile.TemporaryDirectory() as tmp:
        prefix = os.path.join(tmp, "smoke")
        run([ARGS.peel, "generate", "nested", "--points", "300", "--seed", "5", "-o", prefix, "-q"])
        truth = read_edges(prefix + ".edges")
        e = evaluate(ARGS.peel, prefix + ".xy", prefix + ".edges", prefix + ".edges")
        checks = [(e["edges"]["precision"], 1.0), (e["edges"]["recall"], 1.0), (e["edges"]["f1"], 1.0),
                  (e["distance"]["hausdorff"], 0.0), (e["distance"]["rms"], 0.0),
                  (e["topology"]["result"]["closed"], e["topology"]["truth"]["closed"])]
        write_scene(prefix + ".minus1", read_xy(prefix + ".xy"), truth[1:])
        e1 = evaluate(ARGS.peel, prefix + ".xy", prefix + ".edges", prefix + ".minus1.edges")
        checks += [(e1["edges"]["recall"], (len(truth) - 1) / len(truth)), (e1["edges"]["precision"], 1.0),
                   (e1["edges"]["matched"], len(truth) - 1),
                   (e1["topology"]["result"]["open"], e1["topology"]["truth"]["open"] + 1)]
        square = svg_subpaths("M 0,0 L 10,0 10,10 Z")  # implicit line-to after L, closing piece from Z
        rel = svg_subpaths("m 1,1 h 2 v 2 c 0,1 1,1 1,0")
        checks += [(len(square), 1), (square[0][1], True), (len(square[0][0]), 3), (square[0][0][-1][3], (0.0, 0.0)),
                   (rel[0][1], False), (rel[0][0][1][3], (3.0, 3.0)), (rel[0][0][2][3], (4.0, 3.0)),
                   (len(resample([(0.0, 0.0), (4.0, 0.0)], 1.0, False)), 5)]
        bad = [(i, got, want) for i, (got, want) in enumerate(checks) if got != want]
        if bad:
            sys.exit(f"quality smoke check failed (index, got, want): {bad}")
        print(f"quality smoke check: ok ({len(checks)} checks, {len(truth)} truth edges)")


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="a reduced sweep (about a minute)")
    ap.add_argument("--smoke", action="store_true", help="only check peel evaluate on a tiny scene")
    ap.add_argument("--peel", default=str(ROOT / "build" / "bin" / "peel"))
    ap.add_argument("--peers", default=str(ROOT / "build" / "bin" / "peel_peers"))
    ap.add_argument("--peel-args", action="append", default=[], metavar="EXPERIMENT=ARGS",
                    help="extra peel reconstruct arguments for one experiment, e.g. 'noise band=--mu 4x'")
    ARGS = ap.parse_args()
    ARGS.extra = dict(a.split("=", 1) for a in ARGS.peel_args)
    if ARGS.smoke:
        return smoke()
    available = peel_options(ARGS.peel)
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        clean_rows = clean_sweep(tmp, available)
        rows, pictures = sweep(tmp, available)
        sheet(RESULTS / "quality-synthetic.svg", "inputs with ground truth: input | peel | OTR | alpha shape",
              list(pictures.values()))
        sheet(RESULTS / "quality-authors.svg", "the authors' figure inputs (no truth)", authors(tmp, available))
        if not ARGS.quick:
            grid_sheet(RESULTS / "quality-authors-all.svg", "peel on every input of the Peel and Crawl folders "
                       "(blue; purple: --drop-chains, on the inputs with outliers and where it changes the output)",
                       all_authors(tmp, available))
    cmd = "python3 bench/quality.py" + (" --quick" if ARGS.quick else "") + \
          "".join(f" --peel-args {shlex.quote(a)}" for a in ARGS.peel_args)
    legend, summary = write_outputs(rows, cmd)
    noise = write_clean_outputs(clean_rows, cmd)
    print(summary)
    print(noise)
    print(f"{len(rows) + len(clean_rows)} results in {time.perf_counter() - t0:.0f} s")
    if not ARGS.quick:
        replace_doc_section("quality", f"{legend}\n\n{summary}")
        replace_doc_section("quality_noise", noise)


ARGS = None

if __name__ == "__main__":
    main()

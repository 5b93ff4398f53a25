#!/usr/bin/env python3
"""The outlier-chain verdict of `peel --auto` on the quality bench's inputs with and without outliers.

`--auto` runs the chain filter only where the first pass shows outlier chains: the curves the filter
would drop (fewer than 8 vertices, or a mean turn over 0.5 rad) have a median edge at least 3 times
(kOutlierEdgeRatio) the median edge of the curves it keeps. This bench runs `peel reconstruct --auto
--report` on generated scenes (clean, 20-60 % outliers, noise bands, figure-eights) and on the
sampling2d drawings at 200-800 points (clean, sampled as bench/quality.py samples them), and reads
the report's outlier_edge_ratio and outlier_chains. Writes bench/results/outlier_verdict.{csv,md,svg}
and, into the default results folder, the table between the bench:outlier_verdict markers.

usage: python3 bench/outlier_verdict.py [--results DIR] [--peel PATH]
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True
sys.path.insert(0, str(pathlib.Path(__file__).parent))
from benchlib import replace_doc_section, write_rows_csv  # noqa: E402
from quality import SVG_DIR, svg_scene, write_scene  # noqa: E402
from svgplot import bar_plot_svg  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
THRESHOLD = 3.0  # kOutlierEdgeRatio in engine/curves/chains.hpp
# (group, has outliers, generate arguments)
GENERATED = [("mixed, clean", False, ["mixed", "--points", "4000"]),
             ("mixed, 20 % outliers", True, ["mixed", "--points", "2000", "--outliers", "0.2"]),
             ("mixed, 40 % outliers", True, ["mixed", "--points", "2000", "--outliers", "0.4"]),
             ("mixed, 60 % outliers", True, ["mixed", "--points", "2000", "--outliers", "0.6"]),
             ("mixed, 20 % outliers, 10^5", True, ["mixed", "--points", "100000", "--outliers", "0.2"]),
             ("nested, 60 % outliers", True, ["nested", "--points", "20000", "--outliers", "0.6"]),
             ("circles, band 0.5", False, ["circles", "--points", "2000", "--noise", "0.5"]),
             ("circles, band 1", False, ["circles", "--points", "2000", "--noise", "1"]),
             ("circles, band 2", False, ["circles", "--points", "2000", "--noise", "2"]),
             ("figure-eights", False, ["figure8", "--points", "3000"])]
SVG_POINTS = (200, 400, 800)
SEEDS = (1, 2)


def verdict(peel, xy, tmp):
    """The report's outlier_edge_ratio and outlier_chains of `peel reconstruct xy --auto`."""
    report = f"{tmp}/report.json"
    subprocess.run([peel, "reconstruct", xy, "-o", f"{tmp}/out.edges", "-q", "--auto", "--report", report], check=True)
    facts = json.loads(pathlib.Path(report).read_text())["noise_and_crossings"]
    return facts["outlier_edge_ratio"], facts["outlier_chains"]


def inputs(peel, tmp):
    """(group, has outliers, .xy path) of every input, written into tmp."""
    for k, (group, outliers, args) in enumerate(GENERATED):
        for seed in SEEDS:
            prefix = f"{tmp}/generated{k}_{seed}"
            subprocess.run([peel, "generate", *args, "--seed", str(seed), "-q", "--no-truth", "-o", prefix], check=True)
            yield group, outliers, prefix + ".xy"
    for n in SVG_POINTS:
        for svg in sorted(SVG_DIR.glob("*.svg")):
            prefix = f"{tmp}/{svg.stem}_{n}"
            write_scene(prefix, *svg_scene(svg, n, 0.0, 1))
            yield f"sampling2d, {n} points", False, prefix + ".xy"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--results", default=str(ROOT / "bench" / "results"))
    ap.add_argument("--peel", default=str(ROOT / "build" / "bin" / "peel"))
    args = ap.parse_args()
    results = pathlib.Path(args.results)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for group, outliers, xy in inputs(args.peel, tmp):
            ratio, detected = verdict(args.peel, xy, tmp)
            rows.append({"group": group, "outliers": outliers, "input": pathlib.Path(xy).stem,
                         "edge_ratio": round(ratio, 3), "detected": detected})
    write_rows_csv(results / "outlier_verdict.csv", rows)
    groups = list(dict.fromkeys(r["group"] for r in rows))
    lines = ["`python3 bench/outlier_verdict.py`: `peel reconstruct --auto --report` per input; the edge ratio is "
             "the median edge of the curves the chain filter would drop over that of the curves it keeps (0: no "
             f"curve on one side); outlier chains are detected at {THRESHOLD:g} or more.", "",
             "| inputs | with outliers | count | edge ratio min / median / max | detected |", "|---|---|---|---|---|"]
    bars = []
    for g, group in enumerate(groups):
        of = [r for r in rows if r["group"] == group]
        ratios = [r["edge_ratio"] for r in of]
        found = sum(r["detected"] for r in of)
        lines.append(f"| {group} | {'yes' if of[0]['outliers'] else 'no'} | {len(of)} | {min(ratios):.2f} / "
                     f"{statistics.median(ratios):.2f} / {max(ratios):.2f} | {found} of {len(of)} |")
        bars.append((group, max(ratios) if not of[0]["outliers"] else min(ratios), 0 if of[0]["outliers"] else 1))
    (results / "outlier_verdict.md").write_text("\n".join(lines) + "\n")
    if results == ROOT / "bench" / "results":
        replace_doc_section("outlier_verdict", "\n".join(lines))
    (results / "outlier_verdict.svg").write_text(bar_plot_svg(
        "Outlier-chain verdict: edge ratio (least with outliers, most without)", "median edge, dropped / kept",
        bars, threshold=THRESHOLD, threshold_label="3 (detected at or above)"))
    print("\n".join(lines))


if __name__ == "__main__":
    main()

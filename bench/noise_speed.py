#!/usr/bin/env python3
"""Cost of the noise and outlier modes against the plain run, side by side on one input.

A 10^6-point noise band (`circles --noise 2`) and a 10^6-point outlier scene (`mixed --outliers
0.2`), each run plain, with `--mu auto` (refined, the default), with `--mu auto --no-refine`, with
`--drop-chains`, and with `--theta auto --drop-chains`; --repeat runs each, interleaved, and the
median wall time is kept. Ratios are to the plain run on the same input, measured in the same
run. Writes bench/results/noise_speed.{csv,md,svg} and, into the default results folder, the
table between the bench:noise_speed markers of docs/noise.md.

usage: python3 bench/noise_speed.py [--points N] [--repeat R] [--results DIR] [--peel PATH]
"""

import argparse
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True
sys.path.insert(0, str(pathlib.Path(__file__).parent))
from benchlib import replace_doc_section, write_rows_csv  # noqa: E402
from svgplot import bar_plot_svg  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
MODES = [("plain", []), ("mu auto", ["--mu", "auto"]), ("mu auto, no refine", ["--mu", "auto", "--no-refine"]),
         ("drop-chains", ["--drop-chains"]), ("theta auto + drop-chains", ["--theta", "auto", "--drop-chains"])]
INPUTS = [("noise band", ["circles", "--noise", "2"]), ("outliers 20 %", ["mixed", "--outliers", "0.2"])]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--results", default=str(ROOT / "bench" / "results"))
    ap.add_argument("--peel", default=str(ROOT / "build" / "bin" / "peel"))
    args = ap.parse_args()
    results = pathlib.Path(args.results)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, scene in INPUTS:
            prefix = f"{tmp}/{scene[0]}"
            subprocess.run([args.peel, "generate", scene[0], "--points", str(args.points), "--seed", "1", *scene[1:],
                            "-q", "--no-truth", "-o", prefix], check=True)
            times = {mode: [] for mode, _ in MODES}
            for _ in range(args.repeat):
                for mode, options in MODES:
                    t0 = time.perf_counter()
                    subprocess.run([args.peel, "reconstruct", prefix + ".xy", "-o", f"{tmp}/out.geojson", "-q",
                                    *options], check=True)
                    times[mode].append(time.perf_counter() - t0)
            plain = statistics.median(times["plain"])
            for mode, _ in MODES:
                seconds = statistics.median(times[mode])
                rows.append({"input": name, "points": args.points, "mode": mode, "seconds": round(seconds, 3),
                             "ratio_to_plain": round(seconds / plain, 2)})
    write_rows_csv(results / "noise_speed.csv", rows)
    lines = [f"`python3 bench/noise_speed.py --points {args.points} --repeat {args.repeat}`: median wall seconds "
             "of `peel reconstruct` to .geojson (read and write included), and the ratio to the plain run on the "
             "same input, all threads of this machine.", "", "| input | mode | seconds | × plain |", "|---|---|---|---|"]
    lines += [f"| {r['input']} | {r['mode']} | {r['seconds']:.2f} | {r['ratio_to_plain']:.2f} |" for r in rows]
    (results / "noise_speed.md").write_text("\n".join(lines) + "\n")
    if results == ROOT / "bench" / "results":
        replace_doc_section("noise_speed", "\n".join(lines))
    bars = [(f"{r['input']}: {r['mode']}", r["ratio_to_plain"], g) for g, (name, _) in enumerate(INPUTS)
            for r in rows if r["input"] == name]
    (results / "noise_speed.svg").write_text(bar_plot_svg("Noise and outlier modes: time / plain", "× plain", bars,
                                                          threshold=2.0, threshold_label="2× (the μ target)"))
    print("\n".join(lines))


if __name__ == "__main__":
    main()

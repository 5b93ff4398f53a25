"""Pieces the benchmarks share: a measured run and the docs sections they refresh."""

import csv
import os
import pathlib
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent


def run_measured(cmd):
    """Runs cmd; returns (wall seconds, peak RSS in MiB); exits with its stderr when it fails."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{proc.stderr.read().decode()}")
    return wall, usage.ru_maxrss / 1024.0


def replace_doc_section(name, body):
    """Puts body between the <!-- bench:name --> and <!-- /bench:name --> markers of the page
    (README.md or docs/*.md) that holds them."""
    begin, end = f"<!-- bench:{name} -->", f"<!-- /bench:{name} -->"
    for page in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        text = page.read_text()
        if begin not in text:
            continue
        head, rest = text.split(begin, 1)
        _, tail = rest.split(end, 1)
        page.write_text(head + begin + "\n" + body + "\n\n" + end + tail)
        return
    sys.exit(f"no page holds the <!-- bench:{name} --> markers")


def machine_line(cmd):
    """The line that opens a measured table: the command and the machine."""
    return f"`{cmd}` on this machine ({os.cpu_count()} cores), Release build:"


def write_rows_csv(path, rows):
    """Writes a list of dicts as CSV, the first row's keys as the header."""
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def mixed_npy_scene(peel, tmp, n):
    """The NPY file of a generated mixed scene of n points (5 % outliers, seed 1), made once per folder."""
    prefix = os.path.join(tmp, f"mixed{n}")
    if not os.path.exists(prefix + ".npy"):
        subprocess.run([peel, "generate", "mixed", "--points", str(n), "--outliers", "0.05", "--seed", "1",
                        "--npy", "--no-truth", "-o", prefix, "-q"], check=True)
    return prefix + ".npy"

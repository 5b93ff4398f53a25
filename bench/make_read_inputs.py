#!/usr/bin/env python3
"""Writes the same N random points as text, NPY (<f8), binary PLY (double) and LAS 1.2
(format 0, scale 0.001) for bench/read_throughput: make_read_inputs.py N OUTDIR."""
import array
import os
import random
import struct
import sys


def main():
    n, out = int(sys.argv[1]), sys.argv[2]
    os.makedirs(out, exist_ok=True)
    rng = random.Random(1)
    xs = array.array("i", (rng.randrange(0, 10_000_000) for _ in range(n)))
    ys = array.array("i", (rng.randrange(0, 10_000_000) for _ in range(n)))
    xy = array.array("d")
    for x, y in zip(xs, ys):
        xy.append(x * 0.001)
        xy.append(y * 0.001)
    with open(os.path.join(out, "pts.xy"), "w") as f:
        f.writelines(f"{xy[2 * i]!r} {xy[2 * i + 1]!r}\n" for i in range(n))
    with open(os.path.join(out, "pts.npy"), "wb") as f:
        header = "{'descr': '<f8', 'fortran_order': False, 'shape': (%d, 2), }" % n
        header += " " * (63 - (10 + len(header)) % 64) + "\n"
        f.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode())
        xy.tofile(f)
    with open(os.path.join(out, "pts.ply"), "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
                 "property double x\nproperty double y\nend_header\n" % n).encode())
        xy.tofile(f)
    with open(os.path.join(out, "pts.las"), "wb") as f:
        h = bytearray(227)
        h[0:4] = b"LASF"
        h[24], h[25] = 1, 2
        struct.pack_into("<HIIBHI", h, 94, 227, 227, 0, 0, 20, n)
        struct.pack_into("<6d", h, 131, 0.001, 0.001, 0.001, 0.0, 0.0, 0.0)
        f.write(h)
        rec = bytearray(20 * n)
        for i in range(n):
            struct.pack_into("<ii", rec, 20 * i, xs[i], ys[i])
        f.write(rec)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Reconstructs a noisy ring with peel's Python module and checks the result with shapely.

usage: python3 examples/python/rings.py   (with build/python on PYTHONPATH, or peel installed)
"""
import numpy as np
import shapely.geometry

import peel

rng = np.random.default_rng(7)
t = rng.uniform(0, 2 * np.pi, 4000)
r = 50 + rng.uniform(-1.5, 1.5, t.size)          # a band of half-width 1.5 around a circle of radius 50
points = np.column_stack([r * np.cos(t), r * np.sin(t)])

result = peel.reconstruct(points, mu="auto")     # noise detected: simplified, then refined
print(result)
print("mu:", result.stats["noise_and_crossings"]["mu"], "-", result.stats["noise_and_crossings"]["mu_choice"])
ring = shapely.geometry.shape(result.__geo_interface__["features"][0]["geometry"])
print(f"area {ring.area:.1f} (a circle of radius 50: {np.pi * 2500:.1f}), valid: {ring.is_valid}")
assert ring.is_valid and abs(ring.area / (np.pi * 2500) - 1) < 0.02

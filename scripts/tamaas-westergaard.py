#!/usr/bin/env python3
"""The elastic Westergaard case of docs/speed.md on Tamaas (Polonsky–Keer, constrained CG),
for a side-by-side timing against `hysfric run scenes/verification/spectral_westergaard.ron`.

    python3 scripts/tamaas-westergaard.py 4096 16384 65536    (needs `pip install tamaas`)

Prints per N: wall time of the solve (median of 3), contact fraction, its error against the
closed form, and the tolerance used.
"""
import math
import sys
import time

import numpy as np
import tamaas as tm

WAVELENGTH, AMPLITUDE, E, NU, PRESSURE = 100.0, 4.0, 10.0, 0.4999, 1.0


def westergaard_fraction():
    estar = E / (1 - NU**2)
    pstar = math.pi * estar * AMPLITUDE / WAVELENGTH
    return 2 / math.pi * math.asin(math.sqrt(PRESSURE / pstar))


def solve(n, tolerance):
    model = tm.ModelFactory.createModel(tm.model_type.basic_1d, [WAVELENGTH], [n])
    model.E, model.nu = E, NU
    x = np.arange(n) * WAVELENGTH / n
    heights = AMPLITUDE * np.cos(2 * math.pi * x / WAVELENGTH)
    solver = tm.PolonskyKeerRey(model, heights, tolerance)
    solver.max_iter = 100000
    start = time.perf_counter()
    solver.solve([PRESSURE])
    wall = time.perf_counter() - start
    fraction = float(np.mean(model.traction > 0))
    return wall, fraction


def main():
    tm.set_log_level(tm.LogLevel.error)
    reference = westergaard_fraction()
    for n in map(int, sys.argv[1:] or ["4096", "16384", "65536"]):
        tolerance = 1e-12
        runs = [solve(n, tolerance) for _ in range(3)]
        wall = sorted(r[0] for r in runs)[1]
        fraction = runs[0][1]
        print(f"tamaas N={n} wall_s={wall:.4f} contact_fraction={fraction:.6f} "
              f"error={(fraction - reference) / reference:+.2e} tolerance={tolerance:g}")


if __name__ == "__main__":
    main()

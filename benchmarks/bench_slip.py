"""Benchmark (prints, asserts nothing): narrowbackfill.runs.slip_surface.extract_slip_surface on
synthetic block fields of 1,500 to 48,000 particles, with and without the uncertainty
(bootstrap and threshold refits).

    .venv/bin/python benchmarks/bench_slip.py
"""

import math
import time

import numpy as np

from narrowbackfill.runs import slip_surface

H, CUSHION, WALL = 8.5, 0.5, 0.0085


def block_field(b, theta_deg, scale=1.0, seed=0):
    """Random disc centres (radius 0.03-0.05 m / scale) in the box, the part above the line
    z = x tan(theta) moving by one wall displacement, 5 % surface rattlers."""
    rng = np.random.default_rng(seed)
    r_min, r_max = 0.03 / scale, 0.05 / scale
    n = int(0.85 * b * (H + CUSHION) / (math.pi * (r_min**2 + r_min * r_max + r_max**2) / 3))
    radius = rng.uniform(r_min, r_max, n)
    x = rng.uniform(radius, b - radius)
    y = rng.uniform(radius, H + CUSHION)
    z = y - CUSHION
    moving = z > x * math.tan(math.radians(theta_deg))
    u = np.zeros((n, 2))
    u[moving] = [-WALL, -0.6 * WALL]
    u += rng.normal(0.0, 0.1 * WALL, (n, 2))
    top = np.flatnonzero(z > H - 0.3)
    pick = rng.choice(top, len(top) // 20, replace=False)
    u[pick] = rng.normal(0.0, 0.02, (len(pick), 2))
    return {
        "position0": np.c_[x, y],
        "displacement": u,
        "radius": radius,
        "fixed": y < CUSHION,
        "wall_displacement": WALL,
    }


def best_of(function, repeats=3):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        out = function()
        times.append(time.perf_counter() - start)
    return min(times), out


def main():
    print(f"{'case':>24} {'particles':>9} {'fit only s':>10} {'+ uncertainty s':>15} {'theta deg':>9} {'+-':>6}")
    for b, scale in ((1.0, 1.0), (3.0, 1.0), (8.0, 1.0), (8.0, 2.0)):
        field = block_field(b, 60.0, scale)
        fit_only, _ = best_of(
            lambda field=field, b=b: slip_surface.extract_slip_surface(
                field, b, H, CUSHION, n_bootstrap=0, threshold_sensitivity=()
            )
        )
        full, result = best_of(lambda field=field, b=b: slip_surface.extract_slip_surface(field, b, H, CUSHION))
        label = f"b = {b:g} m, r / {scale:g}"
        print(
            f"{label:>24} {len(field['radius']):>9} {fit_only:>10.3f} {full:>15.3f} "
            f"{result['theta_deg']:>9.3f} {result['theta_uncertainty_deg']:>6.3f}"
        )


if __name__ == "__main__":
    main()

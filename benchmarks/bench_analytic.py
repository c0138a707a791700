"""Benchmark (prints, asserts nothing): closed form against quadrature of equations 15-16,
and the vectorised throughput of narrowbackfill.theory.analytic.solve.

    .venv/bin/python benchmarks/bench_analytic.py
"""

import time

import numpy as np
from scipy.integrate import quad

from narrowbackfill.theory import analytic

CASES = {
    "Table 2, b = 3 m": (8.5, 3.0, 18.0, 30.0, 20.0),
    "Case 1 (Tsagareli)": (4.0, 1.2, 17.658, 37.0, 10.0),
    "Case 2 (Fang & Ishibashi)": (1.0, 1.02, 15.4, 34.0, 17.0),
    "full wedge, b = 8 m": (8.5, 8.0, 18.0, 30.0, 20.0),
}


def best_of(function, repeats=5):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def by_quadrature(H, b, gamma, phi, delta):
    h = float(analytic.solve(H, b, gamma, phi, delta).h)

    def sigma(z):
        return float(analytic.lateral_stress(z, H, b, gamma, phi, delta))

    pieces = [(0.0, h), (h, H)] if h > 0 else [(0.0, H)]
    force = sum(quad(sigma, a, c, epsrel=1e-10)[0] for a, c in pieces)
    moment = sum(quad(lambda z: sigma(z) * (H - z), a, c, epsrel=1e-10)[0] for a, c in pieces)
    return force, moment


def main():
    print(f"{'case':<28}{'closed form (us)':>18}{'quadrature (us)':>18}{'ratio':>10}")
    for name, case in CASES.items():
        closed = best_of(lambda case=case: analytic.solve(*case), repeats=200)
        quadrature = best_of(lambda case=case: by_quadrature(*case), repeats=5)
        print(f"{name:<28}{closed * 1e6:>18.1f}{quadrature * 1e6:>18.1f}{quadrature / closed:>10.0f}")
    rng = np.random.default_rng(0)
    n = 1_000_000
    phi = rng.uniform(5.0, 60.0, n)
    arguments = (rng.uniform(1.0, 20.0, n), rng.uniform(0.1, 10.0, n), 18.0, phi, phi * rng.uniform(0.0, 1.0, n))
    seconds = best_of(lambda: analytic.solve(*arguments), repeats=3)
    print(f"vectorised: {n:,} parameter sets in {seconds:.3f} s = {n / seconds:,.0f} sets/s (goal 1e6 sets/s)")


if __name__ == "__main__":
    main()

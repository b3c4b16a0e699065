"""Operations with their Jacobians against the same calls without, in one run.

Run: ``python3 bench/jacobians.py`` (``--quick`` for a smoke run).

Two tables, the targets of the architecture issue:

1. A batch of ``N`` (default 1e5) SO3 and SE3 elements: ns per element of each
   operation plain and with ``jacobians=True``, and their ratio (target ≤ 4).
2. One element: µs per call of ``compose``, ``between``, ``minus``, ``plus``
   plain (target ≤ NumPy's ``np.multiply`` of two 4-vectors, the cost of any
   call that returns a new small array) and with ``jacobians=True`` (target
   ≤ 3.5× that), each as a ratio to ``np.multiply`` timed in the same run.

Timings are the best of repeated runs (batches) or medians of ``timeit``
repeats (one element); the machine is shared, so read the ratios.
"""

from __future__ import annotations

import argparse
import statistics
import time
import timeit

import numpy as np

import liekit

OPS = [
    ("compose", "a.compose(b)", "a.compose(b, jacobians=True)"),
    ("between", "a.between(b)", "a.between(b, jacobians=True)"),
    ("inverse", "a.inverse()", "a.inverse(jacobians=True)"),
    ("plus (right)", "a.plus(v)", "a.plus(v, jacobians=True)"),
    ("plus (left)", "a.plus(v, side='left')", "a.plus(v, side='left', jacobians=True)"),
    ("minus (right)", "a.minus(b)", "a.minus(b, jacobians=True)"),
    ("minus (left)", "a.minus(b, side='left')", "a.minus(b, side='left', jacobians=True)"),
    ("act", "a.act(p)", "a.act(p, jacobians=True)"),
    ("exp", "G.exp(v)", "G.exp(v, jacobians=True)"),
    ("log", "a.log()", "a.log(jacobians=True)"),
]


def setup(G, shape, rng):
    return {
        "G": G,
        "a": G.random(shape, rng=rng),
        "b": G.random(shape, rng=rng),
        "v": rng.normal(size=shape + (G.dof,)) * 0.5,
        "p": rng.normal(size=shape + (G.point_dim,)),
        "np": np,
    }


def best_ns(stmt: str, ns: dict, n: int, reps: int) -> float:
    code = compile(stmt, "<bench>", "eval")
    eval(code, ns)
    best = float("inf")
    for _ in range(reps):
        t0 = time.perf_counter()
        eval(code, ns)
        best = min(best, time.perf_counter() - t0)
    return best / n * 1e9


def median_us(stmt: str, ns: dict, number: int, repeat: int) -> float:
    runs = timeit.repeat(stmt, number=number, repeat=repeat, globals=ns)
    return statistics.median(runs) / number * 1e6


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes, few repetitions")
    ap.add_argument("-n", type=int, default=100_000, help="batch size (default 1e5)")
    args = ap.parse_args(argv)
    n = 1000 if args.quick else args.n
    reps, number, repeat = (3, 200, 3) if args.quick else (30, 20000, 7)
    rng = np.random.default_rng(0)
    print(f"liekit {liekit.__version__}, {liekit.get_num_threads()} thread(s)\n")

    print(f"## A batch of {n:g}: ns per element, with Jacobians / without (target ≤ 4)\n")
    print("| group | operation | plain | jacobians=True | ratio |")
    print("|---|---|---:|---:|---:|")
    worst = 0.0
    for G in (liekit.SO3, liekit.SE3):
        ns = setup(G, (n,), rng)
        for name, plain, jac in OPS:
            t0, t1 = best_ns(plain, ns, n, reps), best_ns(jac, ns, n, reps)
            worst = max(worst, t1 / t0)
            print(f"| {G.__name__} | {name} | {t0:.1f} | {t1:.1f} | {t1 / t0:.2f} |")
    print(f"\nworst ratio: {worst:.2f}\n")

    print("## One element: µs per call, and the ratio to np.multiply of two 4-vectors\n")
    ref_ns = {"np": np, "x": rng.normal(size=4), "y": rng.normal(size=4)}
    ref = median_us("np.multiply(x, y)", ref_ns, number, repeat)
    print(f"np.multiply(x, y): {ref:.3f} µs\n")
    print("| group | operation | plain | / multiply (≤ 1) | jacobians=True | / multiply (≤ 3.5) |")
    print("|---|---|---:|---:|---:|---:|")
    for G in (liekit.SO3, liekit.SE3):
        ns = setup(G, (), rng)
        for name, plain, jac in OPS[:2] + OPS[3:7]:
            t0 = median_us(plain, ns, number, repeat)
            t1 = median_us(jac, ns, number, repeat)
            print(
                f"| {G.__name__} | {name} | {t0:.3f} | {t0 / ref:.2f} | {t1:.3f} | {t1 / ref:.2f} |"
            )


if __name__ == "__main__":
    main()

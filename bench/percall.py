"""Per-call cost of one-element operations: liekit beside scipy, in one process.

Run: ``python3 bench/percall.py`` (needs scipy; ``--quick`` for a smoke run).
Prints the median µs per call of each operation and the ratio scipy / liekit.
Timings are medians of repeated ``timeit`` runs; the machine is shared, so read
the ratios, not the absolute numbers.
"""

from __future__ import annotations

import argparse
import statistics
import timeit

import numpy as np

import liekit


def median_us(stmt: str, ns: dict, number: int, repeat: int) -> float:
    """Median over ``repeat`` runs of the time per call of ``stmt``, in µs."""
    runs = timeit.repeat(stmt, number=number, repeat=repeat, globals=ns)
    return statistics.median(runs) / number * 1e6


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="few repetitions (CI smoke)")
    args = ap.parse_args(argv)
    number, repeat = (200, 3) if args.quick else (20000, 7)

    try:
        from scipy.spatial.transform import Rotation
    except ImportError:  # scipy is an optional extra of the benchmark
        Rotation = None

    rng = np.random.default_rng(0)
    q1, q2 = rng.normal(size=4), rng.normal(size=4)
    q1 /= np.linalg.norm(q1)
    ns = {
        "SO3": liekit.SO3,
        "q1": q1,
        "v": rng.normal(size=3) * 0.5,
        "p": rng.normal(size=3),
        "a": liekit.SO3.from_quat(q1),
        "b": liekit.SO3.from_quat(q2),
    }
    # statements, timed as written (no wrapper call around each one)
    cases = {
        "a @ b": ("a @ b", "sa * sb"),
        "a.inverse()": ("a.inverse()", "sa.inv()"),
        "SO3.exp(v)": ("SO3.exp(v)", "Rotation.from_rotvec(v)"),
        "a.log()": ("a.log()", "sa.as_rotvec()"),
        "a.act(p)": ("a.act(p)", "sa.apply(p)"),
        "SO3.from_quat(q)": ("SO3.from_quat(q1)", "Rotation.from_quat(q1)"),
        "a.as_matrix()": ("a.as_matrix()", "sa.as_matrix()"),
    }
    if Rotation is not None:
        ns.update(Rotation=Rotation, sa=Rotation.from_quat(q1), sb=Rotation.from_quat(q2))
    else:
        cases = {k: (ours, None) for k, (ours, _) in cases.items()}
    print(f"liekit {liekit.__version__}, numpy {np.__version__}; one element, float64")
    print(f"{'operation':<20}{'liekit µs':>11}{'scipy µs':>11}{'scipy/liekit':>14}")
    for name, (ours, theirs) in cases.items():
        t = median_us(ours, ns, number, repeat)
        if theirs is None:
            print(f"{name:<20}{t:>11.3f}{'-':>11}{'-':>14}")
        else:
            s = median_us(theirs, ns, number, repeat)
            print(f"{name:<20}{t:>11.3f}{s:>11.3f}{s / t:>13.1f}x")


if __name__ == "__main__":
    main()

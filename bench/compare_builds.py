"""Two builds of liekit side by side: per-call and batch timings, as ratios.

Run: ``python3 bench/compare_builds.py BEFORE_PYTHON_DIR AFTER_PYTHON_DIR``

Each directory is a ``python/`` folder holding a built ``liekit`` package
(e.g. a worktree of an earlier commit with its ``_core`` built in place).
The two builds are timed in alternating subprocesses, ``--rounds`` times each,
and the best median per case is kept, so both see the same machine load.
Prints a Markdown table: µs per call (one element) or ns per element
(batches), before, after, and after / before (below 1 is faster).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

# (label, setup kind, statement); the setup defines a, b (elements), v
# (tangent), p (point or points) for the group and size
CASES = [
    ("a @ b", "a @ b"),
    ("compose", "a.compose(b)"),
    ("between", "a.between(b)"),
    ("minus", "a.minus(b)"),
    ("plus", "a.plus(v)"),
    ("inverse", "a.inverse()"),
    ("log", "a.log()"),
    ("exp", "G.exp(v)"),
    ("act", "a.act(p)"),
    ("as_matrix", "a.as_matrix()"),
    ("from_params", "G.from_params(q)"),
    ("from_matrix", "G.from_matrix(m)"),
    ("from_euler (SO3)", "G.from_euler('xyz', e)"),
    ("as_euler (SO3)", "a.as_euler('xyz')"),
    ("as_quat (SO3)", "a.as_quat()"),
    ("right_jacobian", "G.right_jacobian(v)"),
    ("adjoint", "a.adjoint()"),
    ("compose J", "a.compose(b, jacobians=True)"),
    ("between J", "a.between(b, jacobians=True)"),
    ("minus J", "a.minus(b, jacobians=True)"),
    ("minus left J", "a.minus(b, side='left', jacobians=True)"),
    ("plus J", "a.plus(v, jacobians=True)"),
    ("plus left J", "a.plus(v, side='left', jacobians=True)"),
    ("inverse J", "a.inverse(jacobians=True)"),
    ("log J", "a.log(jacobians=True)"),
    ("exp J", "G.exp(v, jacobians=True)"),
    ("act J", "a.act(p, jacobians=True)"),
]

CHILD = r"""
import json, statistics, sys, timeit
import numpy as np
import liekit
group, n, cases = sys.argv[1], int(sys.argv[2]), json.loads(sys.argv[3])
G = getattr(liekit, group)
rng = np.random.default_rng(0)
shape = () if n == 0 else (n,)
a, b = G.random(shape, rng=rng), G.random(shape, rng=rng)
v = rng.normal(size=shape + (G.dof,)) * 0.5
p = rng.normal(size=shape + (G.point_dim,))
q = np.array(a.params)
m = a.as_matrix()
e = rng.uniform(-1.0, 1.0, size=shape + (3,))
ns = dict(G=G, a=a, b=b, v=v, p=p, q=q, m=m, e=e)
number = 20000 if n == 0 else max(3, 200000 // n)
out = {}
for _label, stmt in cases:  # warm the allocator and caches first
    try:
        exec(stmt, ns)
    except Exception:
        pass
for label, stmt in cases:
    try:
        runs = timeit.repeat(stmt, number=number, repeat=5, globals=ns)
    except Exception as e:  # an operation one build lacks
        out[label] = None
        continue
    t = statistics.median(runs) / number
    out[label] = t * 1e6 if n == 0 else t / n * 1e9
print(json.dumps(out))
"""


def run(pydir: str, group: str, n: int) -> dict:
    env = dict(
        os.environ, PYTHONPATH=pydir, LIEKIT_NUM_THREADS=os.environ.get("LIEKIT_NUM_THREADS", "2")
    )
    r = subprocess.run(
        [sys.executable, "-c", CHILD, group, str(n), json.dumps(CASES)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(r.stdout)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--groups", default="SO3,SE3")
    ap.add_argument("--sizes", default="0,1000,100000")
    args = ap.parse_args(argv)
    for group in args.groups.split(","):
        for n in (int(s) for s in args.sizes.split(",")):
            best: dict[str, dict[str, float]] = {"before": {}, "after": {}}
            for _ in range(args.rounds):
                for which in ("before", "after"):
                    res = run(getattr(args, which), group, n)
                    for k, t in res.items():
                        if t is not None:
                            best[which][k] = min(best[which].get(k, t), t)
            unit = "µs per call" if n == 0 else "ns per element"
            size = "one element" if n == 0 else f"N = {n:g}"
            print(f"\n### {group}, {size} ({unit})\n")
            print("| operation | before | after | after / before |")
            print("|---|---:|---:|---:|")
            for label, _ in CASES:
                b, a = best["before"].get(label), best["after"].get(label)
                fmt = (lambda x: f"{x:.3f}") if n == 0 else (lambda x: f"{x:.1f}")
                if a is None:
                    continue
                ratio = f"{a / b:.2f}" if b else "—"
                print(f"| {label} | {fmt(b) if b else '—'} | {fmt(a)} | {ratio} |")


if __name__ == "__main__":
    main()

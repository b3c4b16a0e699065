"""liekit on a Dask cluster: scaling from one worker to two (``docs/dask.md``).

A batch of ``--n`` quaternions is generated chunk-wise on the workers
(``dask.array.random``, ``--chunk`` quaternions a chunk) and kept there
(``persist``, not timed). Timed: one liekit operation over every chunk followed
by a reduction to a few numbers, so that nothing large travels back:

- ``log``: ``liekit.dask.log(SO3, q).sum()`` (rotation vectors, summed);
- ``as_matrix``: ``liekit.dask.as_matrix(SO3, q).sum()`` (matrices, summed).

Cluster layouts (``dask.distributed.LocalCluster``, processes):

- 1 worker x 1 thread, 2 workers x 1 thread, 1 worker x 2 threads (a threaded
  worker scales only because liekit's kernels release the GIL), each with
  liekit's own pool set to 1 thread per worker (``liekit.dask.limit_threads``);
- 2 workers x 1 thread with liekit's default pool (one thread per core on each
  worker: oversubscribed);

and for reference the same work in memory in this process (one NumPy array,
liekit with 1 thread and with its default pool). Times are the best of
``--repeat`` runs; the machine's load average is printed with the table
(other processes share the cores).

Run: ``python3 bench/dask_scaling.py [--n 1e7] [--chunk 1000000]``.
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable
from typing import Any

import numpy as np


def best(fn: Callable[[], Any], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def angle_sum(ld: Any, SO3: Any, q: Any) -> Any:
    return ld.log(SO3, q).sum()


def matrix_sum(ld: Any, SO3: Any, q: Any) -> Any:
    return ld.as_matrix(SO3, q).sum()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=float, default=1e7, help="quaternions (default 1e7)")
    ap.add_argument("--chunk", type=float, default=1e6, help="quaternions per chunk")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    n, chunk = int(args.n), int(args.chunk)

    import dask.array as da
    from distributed import Client, LocalCluster

    import liekit
    import liekit.dask as ld
    from liekit import SO3

    ops = {"log": angle_sum, "as_matrix": matrix_sum}
    layouts = [
        ("1 worker x 1 thread", 1, 1, 1),
        ("2 workers x 1 thread", 2, 1, 1),
        ("1 worker x 2 threads", 1, 2, 1),
        ("2 workers x 1 thread, liekit default pool", 2, 1, None),
    ]
    rows: list[tuple[str, dict[str, float]]] = []
    results: dict[str, dict[str, Any]] = {}
    for label, workers, threads, lk in layouts:
        with (
            LocalCluster(
                n_workers=workers,
                threads_per_worker=threads,
                processes=True,
                dashboard_address=None,
                memory_limit=None,
            ) as cluster,
            Client(cluster) as client,
        ):
            if lk is not None:
                ld.limit_threads(client, lk)
            q = da.random.default_rng(0).normal(size=(n, 4), chunks=(chunk, 4)).persist()
            client.wait_for_workers(workers)
            from distributed import wait

            wait(q)
            t = {}
            for name, op in ops.items():
                expr = op(ld, SO3, q)
                t[name] = best(lambda expr=expr: expr.compute(), args.repeat)
                results.setdefault(name, {})[label] = expr.compute()
            rows.append((label, t))
            del q

    # the same work in memory, in this process
    q_mem = da.random.default_rng(0).normal(size=(n, 4), chunks=(chunk, 4)).compute()
    default = liekit.get_num_threads()
    for label, nthreads in [
        ("in memory, liekit 1 thread", 1),
        (f"in memory, liekit {default} threads", default),
    ]:
        liekit.set_num_threads(nthreads)
        t = {
            "log": best(
                lambda: SO3.from_params(q_mem).log().sum(),
                args.repeat,
            ),
            "as_matrix": best(lambda: SO3.from_params(q_mem).as_matrix().sum(), args.repeat),
        }
        rows.append((label, t))
    liekit.set_num_threads(default)
    # every layout computed the same numbers (to the reduction's rounding)
    for name, by_layout in results.items():
        vals = list(by_layout.values())
        for v in vals[1:]:
            assert np.allclose(v, vals[0], rtol=1e-9, atol=1e-9 * n), name

    base = rows[0][1]
    print(
        f"{n:.0e} quaternions (float64) in chunks of {chunk:.0e}; {os.cpu_count()} cores; "
        f"load average at the end {os.getloadavg()[0]:.2f} (1 min)\n"
    )
    print("| layout | log + sum (s) | speed-up | as_matrix + sum (s) | speed-up |")
    print("|---|---|---|---|---|")
    for label, t in rows:
        print(
            f"| {label} | {t['log']:.3f} | {base['log'] / t['log']:.2f}x "
            f"| {t['as_matrix']:.3f} | {base['as_matrix'] / t['as_matrix']:.2f}x |"
        )


if __name__ == "__main__":
    main()

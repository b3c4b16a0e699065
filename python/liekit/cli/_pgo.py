"""``liekit pgo FILE.g2o``: optimize a g2o pose graph with liekit's sparse solver.

Loads the file (:func:`liekit.solve.read_g2o`), fixes the first vertex if the
file fixes none (the gauge), runs :meth:`liekit.solve.PoseGraph.solve`, prints
one line per iteration (iteration, cost ``Σ eᵀΩe``, step norm, damping, time)
and the initial and final cost, writes the optimized graph (``--out``, full
precision) and draws the trajectory before and after (``--plot``, matplotlib
through :mod:`liekit.plot`).

Every user error (a missing or malformed file, a bad option value, missing
matplotlib) is a :class:`CliError` or a ``ValueError``: one line on stderr,
exit status 2.
"""

from __future__ import annotations

import argparse
import math
import time
import warnings
from typing import Any

import numpy as np

from ._parse import CliError, Parser, one_line

__all__ = ["add_pgo_parser", "pgo"]


def add_pgo_parser(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """Adds the ``pgo`` subcommand to the subcommands of the top-level ``parser``."""
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    p = sub.add_parser(
        "pgo",
        help="optimize a g2o pose graph (SE2, SE3:QUAT) with liekit's sparse solver",
        usage=(
            "%(prog)s FILE.g2o [--out OUT.g2o] [--solver dogleg|lm|gn] "
            "[--max-iterations N] [--plot PNG]"
        ),
        description=(
            "Pose-graph optimization of a g2o file (VERTEX_SE2/EDGE_SE2 or "
            "VERTEX_SE3:QUAT/EDGE_SE3:QUAT, FIX) from its initial guess, minimizing "
            "Σ eᵀΩe with e = Log(Z⁻¹ Xi⁻¹ Xj). Prints the iterations and the initial and "
            "final cost; --out writes the result at full precision, --plot draws the "
            "trajectory before and after. If the file fixes no vertex, the first is fixed."
        ),
    )
    assert isinstance(p, Parser)
    p.add_argument("file", metavar="FILE.g2o", help="the g2o pose graph")
    p.add_argument("--out", "-o", metavar="OUT.g2o", help="write the optimized graph here")
    p.add_argument(
        "--solver",
        choices=("dogleg", "lm", "gn"),
        default="dogleg",
        help="Levenberg-Marquardt, Gauss-Newton or Powell's dogleg trust region (default)",
    )
    p.add_argument(
        "--max-iterations", type=int, default=100, metavar="N", help="iteration limit (100)"
    )
    p.add_argument(
        "--rel-tol",
        type=float,
        default=1e-10,
        metavar="TOL",
        help="stop at a relative cost decrease below TOL (1e-10)",
    )
    p.add_argument("--robust", choices=("huber", "cauchy"), help="a robust kernel (default: none)")
    p.add_argument(
        "--robust-delta", type=float, default=1.0, metavar="D", help="kernel threshold (1.0)"
    )
    p.add_argument("--plot", metavar="PNG", help="draw the trajectory before and after")
    p.add_argument("--quiet", "-q", action="store_true", help="no per-iteration lines")
    p.set_defaults(command="pgo")
    return p


def _num(v: float) -> str:
    return "-" if not math.isfinite(v) else f"{v:.6e}"


def pgo(args: argparse.Namespace, out: Any = None) -> int:
    """Runs ``liekit pgo`` on parsed ``args``; returns the exit status (0)."""
    import sys

    from ..solve import read_g2o, write_g2o

    out = sys.stdout if out is None else out
    if args.max_iterations < 0:
        raise CliError(f"--max-iterations must be >= 0, got {args.max_iterations}")
    if not (math.isfinite(args.rel_tol) and args.rel_tol >= 0):
        raise CliError(f"--rel-tol must be finite and >= 0, got {args.rel_tol!r}")
    if not (math.isfinite(args.robust_delta) and args.robust_delta > 0):
        raise CliError(f"--robust-delta must be finite and > 0, got {args.robust_delta!r}")
    t0 = time.perf_counter()
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            graph = read_g2o(args.file)
    except OSError as e:
        raise CliError(f"cannot read {args.file!r}: {one_line(e.strerror or e)}") from None
    for w in caught:
        sys.stderr.write(f"liekit: warning: {one_line(w.message)}\n")
    t_load = time.perf_counter() - t0
    fixed_note = ""
    if not graph.fixed.any() and graph.num_priors == 0:
        graph.fix([0])
        fixed_note = f" (no FIX line: vertex {int(graph.ids[0])} fixed)"
    out.write(
        f"{args.file}: {graph.group.__name__}, {graph.num_variables} vertices, "
        f"{graph.num_edges} edges, {int(graph.fixed.sum())} fixed{fixed_note}; "
        f"loaded in {t_load:.3f} s\n"
    )

    def progress(it: int, cost: float, step: float, damping: float, t: float) -> None:
        # one line as each iteration ends (the solver calls back from the core)
        if it == 0:
            out.write(f"{'iter':>5} {'cost':>14} {'step':>13} {'damping':>13} {'time (s)':>9}\n")
        step_s = _num(step if it else math.nan)
        out.write(f"{it:>5} {cost:>14.8e} {step_s:>13} {_num(damping):>13} {t:>9.3f}\n")
        out.flush()

    try:
        result = graph.solve(
            method=args.solver,
            max_iterations=args.max_iterations,
            rel_tol=args.rel_tol,
            robust=args.robust,
            robust_delta=args.robust_delta,
            callback=None if args.quiet else progress,
        )
    except RuntimeError as e:
        raise CliError(one_line(e)) from None
    h = result.history
    initial = graph.cost()
    final = graph.cost(result.x)
    status = "converged" if result.converged else "stopped at --max-iterations"
    out.write(f"initial cost Σ eᵀΩe: {initial!r}\n")
    out.write(f"final cost Σ eᵀΩe:   {final!r}\n")
    total = float(np.asarray(h["time"])[-1]) if len(h["time"]) else 0.0
    out.write(f"{args.solver}: {status} after {result.iterations} iterations in {total:.3f} s\n")
    if args.out:
        try:
            write_g2o(args.out, graph, result.x)
        except OSError as e:
            raise CliError(f"cannot write {args.out!r}: {one_line(e.strerror or e)}") from None
        out.write(f"wrote {args.out}\n")
    if args.plot:
        from .. import plot

        try:
            plot.save_pose_graph(
                args.plot, graph.x0, result.x, title=f"{args.file} ({args.solver})"
            )
        except ImportError as e:
            raise CliError(one_line(e)) from None
        except OSError as e:
            reason = one_line(getattr(e, "strerror", None) or e)
            raise CliError(f"cannot write {args.plot!r}: {reason}") from None
        out.write(f"drew {args.plot}\n")
    return 0

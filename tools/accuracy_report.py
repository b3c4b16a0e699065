"""The accuracy report: every operation of every group against an mpmath
reference, over an adversarial input set plus random inputs, float64 and
float32. One command writes ``docs/accuracy.md``::

    python3 tools/accuracy_report.py            # full report (~1 min on 2 cores)
    python3 tools/accuracy_report.py --quick    # the small set the tests use

Errors are in units of the input dtype's eps (2^-52, 2^-23). The rows, their
inputs, bounds and error measures, and the reference are the test-support
package ``tests/liekit_ref`` (its docstring states the precision policy):
this tool iterates its registry (``liekit_ref.registry``) and writes the page;
``tests/test_accuracy_report.py`` parametrizes over the same registry and
asserts each row's bound on the quick set.
"""

from __future__ import annotations

import argparse
import datetime
import importlib
import importlib.util
import os
import pathlib
import platform
import subprocess
import sys
import time

import mpmath
import numpy as np

import liekit

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _load_liekit_ref():
    """The test-support package ``tests/liekit_ref``, found relative to this
    file and loaded by its location (``sys.path`` is not touched); the one
    place the tool locates it. Reused if already imported (e.g. by pytest)."""
    name = "liekit_ref"
    if name in sys.modules:
        return sys.modules[name]
    pkg = ROOT / "tests" / name
    spec = importlib.util.spec_from_file_location(
        name, pkg / "__init__.py", submodule_search_locations=[str(pkg)]
    )
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


_load_liekit_ref()
registry = importlib.import_module("liekit_ref.registry")

BOUND = registry.BOUND
DTYPES = tuple(np.dtype(d).name for d in registry.DTYPES)


# ---------------------------------------------------------------- writing


def _versions() -> list[str]:
    cpu = platform.processor() or platform.machine()
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        rustc = subprocess.run(
            ["rustc", "--version"], capture_output=True, text=True, check=False
        ).stdout.strip()
    except OSError:
        rustc = "unknown"
    return [
        f"- machine: {cpu}, {os.cpu_count()} CPUs, {platform.system()} {platform.release()}",
        f"- Python {platform.python_version()}, NumPy {np.__version__}, "
        f"mpmath {mpmath.__version__} (backend {mpmath.libmp.BACKEND}), "
        f"liekit {liekit.__version__}, {rustc or 'rustc: unknown'}",
        f"- generated {datetime.date.today().isoformat()} by `python3 tools/accuracy_report.py`",
    ]


def _fmt(e: float, bound: float = BOUND) -> str:
    if not np.isfinite(e):
        return "**inf**"
    t = f"{e:.2f}"
    return f"**{t}**" if e > bound else t


HEADER = """# Accuracy

Every operation of every group, against an independent high-precision
reference, over an adversarial input set plus random inputs: the maximum
error in units of eps (2^-52 for float64, 2^-23 for float32). The target is
**≤ 4 eps for every row**; a row above it is a bug to fix, not a number to
publish. Regenerate this page with one command (about 1–3 minutes on two
cores):

```sh
python3 tools/accuracy_report.py
```

`tests/test_accuracy_report.py` runs the same measurement on a smaller set
(`python3 tools/accuracy_report.py --quick --out /dev/stdout` prints it) and
asserts each row's bound: the rows, their inputs, bounds and error measures
are one registry (`tests/liekit_ref/registry.py`) that both iterate.

## How errors are measured

- **The reference** (`tests/liekit_ref`, mpmath, test-only) takes the
  *exact* value of each floating-point input (a binary float is a rational
  number) and computes the exact result to 50+ digits (every reference
  function and every error measure works at 50 digits at least).
  Nothing is rounded before the comparison: the difference is taken in
  mpmath, so a correctly rounded result shows its true error of up to
  0.5 eps per component.
- **The reference's formulas.** exp by Rodrigues and the closed-form `V`;
  log by `θ = 2 atan2(‖v‖, w)` and by *solving* `V ρ = t`; `J_r`, `J_l` by
  their closed forms (Solà et al. eq. 143–145, Barfoot's `Q` block) with
  every coefficient evaluated at a precision raised by four digits per
  decade of a small angle, so its cancellation is harmless; the inverse
  Jacobians as *matrix inverses* of those (no closed-form `D` or inverse
  block assumed); `Ad(X)` by its block form; the Jacobians of operations by
  their formulas (e.g. compose: `J_X = Ad(Y⁻¹)`; minus: `J_r⁻¹(τ)`,
  `−J_l⁻¹(τ)`). `tests/test_accuracy_report.py` checks all of these against
  the definitions: `J_r(τ) = Σ (−ad τ)^k/(k+1)!` (the derivative of the
  exponential map, `ad` from the commutator), `(Ad(X) τ)^ = X τ^ X⁻¹`, and
  numerical differentiation of `f(X ⊕ δ) ⊖ f(X)` at 100+ digits.
  Projections of non-orthogonal matrices against the polar factor by Newton's
  iteration; Euler angles against products of exact elemental rotations.
- **Metrics.** Norm-wise relative error `‖x − ref‖ / ‖ref‖` (2-norm, Frobenius
  for matrices), with a group element's rotation part (a quaternion: the
  nearer of `±ref`) and translation measured separately, a tangent's `ρ` and
  `φ` separately, and matrices (Jacobians, adjoints, homogeneous matrices) per
  block (rotation/translation blocks; a block that is zero in the reference is
  measured relative to the whole matrix). Each row shows the larger part.
- **Differences are measured against the size of their terms.** The relative
  error of a difference of nearly equal quantities is unbounded for every
  floating-point algorithm (`X ∘ X` for `X` near a rotation by π has the
  translation `t + R t ≈ 0`), so where an output is a sum that can cancel,
  the denominator is the larger of the result's norm and the norm of the
  stacked terms: `‖(t₁, t₂)‖` for the translation of `t₁ + R t₂` (compose,
  between, plus, act's `R p + t`), `‖(t_X, t_Y)‖` for `minus`'s `ρ` and the
  translation block of Jacobians of differences (`minus`, `between`), 1 rad
  for `minus`'s `φ` (its inputs are unit quaternions or unit complex numbers),
  and `‖ |A| |B| ‖` (entrywise absolute values) for the translation block of
  a Jacobian the Python layer forms as a product `A B` (left `plus` and
  `minus`), the scale of the classical bound `|fl(AB) − AB| ≤ γₙ|A||B|`.
  Without cancellation this is the norm-wise relative error.
- **Euler angles**: `as_euler` is measured by the angle of the rotation between
  the input and the *exact* rotation of the returned angles (its backward
  error); the round trip `from_euler(as_euler(q))` by the same angle, with
  `from_euler` evaluated in floating point.
- **Either sign at π.** For a rotation by exactly π (quaternion `w = 0`) both
  `±π u` are correct logarithms; so they are for a computed difference
  (`minus`) whose exact rotation is within rounding of π (`|w| ≤ 4 eps`). The
  reference then takes the answer nearer to liekit's.

## The input set

- **angles**: 0; 10^-k for every k from 300 (float32: 37, the smallest normal
  power of ten) to 1; 0.3 … 3.0; both sides (±1e-6 relative) of the series
  threshold ε^¼ and of 2.5 (±1e-9); π − 10^-k (k = 1 … 15, rounded to the
  dtype: in float32 several become float32(π) > π); π. Each on a random axis
  (SO2/SE2: a random sign), plus 200 random angles in [0, π].
- **translations** (SE2, SE3 tangents and elements) and **points**: scales
  cycling through 1e-8, 1e-7, … 1e8, and log-uniform random in [1e-8, 1e8].
- **elements**: `Exp` of those tangents (quaternions with a random sign),
  rotations by exactly π (`w = 0`; SO2 `[−1, ±0]`), 200 random elements.
  Binary operations: every element paired with a random one (alternately
  first and second), and 150 (random, random) pairs.
- **parameters of any scale**: the rotation part scaled by 1e±200 and 1e±300
  (float32: 1e±30, 1e±36), where a plain sum of squares over- or underflows.
- **matrices**: the rotations above rounded to the dtype, and near-orthogonal
  `R + δE` (`‖E‖_F = 1`) at δ = 1e-2, 1e-3, … 1e-15 (float32: … 1e-7) around
  angles 0, 1e-12, 1e-6, 1e-3, 1, 2.5, π − 1e-6, π.
- **Euler angles**, all 24 sequences: rotations exactly at gimbal lock and at
  10^-k (k = 1 … 16) from it, at both locks, on both sides, with random outer
  angles, plus 100 random rotations (for `as_euler`); angles with the middle
  one at and within 10^-k of lock, random angles in the principal ranges and
  in [−2π, 2π] (for `from_euler`).
"""


def write_report(path, results, quick: bool, elapsed: float) -> int:
    """Writes the page from ``results`` (of ``registry.run``: every case);
    returns the number of (row, dtype) results above their bound."""
    lines = [HEADER]
    lines.append("## Machine and versions\n")
    lines += _versions()
    lines.append(f"- {'quick set' if quick else 'full set'}, {elapsed:.0f} s\n")
    above = []
    lines.append("## Maximum error per operation (eps)\n")
    lines.append("| group | operation | inputs | n (f64) | float64 | float32 |")
    lines.append("|---|---|---|---|---|---|")
    for row in registry.rows(registry.Row):
        r64, r32 = (results[(row.key, d)] for d in DTYPES)
        cells = [row.group, row.op, row.inputs, str(r64[2])]
        cells += [_fmt(r64[0], row.bound), _fmt(r32[0], row.bound)]
        lines.append("| " + " | ".join(cells) + " |")
        for d in DTYPES:
            above += ["- " + f for f in row.failures(results[(row.key, d)], d)]
    euler = registry.rows(registry.EulerRow)
    ops = registry.EULER_OPS
    for op in ops:
        cells = []
        for d in DTYPES:
            worst = max(euler, key=lambda r, d=d: results[(r.key, d)][op][0])
            cells.append(_fmt(results[(worst.key, d)][op][0], worst.bounds[op]))
        lines.append(
            f"| SO3 | Euler {op} (all 24 sequences) | see below | | " + " | ".join(cells) + " |"
        )
    lines.append("")
    lines.append("## Euler angles per sequence (eps)\n")
    lines.append(
        "`as_euler`: angle between the input rotation and the exact rotation of the "
        "returned angles. Round trip: the same for `from_euler(as_euler(q))` in "
        "floating point.\n"
    )
    lines.append("| sequence | from_euler f64 | f32 | as_euler f64 | f32 | round trip f64 | f32 |")
    lines.append("|---|---|---|---|---|---|---|")
    for row in euler:
        cells = [_fmt(results[(row.key, d)][op][0], row.bounds[op]) for op in ops for d in DTYPES]
        lines.append(f"| `{row.seq}` | " + " | ".join(cells) + " |")
        for d in DTYPES:
            above += ["- " + f for f in row.failures(results[(row.key, d)], d)]
    lines.append("")
    lines.append("## Rows above the target\n")
    if above:
        lines += above
    else:
        lines.append("None: every row is within 4 eps.")
    lines.append(NOTES)
    pathlib.Path(path).write_text("\n".join(lines) + "\n")
    return len(above)


NOTES = """
## Notes

- `SO2` Jacobians and `ad` are exact constants (1 and 0); their rows show 0.
- The Jacobians of operations are evaluated by the Python layer from the core's
  adjoints and Jacobians (e.g. `J_τ = Ad(Y⁻¹) J_l(τ)` for a left plus, one
  matrix product); their rows include that product's rounding.
- The Euler round trip composes two operations (`as_euler`, then `from_euler`)
  and is held to the same bound: `as_euler` forms its `atan2` arguments in
  double-word arithmetic (nearly correctly rounded angles) and `from_euler`
  rounds each quaternion component once, so over 2·10⁷ float64 samples, at
  and near lock included, the worst round trip measured 3.5 eps
  (`tests/test_euler.py`; float32: 2.7). float32 batches compute in float64
  lanes at float32 grade — `atan2` arguments that are float32 products rounded
  once, or the double-word path within twice the lock tolerance of a lock —
  and round each result once.
- The set is thinned for the tests (`--quick`); ranking 10⁵ random inputs of
  the SO3 conversions in a wider float type and confirming the worst against
  mpmath is `tests/test_accuracy.py`'s job.
"""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="the small input set of the tests")
    ap.add_argument("--out", default=str(ROOT / "docs" / "accuracy.md"))
    ap.add_argument("--jobs", type=int, default=None, help="worker processes (default: CPUs)")
    ap.add_argument("-v", "--verbose", action="store_true")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()

    def progress(k, n, key, dtname, dt):
        if args.verbose:
            print(f"[{k}/{n}] {key} {dtname}: {dt:.1f} s", file=sys.stderr)

    results = registry.run(quick=args.quick, jobs=args.jobs, progress=progress)
    n_above = write_report(args.out, results, args.quick, time.perf_counter() - t0)
    print(f"wrote {args.out} ({time.perf_counter() - t0:.0f} s); rows above their bound: {n_above}")
    return 1 if n_above else 0


if __name__ == "__main__":
    sys.exit(main())

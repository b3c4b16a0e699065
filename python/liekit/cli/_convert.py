"""``liekit convert``: one rotation or pose, or a file of them, into other
representations (the representations are the records of :mod:`._reprs`)."""

from __future__ import annotations

import argparse
import itertools
import re
import sys

import numpy as np

from .. import SE3, SO3
from ._parse import CliError, check_seq, numbers, one_line, parse_outputs, split
from ._reprs import INPUTS, REPRS, fmt

_SEQ_RE = re.compile(r"^[xyzXYZ]{3}$")
_INDEX_RE = re.compile(r" at index \([^)]*\)")
_PROJECT_WARN = 1e-6  # max |MᵀM − I| above which a projected matrix is reported


# ------------------------------------------------------------ conversions


def _build(rep, arr, seq, degrees, linenos) -> SO3 | SE3:
    """The SO3 (rotation input) or SE3 (pose input) batch of shape (N,) of an (N, k)
    array of numbers, with liekit's errors turned into :class:`CliError`.

    In batch mode the first bad row is located and its line number reported.
    A pose whose translation overflows (``tangent`` with a huge ρ) is an error too.
    """
    build = INPUTS[rep].build
    try:
        obj = build(arr, seq, degrees)
    except (ValueError, TypeError) as e:
        first = e
    else:
        if isinstance(obj, SE3):
            _check_finite(obj.translation(), f"{rep}: the translation", linenos)
        return obj
    if linenos is not None:
        for i, line in enumerate(linenos):
            try:
                build(arr[i : i + 1], seq, degrees)
            except (ValueError, TypeError) as e:
                raise CliError(f"line {line}: {_strip_index(e)}") from None
    raise CliError(_strip_index(first)) from None


def _check_finite(vals: np.ndarray, what: str, linenos) -> None:
    """Raises :class:`CliError` naming the first row of ``vals`` with a non-finite entry
    (results of finite input that overflowed float64)."""
    bad = ~np.isfinite(np.asarray(vals, dtype=np.float64).reshape(len(vals), -1)).all(axis=1)
    if bad.any():
        i = int(np.argmax(bad))
        where = f"line {linenos[i]}: " if linenos is not None else ""
        raise CliError(f"{where}{what} overflows (a number beyond the float64 range)")


def _strip_index(e: Exception) -> str:
    """liekit's message without its ``at index (i,)`` (the CLI names lines instead)."""
    return one_line(_INDEX_RE.sub("", str(e)))


def _as_pose(obj: SO3 | SE3) -> SE3:
    """``obj`` as poses: a rotation becomes the pose with zero translation."""
    if isinstance(obj, SE3):
        return obj
    return SE3.from_rotation_translation(obj, np.zeros(obj.shape + (3,)))


def _compute(obj: SO3 | SE3, name: str, seq: str | None, degrees: bool, canonical: bool):
    """The values of one output for a batch: ``(N, k)`` floats, plus the gimbal-lock
    mask ``(N,)`` for Euler angles (else None). Rotation outputs of a pose are those
    of its rotation part; pose outputs of a rotation, those of a zero translation."""
    r = REPRS[name]
    if r.pose:
        target = _as_pose(obj)
    else:
        target = obj.rotation() if isinstance(obj, SE3) else obj
    return r.compute(target, seq, degrees, canonical)


def _matrix_warning(rep: str, arr: np.ndarray, linenos) -> str | None:
    """A warning if input matrices (3×3, or the rotation blocks of 4×4 ones) were not
    orthogonal to rounding (then projected)."""
    blocks = INPUTS[rep].rotation_blocks
    if blocks is None:
        return None
    m = blocks(arr)
    dev = np.abs(np.swapaxes(m, -1, -2) @ m - np.eye(3)).max(axis=(-2, -1))
    bad = np.flatnonzero(dev > _PROJECT_WARN)
    if bad.size == 0:
        return None
    i = bad[0]
    where = f"; first on line {linenos[i]}" if linenos is not None else ""
    return (
        f"liekit: warning: {bad.size} input matrix(es) not orthogonal "
        f"(max |M^T M - I| = {dev[i]:.3g}{where}); used the nearest rotation"
    )


# ---------------------------------------------------------------- reading


def _read_rows(path: str, rep: str, stdin) -> tuple[list[list[float]], list[int]]:
    """Rows of numbers and their line numbers from ``path`` (``-`` = ``stdin``).

    A UTF-8 byte-order mark at the start (Excel's "CSV UTF-8") is dropped.
    """
    try:
        if path == "-":
            lines = stdin.read().removeprefix("\ufeff").splitlines()
        else:
            with open(path, encoding="utf-8-sig") as fh:
                lines = fh.read().splitlines()
    except (OSError, UnicodeDecodeError) as e:
        reason = one_line(getattr(e, "strerror", None) or e)
        raise CliError(f"cannot read {path!r}: {reason}") from None
    header = INPUTS[rep].input_header()
    rows, linenos = [], []
    for k, line in enumerate(lines, start=1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        tokens = split([text], where=f"line {k}: ")
        if not rows and header is not None and tokens == header:
            continue
        rows.append(numbers(tokens, rep, where=f"line {k}: "))
        linenos.append(k)
    return rows, linenos


# ---------------------------------------------------------------- writing


def _write_csv(out, outputs, results, full: bool) -> None:
    """Header row, then one row per rotation or pose; each float round-trips exactly.

    ``full`` (no ``--to``): an output whose columns were all written already is left
    out (``quat-wxyz`` after ``quat``; for a pose ``pose-wxyz``, ``translation``,
    ``quat``, ``quat-wxyz`` and ``matrix`` after ``pose`` and ``matrix4``).
    """
    header, blocks = [], []
    keep, seen = [], set()
    for i, (name, seq) in enumerate(outputs):
        cols = REPRS[name].column_names(seq)
        if full and seen.issuperset(cols):
            continue
        seen.update(cols)
        keep.append(i)
    for i in keep:
        name, seq = outputs[i]
        header.extend(REPRS[name].column_names(seq))
        if results is None:
            continue
        vals, flag = results[i]
        blocks.append(np.asarray(vals, dtype=np.float64).tolist())  # Python floats: repr
        if flag is not None:
            blocks.append(np.asarray(flag, dtype=np.int64).reshape(-1, 1).tolist())
    out.write(",".join(header) + "\n")
    chain = itertools.chain.from_iterable
    out.writelines(",".join(map(repr, chain(parts))) + "\n" for parts in zip(*blocks, strict=True))


def _write_human(out, rep, values, seq_in, degrees, outputs, results) -> None:
    """Labelled sections for one rotation or pose."""
    unit = "degrees" if degrees else "radians"
    src = f"{rep} {seq_in}" if seq_in else rep
    nums = " ".join(fmt(v) for v in values)
    ang = INPUTS[rep].input_unit.format(unit=unit)
    out.write(f"input: {src} {nums}{ang}\n")
    part_said = not INPUTS[rep].pose
    for (name, seq), (vals, flag) in zip(outputs, results, strict=True):
        r = REPRS[name]
        if not r.pose and not part_said:
            out.write("\n== the rotation part R of the pose ==\n")
            part_said = True
        out.write("\n")
        out.write(r.human(vals[0], seq, None if flag is None else flag[0], unit))


# ---------------------------------------------------------------- command


def convert(args: argparse.Namespace, out=None, err=None, stdin=None) -> int:
    """Runs ``liekit convert`` for parsed ``args``; raises :class:`CliError` on bad input."""
    out = sys.stdout if out is None else out
    err = sys.stderr if err is None else err
    stdin = sys.stdin if stdin is None else stdin
    rep = args.rep
    if rep is None:
        raise CliError(
            "convert needs a representation and its numbers, e.g. "
            "'liekit convert euler xyz 10 20 30 --degrees' (see 'liekit convert --help')"
        )
    if rep not in INPUTS:
        raise CliError(f"unknown representation {rep!r}; choose from {', '.join(INPUTS)}")
    r = INPUTS[rep]
    values = split(args.values, where=f"{rep}: ")
    seq_in = None
    if r.takes_seq:
        example = f"'liekit convert {rep} xyz 10 20 30'"
        if not values:
            raise CliError(f"{rep} needs a sequence, e.g. {example}")
        seq_in = values.pop(0)
        if not _SEQ_RE.match(seq_in):
            raise CliError(
                f"{rep}: {seq_in!r} is not an Euler sequence; give one first, e.g. {example}"
            )
        check_seq(seq_in, rep)
    outputs = parse_outputs(args.to, args.seq, pose=r.pose)
    if args.file is not None:
        if values:
            raise CliError("give the numbers on the command line or --file, not both")
        rows, linenos = _read_rows(args.file, rep, stdin)
    else:
        if not values:
            raise CliError(f"{rep}: no numbers given (or use --file PATH, --file - for stdin)")
        rows, linenos = [numbers(values, rep)], None
    arr = np.array(rows, dtype=np.float64).reshape(len(rows), r.n_inputs)
    full = not args.to
    if arr.shape[0] == 0:  # a file without rotations or poses: the header alone
        _write_csv(out, outputs, None, full)
        return 0
    obj = _build(rep, arr, seq_in, args.degrees, linenos)
    results = [_compute(obj, name, seq, args.degrees, args.canonical) for name, seq in outputs]
    for (name, _), (vals, _) in zip(outputs, results, strict=True):
        _check_finite(vals, f"the {name} output", linenos)  # e.g. log T for t near 1e308
    warning = _matrix_warning(rep, arr, linenos)
    if warning:
        err.write(warning + "\n")
    if args.file is not None or args.csv:
        _write_csv(out, outputs, results, full)
    else:
        _write_human(out, rep, rows[0], seq_in, args.degrees, outputs, results)
    return 0

"""The ``liekit`` command: ``liekit tour`` and ``liekit convert``.

``liekit tour`` walks through the seed text (``3d-rotation-and-lie-group.md``)
on live numbers. ``liekit convert`` turns one rotation or pose (rigid motion,
SE(3)), or a file of them, from any representation into the others::

    liekit convert euler xyz 10 20 30 --degrees
    liekit convert quat 0 0 0.3826834 0.9238795 --to matrix
    liekit convert quat --file rots.txt --to rotvec > rotvecs.csv
    liekit convert euler ZYX --file - --degrees < angles.txt
    liekit convert pose 1 2 3 0 0 0.3826834 0.9238795 --to matrix4
    liekit convert matrix4 --file poses.csv --to pose --to euler:ZYX

Errors in the input print one line, ``liekit: error: <message>``, on stderr and
exit with status 2. :func:`main` takes ``argv`` and returns the exit status, so
it can be called in-process.
"""

from __future__ import annotations

import argparse
import itertools
import os
import re
import sys

import numpy as np

from . import SE3, SO3, __version__
from . import _tutorial as tut

__all__ = ["main", "build_parser", "convert", "tour", "CliError"]

# ------------------------------------------------------------------ tables

#: Input representations: name -> (number of values, names of the values).
INPUTS = {
    "quat": (4, "X Y Z W"),
    "quat-wxyz": (4, "W X Y Z"),
    "matrix": (9, "m00 m01 m02 m10 m11 m12 m20 m21 m22"),
    "rotvec": (3, "X Y Z"),
    "axis-angle": (4, "AX AY AZ ANGLE"),
    "euler": (3, "A B C"),
    "pose": (7, "X Y Z QX QY QZ QW"),
    "pose-wxyz": (7, "X Y Z QW QX QY QZ"),
    "matrix4": (16, "m00 m01 ... m33, row-major, last row 0 0 0 1"),
    "tangent": (6, "RHO_X RHO_Y RHO_Z PHI_X PHI_Y PHI_Z"),
}

#: Input representations of a pose (an element of SE(3)); the others are rotations.
POSE_INPUTS = ("pose", "pose-wxyz", "matrix4", "tangent")

#: Output representations of a rotation, in the order of the full report.
OUTPUTS = ("quat", "quat-wxyz", "matrix", "rotvec", "axis-angle", "euler")

#: Output representations of a pose, in the order of the full report (which goes
#: on with every rotation output, of the pose's rotation part).
POSE_OUTPUTS = ("pose", "pose-wxyz", "matrix4", "tangent", "translation")

_SEQ_RE = re.compile(r"^[xyzXYZ]{3}$")
_INDEX_RE = re.compile(r" at index \([^)]*\)")
_HUMAN_DIGITS = 12
_PROJECT_WARN = 1e-6  # max |MᵀM − I| above which a projected matrix is reported


class CliError(Exception):
    """A user error: reported as ``liekit: error: <message>``, exit status 2."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line, ``liekit: error: …``."""

    def error(self, message):
        """Prints a one-line error naming the help command, exits with status 2."""
        hint = f"{self.prog} --help"
        self.exit(2, f"liekit: error: {_one_line(message)} (see '{hint}')\n")


def _one_line(message) -> str:
    """``message`` as one line: runs of whitespace, newlines included, become one space."""
    return " ".join(str(message).split())


# ----------------------------------------------------------------- parsing


_CONVERT_EPILOG = """\
rotations (REPR, followed by its numbers):
  quat        X Y Z W                 Hamilton quaternion, scalar last (liekit's order)
  quat-wxyz   W X Y Z                 the same, scalar first
  matrix      m00 m01 ... m22         9 numbers, row-major (near-orthogonal input is
                                      projected to the nearest rotation)
  rotvec      X Y Z                   rotation vector ω = θ u (the log map)
  axis-angle  AX AY AZ ANGLE          axis of any non-zero norm, angle
  euler       SEQ A B C               scipy's rules: lowercase SEQ = extrinsic (fixed
                                      axes), uppercase = intrinsic; angles in SEQ order

poses (rigid motions T = (R, t), mapping a point p to R p + t):
  pose        X Y Z QX QY QZ QW       translation, then the quaternion scalar last
  pose-wxyz   X Y Z QW QX QY QZ       translation, then the quaternion scalar first
  matrix4     m00 m01 ... m33         16 numbers, row-major, [[R, t], [0 0 0 1]]; the
                                      last row must be 0 0 0 1 (R is projected as
                                      for matrix)
  tangent     RHO_X .. RHO_Z PHI_X .. PHI_Z
                                      SE(3) tangent τ = [ρ, φ], translation part first:
                                      T = exp(τ), R = exp(φ), t = V(φ) ρ

outputs (--to, may be repeated):
  of a rotation, or of the rotation part of a pose:
    quat, quat-wxyz, matrix, rotvec, axis-angle, euler (in --seq), euler:SEQ
  of a pose (a rotation input is the pose with zero translation):
    pose, pose-wxyz, matrix4, tangent (τ = log T), translation
  Without --to, a rotation prints every rotation output; a pose prints every pose
  output, then every output of its rotation part.

Numbers may be separated by spaces or commas. Angles are radians unless --degrees
(it applies to input and output angles, including φ of a tangent, which is the
rotation vector of R; ρ and translations are lengths, in the input's units).
Quaternions are printed with w >= 0 unless --no-canonical.

batch mode (--file PATH, or --file - for stdin): one rotation or pose per line,
numbers separated by whitespace or commas; empty lines and lines starting with #
are skipped, as is a first line equal to the CSV header liekit writes for REPR
(e.g. x,y,z,qx,qy,qz,qw for pose; m00,...,m33 for matrix4; rho_x,...,phi_z for
tangent). For euler, SEQ stays on the command line. Errors name the line. The
output is CSV with a header row, full precision (round-trippable floats).
Without --to, every column, each once: for a rotation qx,qy,qz,qw, m00..m22,
rotvec_x.., axis_x..,angle, the Euler angles euler_SEQ_1..3 and gimbal_lock (0/1);
for a pose x,y,z,qx,qy,qz,qw, m00..m33, rho_x..phi_z, then rotvec_x.. and the rest.

examples:
  liekit convert euler xyz 10 20 30 --degrees
  liekit convert euler xyz 10 20 30 --degrees --to quat --to euler:ZYX
  liekit convert matrix 0,-1,0,1,0,0,0,0,1 --to axis-angle --degrees
  liekit convert quat --file rots.txt --to matrix > matrices.csv
  printf '1 2 3\\n0.1 0 0\\n' | liekit convert rotvec --file - --to quat
  liekit convert pose 1 2 3 0 0 0.3826834 0.9238795 --to matrix4 --to euler:xyz
  liekit convert tangent 1 0 0 0 0 1.5707963 --to pose
  liekit convert matrix4 --file poses.csv --to pose > poses_xyzq.csv
"""


def build_parser() -> tuple[argparse.ArgumentParser, dict[str, argparse.ArgumentParser]]:
    """The top-level parser and the parser of each subcommand (by name)."""
    parser = _Parser(
        prog="liekit",
        description=(
            "liekit: rotations as Lie groups. 'liekit tour' walks through the seed text "
            "on live numbers; 'liekit convert' converts rotations and poses between "
            "representations."
        ),
        epilog="Run 'liekit COMMAND --help' for the options of a command.",
    )
    parser.add_argument("--version", action="version", version=f"liekit {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    tour_p = sub.add_parser(
        "tour",
        help="a short walkthrough of the seed text on live numbers",
        description=(
            "Euler order (eqs. 4, 5), the small-angle approximation (6), exp as a product "
            "limit (7, 8) and as a series (9) against Rodrigues (10), the log round trip "
            "(12-14) including θ = π, and gimbal lock, computed live with liekit and numpy."
        ),
    )
    tour_p.set_defaults(command="tour")
    conv = sub.add_parser(
        "convert",
        help="convert rotations and poses between representations",
        usage=(
            "%(prog)s REPR [VALUE ...] [--to OUT] [--seq SEQ] [--degrees]\n"
            "       [--file PATH] [--csv] [--no-canonical]"
        ),
        description="Convert one rotation or pose (or a file of them) to other representations.",
        epilog=_CONVERT_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    conv.add_argument("rep", metavar="REPR", nargs="?", help="input representation (see below)")
    conv.add_argument(
        "values",
        metavar="VALUE",
        nargs="*",
        help="the numbers of the rotation or pose (for euler: SEQ, then 3 angles)",
    )
    conv.add_argument(
        "--to",
        action="append",
        metavar="OUT",
        help="output only this representation (repeatable); default: all of them",
    )
    conv.add_argument(
        "--seq", default="xyz", help="Euler sequence of the 'euler' output (default: xyz)"
    )
    conv.add_argument("--degrees", action="store_true", help="angles in degrees (input and output)")
    conv.add_argument(
        "--file",
        "-f",
        metavar="PATH",
        help="read one rotation or pose per line from PATH ('-' = stdin); writes CSV",
    )
    conv.add_argument(
        "--csv", action="store_true", help="CSV output for a single rotation or pose as well"
    )
    conv.add_argument(
        "--no-canonical",
        dest="canonical",
        action="store_false",
        help="keep liekit's sign of the quaternion (default: the sign with w >= 0)",
    )
    conv.set_defaults(command="convert")
    return parser, {"tour": tour_p, "convert": conv}


def _is_numbers(token: str) -> bool:
    """Whether ``token`` is a number or a comma-separated list of numbers."""
    try:
        [float(p) for p in token.split(",") if p]
    except ValueError:
        return False
    return any(token.split(","))


def _protect_negative_numbers(argv: list[str]) -> list[str]:
    """Makes numbers such as ``-1e-3`` or ``-inf`` reach argparse as positionals.

    argparse only recognizes plain negative numbers (``-1``, ``-0.5``); a leading
    space marks any other token starting with ``-`` as a positional, and
    ``float()`` ignores the space. The value of ``--file`` is left alone.
    """
    out = []
    for i, tok in enumerate(argv):
        after_file = i > 0 and argv[i - 1] in ("--file", "-f")
        if tok.startswith("-") and len(tok) > 1 and not after_file and _is_numbers(tok):
            tok = " " + tok
        out.append(tok)
    return out


def _split(tokens) -> list[str]:
    """Tokens split further at commas and whitespace, empty pieces dropped."""
    out = []
    for tok in tokens:
        out.extend(tok.replace(",", " ").split())
    return out


def _numbers(tokens: list[str], rep: str, where: str = "") -> list[float]:
    """Parses the numbers of one rotation of representation ``rep``."""
    n, what = INPUTS[rep]
    if len(tokens) != n:
        raise CliError(f"{where}{rep} needs {n} numbers ({what}), got {len(tokens)}")
    try:
        return [float(tok) for tok in tokens]
    except ValueError:
        bad = next(tok for tok in tokens if not _is_numbers(tok))
        raise CliError(f"{where}{bad!r} is not a number") from None


def _check_seq(seq: str, what: str) -> str:
    """Validates an Euler sequence with liekit itself; ``what`` names the argument."""
    try:
        SO3.identity().as_euler(seq, return_gimbal_lock=True)
    except (ValueError, TypeError) as e:
        raise CliError(f"{what}: {_one_line(e)}") from None
    return seq


def _parse_outputs(to, seq: str, pose: bool = False) -> list[tuple[str, str | None]]:
    """The requested outputs as ``(name, euler_seq_or_None)``; if ``to`` is None, all
    of them: every rotation output, preceded by every pose output if ``pose``."""
    if not to:
        names = POSE_OUTPUTS + OUTPUTS if pose else OUTPUTS
        return [(name, _check_seq(seq, "--seq") if name == "euler" else None) for name in names]
    outs = []
    for item in to:
        name, sep, s = item.partition(":")
        if name not in OUTPUTS + POSE_OUTPUTS or (sep and name != "euler"):
            choices = ", ".join(OUTPUTS[:-1] + POSE_OUTPUTS) + ", euler, euler:SEQ"
            raise CliError(f"--to: unknown output {item!r}; choose from {choices}")
        if name == "euler":
            s = _check_seq(s, f"--to {item}") if sep else _check_seq(seq, "--seq")
        outs.append((name, s if name == "euler" else None))
    return outs


# ------------------------------------------------------------ conversions


def _rotations(rep: str, arr: np.ndarray, seq: str | None, degrees: bool) -> SO3 | SE3:
    """An SO3 (rotation inputs) or SE3 (pose inputs) batch of shape (N,) from an
    (N, k) array of numbers."""
    if rep in POSE_INPUTS:
        return _poses(rep, arr, degrees)
    if rep == "quat":
        return SO3.from_quat(arr)
    if rep == "quat-wxyz":
        return SO3.from_quat(arr, scalar_first=True)
    if rep == "matrix":
        return SO3.from_matrix(arr.reshape(-1, 3, 3))
    if rep == "rotvec":
        return SO3.from_rotvec(arr, degrees=degrees)
    if rep == "axis-angle":
        # Batched on purpose: from_axis_angle of one (3,) axis and a scalar angle
        # returns shape (1,) rather than ().
        return SO3.from_axis_angle(arr[:, :3], arr[:, 3], degrees=degrees)
    return SO3.from_euler(seq, arr, degrees=degrees)


def _poses(rep: str, arr: np.ndarray, degrees: bool) -> SE3:
    """An SE3 batch of shape (N,) from an (N, k) array of pose numbers."""
    if rep == "matrix4":
        return SE3.from_matrix(arr.reshape(-1, 4, 4))
    if rep == "tangent":
        tau = arr.copy()
        if degrees:
            tau[:, 3:] = np.deg2rad(tau[:, 3:])
        return SE3.exp(tau)
    # Built from its parts (not SE3.from_params) so that errors name the part:
    # "quaternion has zero norm", "translation has a NaN or infinite entry".
    rot = SO3.from_quat(arr[:, 3:], scalar_first=rep == "pose-wxyz")
    return SE3.from_rotation_translation(rot, arr[:, :3])


def _build(rep, arr, seq, degrees, linenos) -> SO3 | SE3:
    """:func:`_rotations` with liekit's errors turned into :class:`CliError`.

    In batch mode the first bad row is located and its line number reported.
    A pose whose translation overflows (``tangent`` with a huge ρ) is an error too.
    """
    try:
        obj = _rotations(rep, arr, seq, degrees)
    except (ValueError, TypeError) as e:
        first = e
    else:
        if isinstance(obj, SE3):
            _check_finite(obj.translation(), f"{rep}: the translation", linenos)
        return obj
    if linenos is not None:
        for i, line in enumerate(linenos):
            try:
                _rotations(rep, arr[i : i + 1], seq, degrees)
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
    return _one_line(_INDEX_RE.sub("", str(e)))


def _columns(name: str, seq: str | None) -> list[str]:
    """CSV column names of one output (of an input representation, for the header
    skipped in batch files). Equal names mean equal numbers (``qx`` of ``quat`` and of
    ``pose``; ``m01`` of ``matrix`` and of ``matrix4``)."""
    if name in ("pose", "pose-wxyz"):
        return ["x", "y", "z"] + _columns("quat" if name == "pose" else "quat-wxyz", None)
    if name == "matrix4":
        return [f"m{i}{j}" for i in range(4) for j in range(4)]
    if name == "tangent":
        return ["rho_x", "rho_y", "rho_z", "phi_x", "phi_y", "phi_z"]
    if name == "translation":
        return ["x", "y", "z"]
    if name == "quat":
        return ["qx", "qy", "qz", "qw"]
    if name == "quat-wxyz":
        return ["qw", "qx", "qy", "qz"]
    if name == "matrix":
        return [f"m{i}{j}" for i in range(3) for j in range(3)]
    if name == "rotvec":
        return ["rotvec_x", "rotvec_y", "rotvec_z"]
    if name == "axis-angle":
        return ["axis_x", "axis_y", "axis_z", "angle"]
    return [f"euler_{seq}_{k}" for k in (1, 2, 3)] + ["gimbal_lock"]


def _as_pose(obj: SO3 | SE3) -> SE3:
    """``obj`` as poses: a rotation becomes the pose with zero translation."""
    if isinstance(obj, SE3):
        return obj
    return SE3.from_rotation_translation(obj, np.zeros(obj.shape + (3,)))


def _compute(obj: SO3 | SE3, name: str, seq: str | None, degrees: bool, canonical: bool):
    """The values of one output for a batch: ``(N, k)`` floats, plus the gimbal-lock
    mask ``(N,)`` for Euler angles (else None). Rotation outputs of a pose are those
    of its rotation part; pose outputs of a rotation, those of a zero translation."""
    n = obj.size
    if name in POSE_OUTPUTS:
        pose = _as_pose(obj)
        if name in ("pose", "pose-wxyz"):
            q = pose.rotation().as_quat(canonical=canonical, scalar_first=name == "pose-wxyz")
            return np.column_stack([pose.translation(), q]), None
        if name == "matrix4":
            return pose.as_matrix().reshape(n, 16), None
        if name == "tangent":
            tau = pose.log()
            if degrees:
                tau[:, 3:] = np.rad2deg(tau[:, 3:])
            return tau, None
        return pose.translation(), None
    rot = obj.rotation() if isinstance(obj, SE3) else obj
    if name == "quat":
        return rot.as_quat(canonical=canonical), None
    if name == "quat-wxyz":
        return rot.as_quat(canonical=canonical, scalar_first=True), None
    if name == "matrix":
        return rot.as_matrix().reshape(n, 9), None
    if name == "rotvec":
        return rot.as_rotvec(degrees=degrees), None
    if name == "axis-angle":
        axis, angle = rot.as_axis_angle(degrees=degrees)
        return np.column_stack([axis, np.reshape(angle, n)]), None
    angles, lock = rot.as_euler(seq, degrees=degrees, return_gimbal_lock=True)
    return angles, np.reshape(lock, n)


def _matrix_warning(arr: np.ndarray, linenos) -> str | None:
    """A warning if input matrices (3×3, or the rotation blocks of 4×4 ones) were not
    orthogonal to rounding (then projected)."""
    m = arr.reshape(-1, 3, 3) if arr.shape[1] == 9 else arr.reshape(-1, 4, 4)[:, :3, :3]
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
    """Rows of numbers and their line numbers from ``path`` (``-`` = ``stdin``)."""
    try:
        if path == "-":
            lines = stdin.read().splitlines()
        else:
            with open(path, encoding="utf-8") as fh:
                lines = fh.read().splitlines()
    except (OSError, UnicodeDecodeError) as e:
        reason = _one_line(getattr(e, "strerror", None) or e)
        raise CliError(f"cannot read {path!r}: {reason}") from None
    header = _header_of_input(rep)
    rows, linenos = [], []
    for k, line in enumerate(lines, start=1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        tokens = _split([text])
        if not rows and header is not None and tokens == header:
            continue
        rows.append(_numbers(tokens, rep, where=f"line {k}: "))
        linenos.append(k)
    return rows, linenos


def _header_of_input(rep: str) -> list[str] | None:
    """The CSV columns liekit writes for ``rep`` (skipped if they head a file)."""
    if rep == "euler":
        return None
    return _columns(rep, None)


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
        cols = _columns(name, seq)
        if full and seen.issuperset(cols):
            continue
        seen.update(cols)
        keep.append(i)
    for i in keep:
        name, seq = outputs[i]
        header.extend(_columns(name, seq))
        if results is None:
            continue
        vals, lock = results[i]
        blocks.append(np.asarray(vals, dtype=np.float64).tolist())  # Python floats: repr
        if lock is not None:
            blocks.append(np.asarray(lock, dtype=np.int64).reshape(-1, 1).tolist())
    out.write(",".join(header) + "\n")
    chain = itertools.chain.from_iterable
    out.writelines(",".join(map(repr, chain(parts))) + "\n" for parts in zip(*blocks, strict=True))


def _fmt(x: float) -> str:
    """One number for human output, with 12 significant digits."""
    return f"{float(x) + 0.0:.{_HUMAN_DIGITS}g}"  # + 0.0 turns -0.0 into 0.0


def _row(vals) -> str:
    """A row of right-aligned numbers for human output."""
    return "  " + " ".join(_fmt(v).rjust(_HUMAN_DIGITS + 7) for v in vals)


def _line(vals) -> str:
    """A long row of numbers (a pose, a tangent) for human output: compact, one line,
    so that it can be pasted back as input."""
    return "  " + "  ".join(_fmt(v) for v in vals)


def _is_proper(seq: str) -> bool:
    """Whether ``seq`` is a proper Euler sequence (first axis = last, e.g. zxz)."""
    return seq[0].lower() == seq[2].lower()


def _write_human(out, rep, values, seq_in, degrees, outputs, results) -> None:
    """Labelled sections for one rotation or pose."""
    unit = "degrees" if degrees else "radians"
    src = f"{rep} {seq_in}" if seq_in else rep
    nums = " ".join(_fmt(v) for v in values)
    ang = f" ({unit})" if rep in ("rotvec", "axis-angle", "euler") else ""
    if rep == "tangent":
        ang = f" (φ in {unit})"
    out.write(f"input: {src} {nums}{ang}\n")
    part_said = rep not in POSE_INPUTS
    for (name, seq), (vals, lock) in zip(outputs, results, strict=True):
        v = vals[0]
        if name in OUTPUTS and not part_said:
            out.write("\n== the rotation part R of the pose ==\n")
            part_said = True
        out.write("\n")
        if name == "pose":
            out.write("pose [x, y, z, qx, qy, qz, qw] (translation, quaternion scalar last):\n")
            out.write(_line(v) + "\n")
        elif name == "pose-wxyz":
            out.write("pose [x, y, z, qw, qx, qy, qz] (translation, quaternion scalar first):\n")
            out.write(_line(v) + "\n")
        elif name == "matrix4":
            out.write("homogeneous matrix T = [[R, t], [0 0 0 1]] (T @ [p, 1] = [R p + t, 1]):\n")
            for i in range(4):
                out.write(_row(v[4 * i : 4 * i + 4]) + "\n")
        elif name == "tangent":
            out.write(f"tangent τ = log T = [ρ, φ] (ρ: translation part; φ in {unit}):\n")
            out.write(_line(v) + "\n")
        elif name == "translation":
            out.write("translation t (T maps p to R p + t):\n" + _row(v) + "\n")
        elif name == "quat":
            out.write("quaternion [x, y, z, w] (scalar last):\n" + _row(v) + "\n")
        elif name == "quat-wxyz":
            out.write("quaternion [w, x, y, z] (scalar first):\n" + _row(v) + "\n")
        elif name == "matrix":
            out.write("rotation matrix (R @ v rotates v):\n")
            for i in range(3):
                out.write(_row(v[3 * i : 3 * i + 3]) + "\n")
        elif name == "rotvec":
            out.write(f"rotation vector ω = θ u ({unit}):\n" + _row(v) + "\n")
        elif name == "axis-angle":
            out.write(f"axis-angle ({unit}):\n")
            out.write("  axis:" + _row(v[:3])[6:] + "\n")
            out.write("  angle:" + _row(v[3:])[7:] + "\n")
        else:
            kind = "extrinsic, fixed axes" if seq.islower() else "intrinsic, moving axes"
            out.write(f"Euler angles {seq} ({kind}; {unit}):\n" + _row(v) + "\n")
            if lock[0]:
                limit = "0 or 180°" if _is_proper(seq) else "±90°"
                how = "difference or sum"
                out.write(
                    f"  gimbal lock: YES (middle angle at {limit}); only the {how} of the\n"
                    "  first and third angles is determined, and this split is one choice\n"
                )
            else:
                out.write("  gimbal lock: no\n")


# --------------------------------------------------------------- commands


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
    is_pose = rep in POSE_INPUTS
    values = _split(args.values)
    seq_in = None
    if rep == "euler":
        if not values:
            raise CliError("euler needs a sequence, e.g. 'liekit convert euler xyz 10 20 30'")
        seq_in = values.pop(0)
        if not _SEQ_RE.match(seq_in):
            raise CliError(
                f"euler: {seq_in!r} is not an Euler sequence; give one first, "
                "e.g. 'liekit convert euler xyz 10 20 30'"
            )
        _check_seq(seq_in, "euler")
    outputs = _parse_outputs(args.to, args.seq, pose=is_pose)
    if args.file is not None:
        if values:
            raise CliError("give the numbers on the command line or --file, not both")
        rows, linenos = _read_rows(args.file, rep, stdin)
    else:
        if not values:
            raise CliError(f"{rep}: no numbers given (or use --file PATH, --file - for stdin)")
        rows, linenos = [_numbers(values, rep)], None
    k = INPUTS[rep][0]
    arr = np.array(rows, dtype=np.float64).reshape(len(rows), k)
    full = not args.to
    if arr.shape[0] == 0:  # a file without rotations or poses: the header alone
        _write_csv(out, outputs, None, full)
        return 0
    obj = _build(rep, arr, seq_in, args.degrees, linenos)
    results = [_compute(obj, name, seq, args.degrees, args.canonical) for name, seq in outputs]
    for (name, _), (vals, _) in zip(outputs, results, strict=True):
        _check_finite(vals, f"the {name} output", linenos)  # e.g. log T for t near 1e308
    if rep in ("matrix", "matrix4"):
        warning = _matrix_warning(arr, linenos)
        if warning:
            err.write(warning + "\n")
    if args.file is not None or args.csv:
        _write_csv(out, outputs, results, full)
    else:
        _write_human(out, rep, rows[0], seq_in, args.degrees, outputs, results)
    return 0


# ------------------------------------------------------------------- tour


def _m(R, fmt="{: .4f}") -> list[str]:
    """A 3×3 matrix as three bracketed rows of text (for the tour)."""
    return ["[" + " ".join(fmt.format(x + 0.0) for x in row) + " ]" for row in R]


def _angle_between(A, B) -> float:
    """The angle (radians) of the rotation taking matrix ``A`` to matrix ``B``."""
    return float((SO3.from_matrix(A).inverse() @ SO3.from_matrix(B)).magnitude())


def tour(out=None) -> int:
    """Prints the walkthrough of the seed on live numbers (``liekit tour``)."""
    out = sys.stdout if out is None else out
    w = out.write
    d2r = np.deg2rad
    w("liekit tour: the seed '3D rotation and Lie group' on live numbers\n")
    w("=" * 66 + "\n")
    w(
        "Conventions: rotations are active (R @ v rotates v); quaternions are Hamilton,\n"
        "stored [x, y, z, w] (scalar last); Euler sequences follow scipy: lowercase =\n"
        "extrinsic (fixed axes), uppercase = intrinsic (moving axes), angles in sequence\n"
        'order. Seed R_xyz(α, β, γ) = Rz(γ) Ry(β) Rx(α) is SO3.from_euler("xyz", [α, β, γ]).\n'
    )

    # 1. Euler order
    a, b, g = d2r([10.0, 20.0, 30.0])
    r_xyz = tut.rz(g) @ tut.ry(b) @ tut.rx(a)
    r_zxy = tut.ry(b) @ tut.rx(a) @ tut.rz(g)
    w("\n1. Euler order matters (eqs. 4 and 5), α, β, γ = 10°, 20°, 30° about x, y, z\n")
    w(f"   {'R_xyz = Rz Ry Rx (eq. 4)':<30}    R_zxy = Ry Rx Rz (eq. 5)\n")
    for left, right in zip(_m(r_xyz), _m(r_zxy), strict=True):
        w(f"   {left:<30}    {right}\n")
    diff = np.abs(r_xyz - r_zxy).max()
    ang = np.rad2deg(_angle_between(r_xyz, r_zxy))
    w(f"   max |R_xyz - R_zxy| = {diff:.4f}: the two differ by a rotation of {ang:.3f}°.\n")
    e4 = np.abs(SO3.from_euler("xyz", [a, b, g]).as_matrix() - r_xyz).max()
    e5 = np.abs(SO3.from_euler("zxy", [g, a, b]).as_matrix() - r_zxy).max()
    w(
        f'   liekit: from_euler("xyz", [α, β, γ]) matches eq. 4 to {e4:.1e},\n'
        f'           from_euler("zxy", [γ, α, β]) matches eq. 5 to {e5:.1e}.\n'
    )

    # 2. Small angles
    w("\n2. Small angles (eq. 6): cos a ≈ 1, sin a ≈ a, sin a sin b ≈ 0 in eqs. 4 and 5\n")
    w("   (the seed says 8 and 9). With α = β = γ = θ both orders tend to I + [ω]x,\n")
    w("   and to each other, with an error ~ θ²:\n")
    w("        θ    max|R_xyz - (I+[ω]x)|   / θ²    max|R_xyz - R_zxy|   / θ²\n")
    for th in (0.1, 0.05, 0.025):
        rx = SO3.from_euler("xyz", [th, th, th]).as_matrix()
        rz = SO3.from_euler("zxy", [th, th, th]).as_matrix()
        e_lin = np.abs(rx - (np.eye(3) + tut.hat([th, th, th]))).max()
        e_ord = np.abs(rx - rz).max()
        w(
            f"   {th:6.3f}        {e_lin:.3e}        {e_lin / th**2:.3f}"
            f"        {e_ord:.3e}        {e_ord / th**2:.3f}\n"
        )

    # 3. Product limit
    om = np.array([0.3, -0.5, 0.9])
    theta = float(np.linalg.norm(om))
    R = SO3.exp(om).as_matrix()
    w(f"\n3. exp as a product limit (eqs. 7, 8), ω = {om.tolist()}, θ = |ω| = {theta:.4f}\n")
    w("   (I + [ω]x/n)^n is exp([ω]x) only in the limit n → ∞; at finite n the error ~ 1/n\n")
    w("   and the product is not even a rotation (det > 1):\n")
    w("        n    max error    n · error    det - 1\n")
    for n in (10, 100, 1000):
        P = np.linalg.matrix_power(np.eye(3) + tut.hat(om) / n, n)
        e = np.abs(P - R).max()
        w(f"   {n:6d}    {e:.3e}    {n * e:.4f}       {np.linalg.det(P) - 1:.3e}\n")

    # 4. Series vs Rodrigues
    r = om / theta
    rod = tut.rodrigues(r, theta)
    w("\n4. The series (eq. 9, exponent k) truncated after k terms vs Rodrigues (eq. 10)\n")
    w("   R = I + sin θ [r]x + (1 - cos θ) [r]x², using [r]x³ = -[r]x and r rᵀ = [r]x² + I\n")
    terms, S, term = [], np.zeros((3, 3)), np.eye(3)
    for k in range(1, 21):
        S = S + term
        term = term @ tut.hat(om) / k
        if k in (2, 4, 8, 12, 16, 20):
            terms.append(f"k={k}: {np.abs(S - rod).max():.1e}")
    w("   max error: " + ", ".join(terms[:3]) + ",\n              " + ", ".join(terms[3:]) + "\n")
    w(f"   Rodrigues in numpy vs SO3.exp(ω).as_matrix(): {np.abs(rod - R).max():.1e}\n")

    # 5. Log round trip
    w("\n5. Log round trip (eqs. 12-14): R = exp(ω) as a matrix, then log R; |ω' - ω| / |ω|\n")
    w("                        SO3.from_matrix(R).log()    seed eqs. 12-14\n")
    cases = [
        ("θ = 1.07 (generic)", om, False),
        ("θ = 1e-8", 1e-8 * r, False),
        ("θ = π exactly", np.pi * r, True),
    ]
    for label, v, up_to_sign in cases:
        Rm = SO3.exp(v).as_matrix()
        errs = []
        for est in (SO3.from_matrix(Rm).log(), tut.log(Rm)):
            e = np.linalg.norm(est - v)
            if up_to_sign:
                e = min(e, np.linalg.norm(est + v))
            errs.append(f"{e / np.linalg.norm(v):.1e}")
        w(f"   {label:<20}  {errs[0]:<26}  {errs[1]}\n")
    w(
        "   At θ = 1e-8, tr R rounds to 3 and eq. 14 is 0/0; at θ = π the skew part is\n"
        "   rounding noise and the axis must come from r rᵀ = (R + I)/2 (ω and -ω are then\n"
        "   the same rotation, so the error is up to sign). liekit goes matrix → quaternion\n"
        "   → 2 atan2(|v|, w). The seed's third component R12 - R21 should read R21 - R12.\n"
    )

    # 6. Gimbal lock
    rl = SO3.from_euler("xyz", [10, 90, 30], degrees=True)
    angles, lock = rl.as_euler("xyz", degrees=True, return_gimbal_lock=True)
    rebuilt = float((SO3.from_euler("xyz", angles, degrees=True).inverse() @ rl).magnitude())
    same = float((SO3.from_euler("xyz", [25, 90, 45], degrees=True).inverse() @ rl).magnitude())
    batch = SO3.from_euler("xyz", [[10, 90, 30], [10, 89.99, 30], [10, 20, 30]], degrees=True)
    _, mask = batch.as_euler("xyz", return_gimbal_lock=True)
    w("\n6. Gimbal lock: at β = 90° the x and z rotations act about the same axis\n")
    w(
        f'   R = from_euler("xyz", [10°, 90°, 30°]); as_euler(..., return_gimbal_lock=True)\n'
        f"   gives [{', '.join(f'{x:.4f}' for x in angles)}]°, lock = {bool(lock)}; "
        f"rebuilt rotation error {rebuilt:.1e} rad.\n"
        f"   Only γ - α is determined: [25°, 90°, 45°] is the same rotation\n"
        f"   (angle between them: {same:.1e} rad).\n"
        f"   Lock mask for β = 90°, 89.99°, 20°: {mask.tolist()}.\n"
        f"   The rotation vector has no such singularity: log R = "
        f"[{', '.join(f'{x:.6f}' for x in rl.log())}].\n"
    )
    return 0


# ------------------------------------------------------------------- main


def main(argv=None) -> int:
    """Entry point of the ``liekit`` command; returns the exit status (0 or 2).

    ``argv`` defaults to ``sys.argv[1:]``. Help and ``--version`` return 0; bad
    arguments or input print ``liekit: error: <message>`` on stderr and return 2.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    parser, commands = build_parser()
    try:
        if argv and argv[0] in commands:
            args = commands[argv[0]].parse_intermixed_args(_protect_negative_numbers(argv[1:]))
        else:
            args = parser.parse_args(argv)
    except SystemExit as e:
        return e.code if isinstance(e.code, int) else 2
    try:
        if args.command == "tour":
            return tour()
        return convert(args)
    except CliError as e:
        sys.stderr.write(f"liekit: error: {_one_line(e)}\n")
        return 2
    except (ValueError, TypeError) as e:  # anything liekit rejects that slipped through
        sys.stderr.write(f"liekit: error: {_one_line(e)}\n")
        return 2
    except BrokenPipeError:  # e.g. `liekit convert ... | head`
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError, AttributeError):
            pass
        return 141


if __name__ == "__main__":
    sys.exit(main())

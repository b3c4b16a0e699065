"""The representations of ``liekit convert``: one :class:`Repr` record each.

A record holds everything the command knows about a representation: its name,
its CSV columns, how many numbers it takes as input, how to build liekit objects
from rows of numbers, how to compute it from them, how to print it for a human
and how ``--help`` describes it. Adding a representation is adding one record to
:data:`REPRS`; parsing, batch reading, CSV and human output, the error messages
and the help text all follow from the table.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .. import SE3, SO3

HUMAN_DIGITS = 12


# ------------------------------------------------------- human formatting


def fmt(x: float) -> str:
    """One number for human output, with 12 significant digits."""
    return f"{float(x) + 0.0:.{HUMAN_DIGITS}g}"  # + 0.0 turns -0.0 into 0.0


def row(vals) -> str:
    """A row of right-aligned numbers for human output."""
    return "  " + " ".join(fmt(v).rjust(HUMAN_DIGITS + 7) for v in vals)


def line(vals) -> str:
    """A long row of numbers (a pose, a tangent) for human output: compact, one line,
    so that it can be pasted back as input."""
    return "  " + "  ".join(fmt(v) for v in vals)


def _rows(v, k: int) -> str:
    """A k×k matrix (flattened row-major in ``v``) as k lines of :func:`row`."""
    return "".join(row(v[k * i : k * i + k]) + "\n" for i in range(k))


def _is_proper(seq: str) -> bool:
    """Whether ``seq`` is a proper Euler sequence (first axis = last, e.g. zxz)."""
    return seq[0].lower() == seq[2].lower()


# ----------------------------------------------------------------- record


@dataclass(frozen=True)
class Repr:
    """One input and/or output representation of ``liekit convert``."""

    #: The name on the command line (``REPR`` and ``--to``).
    name: str
    #: CSV column names of the output; ``{seq}`` stands for the Euler sequence. Equal
    #: names mean equal numbers (``qx`` of ``quat`` and of ``pose``), which is how the
    #: full CSV report leaves out outputs whose columns were all written already.
    columns: tuple[str, ...]
    #: Whether it is a pose (SE(3)) representation; else a rotation (SO(3)) one. The
    #: outputs of a rotation representation, computed from a pose, are those of its
    #: rotation part; those of a pose representation, computed from a rotation, are
    #: those of the pose with zero translation.
    pose: bool
    #: ``compute(obj, seq, degrees, canonical)``: the output of a batch ``obj`` (an SO3
    #: for a rotation representation, an SE3 for a pose one) as ``(N, k)`` floats, plus
    #: a per-element ``(N,)`` flag (the gimbal lock of Euler angles) or None.
    compute: Callable
    #: ``human(v, seq, flag, unit)``: the labelled section of one output ``v`` (a row of
    #: :attr:`compute`'s floats) for human output.
    human: Callable
    #: ``build(arr, seq, degrees)``: an SO3 or SE3 batch ``(N,)`` from an ``(N, arity)``
    #: array of input numbers; None if the representation is an output only.
    build: Callable | None = None
    #: Number of input numbers (default: one per column).
    arity: int | None = None
    #: The input numbers, for error messages ("quat needs 4 numbers (X Y Z W)").
    what: str = ""
    #: Whether it takes an Euler sequence (``euler SEQ A B C``, ``--to euler:SEQ``).
    takes_seq: bool = False
    #: How the ``input:`` line of human output names the unit of its angles.
    input_unit: str = ""
    #: ``rotation_blocks(arr)``: the 3×3 matrices of an input array that liekit projects
    #: to the nearest rotation (their non-orthogonality is reported); None if none.
    rotation_blocks: Callable | None = None
    #: ``--help``: the input numbers and the description lines (empty: output only).
    help_args: str = ""
    help_text: tuple[str, ...] = ()
    #: ``--help``: what follows the name in the list of outputs.
    help_output: str = ""

    @property
    def n_inputs(self) -> int:
        """Number of input numbers."""
        return len(self.columns) if self.arity is None else self.arity

    def column_names(self, seq: str | None) -> list[str]:
        """CSV column names of the output (for Euler angles in ``seq``)."""
        return [c.format(seq=seq) for c in self.columns]

    def input_header(self) -> list[str] | None:
        """The CSV header liekit writes for this representation, which is skipped if
        it heads a batch file; None if no such header can be input."""
        if self.takes_seq or self.n_inputs != len(self.columns):
            return None
        return list(self.columns)


# -------------------------------------------------------------- rotations


def _euler_human(v, seq, lock, unit) -> str:
    kind = "extrinsic, fixed axes" if seq.islower() else "intrinsic, moving axes"
    text = f"Euler angles {seq} ({kind}; {unit}):\n" + row(v) + "\n"
    if lock:
        limit = "0 or 180°" if _is_proper(seq) else "±90°"
        how = "difference or sum"
        return text + (
            f"  gimbal lock: YES (middle angle at {limit}); only the {how} of the\n"
            "  first and third angles is determined, and this split is one choice\n"
        )
    return text + "  gimbal lock: no\n"


def _axis_angle(rot, seq, degrees, canonical):
    axis, angle = rot.as_axis_angle(degrees=degrees)
    return np.column_stack([axis, np.reshape(angle, rot.size)]), None


def _axis_angle_human(v, seq, flag, unit) -> str:
    return f"axis-angle ({unit}):\n  axis:{row(v[:3])[6:]}\n  angle:{row(v[3:])[7:]}\n"


def _euler(rot, seq, degrees, canonical):
    angles, lock = rot.as_euler(seq, degrees=degrees, return_gimbal_lock=True)
    return angles, np.reshape(lock, rot.size)


_QUAT = Repr(
    name="quat",
    columns=("qx", "qy", "qz", "qw"),
    pose=False,
    what="X Y Z W",
    build=lambda arr, seq, degrees: SO3.from_quat(arr),
    compute=lambda rot, seq, degrees, canonical: (rot.as_quat(canonical=canonical), None),
    human=lambda v, seq, flag, unit: "quaternion [x, y, z, w] (scalar last):\n" + row(v) + "\n",
    help_args="X Y Z W",
    help_text=("Hamilton quaternion, scalar last (liekit's order)",),
)

_QUAT_WXYZ = Repr(
    name="quat-wxyz",
    columns=("qw", "qx", "qy", "qz"),
    pose=False,
    what="W X Y Z",
    build=lambda arr, seq, degrees: SO3.from_quat(arr, scalar_first=True),
    compute=lambda rot, seq, degrees, canonical: (
        rot.as_quat(canonical=canonical, scalar_first=True),
        None,
    ),
    human=lambda v, seq, flag, unit: "quaternion [w, x, y, z] (scalar first):\n" + row(v) + "\n",
    help_args="W X Y Z",
    help_text=("the same, scalar first",),
)

_MATRIX = Repr(
    name="matrix",
    columns=tuple(f"m{i}{j}" for i in range(3) for j in range(3)),
    pose=False,
    what="m00 m01 m02 m10 m11 m12 m20 m21 m22",
    build=lambda arr, seq, degrees: SO3.from_matrix(arr.reshape(-1, 3, 3)),
    compute=lambda rot, seq, degrees, canonical: (rot.as_matrix().reshape(rot.size, 9), None),
    human=lambda v, seq, flag, unit: "rotation matrix (R @ v rotates v):\n" + _rows(v, 3),
    rotation_blocks=lambda arr: arr.reshape(-1, 3, 3),
    help_args="m00 m01 ... m22",
    help_text=(
        "9 numbers, row-major (near-orthogonal input is",
        "projected to the nearest rotation)",
    ),
)

_ROTVEC = Repr(
    name="rotvec",
    columns=("rotvec_x", "rotvec_y", "rotvec_z"),
    pose=False,
    what="X Y Z",
    build=lambda arr, seq, degrees: SO3.from_rotvec(arr, degrees=degrees),
    compute=lambda rot, seq, degrees, canonical: (rot.as_rotvec(degrees=degrees), None),
    human=lambda v, seq, flag, unit: f"rotation vector ω = θ u ({unit}):\n" + row(v) + "\n",
    input_unit=" ({unit})",
    help_args="X Y Z",
    help_text=("rotation vector ω = θ u (the log map)",),
)

_AXIS_ANGLE = Repr(
    name="axis-angle",
    columns=("axis_x", "axis_y", "axis_z", "angle"),
    pose=False,
    what="AX AY AZ ANGLE",
    # Batched on purpose: from_axis_angle of one (3,) axis and a scalar angle
    # returns shape (1,) rather than ().
    build=lambda arr, seq, degrees: SO3.from_axis_angle(arr[:, :3], arr[:, 3], degrees=degrees),
    compute=_axis_angle,
    human=_axis_angle_human,
    input_unit=" ({unit})",
    help_args="AX AY AZ ANGLE",
    help_text=("axis of any non-zero norm, angle",),
)

_EULER = Repr(
    name="euler",
    columns=("euler_{seq}_1", "euler_{seq}_2", "euler_{seq}_3", "gimbal_lock"),
    arity=3,
    pose=False,
    what="A B C",
    takes_seq=True,
    build=lambda arr, seq, degrees: SO3.from_euler(seq, arr, degrees=degrees),
    compute=_euler,
    human=_euler_human,
    input_unit=" ({unit})",
    help_args="SEQ A B C",
    help_text=(
        "scipy's rules: lowercase SEQ = extrinsic (fixed",
        "axes), uppercase = intrinsic; angles in SEQ order",
    ),
    help_output=" (in --seq), euler:SEQ",
)


# ------------------------------------------------------------------ poses


def _pose_build(scalar_first: bool):
    def build(arr, seq, degrees):
        # Built from its parts (not SE3.from_params) so that errors name the part:
        # "quaternion has zero norm", "translation has a NaN or infinite entry".
        rot = SO3.from_quat(arr[:, 3:], scalar_first=scalar_first)
        return SE3.from_rotation_translation(rot, arr[:, :3])

    return build


def _pose_compute(scalar_first: bool):
    def compute(pose, seq, degrees, canonical):
        q = pose.rotation().as_quat(canonical=canonical, scalar_first=scalar_first)
        return np.column_stack([pose.translation(), q]), None

    return compute


def _tangent_build(arr, seq, degrees):
    tau = arr.copy()
    if degrees:
        tau[:, 3:] = np.deg2rad(tau[:, 3:])
    return SE3.exp(tau)


def _tangent(pose, seq, degrees, canonical):
    tau = pose.log()
    if degrees:
        tau[:, 3:] = np.rad2deg(tau[:, 3:])
    return tau, None


_POSE = Repr(
    name="pose",
    columns=("x", "y", "z", *_QUAT.columns),
    pose=True,
    what="X Y Z QX QY QZ QW",
    build=_pose_build(scalar_first=False),
    compute=_pose_compute(scalar_first=False),
    human=lambda v, seq, flag, unit: (
        "pose [x, y, z, qx, qy, qz, qw] (translation, quaternion scalar last):\n" + line(v) + "\n"
    ),
    help_args="X Y Z QX QY QZ QW",
    help_text=("translation, then the quaternion scalar last",),
)

_POSE_WXYZ = Repr(
    name="pose-wxyz",
    columns=("x", "y", "z", *_QUAT_WXYZ.columns),
    pose=True,
    what="X Y Z QW QX QY QZ",
    build=_pose_build(scalar_first=True),
    compute=_pose_compute(scalar_first=True),
    human=lambda v, seq, flag, unit: (
        "pose [x, y, z, qw, qx, qy, qz] (translation, quaternion scalar first):\n" + line(v) + "\n"
    ),
    help_args="X Y Z QW QX QY QZ",
    help_text=("translation, then the quaternion scalar first",),
)

_MATRIX4 = Repr(
    name="matrix4",
    columns=tuple(f"m{i}{j}" for i in range(4) for j in range(4)),
    pose=True,
    what="m00 m01 ... m33, row-major, last row 0 0 0 1",
    build=lambda arr, seq, degrees: SE3.from_matrix(arr.reshape(-1, 4, 4)),
    compute=lambda pose, seq, degrees, canonical: (pose.as_matrix().reshape(pose.size, 16), None),
    human=lambda v, seq, flag, unit: (
        "homogeneous matrix T = [[R, t], [0 0 0 1]] (T @ [p, 1] = [R p + t, 1]):\n" + _rows(v, 4)
    ),
    rotation_blocks=lambda arr: arr.reshape(-1, 4, 4)[:, :3, :3],
    help_args="m00 m01 ... m33",
    help_text=(
        "16 numbers, row-major, [[R, t], [0 0 0 1]]; the",
        "last row must be 0 0 0 1 (R is projected as",
        "for matrix)",
    ),
)

_TANGENT = Repr(
    name="tangent",
    columns=("rho_x", "rho_y", "rho_z", "phi_x", "phi_y", "phi_z"),
    pose=True,
    what="RHO_X RHO_Y RHO_Z PHI_X PHI_Y PHI_Z",
    build=_tangent_build,
    compute=_tangent,
    human=lambda v, seq, flag, unit: (
        f"tangent τ = log T = [ρ, φ] (ρ: translation part; φ in {unit}):\n" + line(v) + "\n"
    ),
    input_unit=" (φ in {unit})",
    help_args="RHO_X .. RHO_Z PHI_X .. PHI_Z",
    help_text=(
        "SE(3) tangent τ = [ρ, φ], translation part first:",
        "T = exp(τ), R = exp(φ), t = V(φ) ρ",
    ),
    help_output=" (τ = log T)",
)

_TRANSLATION = Repr(
    name="translation",
    columns=("x", "y", "z"),
    pose=True,
    compute=lambda pose, seq, degrees, canonical: (pose.translation(), None),
    human=lambda v, seq, flag, unit: "translation t (T maps p to R p + t):\n" + row(v) + "\n",
)


# ------------------------------------------------------------------ table

#: Every representation, in the order of the full report and of the help text.
REPRS: dict[str, Repr] = {
    r.name: r
    for r in (
        _QUAT,
        _QUAT_WXYZ,
        _MATRIX,
        _ROTVEC,
        _AXIS_ANGLE,
        _EULER,
        _POSE,
        _POSE_WXYZ,
        _MATRIX4,
        _TANGENT,
        _TRANSLATION,
    )
}

#: Input representations: name -> record.
INPUTS = {name: r for name, r in REPRS.items() if r.build is not None}

#: Output representations of a rotation, in the order of the full report.
OUTPUTS = tuple(name for name, r in REPRS.items() if not r.pose)

#: Output representations of a pose, in the order of the full report (which goes
#: on with every rotation output, of the pose's rotation part).
POSE_OUTPUTS = tuple(name for name, r in REPRS.items() if r.pose)


def _help_inputs(pose: bool) -> str:
    """The ``--help`` lines of the rotation (or pose) inputs: name, numbers, text."""
    indent = " " * 38
    out = []
    for r in INPUTS.values():
        if r.pose != pose:
            continue
        head = f"  {r.name:<12}{r.help_args:<24}"
        if len(r.help_args) >= 24:  # too long: the text starts on the next line
            out.append(head.rstrip())
            out.extend(indent + t for t in r.help_text)
        else:
            out.append(head + r.help_text[0])
            out.extend(indent + t for t in r.help_text[1:])
    return "\n".join(out) + "\n"


def _help_outputs(names) -> str:
    """The ``--help`` list of some outputs, with their notes."""
    return "    " + ", ".join(n + REPRS[n].help_output for n in names) + "\n"


def help_epilog() -> str:
    """The epilog of ``liekit convert --help``: the representations and the rules."""
    return (
        "rotations (REPR, followed by its numbers):\n"
        + _help_inputs(pose=False)
        + "\nposes (rigid motions T = (R, t), mapping a point p to R p + t):\n"
        + _help_inputs(pose=True)
        + "\noutputs (--to, may be repeated):\n"
        "  of a rotation, or of the rotation part of a pose:\n"
        + _help_outputs(OUTPUTS)
        + "  of a pose (a rotation input is the pose with zero translation):\n"
        + _help_outputs(POSE_OUTPUTS)
        + _HELP_RULES
    )


_HELP_RULES = """\
  Without --to, a rotation prints every rotation output; a pose prints every pose
  output, then every output of its rotation part.

Numbers may be separated by spaces or commas; an empty field between commas (as
in 1,,2) is an error. Angles are radians unless --degrees (it applies to input
and output angles, including φ of a tangent, which is the rotation vector of R;
ρ and translations are lengths, in the input's units).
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

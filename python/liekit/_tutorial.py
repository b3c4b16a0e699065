"""The formulas exactly as the tutorial '3D rotation and Lie group' (from the
MathematicalRobotics tutorial) writes them, for comparison; not the library's
algorithms.

``liekit tour`` prints them next to liekit's results, and the tests that pin
the tutorial's equations (``tests/test_seed.py``, ``tests/test_cli.py``) check
liekit against them. They are deliberately naive: plain NumPy on one element,
no special cases near θ = 0 or π, no normalization. Where the tutorial's
printed algebra is wrong, the function follows the corrected form and says so.
"""

from __future__ import annotations

import numpy as np

__all__ = ["rx", "ry", "rz", "hat", "rodrigues", "log"]


def rx(a):
    """Eq. 1: the rotation by ``a`` (radians) about x, ``[[1, 0, 0], [0, c, -s], [0, s, c]]``."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def ry(b):
    """Eq. 2: the rotation by ``b`` (radians) about y, ``[[c, 0, s], [0, 1, 0], [-s, 0, c]]``."""
    c, s = np.cos(b), np.sin(b)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rz(g):
    """Eq. 3: the rotation by ``g`` (radians) about z, ``[[c, -s, 0], [s, c, 0], [0, 0, 1]]``."""
    c, s = np.cos(g), np.sin(g)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def hat(w):
    """Eq. 6's skew-symmetric matrix [ω]×: ``[[0, -γ, β], [γ, 0, -α], [-β, α, 0]]``
    for ω = (α, β, γ), so that ``hat(w) @ p`` is the cross product ω × p."""
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def rodrigues(r, theta):
    """Eq. 10 (Rodrigues): ``I + sin θ [r]× + (1 - cos θ) [r]×²`` for a unit axis ``r``
    (not normalized here) and an angle ``theta`` in radians."""
    K = hat(r)
    return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K


def log(R, printed_sign: bool = False):
    """Eqs. 12-14: θ = arccos((tr R - 1) / 2) (the argument clipped to [-1, 1]) and
    ω = θ [R₃₂ - R₂₃, R₁₃ - R₃₁, R₂₁ - R₁₂] / (2 sin θ), as written: no special cases,
    so ω is 0/0 = NaN at θ = 0 and rounding noise is blown up near θ = π.

    The tutorial prints the third component as R₁₂ - R₂₁, the wrong sign; this is the
    corrected form unless ``printed_sign``.
    """
    th = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))
    third = R[0, 1] - R[1, 0] if printed_sign else R[1, 0] - R[0, 1]
    skew = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], third])
    with np.errstate(divide="ignore", invalid="ignore"):
        return th * skew / (2 * np.sin(th))

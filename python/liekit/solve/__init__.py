"""Least squares on Lie groups: pose graphs, g2o files, solvers (issue 14).

* :class:`PoseGraph`: variables that are group elements (SO2, SE2, SO3, SE3),
  between factors ``e = Log(Z⁻¹ ∘ X_i⁻¹ ∘ X_j)`` and priors ``e = Log(Z⁻¹ ∘ X_i)``
  added as arrays, fixed variables, the cost ``Σ eᵀΩe`` and :meth:`PoseGraph.solve`
  (the sparse Gauss–Newton / Levenberg–Marquardt / dogleg solver of the core);
  with plain vector variables (:meth:`PoseGraph.add_vectors`) and user-defined
  factors written as vectorized NumPy functions (:meth:`PoseGraph.add_factor`,
  checked by :func:`check_factor`);
* :func:`read_g2o`, :func:`write_g2o`, :class:`G2OFileError`: g2o files.

See ``docs/solve.md``.
"""

from __future__ import annotations

from ._check import check_factor
from ._g2o import G2OFileError, read_g2o, write_g2o
from ._graph import PoseGraph, SolveResult

__all__ = ["PoseGraph", "SolveResult", "check_factor", "read_g2o", "write_g2o", "G2OFileError"]

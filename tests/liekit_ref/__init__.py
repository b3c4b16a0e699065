"""liekit's test support: the one independent mpmath reference, the error
measures, the input families and the registry of accuracy rows (test-only;
never imported by liekit, and nothing here asserts liekit against itself).

Layout:

* :mod:`liekit_ref.reference`: the mpmath reference of every operation of
  SO2, SE2, SO3 and SE3 (exp, log, compose, inverse, act, matrices and their
  projection, hat/vee, Ad/ad, the four Jacobians and those of the action,
  quaternion/matrix/rotation-vector/axis-angle conversions, Euler angles,
  numerical differentiation of any definition);
* :mod:`liekit_ref.metrics`: errors in eps;
* :mod:`liekit_ref.wide`: the same formulas vectorized in a wider NumPy float
  type, to *rank* many random inputs before confirming the worst in mpmath;
* :mod:`liekit_ref.inputs`: the adversarial and random input families;
* :mod:`liekit_ref.registry`: the accuracy rows (operation, group, input
  family, bound, for float64 and float32), which ``tools/accuracy_report.py``
  iterates to write ``docs/accuracy.md`` and ``tests/test_accuracy_report.py``
  parametrizes over.

Precision policy. Every reference function, matrix helper and error measure
works at ``DPS = 50`` significant decimal digits at least
(:data:`reference.DPS`), whatever the global mpmath precision (whose default
is 15 digits, i.e. float64: an expression evaluated at it is a *rounded*
reference), and more where a formula cancels: the closed-form Jacobian and
``V`` coefficients get four digits per decade of a small angle, the polar
factor as many digits as a matrix's skew part lies below 1 (up to 400), and
numerical differentiation ``2·h_digits + 10`` more. The registry evaluates
each row's error function, including the reference expressions it builds
(``−Ad``, ``J_r⁻¹ Ad``, ``vee``, …), inside ``mp.workdps(DPS)``. The inputs
are converted exactly (a binary float is a rational number), so the reference
is the exact result of the exact input to ~50 digits. Why 50 for all: the
errors measured are fractions of an eps (float64: 2^-52 ≈ 2.2e-16, 16
digits), so the reference must be right to far more than 16 digits; 50 leaves
34 digits of margin where the formulas do not cancel, is the precision the
SO(3) reference always had (the other groups' used 32, now raised, so no
reference got less precise), and costs little: the full report takes ~44 s
on two cores instead of ~37 s at 32 digits.

Error metric (:mod:`liekit_ref.metrics`): the norm-wise relative error
``‖x − ref‖ / ‖ref‖`` in units of the input dtype's eps (2^-52 for float64,
2^-23 for float32), the difference taken in mpmath against the *unrounded*
reference; per part (rotation, translation; ``ρ``, ``φ``; matrix blocks) and,
for sums that can cancel, relative to the size of their terms. The report's
"How errors are measured" section states the same for readers.

How it is imported (the one place this is decided). The package lives in
``tests/`` because it is test code. pytest (rootdir the repository,
``testpaths = ["tests"]``) puts ``tests/`` on ``sys.path`` for the
``tests/conftest.py`` it loads there (rootdir-relative "prepend" import mode,
no ``__init__.py`` in ``tests/``), so the tests write ``import liekit_ref``.
``tools/accuracy_report.py``, run as ``python3 tools/accuracy_report.py`` from
anywhere, loads this package by its file location relative to the tool
(``../tests/liekit_ref``) with ``importlib`` in its function
``_load_liekit_ref`` and registers it as ``liekit_ref`` in ``sys.modules``;
nothing edits ``sys.path``.
"""

from .reference import DPS

__all__ = ["DPS"]

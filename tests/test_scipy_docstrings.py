"""Every example in the docstrings of scipy 1.17's ``Rotation``,
``RigidTransform``, ``Slerp`` and ``RotationSpline`` (the class docstring and
every public method's), run with the import switched to ``liekit.scipy``,
prints scipy's values: scipy's own documentation as a test of the drop-in.

Values are compared as numbers (arrays to 1e-8, as scipy's own doctests
compare), not as printed text. Outputs marked ``# random`` are not compared
(scipy's own doctest convention), nor are the examples that only draw with
matplotlib; seeded examples are (liekit.scipy draws the same numbers from the
same seed). Examples that show scipy's own known
inconsistencies are listed in ``_SKIP`` with the reason.
"""

from __future__ import annotations

import doctest
import re

import numpy as np
import pytest

sst = pytest.importorskip("scipy.spatial.transform")


class _NumericChecker(doctest.OutputChecker):
    """Doctest output comparison by value (arrays to 1e-8): the printed
    layout of arrays is not part of the API."""

    def check_output(self, want: str, got: str, optionflags: int) -> bool:
        if super().check_output(want, got, optionflags):
            return True
        ns = {"array": np.array, "float64": np.float64, "inf": np.inf, "nan": np.nan}
        ns.update({"True": True, "False": False, "np": np})
        try:
            w, g = eval(want, ns), eval(got, ns)  # noqa: S307 - doctest output of numbers
        except Exception:  # noqa: BLE001 - not a value: compared as text above
            return False
        pairs = zip(w, g, strict=True) if isinstance(w, tuple) else [(w, g)]
        return all(
            np.shape(a) == np.shape(b) and np.allclose(a, b, atol=1e-8, equal_nan=True)
            for a, b in pairs
        )


# (class, source line) -> why it is not compared
_SKIP = {
    # scipy 1.17's docstring prints shape (1, 4, 4) for a single transform;
    # scipy itself returns (4, 4), as liekit.scipy does
    ("RigidTransform", "(tf.inv() * tf).as_matrix()"): "scipy's docstring is wrong",
    ("RigidTransform", "(tf_r_inv * tf_t_inv * tf).as_matrix()"): "scipy's docstring is wrong",
    # scipy 1.17 returns array([False]) (shape (1,)) for two single rotations,
    # as liekit.scipy does; its docstring prints False
    ("Rotation", "p.approx_equal(q[0])"): "scipy's docstring is wrong",
}
#: examples that only draw (matplotlib calls print their artists' reprs)
_PLOT = re.compile(r"\b(ax|plt|fig|matplotlib)\b|plot_")


def _docs():
    out = []
    for cname in ("Rotation", "RigidTransform", "Slerp", "RotationSpline"):
        cls = getattr(sst, cname)
        items = [("", cls)] + [(n, getattr(cls, n)) for n in sorted(dir(cls))]
        for name, obj in items:
            if name.startswith("_") and name not in ("__mul__", "__pow__", "__getitem__"):
                continue
            obj = obj.fget if isinstance(obj, property) else obj
            doc = getattr(obj, "__doc__", None) or ""
            if ">>>" in doc:
                out.append((cname, name or "(class)", doc))
    return out


DOCS = _docs()


def test_there_are_examples():
    assert {c for c, _, _ in DOCS} == {"Rotation", "RigidTransform", "Slerp", "RotationSpline"}
    assert len(DOCS) >= 40


@pytest.mark.parametrize("cname,name,doc", DOCS, ids=[f"{c}.{n}" for c, n, _ in DOCS])
def test_scipy_docstring_examples_run_unchanged(cname, name, doc):
    doc = doc.replace("scipy.spatial.transform", "liekit.scipy")
    test = doctest.DocTestParser().get_doctest(doc, {}, f"{cname}.{name}", None, 0)
    # scipy's own doctest convention: an output marked "# random" is not compared
    test.examples = [
        ex
        for ex in test.examples
        if (cname, ex.source.strip()) not in _SKIP
        and "# random" not in ex.want
        and not _PLOT.search(ex.source)
    ]
    flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
    runner = doctest.DocTestRunner(checker=_NumericChecker(), optionflags=flags)
    report: list[str] = []
    result = runner.run(test, out=report.append)
    assert result.failed == 0, "".join(report)

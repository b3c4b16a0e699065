"""The typed surface: the stubs match the runtime (``mypy.stubtest``),
and typical correct code type-checks under ``mypy --strict`` with the precise
types (``SE3.from_matrix(M)`` is an ``SE3``, ``a @ b`` of ``SO3`` an ``SO3``,
``jacobians=True`` the documented tuples, arrays float arrays).

mypy (pinned in the ``test`` extra) runs in a subprocess against the liekit
this test session imports, as an installed package would be seen (through
``sys.path``: errors inside liekit are not reported, only its typed surface
counts), with its cache in a temporary directory. About 6 s in all.
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

import liekit

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "docs" / "examples").glob("*.py"))
INFERRED = Path(__file__).resolve().parent / "typing_inferred.py"


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """``run(module, *args)``: ``python -m module *args`` in a temporary
    directory, with the imported liekit first on ``sys.path``; returns the
    completed process (output in ``stdout``)."""
    tmp = tmp_path_factory.mktemp("mypy")
    pkg_root = str(Path(liekit.__file__).resolve().parent.parent)
    path = os.environ.get("PYTHONPATH")
    env = {**os.environ, "PYTHONPATH": pkg_root + (os.pathsep + path if path else "")}

    def run(module, *args):
        cmd = [sys.executable, "-m", module, *args]
        return subprocess.run(
            cmd, cwd=tmp, env=env, capture_output=True, text=True, timeout=300, check=False
        )

    run.cache_dir = str(tmp / "cache")
    return run


def mypy_strict(run, *files):
    return run("mypy", "--strict", "--cache-dir", run.cache_dir, *map(str, files))


#: The modules stubtest compares with the runtime: the compiled module with
#: its stub, and the group modules with what type checkers see of them (the
#: ``if TYPE_CHECKING:`` declarations: the ``inv``/``apply`` aliases, SE(n)'s
#: rotation types). Not ``liekit`` as a whole, which would include the CLI.
STUBTEST_MODULES = ["liekit._core", "liekit._base", "liekit._so3", "liekit._so2"]
STUBTEST_MODULES += ["liekit._se2", "liekit._se3"]


def test_stubs_match_the_runtime(run):
    r = run("mypy.stubtest", *STUBTEST_MODULES)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Success: no issues found in 6 modules" in r.stdout, r.stdout


def test_docs_examples_and_inferred_types_pass_mypy_strict(run):
    """Every docs/examples/*.py (typed_usage.py: typical correct code) and the
    ``assert_type`` checks of tests/typing_inferred.py, zero errors."""
    assert any(p.name == "typed_usage.py" for p in EXAMPLES)
    r = mypy_strict(run, *EXAMPLES, INFERRED)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.startswith("Success: no issues found in"), r.stdout


def test_the_checks_detect_wrong_types(run, tmp_path):
    """The mypy run above fails on wrong annotations (the check is not vacuous)."""
    bad = tmp_path / "bad.py"
    bad.write_text(
        "import numpy as np\n"
        "from typing_extensions import assert_type\n"
        "from liekit import SE3, SO3\n"
        "x: SO3 = SE3.from_matrix(np.eye(4))\n"
        "assert_type(SO3.exp([0.0, 0.0, 0.0]).log(), SO3)\n"
    )
    r = mypy_strict(run, bad)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "bad.py:4: error: Incompatible types in assignment" in r.stdout, r.stdout
    assert "bad.py:5: error: Expression is of type" in r.stdout, r.stdout

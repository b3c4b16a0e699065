"""A smoke run of the per-core benchmark (bench/percore.py --quick --no-write)
in a subprocess, with the current environment: the table has a row for every
operation of bench/run.py's make_cases, and every C floor that compiled passed
its accuracy check against liekit. Timings are printed, never asserted."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

BENCH = Path(__file__).resolve().parent.parent / "bench"


def load_run():
    spec = importlib.util.spec_from_file_location("bench_run_for_percore", BENCH / "run.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_percore_quick_runs_every_operation():
    pytest.importorskip("scipy", reason="bench/percore.py's peers need scipy")
    r = subprocess.run(
        [sys.executable, str(BENCH / "percore.py"), "--quick", "--no-write"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    text = r.stdout
    print(text)
    # the main tables' rows (12 cells; the matched-floor and accuracy tables have fewer)
    main = [ln for ln in text.splitlines() if ln.startswith("| ") and ln.count("|") == 13]
    rows = {ln.split("|")[1].strip(): ln for ln in main}
    for op in load_run().make_cases(1000, np.float64):
        assert op in rows, op
        assert rows[op].split("|")[2].strip() != "–", op  # liekit's own time is there
    assert "threads: liekit.get_num_threads() = 1" in text
    assert "OPENBLAS_NUM_THREADS='1'" in text
    checks = [ln for ln in text.splitlines() if ln.startswith("floor check ")]
    if "floors: not built" in text:
        assert not checks
    else:
        assert checks, "the floors compiled but none was checked"
        assert all(ln.endswith(": ok") for ln in checks), [c for c in checks if "FAILED" in c]
        # every checked floor has a number in its row (float64 floor column)
        for ln in checks:
            op = ln[len("floor check ") :].split(",")[0]
            assert rows[op].split("|")[5].strip() != "–", op
    # the Euler floors' accuracy (mpmath is a test extra): liekit's own errors
    # within the bounds, every floor measured when the floors compiled
    if importlib.util.find_spec("mpmath") is None:
        assert "not measured: mpmath is not installed" in text
        return
    acc = [
        ln.split("|")[1:-1]
        for ln in text.splitlines()
        if ln.startswith(("| as_euler (", "| from_euler |"))
    ]
    assert len(acc) == 8, acc  # two operations × two dtypes × two input families
    for op, _dtype, _inputs, plain, _matched, mine in (map(str.strip, c) for c in acc):
        if op.startswith("as_euler"):
            back, trip = (float(v) for v in mine.split(" / "))
            assert back <= 4 and trip <= 3.5, (op, mine)
        else:
            assert float(mine) <= 4, (op, mine)
        if "floors: not built" not in text:
            assert plain != "–", (op, plain)
    # the accuracy-matched floors were timed beside the plain ones
    if "floors: not built" not in text:
        matched = [ln for ln in text.splitlines() if ln.startswith("| SO3 as_euler | float")]
        assert len(matched) == 2 and all("–" not in ln for ln in matched), matched

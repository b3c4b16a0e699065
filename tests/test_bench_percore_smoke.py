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
    rows = {ln.split("|")[1].strip(): ln for ln in text.splitlines() if ln.startswith("| ")}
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

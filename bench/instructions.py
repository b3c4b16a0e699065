"""Instructions per element of liekit's kernels, counted by valgrind's callgrind.

Run: python3 bench/instructions.py [op ...]   (needs valgrind on PATH)

Counts are deterministic for a given build and input (unlike timings on a
shared machine), so they measure what a change to a kernel gains. Each op runs
once on 200,000 elements with one thread; only the instructions inside the
compiled binding function are counted (--toggle-collect).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile

N = 200_000
OPS = {
    # op: (binding symbol pattern, Python statement)
    "so3_exp": ("so3_exp", "K.so3_exp(v)"),
    "so3_log": ("so3_log", "K.so3_log(a._q)"),
    "so3_compose": ("so3_compose", "K.so3_compose(a._q, b._q)"),
    "so3_inverse": ("so3_inverse", "K.so3_inverse(a._q)"),
    "so3_act": ("so3_act", "K.so3_act(a._q, p)"),
    "so3_act_1xN": ("so3_act", "K.so3_act(a._q[0], p)"),
    "so3_as_matrix": ("so3_as_matrix", "K.so3_as_matrix(a._q)"),
    "so3_from_quat": ("so3_from_quat", "liekit.SO3.from_quat(q)"),
    "so3_from_matrix": ("so3_from_matrix", "liekit.SO3.from_matrix(m)"),
    "so3_from_euler": ("so3_from_euler", "liekit.SO3.from_euler('xyz', e)"),
    "so3_as_euler": ("so3_as_euler", "a.as_euler('xyz')"),
    "se3_exp": ("se3_exp", "K.se3_exp(t6)"),
    "se3_log": ("se3_log", "K.se3_log(x._q)"),
    "se3_compose": ("se3_compose", "K.se3_compose(x._q, x._q)"),
    "so3_right_jacobian": ("so3_right_jacobian", "liekit.SO3.right_jacobian(v)"),
}

SETUP = f"""
import numpy as np, liekit
liekit.set_num_threads(1)
rng = np.random.default_rng(0)
n = {N}
v = rng.normal(size=(n, 3)); p = rng.normal(size=(n, 3)); e = rng.uniform(-1.5, 1.5, (n, 3))
q = rng.normal(size=(n, 4)); q /= np.linalg.norm(q, axis=-1, keepdims=True)

K = liekit._core  # the batch kernels, called directly (the group methods call them too)

def wrap(cls, params):  # without calling any kernel, so only the op is counted
    params.flags.writeable = False; return K.wrap(cls, params)

a = wrap(liekit.SO3, q.copy()); b = wrap(liekit.SO3, q[::-1].copy())
x0, y0, z0, w0 = q.T
m = np.stack([1 - 2*(y0*y0 + z0*z0), 2*(x0*y0 - z0*w0), 2*(x0*z0 + y0*w0),
              2*(x0*y0 + z0*w0), 1 - 2*(x0*x0 + z0*z0), 2*(y0*z0 - x0*w0),
              2*(x0*z0 - y0*w0), 2*(y0*z0 + x0*w0), 1 - 2*(x0*x0 + y0*y0)], -1).reshape(n, 3, 3)
t6 = rng.normal(size=(n, 6))
x = wrap(liekit.SE3, np.concatenate([q, rng.normal(size=(n, 3))], -1))
"""


def count(op: str) -> float:
    sym, stmt = OPS[op]
    with tempfile.TemporaryDirectory() as d:
        script = os.path.join(d, "op.py")
        with open(script, "w") as f:
            f.write(SETUP + stmt + "\n")
        out = os.path.join(d, "cg.out")
        res = subprocess.run(
            [
                "valgrind",
                "--tool=callgrind",
                f"--callgrind-out-file={out}",
                f"--toggle-collect=*__pyfunction_{sym}",
                sys.executable,
                script,
            ],
            capture_output=True,
            text=True,
            check=True,
        )
        m = re.search(r"Collected : (\d+)", res.stderr)
        return int(m.group(1)) / N


def main(argv=None):
    ops = (argv if argv is not None else sys.argv[1:]) or list(OPS)
    for op in ops:
        print(f"{op:22s} {count(op):8.1f} instructions/element", flush=True)


if __name__ == "__main__":
    main()

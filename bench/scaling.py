"""Two-thread scaling: liekit and its C floors on one and two threads, beside the copy bandwidth.

Run:  python3 bench/scaling.py   (``--quick``: N = 1e5, 3 rounds, docs/scaling.md left alone;
      ``--no-write``: leave docs/scaling.md alone)

For the compute-bound rows of ``bench/percore.py`` (SO3 exp, log, from_matrix,
from_euler, as_euler, SE3 exp, log, act, SO3 right_jacobian, act N×N), float64
and float32, at N = 1e6, it times

* liekit with ``set_num_threads(1)`` and ``set_num_threads(2)`` (the same
  callables as ``bench/run.py``'s rows);
* the C floor of ``bench/floors.c`` (compiled by ``percore.compile_floors``) on
  one thread, as ``percore.floor_call`` runs it (``np.empty`` output in the
  call), and on two threads: the output is ``np.empty`` in the calling thread
  (untouched, so its pages fault in the workers, as in liekit's rayon split)
  and two persistent Python worker threads, pinned one to each CPU (ctypes
  releases the GIL), each run the floor on one half of every buffer;

alternating the four in rounds (the order reversed every other round, each
round started once the rest of the machine is quiet) so that drift on the
shared machine falls on all of them alike. It reports the medians, the one- /
two-thread ratios, the GB/s the two-thread runs move (bytes read + written per
element from the floors' shapes), the page faults per call and the CPU the
rest of the machine used meanwhile. Then the same for ``np.copyto`` of an
N × 7 float64 array into a fresh ``np.empty`` destination (as the kernels
write) and into a preallocated, already-touched one (no page faults), on one
thread and split over two; and a control: a floor on an in-cache block on one
and two threads, which says whether two cores were free at all.

BLAS / OpenMP / MKL / XLA are pinned to one thread before NumPy is imported
(``percore.THREAD_ENV``, set when percore is loaded below). Timings are never
asserted; the machine is shared, so read the ratios.
"""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def _load_percore():
    """``bench/percore.py``, loaded by path (as it loads ``bench/run.py``). It
    sets its one-thread environment before it imports NumPy, so it is loaded
    before NumPy is imported here."""
    spec = importlib.util.spec_from_file_location("bench_percore", HERE / "percore.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


percore = _load_percore()
os.environ.update(percore.THREAD_ENV)  # (already set by percore; kept explicit)

import argparse  # noqa: E402
import ctypes  # noqa: E402
import statistics  # noqa: E402
import tempfile  # noqa: E402
import threading  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import liekit  # noqa: E402

run = percore.run

OPS = [
    "SO3 exp",
    "SO3 log",
    "SO3 from_matrix",
    "SO3 from_euler",
    "SO3 as_euler",
    "SE3 exp",
    "SE3 log",
    "SE3 act",
    "SO3 right_jacobian",
    "SO3 act N×N",
]
PF_KEYS = ("lk1", "lk2", "f1", "f2")
COPY_COLS = 7  # the copy is of an N × 7 float64 array (an SE3 params array)


# ------------------------------------------------------------- two workers


class Pair:
    """Two persistent worker threads. ``run((job0, job1))`` hands one job to
    each, both start at once, and it returns when both have finished. Between
    calls the workers block on plain locks (a lock each to start and to
    finish: the cheapest hand-off of ``threading``, about half a
    ``threading.Barrier``'s), so no thread is started in a timed call."""

    def __init__(self):
        self._go = [threading.Lock() for _ in range(2)]
        self._fin = [threading.Lock() for _ in range(2)]
        for lock in self._go + self._fin:
            lock.acquire()
        self._jobs = None
        self._errors: list[BaseException] = []
        self._threads = [
            threading.Thread(target=self._work, args=(i,), daemon=True) for i in range(2)
        ]
        for t in self._threads:
            t.start()
        self.pinned = self._pin()

    def _pin(self) -> str:
        """Worker i pinned to the i-th CPU this process may use (Linux), so
        that the scheduler cannot queue both on one CPU: unpinned, a woken
        worker often waited on its partner's CPU for milliseconds and the
        halves ran one after the other."""
        cpus = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []
        if len(cpus) < 2:
            return "not pinned (fewer than two CPUs)"
        self.run(tuple((lambda c=c: os.sched_setaffinity(0, {c})) for c in cpus[:2]))
        return f"pinned to CPUs {cpus[0]} and {cpus[1]}"

    def _work(self, i: int):
        while True:
            self._go[i].acquire()
            jobs = self._jobs
            if jobs is None:
                return
            try:
                jobs[i]()
            except BaseException as exc:  # reported by run(), never lost in a thread
                self._errors.append(exc)
            self._fin[i].release()

    def run(self, jobs):
        self._jobs = jobs
        self._go[0].release()
        self._go[1].release()
        self._fin[0].acquire()
        self._fin[1].acquire()
        if self._errors:
            raise self._errors.pop()

    def close(self):
        self._jobs = None
        for lock in self._go:
            lock.release()
        for t in self._threads:
            t.join()


# ------------------------------------------------------------- the floors, split


def _kernel(lib, op: str, dt):
    kernel, _, names, _ = percore.FLOORS[op]
    fn = getattr(lib, kernel + ("_f64" if dt == np.float64 else "_f32"))
    fn.restype = None
    fn.argtypes = [ctypes.c_void_p] * (len(names) + 1) + [ctypes.c_long]
    return fn


def floor_call2(lib, op: str, inputs: dict, n: int, dt, pair: Pair):
    """``percore.floor_call`` on two threads: the output is ``np.empty`` in the
    calling thread (untouched), then each worker of ``pair`` runs the floor on
    one half of the inputs and of the output (pointer offsets)."""
    _, shape, names, _ = percore.FLOORS[op]
    fn = _kernel(lib, op, dt)
    bufs = [percore._array(inputs[k], dt) for k in names]
    size = np.dtype(dt).itemsize
    half = n // 2
    lo = [b.ctypes.data for b in bufs]
    hi = [b.ctypes.data + half * (b.size // n) * size for b in bufs]
    out_shape = (n, *shape)
    out_step = half * int(np.prod(shape)) * size

    def call():
        out = np.empty(out_shape, dt)
        po = out.ctypes.data
        pair.run((lambda: fn(*lo, po, half), lambda: fn(*hi, po + out_step, n - half)))
        return out

    call.keep = bufs
    return call


CONTROL_N = 8192  # elements: inputs + output 448 kB, in a core's L2 (1 MB here)
CONTROL_REPS = 64  # calls of the floor per thread and timed call


def control_calls(lib, pair: Pair) -> dict:
    """Variants for :func:`alternate`: the SO3 exp float64 floor on
    ``CONTROL_N`` elements in cache, output preallocated and touched, called
    ``CONTROL_REPS`` times per thread: ``c2`` on each of the two workers at
    once (each on its own buffers), ``c1`` the same work (twice the calls) on
    the calling thread. Compute only, no memory traffic or page faults: its
    ratio says whether two cores were free."""
    fn = _kernel(lib, "SO3 exp", np.float64)
    rng = np.random.default_rng(1)
    ins = [np.ascontiguousarray(rng.normal(size=(CONTROL_N, 3))) for _ in range(2)]
    outs = [np.zeros((CONTROL_N, 4)) for _ in range(2)]
    args = [(i.ctypes.data, o.ctypes.data, CONTROL_N) for i, o in zip(ins, outs, strict=True)]

    def job(k):
        def go():
            for _ in range(CONTROL_REPS):
                fn(*args[k])

        return go

    jobs = (job(0), job(1))

    def c1():
        jobs[0]()
        jobs[1]()

    def c2():
        pair.run(jobs)

    c1.keep = c2.keep = (ins, outs)
    return {"c1": (None, c1), "c2": (None, c2)}


def bytes_per_element(op: str, inputs: dict, n: int, dt) -> int:
    """Bytes read + written per element: the floor's input buffers and its
    output (``percore.FLOORS`` shapes)."""
    _, shape, names, _ = percore.FLOORS[op]
    elems = sum(percore._array(inputs[k], dt).size // n for k in names) + int(np.prod(shape))
    return elems * np.dtype(dt).itemsize


# ------------------------------------------------------------- timing


class Others:
    """The CPU the rest of the machine used while this process ran: busy time
    of all CPUs (``/proc/stat``) minus this process's own (``os.times``), per
    second of wall time, in cores. ``None`` where ``/proc/stat`` is missing."""

    def __init__(self):
        self._tick = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100
        self.reset()

    def _busy(self):
        try:
            f = [int(x) for x in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:]]
        except (OSError, ValueError):
            return None
        return (sum(f) - f[3] - f[4]) / self._tick  # all but idle and iowait

    def reset(self):
        t = os.times()
        self._t0 = (time.perf_counter(), self._busy(), t.user + t.system)

    def cores(self) -> float | None:
        t = os.times()
        wall0, busy0, own0 = self._t0
        busy = self._busy()
        if busy is None or busy0 is None:
            return None
        wall = time.perf_counter() - wall0
        return max(0.0, (busy - busy0 - (t.user + t.system - own0)) / max(wall, 1e-9))


class Gate:
    """Waits, before a round, for the rest of the machine to go quiet: until
    :class:`Others` over a ``window`` s sleep is below ``limit`` cores, at most
    ``per_round`` s a round and ``budget`` s in all (then it stops waiting)."""

    def __init__(self, limit=0.15, window=0.25, per_round=10.0, budget=420.0):
        self.limit, self.window, self.per_round, self.budget = limit, window, per_round, budget
        self.waited = 0.0
        self.rounds = 0
        self.unquiet = 0  # rounds started without a quiet window

    def __call__(self):
        self.rounds += 1
        t0 = time.perf_counter()
        while True:
            m = Others()
            time.sleep(self.window)
            c = m.cores()
            spent = time.perf_counter() - t0
            if c is None or c < self.limit:
                break
            if spent > self.per_round or self.waited + spent > self.budget:
                self.unquiet += 1
                break
        self.waited += time.perf_counter() - t0


GATE = Gate()


def fmt_cores(c: float | None) -> str:
    return "–" if c is None else f"{c:.2f}"


def minor_faults() -> int:
    """Minor page faults of this process so far, all threads (``getrusage``)."""
    try:
        import resource
    except ImportError:
        return 0
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt


def alternate(variants: dict, rounds: int, reps: int) -> tuple[dict, float | None]:
    """``({name: (median s per call, [per-round medians], page faults per
    call)}, others' cores)``
    of ``variants`` ``{name: (liekit threads or None, callable)}``: every
    callable is warmed up once, then each round (after :data:`GATE` waited for
    a quiet machine) times ``reps`` calls of each in turn (the order reversed
    every other round); liekit's thread count is set before a variant's calls,
    outside the timing. Others' cores: :class:`Others` over the rounds only
    (not the gate's waits), weighted by their wall time."""
    names = list(variants)
    for name in names:
        threads, fn = variants[name]
        if threads is not None:
            liekit.set_num_threads(threads)
        fn()
    samples: dict = {k: [] for k in names}
    per_round: dict = {k: [] for k in names}
    faults: dict = dict.fromkeys(names, 0)
    busy = wall = 0.0
    for r in range(rounds):
        GATE()
        meter, t_round = Others(), time.perf_counter()
        for name in names if r % 2 == 0 else names[::-1]:
            threads, fn = variants[name]
            if threads is not None:
                liekit.set_num_threads(threads)
            ts = []
            f0 = minor_faults()
            for _ in range(reps):
                t0 = time.perf_counter()
                fn()
                ts.append(time.perf_counter() - t0)
            faults[name] += minor_faults() - f0
            samples[name] += ts
            per_round[name].append(statistics.median(ts))
        c, w = meter.cores(), time.perf_counter() - t_round
        if c is not None:
            busy, wall = busy + c * w, wall + w
    others = busy / wall if wall > 0 else None
    res = {
        k: (statistics.median(samples[k]), per_round[k], faults[k] / len(samples[k])) for k in names
    }
    return res, others


def speedup(res: dict, one: str, two: str) -> tuple[float, float, float]:
    """``(median t1 / median t2, min, max of the per-round ratios)``."""
    r = [a / b for a, b in zip(res[one][1], res[two][1], strict=True)]
    return res[one][0] / res[two][0], min(r), max(r)


def fmt_ratio(s: tuple[float, float, float] | None) -> str:
    return "–" if s is None else f"{s[0]:.2f}× ({s[1]:.2f}–{s[2]:.2f})"


def ns(t: float | None, n: int) -> str:
    return "–" if t is None else f"{t / n * 1e9:.2f}"


def gbs(nbytes: float, t: float | None) -> str:
    return "–" if t is None else f"{nbytes / t / 1e9:.1f}"


# ------------------------------------------------------------- the run


def bench(n: int, rounds: int, reps: int) -> list[str]:
    lines: list[str] = []

    def out(s=""):
        print(s, flush=True)
        lines.append(s)

    default_threads = liekit.get_num_threads()
    load_before = os.getloadavg()
    out(f"machine: {run.machine()}")
    out(
        f"threads: liekit set_num_threads(1) / (2) alternately (default {default_threads}); "
        + "; ".join(f"{k}={os.environ.get(k)!r}" for k in percore.THREAD_ENV)
    )
    if (os.cpu_count() or 1) < 2:
        out(f"only {os.cpu_count()} logical core: two threads share it")
    out("load average before (1, 5, 15 min): " + ", ".join(f"{x:.2f}" for x in load_before))
    core = Path(liekit._core.__file__)
    out(
        f"liekit core: {core.relative_to(ROOT) if core.is_relative_to(ROOT) else core}, "
        f"modified {time.strftime('%Y-%m-%d %H:%M:%S', time.localtime(core.stat().st_mtime))}"
    )
    out(f"N = {n:,}; {rounds} rounds × {reps} calls of each variant; medians over all calls")

    tmpdir = tempfile.TemporaryDirectory(prefix="liekit-floors-")
    lib, how = percore.compile_floors(Path(tmpdir.name))
    if lib is None:
        out(f"floors: not built ({how}); floor columns left empty")
    else:
        out(f"floors: {how}")
        vm = percore.vector_math(Path(tmpdir.name) / "floors.so")
        out(f"floors' vector math (nm -D): {vm}")

    pair = Pair()
    noop = (lambda: None, lambda: None)
    pair.run(noop)
    t_pair = run.median_time(lambda: pair.run(noop), 1, 0.3)
    out(
        f"two-worker hand-off (locks, empty jobs; workers {pair.pinned}), inside every "
        f"two-thread floor and copy time: {t_pair * 1e6:.1f} µs a call "
        f"({t_pair / n * 1e9:.3f} ns per element at N = {n:,})"
    )

    whole = Others()
    control = None
    if lib is not None:
        c, c_others = alternate(control_calls(lib, pair), rounds, reps)
        control = speedup(c, "c1", "c2")
        out(
            f"control, cores available: the SO3 exp float64 floor on {CONTROL_N:,} elements in "
            f"cache, output preallocated, {CONTROL_REPS} calls per thread: 1T / 2T = "
            f"{fmt_ratio(control)} (2.00× when two cores are free; no memory traffic); "
            f"others' CPU {fmt_cores(c_others)} cores"
        )

    checks: list[str] = []
    rows = []
    t_start = time.perf_counter()
    for dt in (np.float64, np.float32):
        cases = run._group_cases(n, dt)  # the liekit callables of bench/run.py's rows
        inputs = run.group_inputs(n, dt)  # the same inputs (same seed), by name
        for op in OPS:
            lk = cases[op]["liekit"]
            variants = {"lk1": (1, lk), "lk2": (2, lk)}
            nbytes = bytes_per_element(op, inputs, n, dt) * n
            if lib is not None:
                f1 = percore.floor_call(lib, op, inputs, n, dt)
                f2 = floor_call2(lib, op, inputs, n, dt, pair)
                liekit.set_num_threads(1)
                o1 = f1()
                ok, msg = percore.check_message(
                    op, dt, f"N = {n:,}", percore.floor_error(op, o1, lk(), dt)
                )
                same = bool(np.array_equal(o1, f2(), equal_nan=True))
                msg += "; two-thread floor == one-thread floor: " + ("yes" if same else "NO")
                print(msg, flush=True)
                checks.append(msg)
                if ok and same:
                    variants.update(f1=(None, f1), f2=(None, f2))
                del o1
            res, others = alternate(variants, rounds, reps)
            t = {k: v[0] for k, v in res.items()}
            r = {
                "op": op,
                "dt": np.dtype(dt).name,
                "bpe": nbytes // n,
                "lk1": t["lk1"],
                "lk2": t["lk2"],
                "lk_s": speedup(res, "lk1", "lk2"),
                "f1": t.get("f1"),
                "f2": t.get("f2"),
                "f_s": speedup(res, "f1", "f2") if "f1" in res else None,
                "nbytes": nbytes,
                "others": others,
                "pf": {k: v[2] for k, v in res.items()},
            }
            rows.append(r)
            print(
                f"  {op} {r['dt']}: liekit {ns(r['lk1'], n)} / {ns(r['lk2'], n)} ns "
                f"{fmt_ratio(r['lk_s'])}; floor {ns(r['f1'], n)} / {ns(r['f2'], n)} ns "
                f"{fmt_ratio(r['f_s'])}",
                flush=True,
            )
        del cases, inputs
    t_kernels = time.perf_counter() - t_start

    # the copy: fresh destination (page faults, as the kernels) and touched one
    src = np.ones((n, COPY_COLS))
    dst = np.empty_like(src)
    np.copyto(dst, src)
    h = n // 2

    def fresh1():
        d = np.empty_like(src)
        np.copyto(d, src)
        return d

    def fresh2():
        d = np.empty_like(src)
        pair.run((lambda: np.copyto(d[:h], src[:h]), lambda: np.copyto(d[h:], src[h:])))
        return d

    def pre1():
        np.copyto(dst, src)

    def pre2():
        pair.run((lambda: np.copyto(dst[:h], src[:h]), lambda: np.copyto(dst[h:], src[h:])))

    copy_res, copy_others = alternate(
        {
            "fresh1": (None, fresh1),
            "fresh2": (None, fresh2),
            "pre1": (None, pre1),
            "pre2": (None, pre2),
        },
        rounds,
        reps * 2,
    )
    copy_bytes = 2 * src.nbytes
    pair.close()
    liekit.set_num_threads(default_threads)

    out()
    out(
        f"### N = {n:,}: one thread (1T) and two threads (2T), ns per element (median time per "
        "call / N)"
    )
    out()
    out(
        "| operation | dtype | bytes / element | liekit 1T | liekit 2T | liekit 1T / 2T "
        "| floor 1T | floor 2T | floor 1T / 2T | liekit 2T GB/s | floor 2T GB/s "
        "| page faults / call, liekit 1T / 2T, floor 1T / 2T | others' CPU |"
    )
    out("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        cells = [
            r["op"],
            r["dt"],
            str(r["bpe"]),
            ns(r["lk1"], n),
            ns(r["lk2"], n),
            fmt_ratio(r["lk_s"]),
            ns(r["f1"], n),
            ns(r["f2"], n),
            fmt_ratio(r["f_s"]),
            gbs(r["nbytes"], r["lk2"]),
            gbs(r["nbytes"], r["f2"]),
            " / ".join(f"{r['pf'][k]:.0f}" if k in r["pf"] else "–" for k in PF_KEYS),
            fmt_cores(r["others"]),
        ]
        out("| " + " | ".join(cells) + " |")
    out()
    out(
        f"### Copy bandwidth: np.copyto of an N × {COPY_COLS} float64 array "
        f"({src.nbytes / 1e6:.0f} MB; GB/s of bytes read + written)"
    )
    out()
    out(
        "| destination | 1T GB/s | 2T GB/s | 1T / 2T time | 1T ns per element "
        "| 2T ns per element | page faults / call, 1T / 2T |"
    )
    out("|---|---:|---:|---:|---:|---:|---:|")
    for label, a, b in (
        ("fresh `np.empty` each call", "fresh1", "fresh2"),
        ("preallocated, already touched", "pre1", "pre2"),
    ):
        s = speedup(copy_res, a, b)
        ta, tb = copy_res[a][0], copy_res[b][0]
        out(
            f"| {label} | {gbs(copy_bytes, ta)} | {gbs(copy_bytes, tb)} | {fmt_ratio(s)} "
            f"| {ns(ta, n)} | {ns(tb, n)} | {copy_res[a][2]:.0f} / {copy_res[b][2]:.0f} |"
        )
    out()
    out(f"others' CPU over the copy rounds: {fmt_cores(copy_others)} cores")
    out()
    out("Floor checks (before timing; quaternions compared up to sign):")
    out()
    for s in checks:
        out(f"- {s}")
    load_after = os.getloadavg()
    out()
    out("load average after (1, 5, 15 min): " + ", ".join(f"{x:.2f}" for x in load_after))
    out(
        f"kernel rows timed in {t_kernels:.0f} s; quiet gate: waited {GATE.waited:.0f} s in all "
        f"before {GATE.rounds} rounds, {GATE.unquiet} of them started without a quiet "
        f"{GATE.window} s window (others' CPU < {GATE.limit} cores)"
    )
    out(
        f"others' CPU over the whole run, gate waits included: {fmt_cores(whole.cores())} cores "
        "(busy CPU time of the machine, /proc/stat, minus this process's, per second)"
    )
    tmpdir.cleanup()
    return lines


HOW_TO_READ = """\
## How to read

* **1T / 2T**: one thread / two threads. liekit's columns are the same call
  (`bench/run.py`'s row) with `liekit.set_num_threads(1)` and `(2)`; liekit
  splits the batch over its rayon pool and writes a new array.
* **floor** is the plain fused C loop of the same formula from
  `bench/floors.c` (`bench/percore.py`'s floors, compiled the same way),
  called through ctypes. 1T: as in `docs/percore.md`, the output is a fresh
  `np.empty` inside the call. 2T: the output is a fresh `np.empty` made in the
  calling thread and left untouched (its pages fault in the workers, as in
  liekit's split), then two persistent Python worker threads, pinned one to
  each CPU, each run the floor on one half of every input and of the output
  (ctypes releases the GIL) and the caller waits for both. (Unpinned, the
  scheduler often left a woken worker queued behind its partner on one CPU
  for milliseconds, and the halves ran one after the other: 1.0–1.2× where
  pinned workers give 1.8–1.9×.) The hand-off to the workers (line above
  the table) is inside every 2T floor and copy time. Before it was timed,
  each floor was checked against liekit and its 2T output against its 1T
  output (list below); a floor that failed would show `–`.
* Times are ns per element: the median time per call over all calls of all
  rounds, divided by N. The four variants of a row (and the four copies)
  alternate in rounds, the order reversed every other round, so slow spells of
  the shared machine fall on all of them.
* **1T / 2T ratio**: median t1 / median t2 (2.00× is perfect scaling); in
  brackets the lowest and highest ratio of one round's medians, a measure of
  the noise. When the floor's ratio is as low as liekit's, the limit is the
  machine (memory system, page faults, shared cores), not liekit's split.
* **bytes / element**: the bytes the floor reads (its inputs) and writes (its
  output) per element, from `percore.FLOORS`; **GB/s** = bytes / element × N
  / t2 (2T). Compare it with the copy table: a kernel moving its data near
  the two-thread copy rate cannot scale further, whatever its arithmetic.
* **page faults / call**: minor page faults of the process (all threads,
  `getrusage`) per timed call. A fresh `np.empty` output does not always
  fault: glibc serves blocks up to its mmap threshold (which rises to 32 MiB
  after the first large free) from the heap it keeps, already touched; larger
  outputs are new mappings that fault on first touch (with transparent huge
  pages on `madvise`, NumPy asks for huge pages, so a fault covers up to
  2 MB).
* **Copy bandwidth**: `np.copyto` of an N × 7 float64 array, bytes read +
  written (2 × its size) per second, on one thread and split into two halves
  over the same two workers. "fresh" allocates the destination with
  `np.empty` in every call, as the kernels do; "preallocated" copies into one
  destination touched before; the page-fault column says whether "fresh"
  faulted, and the difference between the rows is what those faults cost.
* **control** (line above the table): the same kind of two-worker split on
  compute alone (a floor on an in-cache block, output preallocated). Its
  ratio is what two threads can gain on this machine at that moment; below
  2.00× the two logical cores were not both free (other processes, or the
  host).
* **others' CPU**: the CPU time the rest of the machine used while the row's
  rounds (or the control's, or the copy's) were timed, in cores: the busy
  time of all CPUs (`/proc/stat`) minus this process's (`os.times`), per
  second of wall time, over the rounds (not the quiet gate's waits). On two
  cores, anything well above 0 took a core from the two-thread runs, and
  that row's 2T times and ratios are not the machine's.
* **quiet gate** (line below the tables): before every round the script
  waits (up to 10 s a round, 7 min in all) for a 0.25 s window in which
  the rest of the machine used under 0.15 cores, so that rounds start on an
  idle machine; a round that started without one is counted there.
* The load averages before and after say how quiet the machine was. Read the
  ratios, not the absolute times.
"""


def main(argv=None) -> list[str]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="N = 1e5, 3 rounds (smoke)")
    ap.add_argument(
        "--no-write", action="store_true", help="do not write docs/scaling.md (--quick never does)"
    )
    args = ap.parse_args(argv)
    n, rounds, reps = (100_000, 3, 2) if args.quick else (1_000_000, 9, 4)
    t0 = time.perf_counter()
    lines = bench(n, rounds, reps)
    wall = time.perf_counter() - t0
    print(f"wall time: {wall:.0f} s")
    print()
    print(HOW_TO_READ)
    if not args.no_write and not args.quick:
        text = (
            "# Two-thread scaling\n\n"
            "Generated by `python3 bench/scaling.py`: the compute-bound rows of "
            "`bench/percore.py` on one and two threads, liekit beside its C floor "
            "(`bench/floors.c`) split the same way, and the copy bandwidth on one and two "
            "threads. Every number below comes from one run "
            f"({wall:.0f} s wall time).\n\n" + "\n".join(lines) + "\n\n" + HOW_TO_READ
        )
        (ROOT / "docs" / "scaling.md").write_text(text)
    return lines


if __name__ == "__main__":
    main()

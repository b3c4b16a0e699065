"""liekit on Dask (``liekit.dask``, ``docs/dask.md``).

liekit functions run inside Dask's own ``apply_gufunc`` and ``map_blocks`` and
through ``liekit.dask``'s glue, on a ``dask.distributed`` cluster of two worker
processes (started once for the module) and on the threaded scheduler; every
chunked result equals the in-memory liekit result bit for bit, with the same
dtype. Also: what pickles to the workers, the optional-extra import error, and
the error cases of the glue. No timing is asserted.
"""

from __future__ import annotations

import importlib
import pickle
import subprocess
import sys

import numpy as np
import pytest

da = pytest.importorskip("dask.array", reason="dask is an optional extra (liekit[dask])")
distributed = pytest.importorskip(
    "distributed", reason="dask.distributed is an optional extra (liekit[dask])"
)

import liekit  # noqa: E402
import liekit.dask as ld  # noqa: E402
from liekit import SE2, SE3, SO2, SO3  # noqa: E402

GROUPS = [SO2, SE2, SO3, SE3]
DTYPES = [np.float64, np.float32]


@pytest.fixture(scope="module")
def client():
    """A local cluster of two worker processes, one thread each."""
    cluster = distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    )
    c = distributed.Client(cluster, set_as_default=False)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


def same(a, b):
    """Bit for bit: same dtype, same shape, same values."""
    a, b = np.asarray(a), np.asarray(b)
    assert a.dtype == b.dtype, (a.dtype, b.dtype)
    assert a.shape == b.shape, (a.shape, b.shape)
    assert np.array_equal(a, b)


def params(G, shape, dt, seed=0):
    return G.random(shape, rng=seed).params.astype(dt)


# --- import and pickling -------------------------------------------------------------------


def test_import_liekit_does_not_import_dask():
    code = (
        "import sys, liekit; "
        "assert not [m for m in sys.modules if m.split('.')[0] in ('dask', 'distributed')]"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_missing_dask_raises_an_import_error_naming_the_extra(monkeypatch):
    monkeypatch.delitem(sys.modules, "liekit.dask")
    monkeypatch.setitem(sys.modules, "dask", None)
    monkeypatch.setitem(sys.modules, "dask.array", None)
    with pytest.raises(ImportError, match=r"pip install 'liekit\[dask\]'"):
        importlib.import_module("liekit.dask")
    monkeypatch.undo()
    assert importlib.import_module("liekit.dask") is ld


def test_liekit_objects_and_functions_pickle_by_reference():
    for G in GROUPS:
        for dt in DTYPES:
            for shape in [(), (0,), (5,), (2, 3)]:
                g = G.from_params(params(G, shape, dt))
                h = pickle.loads(pickle.dumps(g))
                assert type(h) is G and h.shape == g.shape
                same(h.params, g.params)
    # classes, bound classmethods and the glue's functions pickle by name
    for obj in [SO3, SO3.exp, SE3.from_matrix, ld.exp, ld.gufunc, liekit.set_num_threads]:
        data = pickle.dumps(obj)
        assert b"liekit" in data and len(data) < 200
        assert pickle.loads(data) == obj
    f = ld.gufunc(SO3.exp, "(3)->(4)")
    v = np.random.default_rng(1).normal(size=(7, 3))
    same(pickle.loads(pickle.dumps(f(da.from_array(v, chunks=3)))).compute(), SO3.exp(v).params)


def test_workers_import_liekit_and_run_its_objects(client):
    files = client.run(lambda: liekit.__file__)
    assert len(files) == 2 and set(files.values()) == {liekit.__file__}
    g = SE3.random((4, 3), rng=2)
    fut = client.submit(SE3.log, g)  # an unbound method and an SE3 batch travel
    same(fut.result(), g.log())
    fut = client.submit(lambda x: x @ x.inverse(), g)
    assert isinstance(fut.result(), SE3)
    same(fut.result().params, (g @ g.inverse()).params)


def test_limit_threads_sets_every_worker(client):
    old = ld.limit_threads(client, 1)
    assert len(old) == 2
    assert set(client.run(liekit.get_num_threads).values()) == {1}
    with pytest.raises(ValueError, match="positive int"):
        ld.limit_threads(client, 0)


# --- Dask's own apply_gufunc and map_blocks, on the cluster ---------------------------------


@pytest.mark.parametrize("dt", DTYPES)
def test_dask_apply_gufunc_and_map_blocks_on_the_cluster(client, dt):
    q = params(SO3, (60, 5), dt)
    x = da.from_array(q, chunks=(16, 2, 4))
    m = da.apply_gufunc(
        lambda b: SO3.from_quat(b).as_matrix(),
        "(i)->(j,k)",
        x,
        output_dtypes=x.dtype,
        output_sizes={"j": 3, "k": 3},
    )
    same(client.compute(m).result(), SO3.from_quat(q).as_matrix())
    v = x.map_blocks(lambda b: SO3.from_quat(b).log(), chunks=x.chunks[:2] + ((3,),), dtype=dt)
    same(client.compute(v).result(), SO3.from_quat(q).log())
    # a bound classmethod as the block function (pickled by reference); its
    # SO3 result stands for its parameters
    v = SO3.from_quat(q).log()
    e = ld.gufunc(SO3.exp, "(3)->(4)")(da.from_array(v, chunks=(16, 2, 3)))
    same(client.compute(e).result(), SO3.exp(v).params)


# --- the glue, on the cluster ---------------------------------------------------------------


@pytest.mark.parametrize("G", GROUPS, ids=lambda G: G.__name__)
@pytest.mark.parametrize("dt", DTYPES)
def test_ready_made_operations_match_in_memory_bit_for_bit(client, G, dt):
    p = params(G, (50, 3), dt)
    x = da.from_array(p, chunks=(13, 2, -1))
    g = G.from_params(p)
    v = np.random.default_rng(3).normal(size=(50, 3, G.dof)).astype(dt)
    pts = np.random.default_rng(4).normal(size=(50, 3, G.point_dim)).astype(dt)
    m = g.as_matrix()
    lazy = {
        "as_matrix": ld.as_matrix(G, x),
        "log": ld.log(G, x),
        "inverse": ld.inverse(G, x),
        "exp": ld.exp(G, da.from_array(v, chunks=(20, 3, -1))),
        "from_matrix": ld.from_matrix(G, da.from_array(m, chunks=(7, 1, -1, -1))),
        "act": ld.act(G, x, da.from_array(pts, chunks=(13, 2, -1))),
        "compose": ld.compose(G, x, x[::-1]),
    }
    want = {
        "as_matrix": m,
        "log": g.log(),
        "inverse": g.inverse().params,
        "exp": G.exp(v).params,
        "from_matrix": G.from_matrix(m).params,
        "act": g.act(pts),
        "compose": (g @ G.from_params(p[::-1])).params,
    }
    got = dict(zip(lazy, client.compute(list(lazy.values()), sync=True), strict=True))
    for name in want:
        assert lazy[name].dtype == dt, name
        same(got[name], want[name])


@pytest.mark.parametrize("dt", DTYPES)
def test_compose_and_act_broadcast_batch_shapes(client, dt):
    a = params(SO3, (12, 1), dt, seed=5)
    b = params(SO3, (1, 9), dt, seed=6)
    want = (SO3.from_params(a) @ SO3.from_params(b)).params
    got = ld.compose(SO3, da.from_array(a, chunks=(5, 1, 4)), da.from_array(b, chunks=(1, 4, 4)))
    assert got.shape == (12, 9, 4) and got.numblocks == (3, 3, 1)
    same(client.compute(got).result(), want)
    # a Dask array with a NumPy array (one element) and a list
    r = SO3.rz(0.3).params.astype(dt)
    same(
        client.compute(ld.compose(SO3, da.from_array(a, chunks=5), r)).result(),
        (SO3.from_params(a) @ SO3.from_params(r)).params,
    )
    pts = np.arange(12 * 9 * 3, dtype=dt).reshape(12, 9, 3)
    got = ld.act(SE3, da.from_array(params(SE3, (12, 1), dt), chunks=(4, 1, 7)), pts)
    same(client.compute(got).result(), SE3.from_params(params(SE3, (12, 1), dt)).act(pts))


def test_mixed_dtypes_promote_to_float64(client):
    a = params(SO3, 10, np.float32)
    b = params(SO3, 10, np.float64, seed=1)
    got = ld.compose(SO3, da.from_array(a, chunks=4), da.from_array(b, chunks=4))
    assert got.dtype == np.float64
    same(client.compute(got).result(), (SO3.from_params(a) @ SO3.from_params(b)).params)


def test_gufunc_of_user_functions(client):
    rng = np.random.default_rng(7)
    q = rng.normal(size=(4, 30, 4))
    x = da.from_array(q, chunks=(2, 8, 4))
    f = ld.gufunc(lambda b: SO3.from_quat(b, scalar_first=True).as_matrix(), "(4)->(3,3)")
    same(client.compute(f(x)).result(), SO3.from_quat(q, scalar_first=True).as_matrix())
    # keyword arguments reach fn on every block
    g = ld.gufunc(lambda b, seq: SO3.from_quat(b).as_euler(seq), "(4)->(3)")
    same(client.compute(g(x, seq="ZYX")).result(), SO3.from_quat(q).as_euler("ZYX"))
    # several outputs
    h = ld.gufunc(
        lambda b: (SO3.from_quat(b).log(), SO3.from_quat(b).as_matrix()), "(4)->(3),(3,3)"
    )
    lo, mat = h(x)
    lo, mat = client.compute([lo, mat], sync=True)
    same(lo, SO3.from_quat(q).log())
    same(mat, SO3.from_quat(q).as_matrix())
    # a named core dimension (whole trajectories per block) and two inputs
    k = ld.gufunc(lambda a, p: SO3.from_quat(a).act(p), "(n,4),(n,3)->(n,3)")
    p = rng.normal(size=(4, 30, 3))
    got = k(da.from_array(q, chunks=(1, -1, -1)), da.from_array(p, chunks=(1, -1, -1)))
    same(client.compute(got).result(), SO3.from_quat(q).act(p))


def test_threaded_scheduler_and_numpy_inputs():
    q = params(SO3, (20_000,), np.float32)  # blocks above the GIL-release size
    x = da.from_array(q, chunks=5000)
    same(ld.as_matrix(SO3, x).compute(scheduler="threads"), SO3.from_params(q).as_matrix())
    same(ld.log(SO3, x).compute(scheduler="threads", num_workers=2), SO3.from_params(q).log())
    # all-NumPy arguments: computed in memory, the same checks, NumPy out
    out = ld.as_matrix(SO3, q)
    assert isinstance(out, np.ndarray)
    same(out, SO3.from_params(q).as_matrix())
    same(ld.exp(SO3, [[0.0, 0.0, 0.0]]), SO3.identity(1).params)


def test_dtype_rule():
    assert ld.exp(SO3, da.zeros((4, 3), dtype=np.float16, chunks=(2, 3))).dtype == np.float32
    assert ld.exp(SO3, da.zeros((4, 3), dtype=np.int64, chunks=(2, 3))).dtype == np.float64
    ints = da.zeros((4, 3), dtype=np.int64, chunks=(2, 3))
    same(ld.exp(SO3, ints).compute(), SO3.identity(4).params)
    f = ld.gufunc(
        lambda q: SO3.from_quat(q).as_matrix().astype(np.float32),
        "(4)->(3,3)",
        output_dtypes=np.float32,
    )
    assert f(da.ones((4, 4), chunks=(2, 4))).compute().dtype == np.float32


def test_empty_and_single_batches():
    for shape in [(0,), (0, 3)]:
        q = params(SO3, shape, np.float64)
        out = ld.as_matrix(SO3, da.from_array(q))
        assert out.shape == shape + (3, 3)
        same(out.compute(), SO3.from_params(q).as_matrix())
    q = SO3.rx(0.2).params  # one element, shape (4,)
    same(ld.as_matrix(SO3, da.from_array(q)).compute(), SO3.rx(0.2).as_matrix())


# --- errors ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "sig", ["(4)->", "4->3", "(4)(3)", "(4)->(3,)", "(4,,)->(3)", "(4)->(3)->(3)", "(4-1)->(3)", ""]
)
def test_a_signature_that_does_not_parse(sig):
    with pytest.raises(ValueError, match="invalid gufunc signature"):
        ld.gufunc(SO3.exp, sig)


def test_bad_arguments_of_gufunc():
    with pytest.raises(TypeError, match="callable"):
        ld.gufunc(3, "(3)->(4)")
    with pytest.raises(TypeError, match="signature must be a str"):
        ld.gufunc(SO3.exp, None)
    with pytest.raises(ValueError, match="output_sizes"):
        ld.gufunc(SO3.exp, "(3)->(m)")
    with pytest.raises(ValueError, match="output_dtypes has 2 entries"):
        ld.gufunc(SO3.exp, "(3)->(4)", output_dtypes=[np.float64, np.float64])
    with pytest.raises(TypeError, match="group must be a liekit group class"):
        ld.exp(np.ndarray, da.zeros((2, 3)))


def test_a_core_dimension_split_over_chunks():
    q = params(SO3, (10,), np.float64)
    x = da.from_array(q, chunks=(5, 2))
    with pytest.raises(ValueError, match=r"core axis -1 .*split over chunks \(2, 2\).*rechunk"):
        ld.as_matrix(SO3, x)
    same(ld.as_matrix(SO3, x, rechunk=True).compute(), SO3.from_params(q).as_matrix())
    m = da.from_array(SO3.from_params(q).as_matrix(), chunks=(5, 3, 1))
    with pytest.raises(ValueError, match=r"core axis -1"):
        ld.from_matrix(SO3, m)
    want = SO3.from_matrix(SO3.from_params(q).as_matrix()).params
    same(ld.from_matrix(SO3, m, rechunk=True).compute(), want)


def test_wrong_core_sizes_and_argument_counts():
    with pytest.raises(
        ValueError, match=r"argument 0 of SO3.as_matrix has shape \(10, 3\).*\(\.\.\., 4\)"
    ):
        ld.as_matrix(SO3, da.zeros((10, 3)))
    with pytest.raises(ValueError, match=r"argument 1 of SE3.act .*\(\.\.\., 3\)"):
        ld.act(SE3, da.zeros((10, 7)), np.zeros((10, 4)))
    with pytest.raises(ValueError, match="at least 2 core axes"):
        ld.from_matrix(SO3, da.zeros(9))
    f = ld.gufunc(SO3.exp, "(3)->(4)")
    with pytest.raises(TypeError, match=r"takes 1 array argument\(s\).*got 2"):
        f(da.zeros((2, 3)), da.zeros((2, 3)))


def test_a_function_returning_the_wrong_shape_or_dtype(client):
    x = da.zeros((10, 3), chunks=5)
    bad = ld.gufunc(lambda v: SO3.exp(v).as_matrix(), "(3)->(4)", name="exp_matrix")
    with pytest.raises(ValueError, match=r"exp_matrix returned shape \(5, 3, 3\).*needs \(5, 4\)"):
        client.compute(bad(x)).result()
    drop = ld.gufunc(lambda v: SO3.exp(v[0]).params, "(3)->(4)")
    with pytest.raises(ValueError, match=r"lambda returned shape \(4,\)"):
        drop(np.zeros((5, 3)))
    f32 = ld.gufunc(lambda v: SO3.exp(v).params, "(3)->(4)", output_dtypes=np.float32)
    with pytest.raises(TypeError, match="returned dtype float64 for output 0; declared float32"):
        f32(x).compute(scheduler="sync")
    two = ld.gufunc(lambda v: SO3.exp(v).params, "(3)->(4),(3)")
    with pytest.raises(ValueError, match="returned 1 output"):
        two(np.zeros((2, 3)))
    junk = ld.gufunc(lambda v: [1, 2, 3, 4], "(3)->(4)")
    with pytest.raises(TypeError, match="returned list"):
        junk(np.zeros(3))


def test_bad_values_raise_liekit_errors_from_the_workers(client):
    q = params(SO3, (10,), np.float64).copy()
    q[7] = np.nan
    with pytest.raises(ValueError, match="NaN or infinite"):
        client.compute(ld.as_matrix(SO3, da.from_array(q, chunks=5))).result()


def test_the_docstring_examples_run_and_every_function_is_documented():
    import doctest

    flags = doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS
    result = doctest.testmod(ld, optionflags=flags)
    assert result.failed == 0 and result.attempted >= 30
    for name in ld.__all__:
        doc = getattr(ld, name).__doc__ or ""
        for section in (
            "Parameters\n    ----------",
            "Returns\n    -------",
            "Examples\n    --------",
        ):
            assert section in doc, (name, section)

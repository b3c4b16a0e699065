"""g2o files: parsing against the raw text (NumPy reads of the same numbers),
bit-exact round trips, every malformed-line case with its line number, unknown
tags reported, non-contiguous ids, and the benchmark files' initial costs against
an independent NumPy/scipy computation and GTSAM's ``graph.error`` × 2."""

from __future__ import annotations

import pathlib
import time
import warnings

import numpy as np
import pytest

from liekit import SE2, SE3
from liekit.solve import G2OFileError, PoseGraph, read_g2o, write_g2o

DATA = pathlib.Path(__file__).resolve().parents[2] / "shared" / "data" / "g2o"
if not DATA.is_dir():
    DATA = pathlib.Path("/work/shared/data/g2o")
DATASETS = {"intel": False, "parking-garage": True, "sphere2500": True}


def dataset(name: str) -> pathlib.Path:
    p = DATA / f"{name}.g2o"
    if not p.is_file():
        pytest.skip(f"{p} is not there")
    return p


SE2_TEXT = """\
# a comment
VERTEX_SE2 10 0 0 0
VERTEX_SE2 3 1.0 0.1 0.2
VERTEX_SE2 7 2.0 0.3 -0.4
EDGE_SE2 10 3 0.9 0.05 0.25 500 1 2 400 3 1000
EDGE_SE2 3 7 1.1 0.2 -0.55 100 0 0 100 0 50
EDGE_SE2 10 7 2.0 0.0 -0.3 10 0 0 10 0 20
FIX 10
"""

SE3_TEXT = (
    """\
VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1
VERTEX_SE3:QUAT 5 1 0.1 -0.2 0.01 0.02 0.1 0.99
VERTEX_SE3:QUAT 2 2 0.5 0.1 0.1 -0.05 0.2 0.97
EDGE_SE3:QUAT 0 5 0.9 0.1 -0.1 0.0 0.01 0.12 0.99 """
    + " ".join(["100 0 0 0 0 0", "100 0 0 0 0", "100 0 0 0", "400 0 0", "400 0", "400"])
    + """
EDGE_SE3:QUAT 5 2 1.1 0.3 0.2 0.05 -0.1 0.1 0.98 """
    + " ".join(["10 1 0 0 0 0", "10 0 0 0 0", "10 0 0 0", "40 2 0", "40 0", "40"])
    + """
FIX 0
"""
)


def write(tmp_path: pathlib.Path, text: str, name: str = "g.g2o") -> pathlib.Path:
    p = tmp_path / name
    p.write_text(text)
    return p


# ------------------------------------------------------------- independent cost


def _se2_log(t: np.ndarray, th: np.ndarray) -> np.ndarray:
    """SE(2) log [ρ, θ] from translation and angle (closed form, Solà et al. eq. 158)."""
    th = np.arctan2(np.sin(th), np.cos(th))
    small = np.abs(th) < 1e-9
    ths = np.where(small, 1.0, th)
    a = np.where(small, 1.0 - th**2 / 6, np.sin(ths) / ths)
    b = np.where(small, th / 2, (1 - np.cos(ths)) / ths)
    det = a * a + b * b
    rx = (a * t[:, 0] + b * t[:, 1]) / det
    ry = (-b * t[:, 0] + a * t[:, 1]) / det
    return np.stack([rx, ry, th], axis=1)


def _se3_log(R: np.ndarray, t: np.ndarray) -> np.ndarray:
    """SE(3) log [ρ, φ] with scipy's rotation vector and V(φ)⁻¹ in closed form."""
    from scipy.spatial.transform import Rotation

    phi = Rotation.from_matrix(R).as_rotvec()
    th = np.linalg.norm(phi, axis=1)
    K = np.zeros((len(phi), 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -phi[:, 2], phi[:, 1], -phi[:, 0]
    K = K - np.swapaxes(K, 1, 2)
    small = th < 1e-6
    ths = np.where(small, 1.0, th)
    c = np.where(small, 1 / 12 + th**2 / 720, (1 - ths / 2 / np.tan(ths / 2)) / ths**2)
    Vinv = np.eye(3) - 0.5 * K + c[:, None, None] * (K @ K)
    return np.concatenate([np.einsum("mij,mj->mi", Vinv, t), phi], axis=1)


def reference_cost(path: pathlib.Path) -> float:
    """Σ eᵀΩe of the file's initial guess, parsed with np.loadtxt-like code and
    computed with 3×3 / 4×4 matrices (not liekit's kernels)."""
    rows = [ln.split() for ln in path.read_text().splitlines() if ln.strip()]
    verts = {r[1]: np.array(r[2:], dtype=float) for r in rows if r[0].startswith("VERTEX")}
    edges = [r for r in rows if r[0].startswith("EDGE")]
    ij = [(r[1], r[2]) for r in edges]
    vals = np.array([r[3:] for r in edges], dtype=float)
    if rows[0][0] == "VERTEX_SE2":

        def mat(v):
            c, s = np.cos(v[..., 2]), np.sin(v[..., 2])
            M = np.zeros(v.shape[:-1] + (3, 3))
            M[..., 0, 0], M[..., 0, 1], M[..., 1, 0], M[..., 1, 1] = c, -s, s, c
            M[..., 0, 2], M[..., 1, 2], M[..., 2, 2] = v[..., 0], v[..., 1], 1
            return M

        w, D = 3, 3
    else:
        from scipy.spatial.transform import Rotation

        def mat(v):
            M = np.zeros(v.shape[:-1] + (4, 4))
            M[..., :3, :3] = (
                Rotation.from_quat(v[..., 3:7].reshape(-1, 4))
                .as_matrix()
                .reshape(v.shape[:-1] + (3, 3))
            )
            M[..., :3, 3] = v[..., :3]
            M[..., 3, 3] = 1
            return M

        w, D = 7, 6
    Xi = mat(np.array([verts[a] for a, _ in ij]))
    Xj = mat(np.array([verts[b] for _, b in ij]))
    Z = mat(vals[:, :w])
    E = np.linalg.inv(Z) @ np.linalg.inv(Xi) @ Xj
    if D == 3:
        e = _se2_log(E[:, :2, 2], np.arctan2(E[:, 1, 0], E[:, 0, 0]))
    else:
        e = _se3_log(E[:, :3, :3], E[:, :3, 3])
    info = np.zeros((len(edges), D, D))
    r, c = np.triu_indices(D)
    info[:, r, c] = vals[:, w:]
    info[:, c, r] = vals[:, w:]
    return float(np.einsum("mi,mij,mj->", e, info, e))


# ----------------------------------------------------------------------- reading


def test_se2_file_parses_to_the_numbers_of_the_text(tmp_path):
    g = read_g2o(write(tmp_path, SE2_TEXT))
    assert g.group is SE2 and g.num_variables == 3 and g.num_edges == 3
    np.testing.assert_array_equal(g.ids, [10, 3, 7])  # non-contiguous, in file order
    np.testing.assert_array_equal(g.edges, [[0, 1], [1, 2], [0, 2]])
    np.testing.assert_array_equal(g.fixed, [True, False, False])
    np.testing.assert_allclose(g.x0.as_xy_theta(), [[0, 0, 0], [1, 0.1, 0.2], [2, 0.3, -0.4]])
    np.testing.assert_allclose(g.measurements[0].as_xy_theta(), [0.9, 0.05, 0.25])
    np.testing.assert_array_equal(g.information[0], [[500, 1, 2], [1, 400, 3], [2, 3, 1000]])


def test_se3_file_parses_quaternions_scalar_last_normalized(tmp_path):
    g = read_g2o(write(tmp_path, SE3_TEXT))
    assert g.group is SE3 and g.num_variables == 3 and g.num_edges == 2
    q = np.array([0.01, 0.02, 0.1, 0.99])
    np.testing.assert_allclose(g.x0.params[1], np.r_[q / np.linalg.norm(q), 1, 0.1, -0.2])
    info = g.information[1]
    assert info[0, 1] == info[1, 0] == 1 and info[3, 4] == info[4, 3] == 2
    np.testing.assert_array_equal(np.diag(info), [10, 10, 10, 40, 40, 40])


@pytest.mark.parametrize("name", list(DATASETS))
def test_datasets_load_fast_and_cost_matches_an_independent_computation(name):
    path = dataset(name)
    t = time.perf_counter()
    g = read_g2o(path)
    elapsed = time.perf_counter() - t
    assert elapsed < 2.0  # "well under a second" on an idle machine; loose for CI load
    want = reference_cost(path)
    assert abs(g.cost() - want) <= 1e-9 * want


@pytest.mark.parametrize("name", list(DATASETS))
def test_datasets_initial_cost_is_twice_gtsams_error(name):
    """GTSAM's BetweenFactor error is ½ eᵀΩe with e = Logmap(Z⁻¹ Xi⁻¹ Xj) (Pose3 in
    [ω, t] order, its g2o reader permuting Ω to match): the same sum as liekit's
    [ρ, φ] cost with Ω as in the file, to rounding."""
    gtsam = pytest.importorskip("gtsam")
    path = dataset(name)
    graph, initial = gtsam.readG2o(str(path), DATASETS[name])
    want = 2.0 * graph.error(initial)
    assert abs(read_g2o(path).cost() - want) <= 1e-9 * want


def test_unknown_tags_are_reported_with_counts_and_skipped(tmp_path):
    text = SE2_TEXT + "PARAMS_SE2OFFSET 0 0 0 0\nVERTEX_XY 99 1 2\nVERTEX_XY 98 1 2\n"
    with pytest.warns(UserWarning, match=r"VERTEX_XY \(2 lines\)") as rec:
        g = read_g2o(write(tmp_path, text))
    assert "PARAMS_SE2OFFSET (1 line)" in str(rec[0].message)
    assert g.num_variables == 3 and g.num_edges == 3


def test_known_files_read_without_warnings(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        read_g2o(write(tmp_path, SE2_TEXT))
        read_g2o(write(tmp_path, SE3_TEXT))


def _replace_line(text: str, lineno: int, new: str) -> str:
    lines = text.splitlines()
    lines[lineno - 1] = new
    return "\n".join(lines) + "\n"


MALFORMED = [
    # (file text, line number, message fragment)
    (_replace_line(SE2_TEXT, 3, "VERTEX_SE2 3 1.0 0.1"), 3, "needs 4 fields after the tag, got 3"),
    (_replace_line(SE2_TEXT, 3, "VERTEX_SE2 3 1.0 abc 0.2"), 3, "'abc' is not a number"),
    (
        _replace_line(SE2_TEXT, 3, "VERTEX_SE2 3.5 1.0 0 0.2"),
        3,
        "vertex id '3.5' is not an integer",
    ),
    (_replace_line(SE2_TEXT, 4, "VERTEX_SE2 7 2.0 nan 0"), 4, "non-finite number"),
    (_replace_line(SE2_TEXT, 4, "VERTEX_SE2 3 2.0 0 0"), 4, "duplicate vertex id 3"),
    (_replace_line(SE2_TEXT, 6, "EDGE_SE2 3 8 1 0 0 1 0 0 1 0 1"), 6, "unknown vertex id 8"),
    (_replace_line(SE2_TEXT, 6, "EDGE_SE2 3 7 1 0 0 1 0 0 1 0"), 6, "needs 11 fields"),
    (
        _replace_line(SE2_TEXT, 6, "EDGE_SE2 3 3 1 0 0 1 0 0 1 0 1"),
        6,
        "edge from vertex 3 to itself",
    ),
    (
        _replace_line(SE2_TEXT, 7, "EDGE_SE2 10 7 1 0 0 1 0 0 -1 0 1"),
        7,
        "not positive semi-definite",
    ),
    (_replace_line(SE2_TEXT, 7, "EDGE_SE2 10 7 1 0 0 1 0 0 1 0 inf"), 7, "non-finite number"),
    (_replace_line(SE2_TEXT, 8, "FIX 10 11"), 8, "FIX: unknown vertex id 11"),
    (_replace_line(SE2_TEXT, 8, "FIX"), 8, "FIX needs at least one vertex id"),
    (_replace_line(SE2_TEXT, 8, "VERTEX_SE3:QUAT 1 0 0 0 0 0 0 1"), 8, "one group per file"),
    (_replace_line(SE3_TEXT, 2, "VERTEX_SE3:QUAT 5 1 0.1 -0.2 0 0 0 0"), 2, "zero quaternion"),
    (_replace_line(SE3_TEXT, 3, "VERTEX_SE3:QUAT 2 2 0.5 0.1 0.1 -0.05 0.2"), 3, "needs 8 fields"),
    (
        _replace_line(SE3_TEXT, 5, "EDGE_SE3:QUAT 5 2 1 0 0 0 0 0 1 1"),
        5,
        "needs 30 fields after the tag, got 10",
    ),
    (_replace_line(SE3_TEXT, 5, "EDGE_SE2 5 2 1 0 0 1 0 0 1 0 1"), 5, "one group per file"),
]


@pytest.mark.parametrize(("text", "line", "msg"), MALFORMED, ids=[m[2] for m in MALFORMED])
def test_malformed_lines_name_the_path_and_line(tmp_path, text, line, msg):
    path = write(tmp_path, text)
    with pytest.raises(G2OFileError) as info:
        read_g2o(path)
    err = info.value
    assert isinstance(err, ValueError)
    assert err.line == line and err.path == str(path)
    assert f"{path}, line {line}:" in str(err) and msg in str(err), str(err)


def test_a_file_without_vertices_is_an_error(tmp_path):
    with pytest.raises(G2OFileError, match="no VERTEX_SE2 or VERTEX_SE3:QUAT line") as info:
        read_g2o(write(tmp_path, "# nothing\nFIX 0\n"))
    assert info.value.line is None
    with pytest.raises(G2OFileError, match="no VERTEX_SE2 line"):
        read_g2o(write(tmp_path, "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"))


def _same_graph(a: PoseGraph, b: PoseGraph) -> None:
    assert a.group is b.group
    for k in ("_x0", "_z", "_edges", "_info", "_raw_z", "_raw_x0", "_ids", "_fixed"):
        x, y = getattr(a, k), getattr(b, k)
        assert x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes(), k


@pytest.mark.parametrize(
    "convert",
    [
        lambda t: t.replace("\n", "\r\n"),
        lambda t: t.replace("\n", "\r"),
        lambda t: "\ufeff" + t,
        lambda t: t.replace(" ", "\t"),
        lambda t: t.replace(" ", " \t  ").replace("\n", " \n\n  \t\n# comment 1 2\n  #x\n"),
        lambda t: t.replace("\n", "\x0c"),  # str.splitlines breaks at form feeds
        lambda t: t.rstrip("\n"),
    ],
    ids=["crlf", "lone-cr", "bom", "tabs", "blanks-and-comments", "form-feed", "no-final-newline"],
)
@pytest.mark.parametrize("text", [SE2_TEXT, SE3_TEXT], ids=["SE2", "SE3"])
def test_line_ends_bom_tabs_and_comments_read_the_same(tmp_path, text, convert):
    want = read_g2o(write(tmp_path, text, "a.g2o"))
    p = tmp_path / "b.g2o"
    p.write_bytes(convert(text).encode("utf-8"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a BOM is not an unknown tag "\ufeff#"
        _same_graph(read_g2o(p), want)


def test_line_numbers_count_crlf_once_and_lone_cr(tmp_path):
    text = "# h\r\nVERTEX_SE2 0 0 0 0\r\rVERTEX_SE2 1 0 0 0\nVERTEX_SE2 1 0 0 0\n"
    p = tmp_path / "c.g2o"
    p.write_bytes(text.encode())
    with pytest.raises(G2OFileError, match="duplicate vertex id 1") as info:
        read_g2o(p)
    assert info.value.line == 5


def test_a_hash_after_the_tag_is_not_a_comment(tmp_path):
    text = _replace_line(SE2_TEXT, 3, "VERTEX_SE2 3 1.0 0.1 0.2 # pose")
    with pytest.raises(G2OFileError, match="needs 4 fields after the tag, got 6") as info:
        read_g2o(write(tmp_path, text))
    assert info.value.line == 3


def test_python_number_syntax_is_kept(tmp_path):
    """Underscores between digits (Python's ``int``/``float``), signs, exponents."""
    text = "VERTEX_SE2 +1_0 1_0.5 -.5e1 5.\nVERTEX_SE2 -0007 1E+2 +0 -0\nFIX 1_0\n"
    g = read_g2o(write(tmp_path, text))
    np.testing.assert_array_equal(g.ids, [10, -7])
    np.testing.assert_array_equal(g._raw_x0, [[10.5, -5.0, 5.0], [100.0, 0.0, -0.0]])
    np.testing.assert_array_equal(g.fixed, [True, False])


SCAN_ERRORS = [
    # (file text, line or None, the whole message after the location)
    (
        _replace_line(SE2_TEXT, 3, "VERTEX_SE2 3 1.0 0.1"),
        3,
        "VERTEX_SE2 needs 4 fields after the tag, got 3",
    ),
    (
        _replace_line(SE2_TEXT, 3, "VERTEX_SE2 3 1 2 3 4"),
        3,
        "VERTEX_SE2 needs 4 fields after the tag, got 5",
    ),
    (_replace_line(SE2_TEXT, 6, "EDGE_SE2"), 6, "EDGE_SE2 needs 11 fields after the tag, got 0"),
    (
        _replace_line(SE2_TEXT, 3, "VERTEX_SE2 x 1.0 0.1 0.2"),
        3,
        "VERTEX_SE2: vertex id 'x' is not an integer",
    ),
    (
        _replace_line(SE2_TEXT, 3, 'VERTEX_SE2 "a 1.0 0.1 0.2'),
        3,
        "VERTEX_SE2: vertex id '\"a' is not an integer",
    ),
    (
        _replace_line(SE2_TEXT, 3, "VERTEX_SE2 'a 1.0 0.1 0.2"),
        3,
        'VERTEX_SE2: vertex id "\'a" is not an integer',
    ),
    (
        _replace_line(SE2_TEXT, 3, "VERTEX_SE2 3 1.0 0,1 0.2"),
        3,
        "VERTEX_SE2: '0,1' is not a number",
    ),
    (
        _replace_line(SE2_TEXT, 3, "VERTEX_SE2 3 1.0 \u00e9 0.2"),
        3,
        "VERTEX_SE2: '\u00e9' is not a number",
    ),
    (_replace_line(SE2_TEXT, 4, "VERTEX_SE2 7 2.0 -inf 0"), 4, "VERTEX_SE2: non-finite number"),
    (_replace_line(SE2_TEXT, 4, "VERTEX_SE2 7 2.0 1e309 0"), 4, "VERTEX_SE2: non-finite number"),
    (
        _replace_line(SE2_TEXT, 4, "VERTEX_SE2 9223372036854775808 2.0 0 0"),
        4,
        "VERTEX_SE2: a vertex id is out of range",
    ),
    (
        _replace_line(SE2_TEXT, 6, "EDGE_SE2 3 7.0 1 0 0 1 0 0 1 0 1"),
        6,
        "EDGE_SE2: vertex id '7.0' is not an integer",
    ),
    (
        _replace_line(SE2_TEXT, 6, "EDGE_SE2 3 7 1 0 0 1 0 0 1 0 one"),
        6,
        "EDGE_SE2: 'one' is not a number",
    ),
    (
        _replace_line(SE2_TEXT, 6, "EDGE_SE2 3 7 1 0 0 1 0 0 1 0 NaN"),
        6,
        "EDGE_SE2: non-finite number",
    ),
    (
        _replace_line(SE2_TEXT, 6, "EDGE_SE2 3 -9223372036854775809 1 0 0 1 0 0 1 0 1"),
        6,
        "EDGE_SE2: a vertex id is out of range",
    ),
    (_replace_line(SE2_TEXT, 8, "FIX 10 y"), 8, "FIX: vertex id 'y' is not an integer"),
    (
        _replace_line(SE2_TEXT, 8, "FIX 10 99999999999999999999"),
        8,
        "FIX: a vertex id is out of range",
    ),
    (_replace_line(SE2_TEXT, 8, "FIX"), 8, "FIX needs at least one vertex id"),
    (_replace_line(SE2_TEXT, 8, "FIX 10 11"), 8, "FIX: unknown vertex id 11"),
    (_replace_line(SE2_TEXT, 4, "VERTEX_SE2 3 2.0 0 0"), 4, "VERTEX_SE2: duplicate vertex id 3"),
    (
        _replace_line(SE2_TEXT, 6, "EDGE_SE2 3 8 1 0 0 1 0 0 1 0 1"),
        6,
        "EDGE_SE2: unknown vertex id 8",
    ),
    (
        _replace_line(SE2_TEXT, 6, "EDGE_SE2 3 3 1 0 0 1 0 0 1 0 1"),
        6,
        "EDGE_SE2: edge from vertex 3 to itself",
    ),
    (
        _replace_line(SE2_TEXT, 8, "VERTEX_SE3:QUAT 1 0 0 0 0 0 0 1"),
        8,
        "VERTEX_SE3:QUAT in a file of SE2 lines (VERTEX_SE2): one group per file",
    ),
    (
        _replace_line(SE3_TEXT, 2, "VERTEX_SE3:QUAT 5 1 0.1 -0.2 0 0 0 0"),
        2,
        "VERTEX_SE3:QUAT: zero quaternion",
    ),
    (
        _replace_line(SE3_TEXT, 4, "EDGE_SE3:QUAT 0 5 0 0 0 0 0 0 0 " + " ".join(["1"] * 21)),
        4,
        "EDGE_SE3:QUAT: zero quaternion",
    ),
    (
        _replace_line(SE3_TEXT, 5, "EDGE_SE3:QUAT 5 2 1 0 0 0 0 0 1 1"),
        5,
        "EDGE_SE3:QUAT needs 30 fields after the tag, got 10",
    ),
    ("# nothing\nFIX 0\n", None, "no VERTEX_SE2 or VERTEX_SE3:QUAT line"),
    ("EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n", None, "no VERTEX_SE2 line"),
]


@pytest.mark.parametrize(("text", "line", "msg"), SCAN_ERRORS, ids=[m[2] for m in SCAN_ERRORS])
def test_every_message_in_full_with_its_line(tmp_path, text, line, msg):
    path = write(tmp_path, text)
    with pytest.raises(G2OFileError) as info:
        read_g2o(path)
    where = str(path) if line is None else f"{path}, line {line}"
    assert str(info.value) == f"{where}: {msg}"
    assert info.value.line == line


ORDER = [
    # several problems: which one is reported (the order of the checks)
    (
        "VERTEX_SE2 0 x 0 0\nVERTEX_SE2 1 0 0\nEDGE_SE2 0 1 1\n",
        2,
        "VERTEX_SE2 needs 4 fields after the tag, got 3",
    ),
    ("VERTEX_SE2 0 x 0 0\nEDGE_SE2 0 1 1\n", 2, "EDGE_SE2 needs 11 fields after the tag, got 3"),
    ("VERTEX_SE2 0 x 0 0\nVERTEX_SE2 y 0 0 0\n", 2, "VERTEX_SE2: vertex id 'y' is not an integer"),
    (
        "VERTEX_SE2 99999999999999999999 0 0 0\nVERTEX_SE2 y 0 0 0\n",
        2,
        "VERTEX_SE2: vertex id 'y' is not an integer",
    ),
    ("VERTEX_SE2 0 inf 0 0\nVERTEX_SE2 1 0 z 0\n", 2, "VERTEX_SE2: 'z' is not a number"),
    ("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 0 0 z 0\n", 2, "VERTEX_SE2: 'z' is not a number"),
    (
        "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\nEDGE_SE2 0 x 0 0 0 1 0 0 1 0 z\n",
        3,
        "EDGE_SE2: vertex id 'x' is not an integer",
    ),
    (
        "VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 0 0 0 0 1 0 0 1 0 z\nEDGE_SE2 0 5 0 0 0 1 0 0 1 0 1\n",
        3,
        "EDGE_SE2: unknown vertex id 5",
    ),
    (
        "VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 0 0 0 0 1 0 0 1 0 z\n",
        2,
        "EDGE_SE2: edge from vertex 0 to itself",
    ),
    (
        "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\nFIX\nEDGE_SE2 0 1 0 0 0 1 0 0 1 0 z\n",
        4,
        "EDGE_SE2: 'z' is not a number",
    ),
    ("VERTEX_SE2 0 0 0 0\nFIX 0 x\nFIX\n", 3, "FIX needs at least one vertex id"),
]


@pytest.mark.parametrize(("text", "line", "msg"), ORDER, ids=[m[2] for m in ORDER])
def test_the_first_check_that_fails_is_reported(tmp_path, text, line, msg):
    path = write(tmp_path, text)
    with pytest.raises(G2OFileError) as info:
        read_g2o(path)
    assert str(info.value) == f"{path}, line {line}: {msg}"


def test_unknown_tags_warn_before_an_error_in_order_of_appearance(tmp_path):
    text = "B 1\nVERTEX_SE2 0 0 0\nA 1\nB 2\n"
    with pytest.warns(UserWarning) as rec, pytest.raises(G2OFileError, match="got 3"):
        read_g2o(write(tmp_path, text))
    assert str(rec[0].message).endswith("skipped unknown g2o tags: B (2 lines), A (1 line)")


def test_a_file_that_is_not_utf8_is_a_unicode_decode_error(tmp_path):
    p = tmp_path / "bad.g2o"
    data = SE2_TEXT.encode() + b"# \xff\xfe\n"
    p.write_bytes(data)
    with pytest.raises(UnicodeDecodeError) as info:
        read_g2o(p)
    with pytest.raises(UnicodeDecodeError) as want:
        p.read_text(encoding="utf-8")
    assert str(info.value) == str(want.value)
    assert isinstance(info.value, ValueError)


def test_a_huge_file_reads_correctly(tmp_path):
    rng = np.random.default_rng(7)
    n, m = 20_000, 100_000
    xs = rng.normal(size=(n, 3)) * 10
    i = rng.integers(0, n, size=m)
    j = (i + rng.integers(1, n, size=m)) % n
    z = rng.normal(size=(m, 3))
    lines = [f"VERTEX_SE2 {k} {x!r} {y!r} {t!r}" for k, (x, y, t) in enumerate(xs.tolist())]
    lines += [
        f"EDGE_SE2 {a} {b} {p!r} {q!r} {r!r} 2 0.5 0 3 0 4"
        for a, b, (p, q, r) in zip(i.tolist(), j.tolist(), z.tolist(), strict=True)
    ]
    path = write(tmp_path, "\r\n".join(lines) + "\r\nFIX 0 5\r\n")
    t = time.perf_counter()
    g = read_g2o(path)
    assert time.perf_counter() - t < 5.0
    assert g.num_variables == n and g.num_edges == m
    assert g._raw_x0.tobytes() == xs.tobytes() and g._raw_z.tobytes() == z.tobytes()
    np.testing.assert_array_equal(g.edges, np.stack([i, j], axis=1))
    np.testing.assert_array_equal(g.information[-1], [[2, 0.5, 0], [0.5, 3, 0], [0, 0, 4]])
    assert np.flatnonzero(g.fixed).tolist() == [0, 5]


def test_a_missing_file_is_an_oserror(tmp_path):
    with pytest.raises(FileNotFoundError):
        read_g2o(tmp_path / "missing.g2o")


# ---------------------------------------------------------------------- writing


def _numbers(path: pathlib.Path) -> list[list[str]]:
    return [ln.split() for ln in path.read_text().splitlines()]


@pytest.mark.parametrize("text", [SE2_TEXT, SE3_TEXT], ids=["SE2", "SE3"])
def test_round_trip_repeats_the_files_numbers_bit_for_bit(tmp_path, text):
    src = write(tmp_path, text)
    g = read_g2o(src)
    out = tmp_path / "out.g2o"
    write_g2o(out, g)
    want = [r for r in _numbers(src) if r and not r[0].startswith("#")]
    got = _numbers(out)
    assert [r[0] for r in got] == [r[0] for r in want]
    for a, b in zip(got, want, strict=True):
        assert a[0] == b[0]
        np.testing.assert_array_equal(np.array(a[1:], float), np.array(b[1:], float))


@pytest.mark.parametrize("name", list(DATASETS))
def test_dataset_round_trip_is_bit_exact(tmp_path, name):
    g = read_g2o(dataset(name))
    out = tmp_path / "rt.g2o"
    write_g2o(out, g)
    h = read_g2o(out)
    np.testing.assert_array_equal(h.ids, g.ids)
    np.testing.assert_array_equal(h.edges, g.edges)
    for a, b in [(h.x0.params, g.x0.params), (h.measurements.params, g.measurements.params)]:
        assert a.tobytes() == b.tobytes()
    assert h.information.tobytes() == g.information.tobytes()
    assert h.cost() == g.cost()


@pytest.mark.parametrize("G", [SE2, SE3])
def test_written_elements_read_back_to_full_precision(tmp_path, G):
    """Elements written from ``x`` read back to within an ulp or two (SE2's angle
    goes through atan2 and cos/sin; SE3's quaternion is renormalized on reading),
    never the 1e-6 of a 6-digit file."""
    rng = np.random.default_rng(3)
    g = PoseGraph(G)
    g.add_variables(G.random(4, rng=rng))
    g.add_between([0, 1, 2], [1, 2, 3], G.identity(3), np.eye(G.dof))
    x = G.exp(rng.normal(size=(4, G.dof)) * 3.0)
    path = tmp_path / "x.g2o"
    write_g2o(path, g, x)
    h = read_g2o(path)
    np.testing.assert_allclose(h.x0.params, x.params, rtol=0, atol=4e-16 * 10)
    text = path.read_text()
    assert any(
        len(tok.split("e")[0].replace("-", "").replace(".", "")) >= 15 for tok in text.split()
    )


def test_ids_and_fixed_vertices_are_written_back(tmp_path):
    g = read_g2o(write(tmp_path, SE2_TEXT))
    out = tmp_path / "o.g2o"
    write_g2o(out, g)
    rows = _numbers(out)
    assert [r[1] for r in rows if r[0] == "VERTEX_SE2"] == ["10", "3", "7"]
    assert [r[1:3] for r in rows if r[0] == "EDGE_SE2"] == [["10", "3"], ["3", "7"], ["10", "7"]]
    assert ["FIX", "10"] in rows


def test_write_rejects_what_g2o_cannot_hold(tmp_path):
    from liekit import SO3

    g = PoseGraph(SO3)
    g.add_variables(SO3.identity(2))
    with pytest.raises(ValueError, match="g2o files hold SE2 or SE3 graphs, got SO3"):
        write_g2o(tmp_path / "a.g2o", g)
    h = PoseGraph(SE2)
    h.add_variables(SE2.identity(2))
    h.add_prior([0], SE2.identity(), np.eye(3))
    with pytest.raises(ValueError, match="no prior lines"):
        write_g2o(tmp_path / "a.g2o", h)
    with pytest.raises(ValueError, match="x must hold 2 elements"):
        g2 = PoseGraph(SE2)
        g2.add_variables(SE2.identity(2))
        write_g2o(tmp_path / "a.g2o", g2, SE2.identity(3))

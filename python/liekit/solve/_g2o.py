"""g2o pose-graph files: ``VERTEX_SE2``, ``EDGE_SE2``, ``VERTEX_SE3:QUAT``,
``EDGE_SE3:QUAT`` and ``FIX`` (Kümmerle et al. 2011, "g2o: a general framework
for graph optimization"; the format of the standard benchmark files).

Lines (whitespace-separated, ``#`` starts a comment line)::

    VERTEX_SE2 id x y θ
    EDGE_SE2 i j dx dy dθ  I11 I12 I13 I22 I23 I33
    VERTEX_SE3:QUAT id x y z qx qy qz qw
    EDGE_SE3:QUAT i j x y z qx qy qz qw  I11 I12 … I16 I22 … I66
    FIX id [id …]

The information matrix is its upper triangle, row by row, in g2o's error order:
SE2 ``[x, y, θ]`` (= liekit's ``[ρx, ρy, θ]``), SE3 ``[x, y, z, qx, qy, qz]``,
used as given in liekit's ``[ρ, φ]`` order (translation block first). The bytes
are scanned once in Rust (``liekit::g2o``: lines grouped by tag, ids and numbers
parsed with the bits of Python's ``int``/``float``); the checks across lines
(duplicate ids, unknown vertices, information matrices, …) are NumPy's.
"""

from __future__ import annotations

import os
import warnings
from typing import Any

import numpy as np

from .. import SE2, SE3, _core
from .._base import LieGroup
from ._graph import PoseGraph, check_information

__all__ = ["G2OFileError", "read_g2o", "write_g2o"]

# tag -> (group, number of fields after the tag); FIX takes one or more ids
_VERTEX = {"VERTEX_SE2": (SE2, 4), "VERTEX_SE3:QUAT": (SE3, 8)}
_EDGE = {"EDGE_SE2": (SE2, 11), "EDGE_SE3:QUAT": (SE3, 30)}
_TAGS = {SE2: ("VERTEX_SE2", "EDGE_SE2"), SE3: ("VERTEX_SE3:QUAT", "EDGE_SE3:QUAT")}


class G2OFileError(ValueError):
    """A malformed g2o file: the message names the file and the line (1-based).

    Attributes
    ----------
    path : str
        The file.
    line : int or None
        The line number (1-based), or None for an error of the whole file.
    """

    def __init__(self, path: Any, line: int | None, message: str) -> None:
        self.path = os.fspath(path) if isinstance(path, (str, os.PathLike)) else str(path)
        self.line = line
        where = self.path if line is None else f"{self.path}, line {line}"
        super().__init__(f"{where}: {message}")


def _raise(path: Any, error: tuple[int, str] | None) -> None:
    """Raises a problem the scanner found, ``(line, message)``, if there is one."""
    if error is not None:
        raise G2OFileError(path, int(error[0]), error[1])


def read_g2o(path: str | os.PathLike[str]) -> PoseGraph:
    """Reads a g2o pose graph (SE2 or SE3:QUAT) into a :class:`PoseGraph`.

    Vertices become variables in file order (their ids, possibly non-contiguous,
    are kept in :attr:`PoseGraph.ids` and written back by :func:`write_g2o`);
    ``EDGE_*`` lines become between factors ``e = Log(Z⁻¹ ∘ X_i⁻¹ ∘ X_j)``;
    ``FIX`` lines fix their vertices. Quaternions are normalized.

    Raises
    ------
    G2OFileError
        (a ``ValueError``) naming the path and the line for a malformed line: a
        wrong number of fields, a field that is not a number (or an id that is
        not an integer), a non-finite number, a zero quaternion, a duplicate
        vertex id, an edge or ``FIX`` naming an unknown vertex, an edge from a
        vertex to itself, an information matrix that is not positive
        semi-definite, or SE2 and SE3 lines in one file; and for a file with no
        vertex.
    OSError
        If the file cannot be read.

    Warns
    -----
    UserWarning
        Naming every unknown tag and how many lines carry it; those lines are
        skipped.
    """
    with open(path, "rb") as f:
        data = f.read()
    # one pass in Rust: lines grouped by tag, ids and numbers parsed, the first bad
    # line of each kind kept (raised below in this function's order); not UTF-8 is
    # the UnicodeDecodeError of open(..., encoding="utf-8")
    groups = _core.g2o_scan(data)
    unknown = groups.pop("unknown")
    if unknown:
        listed = ", ".join(f"{t} ({c} line{'s' if c != 1 else ''})" for t, c, _ in unknown)
        warnings.warn(f"{os.fspath(path)}: skipped unknown g2o tags: {listed}", stacklevel=2)
    # the group: of the first vertex or edge line; a line of the other group is an error
    known = [(int(groups[t][0][0]), t) for t in (*_VERTEX, *_EDGE) if t in groups]
    if not known:
        raise G2OFileError(path, None, "no VERTEX_SE2 or VERTEX_SE3:QUAT line")
    first_tag = min(known)[1]
    group = (_VERTEX.get(first_tag) or _EDGE[first_tag])[0]
    for line, t in sorted(known):
        g = (_VERTEX.get(t) or _EDGE[t])[0]
        if g is not group:
            raise G2OFileError(
                path,
                line,
                f"{t} in a file of {group.__name__} lines ({first_tag}): one group per file",
            )
    vtag, etag = _TAGS[group]
    if vtag not in groups:
        raise G2OFileError(path, None, f"no {vtag} line")
    for tag in (vtag, etag):
        if tag in groups:
            _raise(path, groups[tag][3])
    # vertices
    vlines, vid, vraw, _, id_error, value_error = groups[vtag]
    _raise(path, id_error)
    ids = vid[:, 0]
    _raise(path, value_error)
    order = np.argsort(ids, kind="stable")
    sid = ids[order]
    dup = np.nonzero(sid[1:] == sid[:-1])[0]
    if len(dup):
        later = np.maximum(order[dup], order[dup + 1])
        k = int(later.min())
        raise G2OFileError(path, int(vlines[k]), f"{vtag}: duplicate vertex id {int(ids[k])}")
    vparams = _params(path, group, vtag, vlines, vraw)

    def index_of(tag: str, lines: Any, vid: Any) -> Any:
        pos = np.searchsorted(sid, vid)
        pos = np.minimum(pos, len(sid) - 1)
        ok = sid[pos] == vid
        if not ok.all():
            r, c = np.unravel_index(int(np.argmin(ok)), ok.shape)
            raise G2OFileError(path, int(lines[r]), f"{tag}: unknown vertex id {int(vid[r, c])}")
        return order[pos]

    graph = PoseGraph(group)
    graph._add_variables(vparams, ids, vraw)
    # edges
    if etag in groups:
        elines, eid, vals, _, id_error, value_error = groups[etag]
        _raise(path, id_error)
        ij = index_of(etag, elines, eid)
        self_loop = ij[:, 0] == ij[:, 1]
        if self_loop.any():
            k = int(np.argmax(self_loop))
            raise G2OFileError(
                path, int(elines[k]), f"{etag}: edge from vertex {int(eid[k, 0])} to itself"
            )
        _raise(path, value_error)
        w = 3 if group is SE2 else 7
        zraw, upper = vals[:, :w], vals[:, w:]
        zparams = _params(path, group, etag, elines, zraw)
        D = int(group.dof)
        info = np.zeros((len(vals), D, D))
        r_idx, c_idx = np.triu_indices(D)
        info[:, r_idx, c_idx] = upper
        info[:, c_idx, r_idx] = upper
        z = group.from_params(zparams)
        try:
            graph._add_between(ij[:, 0], ij[:, 1], z, info, zraw)
        except ValueError:
            # the graph checks every matrix (check_information, once): name the line
            bad = check_information(info)
            if bad is None:  # pragma: no cover - nothing else is wrong by now
                raise
            raise G2OFileError(
                path, int(elines[bad[0]]), f"{etag}: information matrix {bad[1]}"
            ) from None
    # fixed vertices
    if "FIX" in groups:
        flines, fids, counts, empty, id_error = groups["FIX"]
        _raise(path, empty)
        _raise(path, id_error)
        flat_lines = np.repeat(flines, counts)
        graph.fix(index_of("FIX", flat_lines, fids[:, None])[:, 0])
    return graph


def _params(path: Any, group: type[LieGroup], tag: str, lines: Any, raw: Any) -> Any:
    """liekit parameters of g2o numbers: SE2 ``[x, y, θ]`` → ``[cos θ, sin θ, x, y]``,
    SE3 ``[x, y, z, qx, qy, qz, qw]`` → ``[qx, qy, qz, qw, x, y, z]`` (normalized)."""
    if group is SE2:
        return np.stack([np.cos(raw[:, 2]), np.sin(raw[:, 2]), raw[:, 0], raw[:, 1]], axis=1)
    q = raw[:, 3:7]
    zero = ~(np.abs(q).max(axis=1) > 0)
    if zero.any():
        raise G2OFileError(path, int(lines[int(np.argmax(zero))]), f"{tag}: zero quaternion")
    params = np.concatenate([q, raw[:, 0:3]], axis=1)
    return np.asarray(SE3.from_params(params).params)


def _lines(tag: str, ids: Any, values: Any) -> list[str]:
    """One line per row: the tag, the integer ids, the floats at full (repr) precision."""
    id_txt = [" ".join(map(str, r)) for r in ids.tolist()]
    val_txt = [" ".join(map(repr, r)) for r in values.tolist()]
    return [f"{tag} {a} {b}" for a, b in zip(id_txt, val_txt, strict=True)]


def write_g2o(path: str | os.PathLike[str], graph: PoseGraph, x: LieGroup | None = None) -> None:
    """Writes ``graph`` as a g2o file, with the vertices at ``x`` (a batch ``(n,)``;
    default: the graph's initial values).

    Every float is written with ``repr`` (the shortest string that reads back as
    the same float, up to 17 significant digits), so ``read_g2o`` of a written
    file gives the same numbers bit for bit, and a file read by :func:`read_g2o`
    and written without ``x`` repeats its numbers exactly (the vertices' and
    edges' numbers as read are kept). Vertex ids are the graph's
    (:attr:`PoseGraph.ids`). SE2 angles are written as ``atan2(sin θ, cos θ)``,
    SE3 rotations as the quaternion ``qx qy qz qw`` of the parameters.

    Raises
    ------
    ValueError
        If the group is not SE2 or SE3, the graph has priors (g2o's pose-graph
        format has no prior lines), vector variables or custom factors (nothing
        is dropped silently), or ``x`` has the wrong length or group.
    """
    group = graph.group
    if group not in _TAGS:
        raise ValueError(f"g2o files hold SE2 or SE3 graphs, got {group.__name__}")
    if graph.num_priors:
        raise ValueError("g2o pose-graph files have no prior lines: the graph has priors")
    if graph.num_vectors or graph.num_factor_sets:
        raise ValueError(
            "g2o pose-graph files hold poses and between factors only: the graph has "
            f"{graph.num_vectors} vector variables and {graph.num_factor_sets} custom factor sets"
        )
    vtag, etag = _TAGS[group]
    ids = graph._ids
    if x is None:
        vraw = graph._raw_x0
    else:
        from ._graph import _raw_of

        vraw = _raw_of(group, graph._params_of(x))
    D = int(group.dof)
    r_idx, c_idx = np.triu_indices(D)
    eids = ids[graph._edges]
    evals = np.concatenate([graph._raw_z, graph._info[:, r_idx, c_idx]], axis=1)
    out = _lines(vtag, ids[:, None], vraw) + _lines(etag, eids, evals)
    fixed = ids[graph._fixed]
    if len(fixed):
        out.append("FIX " + " ".join(map(str, fixed.tolist())))
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(out) + "\n")

"""The runnable examples of the docs pages (``PAGES``) and of the README run.

Every fenced ```` ```python ```` block of the page is executed, in page order,
in one namespace per ``## `` section (a later block of a section may use the
names of an earlier one). A block asserts what its text claims (``assert``
lines), so an example whose result drifts from the docs fails here.
"""

from __future__ import annotations

import pathlib
import re

import pytest

DOCS = pathlib.Path(__file__).resolve().parents[1] / "docs"
DOC = DOCS / "geometry.md"
PAGES = ("geometry.md", "trajectory.md", "scipy.md", "dask.md")
_BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def sections(text: str) -> list[tuple[str, list[str]]]:
    """``(section title, [code of each python block])`` for each ``## `` section."""
    out = []
    for part in re.split(r"^## ", text, flags=re.M)[1:]:
        title, _, body = part.partition("\n")
        out.append((title.strip(), _BLOCK.findall(body)))
    return out


SECTIONS = [
    (page, title, blocks)
    for page in PAGES
    for title, blocks in sections((DOCS / page).read_text(encoding="utf-8"))
]


def test_the_pages_have_sections():
    assert sum(page == "geometry.md" for page, _, _ in SECTIONS) >= 8
    assert sum(page == "trajectory.md" for page, _, _ in SECTIONS) >= 6
    assert sum(page == "scipy.md" for page, _, _ in SECTIONS) >= 5
    assert sum(page == "dask.md" for page, _, _ in SECTIONS) >= 4


@pytest.mark.parametrize("page, title, blocks", SECTIONS, ids=[f"{p}:{t}" for p, t, _ in SECTIONS])
def test_section_examples_run(page, title, blocks):
    assert blocks, f"{page}: section {title!r} has no runnable example"
    ns: dict = {"__name__": "docs_example"}
    for i, code in enumerate(blocks):
        exec(compile(code, f"docs/{page} [{title}] block {i}", "exec"), ns)


def test_readme_examples_run(tmp_path, monkeypatch):
    """The README's python blocks run, in order, in one namespace (in a
    folder holding TUM files under the names the README uses: a random walk
    and a noisy, scaled, time-shifted copy of it)."""
    import numpy as np

    from liekit import SE3, SO3
    from liekit import trajectory as tj

    rng = np.random.default_rng(0)
    t = np.arange(200) * 0.05
    ref = SE3.exp(np.cumsum(0.05 * rng.normal(size=(200, 6)), axis=0))
    noisy = ref @ SE3.random_near(SE3.identity(), 0.01, shape=200, rng=rng)
    est = SE3.from_rotation_translation(noisy.rotation(), 0.5 * noisy.translation())
    est = SE3.from_rotation_translation(SO3.rz(0.3), [1.0, 2.0, 3.0]) @ est
    tj.write_tum(tmp_path / "groundtruth.txt", tj.Trajectory(t, ref))
    tj.write_tum(tmp_path / "estimate.txt", tj.Trajectory(t + 0.003, est))
    monkeypatch.chdir(tmp_path)
    readme = DOC.parents[1] / "README.md"
    blocks = _BLOCK.findall(readme.read_text(encoding="utf-8"))
    assert len(blocks) >= 3
    ns: dict = {"__name__": "readme_example"}
    for i, code in enumerate(blocks):
        exec(compile(code, f"README.md block {i}", "exec"), ns)

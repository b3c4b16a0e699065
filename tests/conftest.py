"""Shared fixtures of the test suite.

pytest imports this file from ``tests/`` (no ``__init__.py`` there, default
"prepend" import mode), which puts ``tests/`` on ``sys.path``: the test-support
package ``tests/liekit_ref`` is then importable as ``liekit_ref`` by every test
module, without any ``sys.path`` edit (see ``liekit_ref.__doc__``).
"""

from __future__ import annotations

import pytest
from liekit_ref import registry


@pytest.fixture(scope="session")
def quick_accuracy(request):
    """The accuracy rows (``liekit_ref.registry``) on the quick input set,
    measured once per session in parallel worker processes: only the
    ``(row key, dtype)`` cases of the collected tests that use this fixture
    with a ``case`` parameter (so ``-k`` selects what is computed).
    ``{(row key, dtype name): result}``."""
    wanted = []
    for item in request.session.items:
        callspec = getattr(item, "callspec", None)
        if callspec is None or "quick_accuracy" not in getattr(item, "fixturenames", ()):
            continue
        case = callspec.params.get("case")
        if case is not None and case not in wanted:
            wanted.append(case)
    return registry.run(wanted, quick=True)

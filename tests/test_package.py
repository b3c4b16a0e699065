"""Package-level checks: the type stubs match the compiled module, every public
function and method is documented, and the runtime dependencies stay NumPy only."""

import ast
import inspect
from importlib import metadata
from pathlib import Path

import liekit
from liekit import _core

PKG = Path(liekit.__file__).parent


def test_stub_lists_exactly_the_compiled_functions():
    tree = ast.parse((PKG / "_core.pyi").read_text())
    stubbed = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    compiled = {n for n in dir(_core) if not n.startswith("_") and callable(getattr(_core, n))}
    assert stubbed == compiled
    assert (PKG / "py.typed").exists()


def test_every_public_api_has_a_docstring():
    missing = []
    for name in liekit.__all__:
        obj = getattr(liekit, name)
        if not inspect.isclass(obj):
            continue
        if not obj.__doc__:
            missing.append(name)
        for attr, member in inspect.getmembers(obj):
            if attr.startswith("_"):
                continue
            if callable(member) or isinstance(member, property):
                if not inspect.getdoc(member):
                    missing.append(f"{name}.{attr}")
    assert not missing, missing


#: The operations of the compiled base class, whose docstrings are the doc
#: comments of ``crates/liekit-py/src/element.rs``.
COMPILED_OPERATIONS = (
    "compose",
    "between",
    "minus",
    "plus",
    "inverse",
    "log",
    "exp",
    "act",
    "as_matrix",
    "adjoint",
)


def test_compiled_operations_have_full_docstrings_whose_examples_run():
    """Every compiled operation documents its parameters, returns and an
    example (numpydoc sections), and the examples are doctests that pass."""
    import doctest

    parser = doctest.DocTestParser()
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    attempted = 0
    for name in COMPILED_OPERATIONS:
        doc = inspect.getdoc(getattr(liekit.SO3, name)) or ""
        for section in ("Returns\n-------", "Examples\n--------"):
            assert section in doc, (name, section)
        if name != "adjoint":
            assert "Parameters\n----------" in doc, name
        test = parser.get_doctest(doc, {}, f"_core.Element.{name}", None, 0)
        result = runner.run(test)
        assert result.failed == 0, name
        attempted += result.attempted
    assert attempted >= 30


def test_numpy_is_the_only_runtime_dependency():
    reqs = metadata.requires("liekit") or []
    runtime = [r for r in reqs if "extra ==" not in r]
    assert [r.split(">")[0].split("=")[0].strip() for r in runtime] == ["numpy"]


def test_version():
    assert liekit.__version__ == metadata.version("liekit")


def test_stub_matches_the_operation_table():
    """Every operation of the compiled table (``_core.OPERATIONS``, generated
    with the bindings) has a stub with the same parameters and defaults."""
    tree = ast.parse((PKG / "_core.pyi").read_text())
    stubs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    for name, sig in _core.OPERATIONS:
        assert name in stubs, name
        a = stubs[name].args
        names = [x.arg for x in a.args]
        defaults = [ast.literal_eval(d) for d in a.defaults]
        want = [p.split("=")[0] for p in sig.split(", ")]
        want_defaults = [
            {"None": None, "false": False, "true": True}[p.split("=")[1]]
            for p in sig.split(", ")
            if "=" in p
        ]
        assert names == want, (name, names, want)
        assert defaults == want_defaults, (name, defaults, want_defaults)


def test_import_liekit_loads_no_optional_package():
    """``import liekit`` loads NumPy and liekit's own core only: not scipy,
    matplotlib or dask (optional extras), nor the subpackages that are loaded
    on first use (``liekit.trajectory``, ``liekit.scipy``, ``liekit.dask``)."""
    import subprocess
    import sys

    code = (
        "import sys, liekit; "
        "bad = [m for m in ('scipy', 'matplotlib', 'dask', 'liekit.trajectory', "
        "'liekit.scipy', 'liekit.dask') if m in sys.modules]; "
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
    # and the lazy names resolve
    out = subprocess.run(
        [sys.executable, "-c", "import liekit; print(liekit.Trajectory.__name__)"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert out.stdout.strip() == "Trajectory"

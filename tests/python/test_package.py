"""The package itself: what it exports, its stub agreeing with the compiled signatures (names
and defaults), docstrings, and room for submodules."""

import ast
import inspect
import pathlib
import re

import globe

STUB = pathlib.Path(globe.__file__).with_name("__init__.pyi")


def stub_functions():
    tree = ast.parse(STUB.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            args = node.args
            names = [a.arg for a in args.args + args.kwonlyargs]
            defaults = [None] * (len(args.args) - len(args.defaults)) + list(args.defaults)
            defaults += list(args.kw_defaults)
            out[node.name] = {n: (ast.literal_eval(d) if d is not None else inspect.Parameter.empty)
                              for n, d in zip(names, defaults)}
    return out


def runtime_signature(func):
    """Parameters and defaults from pybind11's signature line `name(a: T, *, b: T = 1) -> R`."""
    line = func.__doc__.splitlines()[0]
    inner = line[line.index("(") + 1: line.rindex(") ->")]
    params = {}
    for part in re.split(r", (?![^\[]*\])", inner):
        if part == "*":
            continue
        name, _, rest = part.partition(":")
        default = rest.partition(" = ")[2]
        params[name.strip()] = default if default else inspect.Parameter.empty
    return params


def test_exports():
    for name in globe.__all__:
        assert hasattr(globe, name), name
    assert globe.__version__.count(".") == 2
    assert globe.DOMAINS == ("tetra", "octa", "cube", "flat-octa")


def test_stub_and_py_typed_are_shipped():
    assert STUB.exists() and STUB.with_name("py.typed").exists()


def test_stub_matches_the_compiled_signatures():
    stub = stub_functions()
    for name in ("read_mesh", "write_mesh", "info", "parametrize", "remesh", "lod", "compare",
                 "domain", "morph", "align"):
        runtime = runtime_signature(getattr(globe, name))
        assert list(stub[name]) == list(runtime), name
        for param, default in runtime.items():
            if default is inspect.Parameter.empty:
                assert stub[name][param] is inspect.Parameter.empty, (name, param)
            elif default != "None" and not default.startswith("<"):
                assert stub[name][param] == ast.literal_eval(default), (name, param)


def test_everything_public_has_a_docstring():
    for name in globe.__all__:
        obj = getattr(globe, name)
        if callable(obj):
            assert obj.__doc__ and len(obj.__doc__) > 40, name

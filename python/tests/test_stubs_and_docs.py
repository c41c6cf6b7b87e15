"""The type stub (__init__.pyi) names every binding and every binding has a docstring, so type
checkers and help() cover the whole module."""
import ast
import enum
import inspect
import pathlib

import stereoguide as sg

STUB = pathlib.Path(sg.__file__).with_name("__init__.pyi")
# pybind11's own members of every enum, and Error's from ValueError.
INHERITED = {"name", "value"}


def stub_names():
    """{top-level name: set of member names} declared in the stub."""
    names = {}
    for node in ast.parse(STUB.read_text()).body:
        if isinstance(node, ast.ClassDef):
            names[node.name] = {m.name for m in node.body if isinstance(m, ast.FunctionDef)} | {
                m.target.id for m in node.body if isinstance(m, ast.AnnAssign)}
        elif isinstance(node, ast.FunctionDef):
            names[node.name] = set()
        elif isinstance(node, ast.AnnAssign):
            names[node.target.id] = set()
    return names


def own_doc(member):
    """The docstring without pybind11's generated signature line(s)."""
    doc = inspect.getdoc(member) or ""
    name = getattr(member, "__name__", "")
    lines = [l for l in doc.splitlines() if not (name and l.startswith(name + "(")) and l.strip()]
    lines = [l for l in lines if not l.startswith("Overloaded function")]
    return "\n".join(lines)


def public_bindings():
    for name in dir(sg._stereoguide):
        if not name.startswith("_"):
            yield name, getattr(sg._stereoguide, name)


def members(cls):
    for name, value in vars(cls).items():
        if name.startswith("_") or name in INHERITED or isinstance(value, cls):
            continue  # an enum's values are documented by the enum
        yield name, value


def test_every_binding_is_in_the_stub():
    stub = stub_names()
    missing = [name for name, _ in public_bindings() if name not in stub]
    assert not missing, f"not in {STUB.name}: {missing}"
    missing = [f"{name}.{m}" for name, obj in public_bindings() if inspect.isclass(obj)
               and not issubclass(obj, BaseException) for m, _ in members(obj) if m not in stub[name]]
    assert not missing, f"members not in {STUB.name}: {missing}"


def test_every_binding_has_a_docstring():
    undocumented = [name for name, obj in public_bindings()
                    if name != "__version__" and not isinstance(obj, str) and not own_doc(obj)]
    for name, obj in public_bindings():
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for m, value in members(obj):
                doc = value.__doc__ if isinstance(value, property) else own_doc(value)
                if not (doc or "").strip():
                    undocumented.append(f"{name}.{m}")
    assert not undocumented, f"no docstring: {undocumented}"

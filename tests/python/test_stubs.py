"""The type stubs (chargenav/_chargenav.pyi) name exactly what the extension defines:
every function and class of the module, and every method and property of each class."""
import ast
import inspect
import pathlib

import chargenav
from chargenav import _chargenav

STUB = pathlib.Path(chargenav.__file__).with_name("_chargenav.pyi")


def stub_names():
    tree = ast.parse(STUB.read_text())
    top, members = set(), {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            top.add(node.name)
        elif isinstance(node, ast.ClassDef):
            top.add(node.name)
            names = set()
            for n in node.body:
                if isinstance(n, ast.FunctionDef) and n.name != "__init__":
                    names.add(n.name)
                elif isinstance(n, ast.AnnAssign):
                    names.add(n.target.id)
            members[node.name] = names
        elif isinstance(node, ast.AnnAssign):
            top.add(node.target.id)
    return top, members


def test_stubs_match_the_extension():
    top, members = stub_names()
    defined = {n for n in dir(_chargenav) if not n.startswith("__")} | {"__version__"}
    assert top == defined
    for cls, names in members.items():
        obj = getattr(_chargenav, cls)
        if issubclass(obj, BaseException):
            continue  # attributes set per instance (file, line, status, result)
        public = {n for n, _ in inspect.getmembers(obj) if not n.startswith("_")}
        assert names == public, (cls, sorted(names ^ public))

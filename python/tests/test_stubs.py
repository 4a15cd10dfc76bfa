"""softdrone.pyi names what the module has: every public function, class and member on both
sides (parsed with ast), and the stubs are valid Python."""
import ast
import pathlib

import softdrone


def stub_tree():
    stub = pathlib.Path(softdrone.__file__).with_name("softdrone.pyi")
    return ast.parse(stub.read_text())


def public(names):
    return {n for n in names if not n.startswith("__")}


def test_module_level_names_match():
    tree = stub_tree()
    stubbed = {node.name for node in tree.body if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    stubbed |= {node.target.id for node in tree.body if isinstance(node, ast.AnnAssign)}
    stubbed -= {"_StudyModule"}
    assert public(stubbed) == public(dir(softdrone))


def test_class_members_match():
    tree = stub_tree()
    for node in tree.body:
        if not isinstance(node, ast.ClassDef):
            continue
        members = {item.name for item in node.body if isinstance(item, ast.FunctionDef)}
        actual = softdrone.study if node.name == "_StudyModule" else getattr(softdrone, node.name)
        expected = {n for n in dir(actual) if not n.startswith("_")} - {"pybind11_object"}
        if node.name == "_StudyModule":
            expected = {n for n in expected if callable(getattr(actual, n))}
        assert public(members) - {"__call__"} == expected, node.name

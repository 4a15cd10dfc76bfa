"""export_mold(): the report and files of `softdrone export-mold --json` for Design 2."""
import numpy as np
import pytest

import softdrone
from conftest import DESIGN2, cli_input_error, cli_json


def stl_triangles(path):
    """The triangles of a binary STL as a sorted list, each starting at its smallest vertex: the
    order in which CGAL's corefinement emits them depends on the process' heap history."""
    record = np.dtype([("normal", "<f4", 3), ("vertices", "<f4", (3, 3)), ("attribute", "<u2")])
    data = np.frombuffer(path.read_bytes()[84:], dtype=record)
    triangles = []
    for t in data["vertices"]:
        corners = [tuple(c) for c in t]
        k = corners.index(min(corners))
        triangles.append(tuple(corners[k:] + corners[:k]))
    return sorted(triangles)


def test_mold_equals_cli(tmp_path):
    cli = cli_json("export-mold", DESIGN2, "--out", tmp_path / "cli")
    mine = softdrone.export_mold(softdrone.Design.load(DESIGN2), out=tmp_path / "py")
    del cli["seconds"], mine["seconds"]
    assert mine == cli
    for part in cli["parts"]:
        cli_stl, py_stl = tmp_path / "cli" / part["file"], tmp_path / "py" / part["file"]
        assert py_stl.stat().st_size == cli_stl.stat().st_size
        assert stl_triangles(py_stl) == stl_triangles(cli_stl)


def test_bad_options_raise_the_cli_message(tmp_path):
    expected = cli_input_error("export-mold", DESIGN2, "--out", tmp_path / "cli", "--wall", "0.001")
    with pytest.raises(ValueError) as error:
        softdrone.export_mold(softdrone.Design.load(DESIGN2), out=tmp_path / "py", wall_m=0.001)
    assert str(error.value) == expected
    assert not (tmp_path / "py").exists()

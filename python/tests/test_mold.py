"""export_mold(): the report and files of `softdrone export-mold --json` for Design 2."""
import filecmp

import pytest

import softdrone
from conftest import DESIGN2, cli_input_error, cli_json


def test_mold_equals_cli(tmp_path):
    cli = cli_json("export-mold", DESIGN2, "--out", tmp_path / "cli")
    mine = softdrone.export_mold(softdrone.Design.load(DESIGN2), out=tmp_path / "py")
    del cli["seconds"], mine["seconds"]
    assert mine == cli
    for part in cli["parts"]:
        assert filecmp.cmp(tmp_path / "cli" / part["file"], tmp_path / "py" / part["file"],
                           shallow=False)


def test_bad_options_raise_the_cli_message(tmp_path):
    expected = cli_input_error("export-mold", DESIGN2, "--out", tmp_path / "cli", "--wall", "0.001")
    with pytest.raises(ValueError) as error:
        softdrone.export_mold(softdrone.Design.load(DESIGN2), out=tmp_path / "py", wall_m=0.001)
    assert str(error.value) == expected
    assert not (tmp_path / "py").exists()

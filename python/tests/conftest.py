"""Shared fixtures of the Python module's tests: the CLI (run as a subprocess, as the C++ tests
do with tests/support/cli.hpp), the shipped files, and small Design 2 scenes in tmp_path."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("SOFTDRONE_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
DESIGN2 = SOURCE_DIR / "geometry" / "design2.json"


def run_cli(*args, check=True):
    """Runs `softdrone ARGS`; returns (exit code, stdout, stderr)."""
    cli = os.environ["SOFTDRONE_CLI"]
    done = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"softdrone {' '.join(map(str, args))}: {done.stderr}")
    return done.returncode, done.stdout, done.stderr


def cli_json(*args):
    """The JSON object `softdrone ARGS --json` prints."""
    return json.loads(run_cli(*args, "--json")[1])


def cli_input_error(*args):
    """The message of the InputError the CLI reports for ARGS (exit 2)."""
    code, _, err = run_cli(*args, check=False)
    assert code == 2, err
    prefix = "softdrone: bad input: "
    line = err.strip().splitlines()[-1]
    assert line.startswith(prefix), err
    return line[len(prefix):]


def write_design2_scene(directory, name="scene.json", fingers=(0,), edge_length_m=0.012, element_order=1,
                        rest_lengths=(0.19, 0.19, 0.208, 0.208), mesh_keys=None, **extra):
    """A Design 2 scene (as tests/support/design_scene.hpp) in DIRECTORY; MESH_KEYS: more keys of
    its mesh object; EXTRA: top-level keys."""
    scene = {
        "mesh": {"design": str(DESIGN2), "fingers": list(fingers), "edge_length_m": edge_length_m,
                 **(mesh_keys or {})},
        "element_order": element_order,
        "material": {"youngs_modulus": 1.0e6, "poisson_ratio": 0.25, "density": 1000},
        "pins": "mount", "pin_stiffness": 1.0e6,
        "tendons": {"routing": "design", "stiffness": 1.0e4, "rest_lengths": list(rest_lengths)},
    }
    scene.update(extra)
    path = pathlib.Path(directory) / name
    path.write_text(json.dumps(scene))
    return path


@pytest.fixture
def design2_scene(tmp_path):
    return write_design2_scene(tmp_path)

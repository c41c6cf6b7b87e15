"""Shared fixtures: a rendered stair pair (the installed-CLI-free way: render_scene) and the CLI."""
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("SG_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("SG_CLI", str(SOURCE_DIR / "build" / "bin" / "stereoguide"))


def run_cli(*args):
    """Runs the stereoguide CLI; returns stdout (raises with its stderr on failure)."""
    done = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done.stdout


@pytest.fixture(scope="session")
def stair_pair(tmp_path_factory):
    """left.png, right.png, rig.yaml, truth.json of the default stair scene, written by the CLI."""
    out = tmp_path_factory.mktemp("pair")
    run_cli("sim", "render", "--scene", SOURCE_DIR / "scenes" / "default_stairs.yaml", "--out", out)
    return out

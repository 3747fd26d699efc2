# Shared fixtures of the Python tests. CTest (tests/python/CMakeLists.txt) sets
# PYTHONPATH to the built module and BT_BIN, BT_SOURCE_DIR, BT_BUILD_DIR, BT_CMAKE.
import os
import subprocess
from pathlib import Path

import pytest


def env_path(name):
    value = os.environ.get(name)
    if not value:
        pytest.exit(f"{name} is not set: run these tests through ctest", returncode=2)
    return Path(value)


@pytest.fixture(scope="session")
def source_dir():
    return env_path("BT_SOURCE_DIR")


@pytest.fixture(scope="session")
def program():
    return env_path("BT_BIN")


@pytest.fixture(scope="session")
def run_program(program):
    """Runs `beamtire ARGS...`; returns the CompletedProcess (text)."""

    def run(*args, check=True):
        r = subprocess.run([str(program), *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"beamtire {' '.join(map(str, args))}: exit {r.returncode}\n"
                                 f"{r.stderr}")
        return r

    return run


def read_csv_text(path):
    """Header names and rows of cells (strings, as printed) of a CSV without comments."""
    lines = [l for l in Path(path).read_text().splitlines() if l and not l.startswith("#")]
    return lines[0].split(","), [l.split(",") for l in lines[1:]]

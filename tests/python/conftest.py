# The vrths module and binary of the build under test: PYTHONPATH (set by
# scripts/test.sh and CTest) or VRTHS_BUILD (default build/) names them.
import os
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("VRTHS_BUILD", ROOT / "build"))
if not any(pathlib.Path(p, "vrths").exists() or list(pathlib.Path(p).glob("vrths.*.so"))
           for p in sys.path if p and pathlib.Path(p).is_dir()):
    sys.path.insert(0, str(BUILD / "python"))


@pytest.fixture(scope="session")
def binary():
    path = pathlib.Path(os.environ.get("VRTHS_BINARY", BUILD / "apps" / "vrths"))
    assert path.exists(), f"{path} not built"
    return str(path)


@pytest.fixture(scope="session")
def root():
    return ROOT

"""Shared fixtures of the Python package's tests (docs/python.md, "Tests").

CTest runs them with Debian's python3 and PYTHONPATH pointing at the built package
(python/python_tests.cmake), passing the CLI's path, the source tree and the third-party
data (CHARGENAV_SHARED_DATA, default the repository's data/third_party) through the
environment; the reference results come from the CLI's JSON output
(`chargenav plan/compare/simulate --json`, `chargenav sweep`), i.e. the C++ library.
"""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("CHARGENAV_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SHARED_DATA = pathlib.Path(os.environ.get("CHARGENAV_SHARED_DATA") or SOURCE_DIR / "data" / "third_party")
CLI = os.environ.get("CHARGENAV_CLI", str(SOURCE_DIR / "build" / "chargenav"))
DATA = SOURCE_DIR / "data"


def run_cli(*args, expect=0, parse=True):
    """Runs the CLI and returns its parsed JSON (the last stdout line; parse=False: the text)."""
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, cwd=SOURCE_DIR)
    assert p.returncode == expect, f"chargenav {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}"
    if not parse:
        return p.stdout
    return json.loads(p.stdout.strip().splitlines()[-1]) if p.stdout.strip() else None


def shared(*parts):
    """A file of the third-party data (data/third_party/README.md); fails, never skips, when missing."""
    path = SHARED_DATA.joinpath(*parts)
    if not path.exists():
        pytest.fail(f"the third-party data is missing: {path} (the repository's data/third_party, "
                    "or the folder CHARGENAV_SHARED_DATA names)")
    return path


@pytest.fixture(scope="session")
def paper20():
    import chargenav as cn
    return cn.load_map(str(DATA / "maps" / "paper_20x20.txt"))


@pytest.fixture(scope="session")
def depot():
    import chargenav as cn
    return cn.load_map(str(shared("ros", "depot.yaml")))


@pytest.fixture(scope="session")
def random512():
    import chargenav as cn
    return cn.load_map(str(shared("movingai", "random512-10-0.map")))

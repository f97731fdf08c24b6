"""Shared fixtures: the repository, its data files, and the vds program to compare with.

The tests compare the package with the vds program's JSON output (`--json`): both run the same
compiled library, so the numbers must be equal to the last bit. VDS_CLI names the program
(default: build/vds of the repository, built by scripts/build.sh).
"""
import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def repo():
    return REPO


@pytest.fixture(scope="session")
def data():
    return REPO / "data"


class Cli:
    def __init__(self, path):
        self.path = path

    def run(self, *args, expect=0):
        """Runs `vds ARGS` (no shell) and returns its parsed JSON (with --json) or the process."""
        p = subprocess.run([str(self.path), *map(str, args)], capture_output=True, text=True,
                           timeout=600, check=False)
        assert p.returncode == expect, f"vds {' '.join(map(str, args))}: exit {p.returncode}, " \
                                       f"expected {expect}; stderr: {p.stderr}"
        return json.loads(p.stdout) if "--json" in args else p


@pytest.fixture(scope="session")
def cli():
    path = pathlib.Path(os.environ.get("VDS_CLI", REPO / "build" / "vds"))
    if not (path.is_file() and os.access(path, os.X_OK)):
        pytest.fail(f"the vds program is not at {path}: build it with 'bash scripts/build.sh "
                    "build' or set VDS_CLI (scripts/python_test.sh does both)")
    return Cli(path)


EPS = 2.220446049250313e-16  # DBL_EPSILON


def same(a, b):
    """a equals the number the vds program printed as b: cJSON prints 15 significant digits when
    they read back within DBL_EPSILON relative (its compare_double), else 17, so a printed value
    is the double itself or one a unit in the last place away."""
    if a is None or b is None:
        return a is None and b is None
    a, b = float(a), float(b)
    return a == b or abs(a - b) <= max(abs(a), abs(b)) * EPS


def same_list(xs, ys):
    xs, ys = list(xs), list(ys)
    return len(xs) == len(ys) and all(same(x, y) for x, y in zip(xs, ys))


def same_json(py, cli, path="", skip=()):
    """Every key of the vds program's JSON object cli is in py with the same value: numbers as
    printed (same), lists and arrays element by element, nested objects key by key; py may hold
    more keys. skip: keys (at any depth) left out. Fails naming the path of the first
    difference."""
    if isinstance(cli, dict):
        assert isinstance(py, dict), f"{path}: {type(py).__name__}, the program has an object"
        for k, v in cli.items():
            if k in skip or (path == "" and k == "schema_version"):
                continue
            assert k in py, f"{path}.{k}: missing (the program has {v!r})"
            same_json(py[k], v, f"{path}.{k}", skip)
    elif isinstance(cli, list):
        py = list(py)
        assert len(py) == len(cli), f"{path}: {len(py)} items, the program has {len(cli)}"
        for i, (a, b) in enumerate(zip(py, cli)):
            same_json(a, b, f"{path}[{i}]", skip)
    elif isinstance(cli, bool) or isinstance(cli, str):
        assert py == cli, f"{path}: {py!r}, the program has {cli!r}"
    elif cli is None:
        assert py is None, f"{path}: {py!r}, the program has null"
    else:
        assert not isinstance(py, bool) and same(py, cli), \
            f"{path}: {py!r}, the program has {cli!r}"

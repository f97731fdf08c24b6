"""python/setup.py's VDS_BUILD_DIR: a relative path is taken from the directory pip is started
in (setuptools runs setup.py in python/), an absolute one as it is; a folder without the
archives is named in the error, resolved. Builds a wheel offline with this interpreter's pip."""
import os
import pathlib
import subprocess
import sys

import pytest


def pip_wheel(repo, cwd, build_dir, out):
    env = dict(os.environ, VDS_BUILD_DIR=str(build_dir), PWD="/")  # a stale $PWD is not used
    return subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-index",
                           "--no-build-isolation", "--quiet", "-w", str(out), str(repo / "python")],
                          cwd=cwd, env=env, capture_output=True, text=True, timeout=600,
                          check=False)


@pytest.fixture(scope="module")
def build_dir(repo):
    """The folder of the vds program the tests compare with (scripts/build.sh made both)."""
    d = pathlib.Path(os.environ.get("VDS_CLI", repo / "build" / "vds")).parent
    if not (d / "libvds.a").is_file() or not (d / "libvds-core.a").is_file():
        pytest.fail(f"{d} has no libvds.a and libvds-core.a: build it with 'bash scripts/build.sh "
                    "build' (scripts/python_test.sh does)")
    return d


def test_relative_build_dir_is_taken_from_where_pip_starts(repo, tmp_path, build_dir):
    (tmp_path / "vds-build").symlink_to(build_dir, target_is_directory=True)
    assert not (repo / "python" / "vds-build").exists()  # from python/ it names nothing
    p = pip_wheel(repo, tmp_path, "vds-build", tmp_path / "wheels")
    assert p.returncode == 0, p.stdout + p.stderr
    assert len(list((tmp_path / "wheels").glob("vds-*.whl"))) == 1


def test_missing_archives_are_named_resolved(repo, tmp_path):
    p = pip_wheel(repo, tmp_path, "no-such-build", tmp_path / "wheels")
    out = p.stdout + p.stderr
    assert p.returncode != 0
    assert (f"VDS_BUILD_DIR=no-such-build ({tmp_path / 'no-such-build'}, relative to {tmp_path}, "
            "where pip was started) has no libvds.a, libvds-core.a") in out
    assert "absolute path" in out
    assert not list(tmp_path.glob("wheels/*.whl"))

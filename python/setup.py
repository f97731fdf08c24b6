"""Builds the extension vds._vds against the C library of the repository this folder is in.

The library is built with the repository's own CMake build (static archives libvds.a and
libvds-core.a, position-independent), in this build's temporary folder, and linked into the
extension: the module carries the same compiled code as the vds program and the C tests, and
needs no libvds.so at run time (only Debian's libcjson, libgsl and libgomp).

Set VDS_BUILD_DIR to a folder configured and built by scripts/build.sh (it holds libvds.a and
libvds-core.a) to link those archives instead of building them again: an absolute path, or one
relative to the directory pip is started in (pip runs this script in python/).

No network: everything comes from the repository and Debian's packages (scripts/deps.sh
bindings).
"""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
ARCHIVES = ("libvds.a", "libvds-core.a")


def fail(message):
    sys.stderr.write("vds setup: " + message + "\n")
    raise SystemExit(1)


def repository():
    """The repository root, checked: python/ builds only from inside it."""
    if not (ROOT / "CMakeLists.txt").is_file() or not (ROOT / "include/core/vds/model.h").is_file():
        fail(
            f"the C library's sources are not in {ROOT}: build this package from inside the vds "
            "repository (pip install ./python); pip copies nothing for a local folder"
        )
    return ROOT


def version():
    text = (repository() / "CMakeLists.txt").read_text(encoding="utf-8")
    m = re.search(r"project\(vds VERSION ([0-9.]+)", text)
    if not m:
        fail("no 'project(vds VERSION x.y.z)' in CMakeLists.txt")
    return m.group(1)


def pkg_config_libs(*packages):
    if not shutil.which("pkg-config"):
        fail("pkg-config is missing: run 'bash scripts/deps.sh bindings' first")
    out = subprocess.run(["pkg-config", "--libs", *packages], check=False, capture_output=True,
                         text=True)
    if out.returncode != 0:
        fail(f"pkg-config --libs {' '.join(packages)} failed: {out.stderr.strip()} "
             "(run 'bash scripts/deps.sh bindings')")
    return out.stdout.split()


def caller_dir():
    """The directory pip (or another build front end) was started in: setuptools runs this
    script in python/, so a relative VDS_BUILD_DIR is resolved against the front end's working
    directory (Linux: /proc/PARENT/cwd), else the shell's $PWD; None if neither is known."""
    try:
        return Path(os.readlink(f"/proc/{os.getppid()}/cwd"))
    except OSError:
        pwd = os.environ.get("PWD")
        return Path(pwd) if pwd and os.path.isabs(pwd) and os.path.isdir(pwd) else None


def given_build_dir(given):
    """VDS_BUILD_DIR as an absolute folder, and how it was resolved (for the messages)."""
    p = Path(given).expanduser()
    if p.is_absolute():
        return p.resolve(), ""
    base = caller_dir()
    if base is None:
        fail(f"VDS_BUILD_DIR={given} is relative and the directory pip was started in is not "
             "known: give an absolute path")
    return (base / p).resolve(), f", relative to {base}, where pip was started"


class BuildWithLibrary(build_ext):
    """build_ext that first provides the static archives of libvds and libvds-core."""

    def run(self):
        libdir = self.library_dir()
        archives = [str(libdir / a) for a in ARCHIVES]
        for ext in self.extensions:
            ext.extra_objects = archives  # libvds.a before libvds-core.a: link order
            ext.depends = list(ext.depends) + archives  # relink when the library changes
        super().run()

    def library_dir(self):
        given = os.environ.get("VDS_BUILD_DIR")
        if given:
            d, where = given_build_dir(given)
            missing = [a for a in ARCHIVES if not (d / a).is_file()]
            if missing:
                fail(f"VDS_BUILD_DIR={given} ({d}{where}) has no {', '.join(missing)}: build it "
                     f"with 'bash scripts/build.sh DIR' in the repository, give that folder (an "
                     f"absolute path, or one relative to the directory pip is started in), or "
                     f"unset VDS_BUILD_DIR to build the library here")
            return d
        if not shutil.which("cmake"):
            fail("cmake is missing: run 'bash scripts/deps.sh bindings' first")
        build = Path(self.build_temp).resolve() / "vds-cmake"
        jobs = str(min(os.cpu_count() or 1, 4))
        configure = ["cmake", "-S", str(repository()), "-B", str(build),
                     "-DCMAKE_BUILD_TYPE=RelWithDebInfo", "-DVDS_BUILD_TESTS=OFF",
                     "-DVDS_BUILD_BENCH=OFF"]
        make = ["cmake", "--build", str(build), "--target", "vds_static", "vds_core_static",
                "-j", jobs]
        for cmd in (configure, make):
            print("vds setup: " + " ".join(cmd), flush=True)
            if subprocess.run(cmd, check=False).returncode != 0:
                fail("building the C library failed (the command above); "
                     "'bash scripts/deps.sh bindings' installs what it needs")
        return build


def extension():
    root = repository()
    src = Path("src/vds")
    sources = sorted(str(p) for p in src.glob("_vds*.c"))
    headers = [str(p) for p in src.glob("_vds*.h")]
    headers += [str(p) for p in (root / "include").rglob("*.h")]
    return Extension(
        "vds._vds",
        sources=sources,
        depends=headers,
        include_dirs=[str(root / "include"), str(root / "include/core")],
        extra_compile_args=["-std=c11", "-Wall", "-Wextra", "-Wshadow", "-Wconversion"],
        extra_link_args=pkg_config_libs("libcjson", "gsl") + ["-fopenmp", "-lm"],
    )


setup(
    version=version(),
    packages=["vds"],
    package_dir={"": "src"},
    include_package_data=False,
    package_data={"vds": []},
    ext_modules=[extension()],
    cmdclass={"build_ext": BuildWithLibrary},
)

"""Builds and installs the Python package chargenav (python/) through CMake.

    pip install --no-build-isolation .

runs CMake on this source tree with only the Python module enabled (no CLI, tests or
benchmarks), builds the target chargenav_python for the interpreter pip runs under,
and packs the module with the pure-Python files beside it (docs/install.md). The
version is the project's, declared once in CMakeLists.txt's project() call.

Environment:
  CHARGENAV_PIP_BUILD_DIR  the folder of setuptools' and CMake's build files
                           (default build/pip in this tree); reusing one makes a
                           second install an incremental build
  CMAKE_BUILD_PARALLEL_LEVEL  compile jobs (default: the number of CPUs)
  CHARGENAV_PIP_CCACHE=0   do not compile through ccache even when it is installed
  CHARGENAV_PIP_CMAKE_ARGS extra CMake arguments, split on spaces
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
BUILD_BASE = Path(os.environ.get("CHARGENAV_PIP_BUILD_DIR") or ROOT / "build" / "pip").resolve()


def project_version() -> str:
    """The X.Y.Z of `project(chargenav VERSION X.Y.Z ...)` in CMakeLists.txt."""
    text = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    m = re.search(r"^project\(\s*chargenav\s+VERSION\s+([0-9]+\.[0-9]+\.[0-9]+)\b", text, re.MULTILINE)
    if not m:
        raise RuntimeError(f"{ROOT / 'CMakeLists.txt'}: no 'project(chargenav VERSION X.Y.Z ...)' line")
    return m.group(1)


class CMakeBuild(build_ext):
    """build_ext that configures this tree with CMake and builds the pybind11 module."""

    def build_extension(self, ext: Extension) -> None:
        cmake = shutil.which("cmake")
        if cmake is None:
            raise RuntimeError("chargenav: building the Python package needs CMake (apt-get install cmake)")
        cmake_dir = BUILD_BASE / "cmake"
        args = [cmake, "-S", str(ROOT), "-B", str(cmake_dir),
                "-DCMAKE_BUILD_TYPE=Release",
                f"-DPython3_EXECUTABLE={sys.executable}",
                "-DCHARGENAV_PYTHON=ON",
                "-DCHARGENAV_BUILD_CLI=OFF", "-DCHARGENAV_BUILD_TESTS=OFF",
                "-DCHARGENAV_BUILD_BENCH=OFF", "-DCHARGENAV_INSTALL=OFF"]
        if shutil.which("ninja") and not (cmake_dir / "CMakeCache.txt").exists():
            args += ["-G", "Ninja"]
        if os.environ.get("CHARGENAV_PIP_CCACHE", "1") != "0" and shutil.which("ccache"):
            args.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
        args += os.environ.get("CHARGENAV_PIP_CMAKE_ARGS", "").split()
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        subprocess.run(args, check=True)
        subprocess.run([cmake, "--build", str(cmake_dir), "--target", "chargenav_python", "--parallel", jobs],
                       check=True)
        # The module and the pure-Python files CMake put together (python/CMakeLists.txt).
        built = cmake_dir / "python" / "chargenav"
        module = built / Path(self.get_ext_filename(ext.name)).name
        if not module.is_file():
            raise RuntimeError(f"chargenav: CMake built no {module} (is it built for {sys.executable}?)")
        dest = Path(self.get_ext_fullpath(ext.name)).parent
        dest.mkdir(parents=True, exist_ok=True)
        for f in built.iterdir():
            if f.is_file():
                shutil.copy2(f, dest / f.name)


BUILD_BASE.mkdir(parents=True, exist_ok=True)
setup(
    name="chargenav",
    version=project_version(),
    description="Path planning and driving for a Mecanum-wheel charging robot (Zhu & Chen 2025), "
                "from the chargenav C++ library",
    python_requires=">=3.8",
    install_requires=["numpy"],
    packages=["chargenav"],
    package_dir={"": "python"},
    package_data={"chargenav": ["*.pyi", "py.typed"]},
    ext_modules=[Extension("chargenav._chargenav", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": str(BUILD_BASE / "setuptools")},
             "egg_info": {"egg_base": str(BUILD_BASE)}},
    zip_safe=False,
)

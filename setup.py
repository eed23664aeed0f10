# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Builds the extension tron._tron with CMake for `pip install .` (metadata: pyproject.toml).

The CMake build tree is a fresh one under setuptools' build directory (the library and the
module only: no tests, benchmarks or CLI), or, when $TRON_CMAKE_BUILD_DIR names an existing
configured build tree (e.g. the repository's build/), that one: its target tron_python is
brought up to date there and the module copied from it (how the test suite's install check
stays fast). Extra CMake arguments: $TRON_CMAKE_ARGS."""
import os
import pathlib
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        existing = os.environ.get("TRON_CMAKE_BUILD_DIR")
        if existing:
            build_dir = pathlib.Path(existing).resolve()
            if not (build_dir / "CMakeCache.txt").exists():
                raise RuntimeError(f"TRON_CMAKE_BUILD_DIR={existing}: not a configured CMake build tree")
        else:
            build_dir = pathlib.Path(self.build_temp).resolve() / "cmake"
            build_dir.mkdir(parents=True, exist_ok=True)
            configure = ["cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                         "-DTRON_BUILD_TESTS=OFF", "-DTRON_BUILD_BENCHMARKS=OFF",
                         f"-DPython3_EXECUTABLE={sys.executable}"]
            configure += shlex.split(os.environ.get("TRON_CMAKE_ARGS", ""))
            subprocess.run(configure, check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 2))
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "tron_python", "-j", jobs], check=True)
        built = sorted((build_dir / "python" / "tron").glob("_tron*.so"))
        if not built:
            raise RuntimeError(f"no tron/_tron*.so in {build_dir / 'python'} after the build")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[-1], target)


setup(ext_modules=[CMakeExtension("tron._tron")], cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": str(ROOT / "build" / "setuptools")}})

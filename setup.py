"""pip install . : the Python module `skelgraph`, built by CMake (python/CMakeLists.txt).

    pip install --no-build-isolation .     # Debian's setuptools, CMake and pybind11; offline

CMake configures a build of the module alone (no tests, CLI or viewer) in setuptools' build
folder and pip installs the module it builds. Environment:
  SKELGRAPH_PIP_BUILD_DIR   an existing build folder of this repository, configured for the
                            same Python: only its skelgraph_python target is (re)built
  SKELGRAPH_PIP_BUILD_BASE  setuptools' build folder (default: build-pip)
  SKELGRAPH_CMAKE_ARGS      more arguments for the configure, split on spaces
  SKELGRAPH_JOBS            parallel compile jobs (default 2)
"""

import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def project_version():
    text = (ROOT / "CMakeLists.txt").read_text()
    return re.search(r"project\(skelgraph VERSION ([0-9.]+)", text).group(1)


def configure(build_dir):
    args = ["cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
            f"-DPython_EXECUTABLE={sys.executable}", "-DSKELGRAPH_BUILD_PYTHON=ON",
            "-DSKELGRAPH_BUILD_TESTS=OFF", "-DSKELGRAPH_BUILD_CLI=OFF",
            "-DSKELGRAPH_BUILD_VIEWER=OFF"]
    if shutil.which("ninja"):
        args += ["-G", "Ninja"]
    args += os.environ.get("SKELGRAPH_CMAKE_ARGS", "").split()
    subprocess.run(args, check=True)


class CMakeBuild(build_ext):
    """Builds the one extension with CMake instead of setuptools' compiler calls."""

    def build_extension(self, ext):
        reuse = os.environ.get("SKELGRAPH_PIP_BUILD_DIR")
        if reuse:
            build_dir = Path(reuse).resolve()
            if not (build_dir / "CMakeCache.txt").is_file():
                sys.exit(f"SKELGRAPH_PIP_BUILD_DIR={reuse} is not a configured build folder")
        else:
            build_dir = Path(self.build_temp).resolve() / "cmake"
            configure(build_dir)
        jobs = os.environ.get("SKELGRAPH_JOBS", "2")
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "skelgraph_python",
                        "-j", jobs], check=True)
        # The module's file name carries the Python ABI (pybind11 names it so): a build for
        # another Python has no file of this name.
        built = build_dir / "python" / "skelgraph" / ("_core" + sysconfig.get_config_var("EXT_SUFFIX"))
        if not built.is_file():
            sys.exit(f"{built} was not built: is {build_dir} configured for {sys.executable}?")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, target)


BUILD_BASE = os.environ.get("SKELGRAPH_PIP_BUILD_BASE", "build-pip")
os.makedirs(BUILD_BASE, exist_ok=True)  # egg_info wants its folder to exist

setup(
    name="skelgraph",
    version=project_version(),
    description="Sparse skeleton graphs of the free space in 3D maps",
    long_description=(ROOT / "python" / "README.md").read_text(),
    long_description_content_type="text/markdown",
    python_requires=">=3.8",
    install_requires=["numpy"],
    packages=["skelgraph"],
    package_dir={"skelgraph": "python/skelgraph"},
    ext_modules=[Extension("skelgraph._core", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
    # setuptools' folders out of the way of build/ (the CMake build of scripts/setup.sh).
    options={"build": {"build_base": BUILD_BASE}, "egg_info": {"egg_base": BUILD_BASE}},
)

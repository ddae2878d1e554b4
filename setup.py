"""Builds the wheel of the Python package with CMake (pyproject.toml says how to call it).

The extension module (wristlab._wristlab) and the command line (wristlab/bin/wristlab) come
from a CMake build of this source tree: the folder WRISTLAB_BUILD_DIR names when set (a
configured build, say the developers' Release build/: only the two targets are brought up to
date there), else build/python-package, configured here as Release without tests and
benchmarks. The share folder (configs/, data/, the plot scripts) goes into
wristlab/share/wristlab, where the library finds it from the extension's folder and the
command line from its own (io/share_dir.hpp).
"""

import glob
import os
import re
import shutil
import subprocess
import sys

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

HERE = os.path.dirname(os.path.abspath(__file__))


def _version():
    with open(os.path.join(HERE, "CMakeLists.txt"), encoding="utf-8") as f:
        return re.search(r"project\(wristlab VERSION ([0-9.]+)", f.read()).group(1)


def _cmake_build():
    """The build folder with wristlab_python and wristlab up to date."""
    build = os.environ.get("WRISTLAB_BUILD_DIR")
    jobs = os.environ.get("WRISTLAB_BUILD_JOBS", "2")
    if build:
        build = os.path.abspath(build)
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            sys.exit(f"WRISTLAB_BUILD_DIR={build} is not a configured CMake build folder")
    else:
        build = os.path.join(HERE, "build", "python-package")
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            args = ["cmake", "-S", HERE, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                    f"-DPython_EXECUTABLE={sys.executable}", "-DWRISTLAB_BUILD_TESTS=OFF",
                    "-DWRISTLAB_BUILD_BENCH=OFF"]
            if shutil.which("ccache"):
                args.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
            subprocess.run(args, check=True)
    subprocess.run(["cmake", "--build", build, "-j", jobs, "--target", "wristlab_python", "wristlab"],
                   check=True)
    return build


class BuildWithCMake(build_py):
    """build_py, then the compiled parts and the share folder into the package."""

    def run(self):
        super().run()
        build = _cmake_build()
        package = os.path.join(self.build_lib, "wristlab")
        extensions = glob.glob(os.path.join(build, "python", "wristlab", "_wristlab*.so"))
        if len(extensions) != 1:
            sys.exit(f"expected one extension module in {build}/python/wristlab, found {extensions}")
        self.copy_file(extensions[0], package)
        os.makedirs(os.path.join(package, "bin"), exist_ok=True)
        self.copy_file(os.path.join(build, "wristlab"), os.path.join(package, "bin", "wristlab"))
        share = os.path.join(package, "share", "wristlab")
        for folder in ("configs", "data"):
            target = os.path.join(share, folder)
            if os.path.exists(target):
                shutil.rmtree(target)
            shutil.copytree(os.path.join(HERE, folder), target)
        os.makedirs(os.path.join(share, "scripts"), exist_ok=True)
        for script in glob.glob(os.path.join(HERE, "scripts", "plot_*.py")):
            self.copy_file(script, os.path.join(share, "scripts"))


class BinaryDistribution(Distribution):
    """A wheel for this interpreter and platform (it carries a compiled module)."""

    def has_ext_modules(self):
        return True


# setuptools' own build and egg-info folders, inside the CMake build folder's parent build/.
os.makedirs(os.path.join(HERE, "build", "setuptools"), exist_ok=True)
setup(
    version=_version(),
    distclass=BinaryDistribution,
    cmdclass={"build_py": BuildWithCMake},
    package_data={"wristlab": ["py.typed", "*.pyi"]},
    options={"build": {"build_base": os.path.join("build", "setuptools")},
             "egg_info": {"egg_base": os.path.join("build", "setuptools")}},
)

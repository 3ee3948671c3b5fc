# pip install --no-build-isolation .   (setuptools and pybind11 from the interpreter; see README, Python)
import re
from pathlib import Path

from pybind11.setup_helpers import Pybind11Extension, build_ext
from setuptools import setup

root = Path(__file__).parent
header = (root / "bilateral_map.hpp").read_text()
version = ".".join(re.search(rf"#define BILATERAL_MAP_VERSION_{part} (\d+)", header).group(1) for part in ("MAJOR", "MINOR", "PATCH"))

setup(
    name="bilateral_map",
    version=version,
    description="Bilateral maps for partial shape matching (van Kaick, Zhang, Hamarneh 2013): the C++ header as a NumPy module",
    license="MIT",
    packages=["bilateral_map"],
    package_dir={"": "python"},
    package_data={"bilateral_map": ["*.pyi", "py.typed"]},
    ext_modules=[Pybind11Extension("bilateral_map._core", ["python/src/core.cpp"], include_dirs=["single_include"], cxx_std=17)],
    cmdclass={"build_ext": build_ext},
    python_requires=">=3.9",
    install_requires=["numpy"],
    zip_safe=False,
    # Out of the way of CMake build folders named build/.
    options={"build": {"build_base": "build-python"}, "egg_info": {"egg_base": "build-python"}},
)

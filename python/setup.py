"""The beadmill Python package: ctypes bindings of libbeadmill (numpy; pandas
optional). A setup.py and no pyproject.toml on purpose: Debian 12's pip then
builds it with the system's setuptools and wheel, so `pip install ./python`
needs no network (a pyproject.toml makes pip fetch setuptools into an isolated
build environment). Newer pips (Debian 13) want --no-build-isolation."""
from setuptools import setup

setup(
    name="beadmill",
    version="0.1.0",
    description="Python bindings of beadmill: DEM of wet bead mills and their grinding kinetics",
    license="BSD-3-Clause",
    packages=["beadmill"],
    python_requires=">=3.9",
    install_requires=["numpy"],
    extras_require={"pandas": ["pandas"]},
)

"""Shared fixtures of the Python module's tests (run by CTest, which sets
PYTHONPATH to BUILD/python and RSC_BINARY_DIR / RSC_SCENES_DIR / RSC_SOURCE_DIR)."""
import os
import pathlib
import shutil

import pytest

SHIPPED = ["planar_cubicle", "tools", "workshop", "panda_table", "planar_swap", "panda_rearrange", "ur5_shelf",
           "pr2_kitchen"]


def _env_path(name):
    value = os.environ.get(name)
    if not value:
        pytest.fail(f"{name} is not set: run these tests through ctest (label python)")
    return pathlib.Path(value)


@pytest.fixture(scope="session")
def scenes_dir():
    return _env_path("RSC_SCENES_DIR")


@pytest.fixture(scope="session")
def bin_dir():
    return _env_path("RSC_BINARY_DIR")


@pytest.fixture(scope="session")
def source_dir():
    return _env_path("RSC_SOURCE_DIR")


@pytest.fixture(scope="session")
def caches(tmp_path_factory):
    """One cache folder for the session, so that each scene is preprocessed once."""
    return tmp_path_factory.mktemp("caches")


@pytest.fixture()
def scene_copy(tmp_path, scenes_dir):
    """A writable copy of a shipped scene: scene_copy('planar_cubicle')."""
    def make(name):
        dst = tmp_path / name
        shutil.copytree(scenes_dir / name, dst, ignore=shutil.ignore_patterns(".rsc-cache"))
        return dst
    return make

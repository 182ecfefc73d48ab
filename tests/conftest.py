import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")


@pytest.fixture(scope="session")
def lib():
    from mhc_core.motion.library import load_library

    return load_library()


@pytest.fixture(scope="session")
def model():
    from mhc_core.sim.character import build_model

    return build_model()


@pytest.fixture
def rng():
    return np.random.default_rng(0)

import pytest

from omniwheel.pipeline import build
from omniwheel.wheel import load_spec


@pytest.fixture(scope="session")
def default_build():
    return build(load_spec())

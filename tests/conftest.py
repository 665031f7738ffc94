import pytest
from omniwheel.pipeline import build
from omniwheel.wheel import load_spec


def pytest_collection_modifyitems(items):
    """The tests that start Dask in this process run last: once imported and used,
    Dask leaves the process a good deal slower at everything after it (its many
    objects make each garbage collection longer: a build ran 20-40 % slower)."""
    items.sort(key=lambda item: item.get_closest_marker("dask") is not None)


@pytest.fixture(scope="session")
def default_build():
    return build(load_spec())


@pytest.fixture(scope="session")
def default_out(default_build, tmp_path_factory):
    """Every file of the default build, written once for the tests that read them back."""
    from omniwheel.pipeline import write

    return write(default_build, tmp_path_factory.mktemp("default") / "out")


# CI runs the property tests on a fixed sequence of examples, so that a landing
# never depends on the luck of a draw; elsewhere they explore anew each run.
import os  # noqa: E402

from hypothesis import settings  # noqa: E402

settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

import os

import pytest

from omniwheel.pipeline import build
from omniwheel.wheel import load_spec

# The tests measure what the code makes: no result is taken from the cache of kept results
# (omniwheel.core.memo), in this process or a command it starts; tests/test_memo.py turns it on.
os.environ["OMNIWHEEL_NO_CACHE"] = "1"
# The report pages say when they were written: fixed, as reproducible builds fix it, so that two
# builds of one spec write the same bytes however far apart they run
os.environ.setdefault("SOURCE_DATE_EPOCH", "1798761600")  # 2027-01-01 00:00 UTC

# The fixtures that make a whole build; a test using one is marked `slow`.
BUILD_FIXTURES = {"default_build", "default_out", "built"}


def pytest_addoption(parser):
    parser.addoption("--quick", action="store_true",
                     help="the quick tier: leave out every test that runs a whole build or a command that "
                          "builds, or takes seconds (marked `slow`)")


def pytest_collection_modifyitems(config, items):
    """Tests that run a whole build or take seconds are marked `slow`: by the fixture that builds, or by
    hand where the test builds itself.  The tests that start Dask in this process run
    last: once imported and used, Dask leaves the process a good deal slower at
    everything after it (its many objects make each garbage collection longer: a build
    ran 20-40 % slower)."""
    for item in items:
        if BUILD_FIXTURES & set(getattr(item, "fixturenames", ())) or item.get_closest_marker("dask"):
            item.add_marker(pytest.mark.slow)
    if config.getoption("--quick"):
        kept = [item for item in items if not item.get_closest_marker("slow")]
        config.hook.pytest_deselected(items=[item for item in items if item.get_closest_marker("slow")])
        items[:] = kept
    items.sort(key=lambda item: item.get_closest_marker("dask") is not None)


@pytest.fixture(autouse=True)
def _quick_tier_builds_nothing(request, monkeypatch):
    """In the quick tier a whole build is an error, so that the tier stays quick: mark
    the test `slow`."""
    if request.config.getoption("--quick"):
        import omniwheel.pipeline

        def refused(*args, **kwargs):
            raise AssertionError(f"{request.node.nodeid} runs a whole build: mark it @pytest.mark.slow")

        monkeypatch.setattr(omniwheel.pipeline, "compute_layout", refused)  # build()'s first step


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

from hypothesis import settings  # noqa: E402

settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

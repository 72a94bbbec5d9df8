"""Shared test setup: a private compile cache per test session (never the user's); strict conservation guard."""

import os

import pytest

# Every run in the suite must close its energy audit and keep its bounds (thermograph.simulate.guard):
# a run that does not raises SimulationError, so no test passes on it. Subprocesses inherit it.
os.environ["THERMOGRAPH_STRICT"] = "1"


@pytest.fixture(autouse=True, scope="session")
def _private_cache(tmp_path_factory):
    old = os.environ.get("THERMOGRAPH_CACHE")
    os.environ["THERMOGRAPH_CACHE"] = str(tmp_path_factory.mktemp("thermograph-cache"))
    yield
    if old is None:
        os.environ.pop("THERMOGRAPH_CACHE", None)
    else:
        os.environ["THERMOGRAPH_CACHE"] = old


def pytest_configure(config):
    # registered here so that a test anywhere may carry them (``pytest -m "browser or office"``)
    config.addinivalue_line("markers", "browser: renders pages in headless Chromium (apt-get install chromium)")
    config.addinivalue_line("markers", "office: converts workbooks with LibreOffice (apt-get install libreoffice-calc)")

"""The validate tests: a fast subset runs by default; the full set is marked ``slow``.

The full set (ten seeds per case, every effect, both cycles) runs with::

    pytest -q -p no:cacheprovider tests/validate -m "slow or not slow"

and the slow part alone with ``-m slow``. Without a ``-m`` that names ``slow``,
slow tests are deselected here (not skipped), so CI never pays for them.
"""


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: the full diagnosis set (minutes); run with -m 'slow or not slow'")


def pytest_collection_modifyitems(config, items):
    if "slow" in (config.getoption("markexpr") or ""):
        return
    keep, drop = [], []
    for item in items:
        (drop if item.get_closest_marker("slow") and "tests/validate" in str(item.fspath).replace("\\", "/")
         else keep).append(item)
    if drop:
        config.hook.pytest_deselected(items=drop)
        items[:] = keep

"""Fixtures of the study tests (engines in study_engines.py)."""

import pytest
from study_engines import VIPER, demo_with_fuel


@pytest.fixture(scope="session")
def demo_fuel():
    return demo_with_fuel()


@pytest.fixture(scope="session")
def viper_graph():
    from thermograph.sheets.workbook import read_workbook
    if not VIPER.exists():
        pytest.fail(f"the shipped engine {VIPER} is missing")
    return read_workbook(VIPER)

"""Every banded figure of issues 4 and 5's "Done means" on the shipped VIPER workbook, as the studies compute it.

The bands are those of :data:`thermograph.studies.thesis.REFERENCE` (their values are checked against the
issues' text in ``test_comparison.py``); the studies run once, on ``engines/viper.xlsx`` as shipped, with the
one calibration the workbook documents. The figures that miss their band are strict xfails with the measured
value and the reason the issue notes give, so a change that brings one inside fails here until the mark goes.
"""

import pytest

from thermograph.studies.registry import run_study
from thermograph.studies.runner import StudyContext
from thermograph.studies.thesis import REFERENCE, within

#: (study, quantity) -> why it misses (measured on the shipped workbook; README "Studies", issue 4 and 5 notes)
MISSES = {
    ("hot-vs-cold", "cold-start penalty"):
        "2.21 % against 3.5-5.5 %: the cold start's extra friction work is 226 kJ, about half of the thesis's",
    ("oil-heating", "fuel benefit of 1 kW into the sump"):
        "0.474 % against 0.6-1.3 %: the oil passes the heater's heat on to the cooler, bearing metal and mist",
    ("oil-heating", "share of 1 kW retained in the oil"):
        "8.0 % at the end of the cycle against 20-40 % (24.5 % averaged over the cycle)",
    ("warm-up-friction", "rubbing FMEP, fully warm"):
        "38.6 kPa against 47.6-64.4: Table 4.1's Nottingham constants, and the fully warm oil at 110 degC",
}
BANDED = sorted(k for k, (_, band, _) in REFERENCE.items() if band is not None)


@pytest.fixture(scope="module")
def results(viper_graph):
    ctx = StudyContext(viper_graph)
    studies = sorted({s for s, _ in BANDED})
    return {name: run_study(name, viper_graph, ctx=ctx) for name in studies}


def test_every_miss_is_a_banded_row():
    assert set(MISSES) <= set(BANDED) and len(BANDED) > len(MISSES)


@pytest.mark.parametrize("study, quantity", [
    pytest.param(*key, marks=pytest.mark.xfail(strict=True, reason=f"measured: {MISSES[key]}")) if key in MISSES
    else key for key in BANDED], ids=[f"{s}: {q}" for s, q in BANDED])
def test_the_shipped_engine_is_inside_the_band(results, study, quantity):
    value = results[study].value(quantity)
    band = REFERENCE[(study, quantity)][1]
    assert value is not None, f"{study} gave no {quantity!r}"
    assert within(value, band), f"{study}: {quantity} = {value:.4g}, band {band}"

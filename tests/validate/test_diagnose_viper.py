"""The diagnosis on the shipped VIPER engine (marked slow: a VIPER diagnosis takes about a minute).

Hidden effects are added to ``engines/viper.xlsx`` through the workbook (written and
read back); the diagnosis gets the shipped workbook and the measurements. Values give
an output effect of at least 3x the noise (checked). Run with
``pytest tests/validate -m "slow or not slow"`` (or ``-m slow``).
"""

import functools
import os
import warnings
from pathlib import Path

import pytest

from thermograph.sheets.workbook import read_workbook
from thermograph.validate.diagnose import apply_candidate, diagnose
from thermograph.validate.synthetic import Case, effect_size, synthesize, truth_run
from validate_cases import error_fell

pytestmark = pytest.mark.slow

WORKBOOK = Path(__file__).resolve().parents[2] / "engines" / "viper.xlsx"
TEMPERATURES = ("T:coolant", "T:sump", "T:main_gallery", "T:liner_mid")
FRICTION = ("FMEP:total", "fuel", "T:coolant", "T:sump")
ANEDC, FIXED = "anedc", "fixed:2000:30:1500"
#: seeds per case (10 for the 9-of-10 criterion; fewer for a quicker look)
SEEDS = range(int(os.environ.get("THERMOGRAPH_VIPER_SEEDS", "10")))
assert len(SEEDS) >= 1, "THERMOGRAPH_VIPER_SEEDS must be at least 1: with no seed the criteria hold vacuously"

CASES = [
    ("turbo_oil_heat", {"UA_turbo_oil": 1.0}, TEMPERATURES, (ANEDC, FIXED)),
    ("oil_cooler", {"k_oil_cooler": 2.5}, TEMPERATURES, (ANEDC, FIXED)),
    ("sump_mass", {"k_sump_mass": 0.6}, TEMPERATURES, (ANEDC, FIXED)),
    ("ambient_htc", {"k_ambient": 3.0}, TEMPERATURES, (ANEDC,)),
    ("cold_start_friction", {"A_cold_start": 0.5, "tau_cold_start": 60.0}, FRICTION, (ANEDC, FIXED)),
]
#: Effects outside the library. The generic candidate must halve the worst signal's RMSE, which cannot fall
#: below the noise floor: at 0.08 the EGR heat gave the coolant 2.07 K RMSE over a 1.0 K floor, so halving left
#: 3.5 % and the outcome turned on the noise draw (1.0456 against 1.0450 K in one run); 0.12 gives 2.83 K.
OUTSIDE = [("egr_coolant_heat", 0.12, TEMPERATURES, "coolant"), ("gearbox_sump_loss", 8.0, TEMPERATURES, "oil")]


@functools.lru_cache(maxsize=None)
def engine():
    assert WORKBOOK.exists(), f"the shipped engine workbook is missing: {WORKBOOK}"
    return read_workbook(WORKBOOK)


@functools.lru_cache(maxsize=None)
def truth(hidden, key, cycle):
    values = dict(key) if isinstance(key, tuple) else key
    with warnings.catch_warnings():
        # the hidden effect must go through the workbook (synthetic falls back to the graph with this warning)
        warnings.filterwarnings("error", message="hidden effect added to the graph")
        return truth_run(engine(), Case(hidden, values, cycle))


def _k(v):
    return tuple(sorted(v.items())) if isinstance(v, dict) else v


def meas(hidden, values, signals, cycle, seed):
    return synthesize(engine(), Case(hidden, values, cycle, signals, seed), truth(hidden, _k(values), cycle))


@pytest.mark.parametrize("key, values, signals, cycle", [(k, v, s, c) for k, v, s, cs in CASES for c in cs],
                         ids=[f"{k}-{c.split(':')[0]}" for k, v, s, cs in CASES for c in cs])
def test_viper_library_effect_ranked_first(key, values, signals, cycle):
    assert effect_size(truth(key, _k(values), cycle)[0], truth(None, None, cycle)[0], signals) >= 3.0
    first = fallen = 0
    for seed in SEEDS:
        d = diagnose(engine(), meas(key, values, signals, cycle, seed), separate=False)
        if d.significant and d.order[0] == key:
            first += 1
            a = apply_candidate(d, 1)
            fallen += error_fell(d, a)
    n = len(SEEDS)
    assert first >= 0.9 * n, f"{key} on {cycle}: ranked first in {first} of {n}"
    assert fallen >= first - 1, f"{key} on {cycle}: within 1.5x noise after --apply in {fallen} of {first}"


def test_viper_pure_noise():
    quiet = sum(not diagnose(engine(), meas(None, None, TEMPERATURES + ("FMEP:total", "fuel"), ANEDC, seed),
                             separate=False).significant for seed in SEEDS)
    assert quiet >= 0.9 * len(SEEDS)


@pytest.mark.parametrize("key, value, signals, region", OUTSIDE, ids=[c[0] for c in OUTSIDE])
def test_viper_effect_outside_the_library(key, value, signals, region):
    assert effect_size(truth(key, value, ANEDC)[0], truth(None, None, ANEDC)[0], signals) >= 3.0
    for seed in range(2):
        d = diagnose(engine(), meas(key, value, signals, ANEDC, seed), separate=False)
        assert d.localisation["nodes"][0]["region"] == region
        generic = [k for k in d.order if k.startswith("generic_heat") and d.scores[k].passes]
        assert generic
        a = apply_candidate(d, d.order.index(generic[0]) + 1)
        worst = max(d.comparison.signals, key=lambda s: d.comparison.overall[s]["rmse_over_noise"])
        assert a.after[worst]["overall"]["rmse"] <= 0.5 * d.comparison.overall[worst]["rmse"]

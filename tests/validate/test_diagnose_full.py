"""The full diagnosis set (marked slow; run with ``pytest tests/validate -m "slow or not slow"``).

For each library effect at least 3x the noise, on the aNEDC and a fixed-speed warm-up,
ten seeds: the true effect ranks first in at least 9 and, after applying the first
candidate, every affected signal's error is within 1.5x its noise floor. Effects
outside the library: the localisation names their node region and the generic
candidate removes at least half of the error. Pure noise: nothing significant in at
least 9 of 10. A confusable pair is reported as ambiguous.
"""

import pytest

from thermograph.validate.diagnose import apply_candidate, diagnose
from validate_cases import (ANEDC, FIXED, LIBRARY_CASES, OUTSIDE_CASES, TEMPERATURES, engine, error_fell,
                            measurements, size)

SEEDS = range(10)

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("key, values, signals, cycle",
                         [(k, v, s, c) for k, v, s, cycles in LIBRARY_CASES for c in cycles],
                         ids=[f"{k}-{c.split(':')[0]}" for k, v, s, cycles in LIBRARY_CASES for c in cycles])
def test_library_effect_ranked_first(key, values, signals, cycle):
    assert size(key, values, signals, cycle) >= 3.0
    first, fallen = 0, 0
    for seed in SEEDS:
        d = diagnose(engine(), measurements(key, values, signals, cycle, seed), separate=False)
        if d.significant and d.order[0] == key:
            first += 1
            a = apply_candidate(d, 1)
            fallen += error_fell(d, a)
    assert first >= 9, f"{key} on {cycle}: ranked first in {first} of 10"
    assert fallen >= first - 1, f"{key} on {cycle}: error within 1.5x noise after --apply in {fallen} of {first}"


@pytest.mark.parametrize("cycle", [ANEDC, FIXED])
def test_pure_noise_says_nothing_is_missing(cycle):
    quiet = sum(not diagnose(engine(), measurements(None, None, TEMPERATURES + ("FMEP:total",), cycle, seed),
                             separate=False).significant for seed in SEEDS)
    assert quiet >= 9, f"false alarm in {10 - quiet} of 10"


@pytest.mark.parametrize("key, value, signals, region", OUTSIDE_CASES, ids=[c[0] for c in OUTSIDE_CASES])
def test_effect_outside_the_library(key, value, signals, region):
    for seed in range(3):
        d = diagnose(engine(), measurements(key, value, signals, ANEDC, seed), separate=False)
        assert d.localisation["nodes"][0]["region"] == region
        generic = [k for k in d.order if k.startswith("generic_heat") and d.scores[k].passes]
        assert generic
        a = apply_candidate(d, d.order.index(generic[0]) + 1)
        worst = max(d.comparison.signals, key=lambda s: d.comparison.overall[s]["rmse_over_noise"])
        assert a.after[worst]["overall"]["rmse"] <= 0.5 * d.comparison.overall[worst]["rmse"]


def test_confusable_pair_is_ambiguous():
    hits = 0
    for seed in range(3):
        d = diagnose(engine(), measurements("piston_viscosity", {"w_piston_bulk": 0.7}, ("FMEP:total",), FIXED,
                                            seed))
        pair = {d.order[0]} | {k for k, _ in d.ambiguous}
        hits += pair == {"piston_viscosity", "flooded_head"} and d.separating is not None
    assert hits >= 2

"""Synthetic cases shared by the diagnosis tests: hidden truths, simulated once per session.

Values are chosen so that each library effect's output effect is at least three
times the noise (``synthetic.effect_size``, checked by the tests) on the cycle it
is tested on; the measured signals are a test bed's (thermocouples on coolant,
sump, gallery and liner; FMEP from indicated minus brake), chosen per case.
"""

import functools

from thermograph.engine.demo import demo_engine
from thermograph.validate.synthetic import Case, effect_size, synthesize, truth_run

TEMPERATURES = ("T:coolant", "T:sump", "T:gallery", "T:liner_mid")
FRICTION = ("FMEP:total", "T:coolant", "T:sump")
ANEDC, FIXED = "anedc", "fixed:2000:30:1500"

#: (effect, hidden values, measured signals, cycles it is tested on)
LIBRARY_CASES = [
    ("mist_htc", {"k_mist": 3.0}, TEMPERATURES, (ANEDC,)),
    ("turbo_oil_heat", {"turbo_oil_share": 0.04}, TEMPERATURES, (ANEDC, FIXED)),
    ("ambient_htc", {"k_ambient": 2.0}, TEMPERATURES, (ANEDC,)),
    ("sump_mass", {"k_sump_mass": 0.6}, TEMPERATURES, (ANEDC, FIXED)),
    ("friction_heat_to_oil", {"oil_share_extra": 0.3}, TEMPERATURES, (ANEDC, FIXED)),
    ("cold_start_friction", {"A_cold_start": 0.4, "tau_cold_start": 60.0}, FRICTION, (ANEDC, FIXED)),
    ("pump_viscosity", {"dn_pump": 0.45}, FRICTION, (ANEDC, FIXED)),
]
#: Effects the library does not have: (key, value, signals, node region they sit in)
OUTSIDE_CASES = [
    ("gearbox_sump_loss", 5.0, TEMPERATURES, "oil"),
    ("egr_coolant_heat", 0.08, TEMPERATURES, "coolant"),
]


@functools.lru_cache(maxsize=None)
def engine():
    return demo_engine()


@functools.lru_cache(maxsize=None)
def truth(hidden, values_key, cycle):
    values = dict(values_key) if isinstance(values_key, tuple) else values_key
    return truth_run(engine(), Case(hidden, values, cycle))


def _key(values):
    return tuple(sorted(values.items())) if isinstance(values, dict) else values


def measurements(hidden, values, signals, cycle, seed):
    case = Case(hidden, values, cycle, tuple(signals), seed)
    return synthesize(engine(), case, truth(hidden, _key(values), cycle))


def size(hidden, values, signals, cycle):
    return effect_size(truth(hidden, _key(values), cycle)[0], truth(None, None, cycle)[0], signals)


def error_fell(d, applied, within: float = 1.5) -> bool:
    """Whether applying the top candidate of diagnosis ``d`` brought the error down to the noise.

    The misfits are every (signal, scope) whose RMSE is above ``within`` x the signal's noise floor, the scope
    being the whole run or one warm-up stage (cold, warming, warm: a cold-start effect lives in the first
    minutes, where the whole run's RMSE dilutes it); all of them must be within it after the candidate is
    applied. When no scope is above it (the diagnosis found the effect by its fitted likelihood), the summed
    squared error over the noise must have fallen, so the check is never passed by an empty list."""
    noise = d.comparison.noise
    before = {s: {"overall": d.comparison.overall[s], **d.comparison.by_stage[s]} for s in d.comparison.signals}
    after = {s: {"overall": applied.after[s]["overall"], **applied.after[s]["stages"]} for s in before}

    def over(table, s):
        return table["rmse"] is not None and table["rmse"] == table["rmse"] and table["rmse"] > within * noise[s]
    misfits = [(s, k) for s, scopes in before.items() for k, t in scopes.items() if t.get("n") and over(t, s)]
    if misfits:
        return not any(over(after[s][k], s) for s, k in misfits)

    def chi2(tables):
        return sum((t["overall"]["rmse"] / noise[s]) ** 2 for s, t in tables.items())
    return chi2(after) < chi2(before)

"""Tests of thermograph.physics.oil: viscosity laws, properties, fitting."""

import csv
import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from thermograph.errors import MeasurementError
from thermograph.physics import oil

DATA = Path(oil.__file__).parent / "data"
K = 273.15


def _j300_band(grade):
    with open(DATA / "sae_j300_2015.csv") as fh:
        rows = [r for r in csv.DictReader(line for line in fh if not line.startswith("#"))]
    row = next(r for r in rows if r["grade"] == grade)
    return float(row["kv100_min_cSt"]), float(row["kv100_max_cSt"])


def _agree(f, args, values):
    """Symbolic result with numbers substituted equals the numeric result."""
    syms = sp.symbols(" ".join(f"x{i}" for i in range(len(args))))
    syms = syms if isinstance(syms, tuple) else (syms,)
    expr = f(*syms)
    assert isinstance(expr, sp.Basic)
    sub = float(expr.subs(dict(zip(syms, values))).evalf())
    num = f(*values)
    assert isinstance(float(num), float)
    assert sub == pytest.approx(float(num), rel=1e-10)


def test_ford_913c_kv100_in_sae30_band():
    # Done criterion of issue 3: Ford 913c (Table 4.4, Vogel) at 100 degC within 5 % of the
    # SAE J300 "30" KV100 band (9.3-12.5 mm2/s, shared/reference/data/sae_j300_2015.csv).
    lo, hi = _j300_band("30")
    nu = oil.kinematic_viscosity(100 + K) * 1e6
    assert 0.95 * lo <= nu <= 1.05 * hi
    # Hand calculation: 7.85e-5 exp(979/215) = 7.4546e-3 Pa s; rho(100 degC) = 795.76 kg/m3
    # (Table 54D, see test_density_table_54d) -> 9.368 mm2/s.
    assert nu == pytest.approx(9.368, rel=1e-3)


def test_vogel_hand_values():
    # Eq. 4.12 with Table 4.4 Ford 913c: a exp(b/(T - c)), T in degC, c = -115.
    assert oil.vogel(90 + K) == pytest.approx(7.85e-5 * math.exp(979 / 205), rel=1e-12)
    assert oil.vogel(90 + K) == pytest.approx(9.3087e-3, rel=1e-4)   # exp(4.77561) = 118.58
    assert oil.vogel(150 + K) == pytest.approx(3.1572e-3, rel=1e-4)  # exp(979/265) = 40.219
    # Other Table 4.4 rows enter the same way (Bayliss 10w30 at 100 degC: exp(1160/225)).
    o = oil.BAYLISS_10W30
    assert oil.vogel(100 + K, o.A, o.B, o.C) == pytest.approx(5.90e-5 * math.exp(1160 / 225), rel=1e-12)


def test_vogel_array():
    T = np.array([300.0, 350.0, 400.0])
    out = oil.vogel(T)
    assert out.shape == (3,) and np.all(np.diff(out) < 0)


def test_modified_vogel_high_shear_ratio():
    # Eq. 4.13 with d = 1.01, f = -0.00093 /degC (Table 4.4 columns swapped, see oil.py):
    # multiplier 1.01 exp(-0.00093*150) = 0.8784 at HTHS, 1.01 exp(0.0279) = 1.0386 at CCS.
    assert oil.modified_vogel(150 + K) / oil.vogel(150 + K) == pytest.approx(1.01 * math.exp(-0.1395), rel=1e-12)
    assert oil.modified_vogel(-30 + K) / oil.vogel(-30 + K) == pytest.approx(1.0386, rel=1e-4)
    # HTHS of a 5W-30 (J300 min 2.9 mPa s): the thesis constants give 2.77 mPa s, within 5 %.
    assert oil.modified_vogel(150 + K) * 1e3 == pytest.approx(2.77, abs=0.01)


def test_modified_vogel_hths_of_table_4_4_oils_are_engine_oil_values():
    # The reading of Table 4.4's D, F columns (d multiplier, f per degC) must give HTHS
    # viscosities an engine oil can have: SAE J300 lowest HTHS minimum 1.7 mPa s (SAE 8),
    # 5W-30 (SAE 30) 2.9 mPa s; the thesis calls Model and Special "low viscosity oils".
    # Hand: Model 4.85e-5 exp(998/275) * 1.22 exp(-0.00144*150) = 1.8274e-3 * 0.98300 = 1.7963e-3.
    for o, lo, hi in ((oil.FORD_913C, 2.6e-3, 3.2e-3), (oil.MODEL_OIL, 1.7e-3, 2.6e-3), (oil.SPECIAL_OIL, 1.7e-3, 2.6e-3)):
        hths = oil.modified_vogel(oil.T_HTHS, o.A, o.B, o.C, o.D, o.F)
        assert lo <= hths <= hi, o.name
    assert oil.modified_vogel(oil.T_HTHS, *[getattr(oil.MODEL_OIL, k) for k in "ABCDF"]) == pytest.approx(1.7963e-3, rel=1e-4)


def test_walther_table_4_3():
    # Eq. 4.11 with the corrected divisor 1e6: 5W-30 at 100 degC:
    # exp(exp(17.9821 - 2.8894 ln 373.15)) - 0.6 = exp(exp(0.87120)) - 0.6 = 10.31 cSt,
    # inside the SAE 30 band, and within 10 % of the Vogel Ford 913c value (9.37 cSt).
    nu = oil.walther(100 + K) * 1e6
    assert nu == pytest.approx(10.31, abs=0.01)
    lo, hi = _j300_band("30")
    assert lo <= nu <= hi
    nu10 = oil.walther(100 + K, oil.SAE_10W30_WALTHER.W1, oil.SAE_10W30_WALTHER.W2) * 1e6
    assert lo <= nu10 <= hi


def test_walther_astm_roundtrip_and_hand_value():
    # ASTM D341 with A = 9.0, B = 3.5 at 373.15 K: log10(373.15) = 2.571883,
    # 10**(9 - 3.5*2.571883) = 10**(-0.001592) = 0.996341, 10**0.996341 - 0.7 = 9.2161 cSt.
    assert oil.walther_astm(373.15, 9.0, 3.5) * 1e6 == pytest.approx(9.2161, rel=1e-4)
    A, B = oil.fit_walther_astm([313.15, 373.15], [60e-6, 10e-6])
    assert oil.walther_astm(313.15, A, B) == pytest.approx(60e-6, rel=1e-10)
    assert oil.walther_astm(373.15, A, B) == pytest.approx(10e-6, rel=1e-10)


def test_density_table_54d():
    # At 15 degC the correction is 1; at 100 degC: alpha = 0.6278/850 = 7.3859e-4 /K,
    # VCF = exp(-alpha*85*(1 + 0.8*alpha*85)) = exp(-0.065930) = 0.93620 -> 795.77 kg/m3.
    assert oil.density(15 + K) == pytest.approx(850.0, rel=1e-12)
    assert oil.density(100 + K) == pytest.approx(795.77, abs=0.02)


def test_specific_heat_and_conductivity_cragoe_imperial_form():
    # Cragoe (1929) in its published units at 60 degF (15.556 degC), s = 850/999:
    # c = (0.388 + 0.00045*60)/sqrt(s) BTU/(lb F), 1 BTU/(lb F) = 4186.8 J/(kg K);
    # k = 0.0677 (1 - 0.0003*(60 - 32))/s BTU/(h ft F), 1 BTU/(h ft F) = 1.730735 W/(m K).
    s = 850 / 999
    T = (60 - 32) / 1.8 + K
    assert oil.specific_heat(T) == pytest.approx((0.388 + 0.00045 * 60) / math.sqrt(s) * 4186.8, rel=2e-4)
    assert oil.conductivity(T) == pytest.approx(0.0677 * (1 - 0.0003 * 28) / s * 1.730735, rel=2e-4)


def test_fit_vogel_recovers_table_constants():
    Ts = np.array([40.0, 100.0, 150.0]) + K
    o = oil.fit_vogel(Ts, oil.vogel(Ts))
    assert (o.A, o.B, o.C) == pytest.approx((7.85e-5, 979.0, 158.15), rel=1e-9)


def test_fit_modified_vogel_passes_through_ccs_hths():
    # Eq. 4.14-4.15: the fitted curve reproduces CCS at -30 degC and HTHS at 150 degC.
    Ts = np.array([40.0, 100.0, 0.0]) + K
    mu = oil.vogel(Ts, oil.MODEL_OIL.A, oil.MODEL_OIL.B, oil.MODEL_OIL.C)
    o = oil.fit_modified_vogel(Ts, mu, mu_ccs=5.0, mu_hths=2.6e-3)
    assert oil.modified_vogel(oil.T_CCS, o.A, o.B, o.C, o.D, o.F) == pytest.approx(5.0, rel=1e-9)
    assert oil.modified_vogel(oil.T_HTHS, o.A, o.B, o.C, o.D, o.F) == pytest.approx(2.6e-3, rel=1e-9)
    # Fitting Table 4.4's own curve back gives Table 4.4's d, f.
    f913 = oil.fit_modified_vogel(Ts, oil.vogel(Ts), oil.modified_vogel(oil.T_CCS), oil.modified_vogel(oil.T_HTHS))
    assert (f913.D, f913.F) == pytest.approx((1.01, -0.00093), rel=1e-8)


def test_fit_errors():
    with pytest.raises(MeasurementError, match="exactly three"):
        oil.fit_vogel([300, 350], [0.1, 0.01])
    with pytest.raises(MeasurementError, match="fall with temperature"):
        oil.fit_vogel([300, 350, 400], [0.01, 0.02, 0.005])
    with pytest.raises(MeasurementError, match="distinct"):
        oil.fit_vogel([300, 300, 400], [0.1, 0.1, 0.005])
    with pytest.raises(MeasurementError, match="convex"):
        # ln mu linear in T (Arrhenius-free straight line) has no finite Vogel C.
        oil.fit_vogel([300, 350, 400], np.exp([-1.0, -2.0, -3.0]))
    with pytest.raises(MeasurementError, match="two distinct"):
        oil.fit_walther_astm([300, 300], [1e-5, 1e-5])


def test_viscosity_selector():
    assert oil.viscosity(350.0, oil.FORD_913C, "high") == oil.modified_vogel(350.0)
    with pytest.raises(MeasurementError, match="no CCS/HTHS"):
        oil.viscosity(350.0, oil.BAYLISS_5W30, "high")
    with pytest.raises(MeasurementError, match="shear must be"):
        oil.viscosity(350.0, shear="medium")


@pytest.mark.parametrize("f, values", [
    (oil.vogel, (350.0,)),
    (oil.modified_vogel, (350.0,)),
    (oil.walther, (350.0,)),
    (lambda T, A, B: oil.walther_astm(T, A, B), (350.0, 9.0, 3.5)),
    (oil.density, (350.0,)),
    (oil.specific_heat, (350.0,)),
    (oil.conductivity, (350.0,)),
    (oil.kinematic_viscosity, (350.0,)),
    (lambda T, rho: oil.kinematic_viscosity(T, rho_15=rho), (350.0, 870.0)),
])
def test_symbolic_equals_numeric(f, values):
    _agree(f, values, values)


# --- docstring notation (STYLE.md: units in brackets; a test keeps the notation) ---

def _public_functions():
    import inspect

    from thermograph.physics import coolant, exhaust, friction, fuel, pumping
    for mod in (oil, coolant, friction, fuel, pumping, exhaust):
        for name, obj in vars(mod).items():
            if not inspect.isfunction(obj) or name.startswith("_"):
                continue
            # a package (friction) counts with the functions its modules define
            if obj.__module__ == mod.__name__ or obj.__module__.startswith(mod.__name__ + "."):
                yield f"{mod.__name__.rsplit('.', 1)[1]}.{name}", obj


def _section(doc, title):
    lines = doc.splitlines()
    try:
        i = next(k for k, ln in enumerate(lines) if ln.strip() == title)
    except StopIteration:
        return []
    out = []
    for ln in lines[i + 2:]:
        if ln.strip() and set(ln.strip()) == {"-"}:
            out.pop()  # the previous line was the next section's title
            break
        out.append(ln)
    return out


@pytest.mark.parametrize("name, func", list(_public_functions()))
def test_docstrings_state_units_in_brackets(name, func):
    import inspect

    doc = inspect.getdoc(func)
    assert doc, name
    params = _section(doc, "Parameters")
    if inspect.signature(func).parameters:
        assert params, f"{name}: no Parameters section"
    # Group description lines under each parameter name line (no indentation).
    entries, current = {}, None
    for ln in params:
        if ln and not ln.startswith(" "):
            current = ln.split(":")[0].strip()
            entries[current] = ""
        elif current:
            entries[current] += ln
    sig = inspect.signature(func).parameters
    for pname, text in entries.items():
        ann = sig[pname].annotation if pname in sig else inspect.Parameter.empty
        if ann is not inspect.Parameter.empty and ann not in (float, int):
            continue  # objects, names and options (str, dataclasses, tables) carry no unit
        assert "[" in text and "]" in text, f"{name}: parameter {pname} has no [unit]"
    returns = " ".join(_section(doc, "Returns"))
    assert "[" in returns or "dict" in returns or "VogelOil" in returns or "arrays" in returns, \
        f"{name}: Returns has no [unit]"

"""The oil in the workbook sets the friction level, not only its temperature dependence.

References: thesis Eq. 4.1 (FMEP x (mu/mu_0)^n) and Eq. 4.12 (Vogel, mu = A exp(B/(T - C))) with
Table 4.4's constants, written out by hand here. The friction constants of Table 4.1 were fitted
with the factory fill (Ford 913c; Section 4.5: they "account for ... absolute oil viscosity"), so
mu_0 is that oil's viscosity at 90 degC; with 913c in the workbook the factor is the thesis's
exp(n B (1/(T - C) - 1/(T_0 - C))), and another oil scales each hydrodynamic term by its
viscosity ratio to 913c, to the power of the term's index.
"""

import math
from pathlib import Path

import numpy as np
import openpyxl
import pytest

from thermograph.compile import compile_graph
from thermograph.sheets.workbook import read_workbook

ENGINES = Path(__file__).resolve().parents[2] / "engines"

# Table 4.4 (A [Pa s], B [K], C [degC])
FORD_913C = (7.85e-5, 979.0, -115.0)
MODEL_OIL = (4.85e-5, 998.0, -125.0)


def _mu(oil, T):
    A, B, C = oil
    return A * math.exp(B / (T - (C + 273.15)))


def _observe(model, T):
    u = np.array([{"N": 2000.0, "torque": 30.0, "T_amb": 298.15}.get(n, 0.0) for n in model.inputs])
    return model.observe(0.0, np.full(model.n, T), u, model.switch_initial)


def _fmep(model, T, term):
    return float(_observe(model, T)[f"FMEP:{term}"])


def _with_oil(tmp_path, oil):
    wb = openpyxl.load_workbook(ENGINES / "viper.xlsx")
    ws = wb["Parameters"]
    for row in ws.iter_rows(min_row=2):
        for key, value in zip(("oil_A", "oil_B", "oil_C"), (oil[0], oil[1], oil[2] + 273.15)):
            if row[0].value == key:
                row[1].value = value
    path = tmp_path / "other_oil.xlsx"
    wb.save(path)
    return compile_graph(read_workbook(path))


@pytest.fixture(scope="module")
def shipped():
    return compile_graph(read_workbook(ENGINES / "viper.xlsx"))


def test_with_the_factory_fill_the_factor_is_the_thesis_ratio_of_one_oil(shipped):
    # piston skirt, n = 1/2 at the mid-stroke liner: the FMEP at 40 degC over that at 90 degC
    B, C = FORD_913C[1], FORD_913C[2] + 273.15
    ratio = _fmep(shipped, 313.15, "piston_skirt") / _fmep(shipped, 363.15, "piston_skirt")
    assert ratio == pytest.approx(math.exp(0.5 * B * (1 / (313.15 - C) - 1 / (363.15 - C))), rel=1e-12)
    assert shipped.parameter("mu_ref_friction") == pytest.approx(_mu(FORD_913C, 363.15), rel=1e-14)


@pytest.mark.parametrize("term, n", [("piston_skirt", 0.5), ("piston_rings", 0.5), ("main_bearings", 1.0),
                                     ("big_ends", 1.0), ("cam_bearings", 1.0), ("oil_pump", 0.6)])
def test_a_thinner_oil_lowers_each_hydrodynamic_term_by_its_viscosity_ratio(shipped, tmp_path, term, n):
    other = _with_oil(tmp_path, MODEL_OIL)
    for T in (293.15, 363.15, 383.15):
        ratio = _mu(MODEL_OIL, T) / _mu(FORD_913C, T)   # 0.54-0.59 at 20-110 degC: a thinner oil
        assert ratio < 0.6
        if term in ("main_bearings", "big_ends"):
            # at the bearing film, whose temperature (Eq. 5.17) rises less with the thinner oil's smaller friction
            T_other, T_shipped = (float(_observe(m, T)["T:bearing_film"]) for m in (other, shipped))
            assert T_other < T_shipped
            ratio = _mu(MODEL_OIL, T_other) / _mu(FORD_913C, T_shipped)
        # Eq. 4.10: the oil pump's speed part carries the factor, its constant alpha does not
        fixed = shipped.parameter("alpha_oil_pump") if term == "oil_pump" else 0.0
        assert (_fmep(other, T, term) - fixed) / (_fmep(shipped, T, term) - fixed) \
            == pytest.approx(ratio ** n, rel=1e-12)


def test_boundary_terms_do_not_follow_the_oil(shipped, tmp_path):
    # seals, the flat followers' and the valvetrain's mixed terms carry no viscosity factor (Eq. 4.5, 4.9)
    other = _with_oil(tmp_path, MODEL_OIL)
    for term in ("crank_seals", "turbulent_dissipation", "cam_seals", "flat_follower", "oscillating_mixed"):
        assert _fmep(other, 363.15, term) == pytest.approx(_fmep(shipped, 363.15, term), rel=1e-14)

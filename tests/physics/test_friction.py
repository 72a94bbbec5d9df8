"""Tests of thermograph.physics.friction (PNH terms, local and legacy models)."""

import math

import numpy as np
import pytest
import sympy as sp

from thermograph.physics import friction as f
from thermograph.physics import oil

# VIPER geometry for the PNH terms. Public: bore 87.5 mm, stroke 83.1 mm, 4 cylinders,
# 16 valves, DOHC direct-acting buckets (shared/reference/README.md); main bearings
# 5 x D 53 mm x L 18 mm (thesis Table 5.1). Chosen (not public for this engine):
# big ends D 47 mm x L 17 mm (crankpin ~0.9 x main journal, width ~0.36 D, usual for
# I4 gasoline crankshafts); 10 camshaft bearings (5 per camshaft, DOHC I4); valve lift
# 8.25 mm = mean of 8.8 mm intake / 7.7 mm exhaust of the Ford 2.0 Duratec with the same
# bore and stroke (Ford service specification); r_c = 10.0.
VIPER = f.PNHGeometry(B=0.0875, S=0.0831, n_c=4, D_b=0.053, L_b=0.018, n_b=5,
                      D_be=0.047, L_be=0.017, n_be=4, n_cb=10, n_v=16, L_v=0.00825, r_c=10.0)
G = VIPER
B2Snc = G.B ** 2 * G.S * G.n_c  # 0.0875^2 * 0.0831 * 4 = 2.54494e-3 m^3


def _agree(func, values):
    syms = sp.symbols(" ".join(f"x{i}" for i in range(len(values))))
    syms = syms if isinstance(syms, tuple) else (syms,)
    expr = func(*syms)
    assert isinstance(expr, sp.Basic)
    sub = float(expr.subs(dict(zip(syms, values))).evalf())
    assert sub == pytest.approx(float(func(*values)), rel=1e-10)


# --- hand calculations of each term at 2000 rpm (Table 4.1 revised, swap applied) ---

def test_crankshaft_terms_hand_values():
    # 0.156 * 0.053 / 2.54494e-3 = 3.2488 kPa
    assert f.crankshaft_seal_fmep(G.D_b, G.B, G.S, G.n_c) == pytest.approx(3.2488, rel=1e-4)
    # 0.388 * 2000 * 0.053^3 * 0.018 * 5 / 2.54494e-3 = 0.388 * 0.0267963 / 2.54494e-3 = 4.0854 kPa
    assert f.crankshaft_main_bearing_fmep(2000, G.D_b, G.L_b, G.n_b, G.B, G.S, G.n_c) == pytest.approx(4.0854, rel=1e-4)
    # 0.000172 * 0.053^2 * 2000^2 * 5 / 4 = 0.000172 * 14045 = 2.4157 kPa
    assert f.crankshaft_turbulent_dissipation_fmep(2000, G.D_b, G.n_b, G.n_c) == pytest.approx(2.4157, rel=1e-4)


def test_reciprocating_terms_hand_values():
    # S_p = 2 * 0.0831 * 2000 / 60 = 5.54 m/s; 0.318 * 5.54 / 0.0875 = 20.134 kPa
    assert f.piston_skirt_fmep(2000, G.B, G.S) == pytest.approx(20.134, rel=1e-4)
    # 0.0438 * (1 + 500/2000) / 0.0875^2 = 0.05475 / 0.00765625 = 7.1510 kPa
    assert f.piston_ring_fmep(2000, G.B) == pytest.approx(7.1510, rel=1e-4)
    # 0.327 * 2000 * 0.047^3 * 0.017 * 4 / 2.54494e-3 = 0.327 * 0.0141186 / 2.54494e-3 = 1.8141 kPa
    assert f.big_end_bearing_fmep(2000, G.D_be, G.L_be, G.n_be, G.B, G.S, G.n_c) == pytest.approx(1.8141, rel=1e-4)


def test_valvetrain_terms_hand_values():
    assert f.camshaft_seal_fmep() == 4.12  # Eq. 4.9 constant
    # 5.12e-8 * 2000 * 10 / 2.54494e-3 = 0.40237 kPa
    assert f.cam_bearing_fmep(2000, G.n_cb, G.B, G.S, G.n_c) == pytest.approx(0.40237, rel=1e-4)
    # 0.0279 * 1.25 * 16 / (0.0831 * 4) = 0.558 / 0.3324 = 1.6787 kPa
    assert f.flat_follower_fmep(2000, G.n_v, G.S, G.n_c) == pytest.approx(1.6787, rel=1e-4)
    # mm units: 0.105 * 8.25^1.5 * sqrt(2000) * 16 / (87.5 * 83.1 * 4)
    #         = 0.105 * 23.6963 * 44.7214 * 16 / 29085 = 0.061211 kPa
    assert f.oscillating_hydrodynamic_fmep(2000, G.L_v, G.n_v, G.B, G.S, G.n_c) == pytest.approx(0.061211, rel=1e-4)
    # 2.25 * 1.25 * 0.00825 * 16 / 0.3324 = 1.1168 kPa
    assert f.oscillating_mixed_fmep(2000, G.L_v, G.n_v, G.S, G.n_c) == pytest.approx(1.1168, rel=1e-4)
    # 5e-6 * 2000 * 16 / 0.3324 = 0.48135 kPa
    assert f.roller_follower_fmep(2000, G.n_v, G.S, G.n_c) == pytest.approx(0.48135, rel=1e-4)


def test_pnh_constants_equal_the_original_mm_form():
    # PNH (SAE 890836, shared/reference/README.md) in mm/kPa; the m-form constants must
    # give the same FMEP when the geometry is converted. Checks each unit conversion.
    Bm, Sm, Dm, Lm, Dm3 = 87.5, 83.1, 53.0, 18.0, 53.0 ** 3
    c = f.PNH_1989
    N, nb, nc = 3000, 5, 4
    assert f.crankshaft_seal_fmep(G.D_b, G.B, G.S, nc, c["C_cs"]) == pytest.approx(1.22e5 * Dm / (Bm ** 2 * Sm * nc))
    assert f.crankshaft_main_bearing_fmep(N, G.D_b, G.L_b, nb, G.B, G.S, nc, c["C_cb"]) == pytest.approx(
        3.03e-4 * N * Dm3 * Lm * nb / (Bm ** 2 * Sm * nc))
    assert f.crankshaft_turbulent_dissipation_fmep(N, G.D_b, nb, nc, c["C_td"]) == pytest.approx(
        1.35e-10 * Dm ** 2 * N ** 2 * nb / nc)
    Sp = 2 * 0.0831 * N / 60
    assert f.piston_skirt_fmep(N, G.B, G.S, c["C_ps"]) == pytest.approx(2.94e2 * Sp / Bm)
    assert f.piston_ring_fmep(N, G.B, c["C_pr"], N_0=1000) == pytest.approx(4.06e4 * (1 + 1000 / N) / Bm ** 2)
    assert f.cam_bearing_fmep(N, 10, G.B, G.S, nc, c["C_vb"]) == pytest.approx(244 * N * 10 / (Bm ** 2 * Sm * nc))
    # pnh_valvetrain_constants.csv, DOHC-direct: C_ff 133 kPa mm, C_rf 0.005, C_oh 0.5, C_om 10.7
    assert f.flat_follower_fmep(N, 16, G.S, nc, c["C_ff"], N_0=1000) == pytest.approx(133 * (1 + 1000 / N) * 16 / (Sm * nc))
    assert f.roller_follower_fmep(N, 16, G.S, nc, c["C_rf"]) == pytest.approx(0.005 * N * 16 / (Sm * nc))
    assert f.oscillating_hydrodynamic_fmep(N, 0.00825, 16, G.B, G.S, nc, c["C_oh"]) == pytest.approx(
        0.5 * 8.25 ** 1.5 * math.sqrt(N) * 16 / (Bm * Sm * nc))
    assert f.oscillating_mixed_fmep(N, 0.00825, 16, G.S, nc, c["C_om"], N_0=1000) == pytest.approx(
        10.7 * (1 + 1000 / N) * 8.25 * 16 / (Sm * nc))


def test_table_4_1_swap_of_piston_constants():
    # Table 4.1 revised ratios to the originals: both piston constants scaled by ~1.08
    # (the thesis: "the piston group required minimal scaling") once each sits on its term.
    assert f.REVISED["C_ps"] / f.ORIGINAL["C_ps"] == pytest.approx(1.08, abs=0.01)
    assert f.REVISED["C_pr"] / f.ORIGINAL["C_pr"] == pytest.approx(1.08, abs=0.01)
    # and the originals are PNH's values restated in m (0.294 kPa s, 0.0406 kPa m^2).
    assert (f.ORIGINAL["C_ps"], f.ORIGINAL["C_pr"]) == (f.PNH_1989["C_ps"], f.PNH_1989["C_pr"])


def test_original_valvetrain_is_042_times_pnh_dohc_direct():
    # Evidence for the C_oh unit decision: every "Original" valvetrain constant is
    # 0.42 x PNH DOHC direct-acting, C_oh with PNH's mm-unit value 0.5.
    for k in ("C_vb", "C_ff", "C_oh", "C_om"):
        assert f.ORIGINAL[k] / f.PNH_1989[k] == pytest.approx(0.42, rel=0.01), k


# --- headline of the thesis (Section 7.1) ---

def test_fully_warm_rubbing_fmep_2000rpm_vs_thesis():
    # Thesis Sec. 7.1: 0.56 bar rubbing FMEP (pistons, crankshaft, valvetrain; no pumps)
    # at 2000 rpm fully warm. With the revised constants and the geometry above the model
    # gives 46.2 kPa (sum of the hand values in the tests above: 9.750 + 29.099 + 7.379).
    # Band: -20 % / +15 % of 56 kPa. The lower side is wider because of what the public
    # data leave open: the C_oh unit (m instead of mm would add 1.9 kPa), the big-end
    # and valve-lift dimensions (+0.6 kPa for +10 % D_be, +0.1 kPa for +10 % L_v) and the local
    # temperatures of a fired engine (warmer than 90 degC: factor < 1).
    r = f.local_fmep_breakdown(2000, VIPER)
    assert r["rubbing"] == pytest.approx(3.2488 + 4.0854 + 2.4157 + 20.134 + 7.1510 + 1.8141
                                         + 4.12 + 0.40237 + 1.6787 + 0.061211 + 1.1168, rel=1e-4)
    assert 0.80 * 56.0 <= r["rubbing"] <= 1.15 * 56.0


def test_fully_warm_distribution_2000rpm():
    # The thesis quotes 44/15/18/23 % for "piston assembly, crankshaft assembly and
    # valvetrain" (four numbers for three groups). The model's split that reproduces the
    # four numbers is skirt / rings / valvetrain / crankshaft + big ends, each within
    # 3 percentage points; big ends alone are 4 %, far from any of the four numbers.
    r = f.local_fmep_breakdown(2000, VIPER)
    share = {k: 100 * r[k] / r["rubbing"] for k in r}
    assert share["piston_skirt"] == pytest.approx(44, abs=3)
    assert share["piston_rings"] == pytest.approx(15, abs=3)
    assert share["valvetrain"] == pytest.approx(18, abs=3)
    assert share["crankshaft"] + share["big_ends"] == pytest.approx(23, abs=3)
    assert share["big_ends"] < 10


def test_pumps_table_4_1_and_aNEDC_fuel_shares():
    # Eq. 4.10, Table 4.1 pumps at 2000 rpm fully warm (hand):
    # coolant 1.3 + 6 + 0.28 = 7.58; oil 8 + 8 - 4 = 12; fuel 1.72 + 1.38 + 0.48 = 3.58 kPa.
    assert f.coolant_pump_fmep(2000) == pytest.approx(7.58)
    assert f.oil_pump_fmep(2000) == pytest.approx(12.0)
    assert f.fuel_pump_fmep(2000) == pytest.approx(3.58)
    # Viscosity factor applies to the speed terms only: oil pump at factor 2: 8 + 2*4 = 16 kPa.
    assert f.oil_pump_fmep(2000, factor=2.0) == pytest.approx(16.0)
    # Thesis Table 6.1 (pumps): fuel used over the aNEDC 8.8 g coolant, 21 g oil, 4.3 g fuel
    # pump (ratios 2.39 and 0.49); the aNEDC averages about 1000 rpm (thesis Sec. 5).
    # At 1000 rpm fully warm the FMEP ratios are 11/4.37 = 2.52 and 2.53/4.37 = 0.58: within 25 %.
    c, o, fu = f.coolant_pump_fmep(1000), f.oil_pump_fmep(1000), f.fuel_pump_fmep(1000)
    assert o / c == pytest.approx(21 / 8.8, rel=0.25)
    assert fu / c == pytest.approx(4.3 / 8.8, rel=0.25)


def test_oil_pump_speed_part_held_at_zero_beyond_the_fit():
    # Table 4.1's speed part 0.004 N - 1e-6 N^2 is zero at 4000 rpm and negative beyond (5500 rpm: 22 - 30.25
    # = -8.25 kPa, times a cold start's viscosity factor of 5: -41 kPa); the pump draws alpha = 8 kPa there
    assert f.oil_pump_fmep(4000) == pytest.approx(8.0)
    assert f.oil_pump_fmep(5500) == pytest.approx(8.0)
    assert f.oil_pump_fmep(5500, factor=5.0) == pytest.approx(8.0)
    assert f.oil_pump_fmep(3000, factor=5.0) == pytest.approx(8 + 5 * (12 - 9))  # the tested range unchanged
    assert np.all(f.oil_pump_fmep(np.linspace(0, 8000, 81), 5.0) >= 8.0)


def test_term_table_is_consistent():
    names = [t.name for t in f.FRICTION_TERMS]
    assert len(names) == len(set(names))
    allowed_T = {"bearing_film", "liner_mid", "head_mean", "sump_oil", None}
    for t in f.FRICTION_TERMS:
        assert t.group in f.GROUPS
        assert t.temperature in allowed_T
        assert (t.n == 0) == (t.temperature is None), t.name
    idx = {t.name: t for t in f.FRICTION_TERMS}
    # Thesis Sec. 4.2: indices 1 (bearings, Petroff), 0.5 (piston, slider bearing), 0.6/0.5 pumps.
    assert (idx["main_bearings"].n, idx["main_bearings"].temperature) == (1.0, "bearing_film")
    assert (idx["big_ends"].n, idx["big_ends"].temperature) == (1.0, "bearing_film")
    assert (idx["piston_skirt"].n, idx["piston_rings"].n) == (0.5, 0.5)
    assert idx["piston_skirt"].temperature == "liner_mid"
    assert idx["cam_bearings"].temperature == idx["oscillating_hydrodynamic"].temperature == "head_mean"
    assert (idx["oil_pump"].n, idx["fuel_pump"].n, idx["coolant_pump"].n) == (0.6, 0.5, 0.0)
    for p, row in f.PUMPS.items():
        assert idx[p].n == row["n"]


def test_local_model_warm_up_scaling():
    # Cold (25 degC everywhere): each scaled term grows by (mu25/mu90)^n with Vogel Ford 913c.
    T25 = 298.15
    cold = f.local_fmep_breakdown(2000, VIPER, {k: T25 for k in ("bearing_film", "liner_mid", "head_mean", "sump_oil")})
    warm = f.local_fmep_breakdown(2000, VIPER)
    ratio = oil.vogel(T25) / oil.vogel(363.15)  # exp(979/140 - 979/205) = 9.168
    assert ratio == pytest.approx(math.exp(979 / 140 - 979 / 205), rel=1e-12)
    assert cold["main_bearings"] / warm["main_bearings"] == pytest.approx(ratio, rel=1e-10)
    assert cold["piston_skirt"] / warm["piston_skirt"] == pytest.approx(ratio ** 0.5, rel=1e-10)
    assert cold["crank_seals"] == warm["crank_seals"]
    assert cold["oil_pump"] == pytest.approx(8 + 4 * ratio ** 0.6, rel=1e-10)


def test_warm_up_from_20C_vs_thesis_section_7_1():
    # Thesis Sec. 7.1, 2000 rpm warm-up from 20-25 degC: the piston assembly shows the
    # largest absolute reduction (0.7 bar), the crankshaft group the largest relative one
    # (6.5x). At 20 degC everywhere: mu20/mu90 = exp(979/135 - 979/205) = 11.90, so the
    # piston falls by 27.285 (11.90^0.5 - 1) = 66.8 kPa and the crankshaft by
    # (3.249 + 2.416 + 4.085 * 11.90) / 9.750 = 5.57x. Bands: 15 % on the piston,
    # 20 % on the crankshaft ratio (it depends on how fast the film warms in the thesis).
    T20 = {k: 293.15 for k in ("bearing_film", "liner_mid", "head_mean", "sump_oil")}
    cold = f.local_fmep_breakdown(2000, VIPER, T20)
    warm = f.local_fmep_breakdown(2000, VIPER)
    piston = lambda r: r["piston_skirt"] + r["piston_rings"]
    assert piston(cold) - piston(warm) == pytest.approx(70.0, rel=0.15)
    assert cold["crankshaft"] / warm["crankshaft"] == pytest.approx(6.5, rel=0.20)
    drops = {g: cold[g] - warm[g] for g in ("crankshaft", "valvetrain")}
    assert piston(cold) - piston(warm) > max(drops.values())


def test_viscosity_factors():
    assert f.viscosity_ratio_factor(0.04, 0.01, 0.5) == pytest.approx(2.0)
    T = 320.0
    assert f.vogel_viscosity_factor(T, 0.6) == pytest.approx((oil.vogel(T) / oil.vogel(363.15)) ** 0.6, rel=1e-12)
    assert f.vogel_viscosity_factor(363.15, 1.0) == pytest.approx(1.0)


def test_cold_start_factor():
    # Eq. 4.3-4.4 (corrected): C_f0 = 1 + 0.55 * 0.564718 = 1.31060 at a 20 degC start;
    # after one tau (50 s): 1 + 0.31060/e = 1.11426; long after: 1.
    T20 = 293.15
    assert f.cold_start_factor(0.0, T20) == pytest.approx(1.31060, rel=1e-5)
    assert f.cold_start_factor(50.0, T20) == pytest.approx(1.11426, rel=1e-5)
    assert f.cold_start_factor(1e4, T20) == pytest.approx(1.0, abs=1e-12)


def test_legacy_model_hand_values():
    # Eq. 3.30 (PNH coefficient): 6.23 + 10.44 - 0.716 = 15.954 kPa at 2000 rpm.
    assert f.auxiliary_pnh_fmep(2000) == pytest.approx(15.954)
    # Gas loading (PNH): p_i/p_a = 0.5, r_c = 10, S_p = 5.54 m/s:
    # 6.89 * 0.5 * (0.88 + 0.182 * 10^(1.33 - 0.0238*5.54)) = 3.445 * (0.88 + 0.182*15.782) = 12.927 kPa
    assert f.ring_gas_loading_fmep(2000, G.S, 0.5e5, 1e5, 10.0) == pytest.approx(12.927, rel=1e-3)
    warm = f.legacy_fmep_breakdown(2000, VIPER, 363.15, 0.5e5, 1e5)
    assert warm["factor"] == pytest.approx(1.0)
    parts = ("crankshaft", "reciprocating", "valvetrain", "auxiliary")
    assert warm["total"] == pytest.approx(sum(warm[p] for p in parts))
    # At 40 degC bulk oil: (nu40/nu90)^0.24 with Walther 5W-30 (52.148/12.660 cSt) = 1.4048;
    # with a cold-start correction at t = 0 from 40 degC: x (1 + 0.55 exp(-40/35)) = x 1.17523.
    cold = f.legacy_fmep_breakdown(2000, VIPER, 313.15, 0.5e5, 1e5, t=0.0)
    assert cold["factor"] == pytest.approx(1.4048 * 1.17523, rel=1e-3)
    roller = f.legacy_fmep_breakdown(2000, VIPER, 363.15, 0.5e5, 1e5, follower="roller")
    assert "flat_follower" not in roller and roller["roller_follower"] > 0


@pytest.mark.parametrize("func, values", [
    (f.crankshaft_seal_fmep, (0.053, 0.0875, 0.0831, 4)),
    (f.crankshaft_main_bearing_fmep, (2000, 0.053, 0.018, 5, 0.0875, 0.0831, 4)),
    (f.crankshaft_turbulent_dissipation_fmep, (2000, 0.053, 5, 4)),
    (f.piston_skirt_fmep, (2000, 0.0875, 0.0831)),
    (f.piston_ring_fmep, (2000, 0.0875)),
    (f.ring_gas_loading_fmep, (2000, 0.0831, 5e4, 1e5, 10.0)),
    (f.big_end_bearing_fmep, (2000, 0.047, 0.017, 4, 0.0875, 0.0831, 4)),
    (f.camshaft_seal_fmep, (4.12,)),
    (f.cam_bearing_fmep, (2000, 10, 0.0875, 0.0831, 4)),
    (f.flat_follower_fmep, (2000, 16, 0.0831, 4)),
    (f.roller_follower_fmep, (2000, 16, 0.0831, 4)),
    (f.oscillating_hydrodynamic_fmep, (2000, 0.00825, 16, 0.0875, 0.0831, 4)),
    (f.oscillating_mixed_fmep, (2000, 0.00825, 16, 0.0831, 4)),
    (f.pump_fmep, (2000, 8.0, 0.004, -1e-6, 1.3)),
    (f.coolant_pump_fmep, (2000,)),
    (f.oil_pump_fmep, (2000, 1.5)),
    (f.fuel_pump_fmep, (2000, 1.5)),
    (f.auxiliary_pnh_fmep, (2000,)),
    (f.viscosity_ratio_factor, (0.05, 0.01, 0.6)),
    (f.vogel_viscosity_factor, (320.0, 1.0)),
    (f.cold_start_factor, (30.0, 293.15)),
])
def test_symbolic_equals_numeric(func, values):
    _agree(func, values)


def test_local_breakdown_symbolic():
    Tb, Tl = sp.symbols("T_b T_l")
    r = f.local_fmep_breakdown(sp.Symbol("N"), VIPER, {"bearing_film": Tb, "liner_mid": Tl})
    val = float(r["rubbing"].subs({"N": 1500, Tb: 330.0, Tl: 340.0}))
    num = f.local_fmep_breakdown(1500, VIPER, {"bearing_film": 330.0, "liner_mid": 340.0})["rubbing"]
    assert val == pytest.approx(num, rel=1e-10)


def test_pnh_valvetrain_constants_match_shipped_table():
    # physics/data/pnh_valvetrain_constants.csv (Sandoval 2002 Table 4.2), DOHC-direct row,
    # in kPa-mm units; PNH_1989 holds them in m units (C_ff, C_rf scale by 1e-3, C_oh stays mm).
    from pathlib import Path

    import pandas as pd

    import thermograph.physics
    d = pd.read_csv(Path(thermograph.physics.__file__).parent / "data" / "pnh_valvetrain_constants.csv", comment="#")
    row = d.set_index("valvetrain").loc["DOHC-direct"]
    assert f.PNH_1989["C_ff"] == pytest.approx(row["C_ff"] * 1e-3)
    assert f.PNH_1989["C_rf"] == pytest.approx(row["C_rf"] * 1e-3)
    assert f.PNH_1989["C_oh"] == pytest.approx(row["C_oh"])
    assert f.PNH_1989["C_om"] == pytest.approx(row["C_om"])

"""Tests for thermograph.physics.jets, and the thesis's oil-flow-share statements (Sec. 5.4).

The share tests combine the jets with the main and big-end bearing flows
(thermograph.physics.bearings) and the Ford 913c oil (thermograph.physics.oil).
Conventions used for them (see also the module docstrings):
- "fully warm" oil = 90 degC, the fully warm reference of the thesis's friction model
  (Sec. 3.9: viscosity ratio to 90 degC);
- "4 bar gallery pressure" = 4 bar above the crankcase, i.e. gauge: it is the "pressure
  drop of 4 Bar between the main gallery and the jet outlet" of Sec. 5.4 and the
  400000 Pa feed pressure of Table 5.1. The gallery is then at about 5 bar absolute,
  well above the 2.7 bar absolute jet opening pressure;
- block oil flow = 4 jets + 5 mains + 4 big ends (Sec. 5.4, "non-head main gallery flow");
- big ends (not in the thesis, not public): crankpin 48 mm (0.9 of the 53 mm main of
  Table 5.1), width 17 mm (L/D 0.35, as the mains' 18/53), radial clearance 20 microns
  (typical big-end running clearance, 0.03-0.05 mm diametral; the thesis's 30 microns is
  for the mains).

What the share statements imply (test_thesis_share_statements_imply_*): with the structure
of Eq. 5.2-5.10 -- jet flow J(T) independent of speed, main-bearing hydrodynamic flow
proportional to speed and independent of viscosity (Eq. 5.2, eps fixed at 0.8), pressure
flows P(T) independent of speed -- the four shares fix J(fully warm)/J(30 degC) = 2.7-3.6
(depending on the speeds read for the ends of the 76-83 % band) whatever the bearing
geometry, big-end sizes or clearance. Lichtarowicz's C_d (l/d 25) gives that ratio only for
Re_h(90 degC) = 1000-1900, i.e. the thesis's "region of 2000": the statements agree with
each other. At that Re_h the Table 5.2 jets would also need the mains' hydrodynamic flow at
0.43-0.69 of Eq. 5.2 with Table 5.1. Table 5.2 (d_o 2 mm), 4 bar and the Ford
913c Vogel viscosity give Re_h 5443 and a ratio of 1.84, and no reading of the text closes
the factor ~3 in d_o sqrt(2 dP/rho)/nu (tried: d_o 1.4 mm, the nozzle outlet of Sec. 5.8,
3810; jet velocity instead of the ideal one, which the text rules out, 3230; Walther
Eq. 4.11 5W-30, 4989; fully warm 100 degC, 6769; 2.3 bar across the jet after a 2.7 bar
abs valve, 4127). Hence the strict xfails below.
"""

import math

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

from thermograph.physics import bearings, jets, oil

T_FULLY_WARM = 363.15  # 90 degC [K]
T_30C = 303.15  # [K]
DP_GALLERY = 4.0e5  # gauge [Pa]
BIG_END = dict(D=0.048, l=0.017, C=20e-6)


def _symbolic_agrees(f, **values):
    """f on symbols gives a sympy expression that evaluates to f on numbers."""
    syms = {k: sp.Symbol(k, positive=True) for k in values}
    expr = f(**syms)
    assert isinstance(expr, sp.Basic)
    num = f(**values)
    assert float(expr.subs({syms[k]: v for k, v in values.items()})) == pytest.approx(float(num), rel=1e-12)


# --- discharge coefficient -------------------------------------------------------------

@pytest.mark.parametrize("Re, expected", [(10, 0.0817), (100, 0.4284), (1000, 0.7446), (1e4, 0.8081)])
def test_lichtarowicz_check_values_l_over_d_2(Re, expected):
    # Published check values of Lichtarowicz, Duggins and Markland (1965) at l/d = 2
    # (shared/reference/README.md), given to 4 decimals.
    assert jets.discharge_coefficient(Re, 2.0) == pytest.approx(expected, abs=6e-5)


def test_cdu_forms_at_viper_l_over_d():
    # Hand calculation, l/d = 0.05/0.002 = 25 (Table 5.2):
    # original 0.827 - 0.0085*25 = 0.6145; thesis print 0.827 - 0.085*5 = 0.402.
    assert jets.cdu_lichtarowicz(25.0) == pytest.approx(0.6145, abs=1e-12)
    assert jets.cdu_thesis(25.0) == pytest.approx(0.402, abs=1e-12)


def test_discharge_coefficient_tends_to_cdu_at_high_reynolds():
    # With Re_h -> infinity the 20/Re term vanishes and the log term decays as 1/log^2
    # (5e-5 of 1/C_d at Re 1e12), so C_d -> C_du.
    assert jets.discharge_coefficient(1e12, 5.0) == pytest.approx(float(jets.cdu_lichtarowicz(5.0)), rel=1e-4)
    assert jets.discharge_coefficient(1e30, 5.0) == pytest.approx(float(jets.cdu_lichtarowicz(5.0)), rel=2e-5)


def test_discharge_coefficient_array_and_symbolic():
    Re = np.array([10.0, 100.0, 1000.0, 1e4])
    cd = jets.discharge_coefficient(Re, 2.0)
    assert cd.shape == (4,)
    assert np.all(np.diff(cd) > 0)  # C_d rises with Re over the fitted range
    _symbolic_agrees(jets.discharge_coefficient, Re_h=2345.0, l_over_d=7.0)


# --- flow ------------------------------------------------------------------------------

def test_hydraulic_reynolds_hand_calculation():
    # d = 2 mm, dP = 4 bar, rho = 800, mu = 0.008: v = sqrt(2*4e5/800) = 31.623 m/s,
    # Re = 0.002*31.623*800/0.008 = 6324.6.
    assert jets.hydraulic_reynolds(4e5, 800.0, 0.008, 0.002) == pytest.approx(6324.555, rel=1e-6)


def test_jet_volume_flow_hand_calculation():
    # Same case: Re_h = 6324.555, l/d = 25: 1/C_d = 1/0.6145 + 20/6324.555*57.25
    # - 0.125/(1 + 7.5 log10(0.94868)^2) = 1.627339 + 0.181040 - 0.124511 = 1.683868,
    # C_d = 0.593871; Q = C_d * pi/4 * 0.002^2 * 31.6228 = 5.8999e-5 m3/s.
    Q = jets.jet_volume_flow(4e5, 800.0, 0.008)
    assert Q == pytest.approx(5.8999e-5, rel=1e-4)
    # The velocity-of-approach factor 1/sqrt(1 - m^2): m = 0.5 raises the flow by 1/sqrt(0.75).
    assert jets.jet_volume_flow(4e5, 800.0, 0.008, area_ratio=0.5) / Q == pytest.approx(1 / math.sqrt(0.75))
    _symbolic_agrees(jets.jet_volume_flow, dP=3e5, rho=820.0, mu=0.02)


def test_jet_opening_factor():
    # 2.7 bar absolute opening pressure (thesis Sec. 5.2); smooth step of 5 kPa width.
    assert jets.jet_opening_factor(2.7e5) == pytest.approx(0.5)
    assert jets.jet_opening_factor(5.0e5) == pytest.approx(1.0, abs=1e-12)
    assert jets.jet_opening_factor(2.0e5) == pytest.approx(0.0, abs=1e-12)
    # Sharper valve with a smaller width: 5 kPa above the opening it is nearly open.
    assert jets.jet_opening_factor(2.75e5, width=1e3) > 0.9999
    _symbolic_agrees(jets.jet_opening_factor, P_gallery_abs=2.71e5)


def test_easter_heat_transfer_coefficient_hand_calculation():
    # Table 5.4 constants; k = 0.13, d = 2 mm, z = 50 mm (z/d = 25), Re = 1000, Pr = 100:
    # Nu = 0.028 * 25^-0.034 * 1000^0.652 * 100^0.4 = 0.025097*90.365*6.3096 = 14.310;
    # h = 0.13/0.002 * Nu = 930.1 W/m2K.
    nu = jets.nusselt_easter(1000.0, 100.0, 25.0)
    assert nu == pytest.approx(0.028 * 25 ** -0.034 * 1000 ** 0.652 * 100 ** 0.4, rel=1e-12)
    assert nu == pytest.approx(14.310, rel=1e-3)
    assert jets.h_easter(0.13, 0.002, 0.05, 1000.0, 100.0) == pytest.approx(930.1, rel=1e-3)
    _symbolic_agrees(jets.h_easter, k=0.13, d_o=0.002, z=0.05, Re_o=1500.0, Pr_o=80.0)


def test_jet_velocity_and_reynolds():
    # 1e-5 m3/s through 2 mm: v = 1e-5/(pi*1e-6) = 3.1831 m/s; Re = 800*3.1831*0.002/0.01 = 509.3.
    v = jets.jet_velocity(1e-5)
    assert v == pytest.approx(3.18310, rel=1e-5)
    assert jets.jet_reynolds(800.0, v, 0.01) == pytest.approx(509.30, rel=1e-4)


# --- thesis Sec. 5.4 statements --------------------------------------------------------

def _block_flows(T, N, C_du=None):
    """Volume flows [m3/s]: 4 jets, 5 mains, 4 big ends at 4 bar gauge."""
    mu, rho = oil.vogel(T), oil.density(T)
    q_jets = 4 * jets.jet_volume_flow(DP_GALLERY, rho, mu, C_du=C_du)
    q_mains = 5 * bearings.main_bearing_flow(N, DP_GALLERY, mu)
    q_big_ends = 4 * bearings.mian_big_end_flow(DP_GALLERY, mu, **BIG_END)
    return q_jets, q_mains, q_big_ends


def jet_share(T, N, C_du=None):
    q_jets, q_mains, q_big_ends = _block_flows(T, N, C_du)
    return float(q_jets / (q_jets + q_mains + q_big_ends))


@pytest.mark.parametrize("N", [1000, 2000, 3000, 4000])
def test_thesis_jet_share_fully_warm_up_to_4000rpm(N):
    # Thesis Sec. 5.4: jets take 76-83 % of the non-head block flow at fully warm oil and
    # 4 bar across engine speed. Measured: 80.7, 79.1, 77.5, 76.1 % at 1000-4000 rev/min.
    assert 0.76 <= jet_share(T_FULLY_WARM, N) <= 0.83


@pytest.mark.xfail(strict=True, reason="not reproduced: fully warm share 74.6 % at 5000 and 71.9 % at "
                   "7000 rev/min (thesis >= 76 %). Our jets carry 40x the 1000 rev/min hydrodynamic "
                   "main-bearing flow (Eq. 5.2, Table 5.1, C 30 um); the thesis's 76-83 % band needs "
                   "45-59x, and with the cold statements a jet flow 2.7-3.6x larger at fully warm than at "
                   "30 degC, which Eq. 5.7-5.10 give only at Re_h 1000-1900 (ours 5443, ratio 1.84)")
def test_thesis_jet_share_fully_warm_7000rpm():
    assert jet_share(T_FULLY_WARM, 7000) >= 0.76


def test_thesis_jet_share_30C_500rpm():
    # Thesis Sec. 5.4: "at 30 degC ... 91 % of block oil flow when the engine speed is
    # 500 RPM". Measured 92.8 %; "about" taken as +-2 percentage points.
    assert jet_share(T_30C, 500) == pytest.approx(0.91, abs=0.02)


@pytest.mark.xfail(strict=True, reason="not reproduced: 72.5 % at 30 degC, 7000 rev/min against the "
                   "thesis's 67 %. Our cold jet flow is too large relative to the bearings: J(90 degC)/"
                   "J(30 degC) is 1.84 at Re_h 5443, the thesis's four shares need 2.7-3.6 (Re_h "
                   "1000-1900). The printed C_du (Eq. 5.9) gives 67.3 % here but 63-75 % fully warm")
def test_thesis_jet_share_30C_7000rpm():
    assert jet_share(T_30C, 7000) == pytest.approx(0.67, abs=0.02)


def test_jet_flow_independent_of_speed_and_share_falls_with_speed():
    # Sec. 5.4: "Piston cooling jet flow rate is independent of engine speed"; the bearing
    # flow grows with speed (hydrodynamic term), so the share falls.
    q1 = _block_flows(T_FULLY_WARM, 1000)[0]
    q7 = _block_flows(T_FULLY_WARM, 7000)[0]
    assert q1 == q7
    shares = [jet_share(T_FULLY_WARM, N) for N in (1000, 3000, 5000, 7000)]
    assert all(a > b for a, b in zip(shares, shares[1:]))


def test_cdu_form_choice_thesis_print_misses_fully_warm_share():
    # The default C_du is the cited source's form (jets.cdu_lichtarowicz); the printed
    # Eq. 5.9 (0.402 at l/d = 25) would also contradict the fully warm statement: 73.6 %
    # already at 1000 rev/min, outside the thesis's 76-83 %.
    assert jet_share(T_FULLY_WARM, 1000, C_du=jets.cdu_thesis(25.0)) < 0.76
    assert 0.76 <= jet_share(T_FULLY_WARM, 1000) <= 0.83


def _re_h_fully_warm():
    return float(jets.hydraulic_reynolds(DP_GALLERY, oil.density(T_FULLY_WARM), oil.vogel(T_FULLY_WARM)))


def test_thesis_jet_flow_below_turbulent_threshold_fully_warm():
    # Sec. 5.4: at 4 bar and fully warm 5W-30 the jets stay below the Re_h 20000 above which
    # C_du (Eq. 5.9) applies, so Eq. 5.10 is the relation used. Measured at 90 degC, 4 bar:
    # Re_h = 5443 (mu 9.31 mPa s, rho 802 kg/m3), a factor 3.7 below 20000.
    assert _re_h_fully_warm() < 2e4 / 3


@pytest.mark.xfail(strict=True, reason="not reproduced: Re_h at 90 degC, 4 bar, d_o 2 mm (Table 5.2), "
                   "Ford 913c Vogel is 5443, 2.7x the thesis's 'region of 2000'; no reading of Eq. 5.8 "
                   "in the text gives 2000 (d_o 1.4 mm: 3810, Walther 5W-30: 4989, 100 degC: 6769)")
def test_thesis_jet_reynolds_in_the_region_of_2000_fully_warm():
    # Sec. 5.4: "Reynolds numbers more in the region of 2000", and at 4 bar the viscosity
    # "would have to be an order of magnitude lower" than fully warm 5W-30 to reach 20000.
    # "In the region of" taken as within a factor 1.5 of 2000.
    assert 2000 / 1.5 <= _re_h_fully_warm() <= 2000 * 1.5


def _implied_by_thesis_shares(n_lo, n_hi):
    """Flow ratios fixed by the Sec. 5.4 shares alone, for a reading of the 76-83 % band.

    Returns (J_fw/J_30, P_fw/P_30, h/J_fw [min/rev]): jet flow and pressure-driven bearing
    flow at fully warm over those at 30 degC, and the hydrodynamic flow per rev/min over
    the fully warm jet flow. Structure used (Eq. 5.2-5.10): block flow = J(T) + P(T) + h N,
    h the hydrodynamic flow per rev/min of the mains (viscosity-independent, eps fixed), so
    (block - J)/J = P/J + (h/J) N is linear in N at each temperature. The band ends
    83 % and 76 % are read at n_lo and n_hi (Figure 5.8 is missing from the text); the cold
    statements are at 500 and 7000 rev/min.
    """
    hw = ((1 / 0.76 - 1) - (1 / 0.83 - 1)) / (n_hi - n_lo)
    pw = (1 / 0.83 - 1) - hw * n_lo
    hc = ((1 / 0.67 - 1) - (1 / 0.91 - 1)) / (7000 - 500)
    pc = (1 / 0.91 - 1) - hc * 500
    j_ratio = hc / hw  # h cancels: (h/J_30) / (h/J_fw)
    return j_ratio, pw / pc * j_ratio, hw


@pytest.mark.parametrize("n_lo, n_hi", [(500, 7000), (1000, 7000), (500, 6000), (1000, 6000)])
def test_thesis_share_statements_imply_reynolds_of_order_2000(n_lo, n_hi):
    # The shares and the Re_h statement of Sec. 5.4 agree with each other; our Eq. 5.8 input
    # does not (see the module docstring).
    j_ratio, p_ratio, h_per_jet = _implied_by_thesis_shares(n_lo, n_hi)
    # Algebra above: J ratio 3.55 / 3.27 / 3.00 / 2.73, P ratio 10.2 / 8.9 / 8.5 / 7.3 for
    # the four readings. The Ford 913c viscosity ratio 30/90 degC is 7.21 (Vogel, Table 4.4),
    # so P ~ 1/mu fits the (1000, 6000) reading and needs a hotter "fully warm" otherwise.
    assert 2.7 <= j_ratio <= 3.6
    assert 7.2 <= p_ratio <= 10.2
    # Re_h at fully warm for which Eq. 5.7-5.10 (Table 5.2, l/d 25, 4 bar) give that jet
    # ratio, with the real 90/30 degC ratio of sqrt(2 dP/rho)/nu.
    rho_w, rho_c = float(oil.density(T_FULLY_WARM)), float(oil.density(T_30C))
    re_w = _re_h_fully_warm()
    re_ratio = re_w / float(jets.hydraulic_reynolds(DP_GALLERY, rho_c, oil.vogel(T_30C)))
    v_ratio = math.sqrt(rho_c / rho_w)

    def jet_ratio_at(Re):
        cd_warm = jets.discharge_coefficient(Re, 25.0)
        cd_cold = jets.discharge_coefficient(Re / re_ratio, 25.0)
        return float(cd_warm / cd_cold) * v_ratio

    re_implied = brentq(lambda Re: jet_ratio_at(Re) - j_ratio, 200.0, 2e4)
    # Measured: 1040 / 1258 / 1540 / 1919 -- "in the region of 2000" -- while our Re_h,
    # 5443, gives a jet ratio of 1.84, outside 2.7-3.6.
    assert 1000 <= re_implied <= 2000
    assert jet_ratio_at(re_w) < 2.7 and re_w > 2.5 * re_implied
    # Granting that Re_h, four Table 5.2 jets at 4 bar (C_d 0.37-0.46) would need the
    # hydrodynamic flow of the five mains to be 0.43 / 0.50 / 0.59 / 0.69 of Eq. 5.2 with
    # Table 5.1 and C = 30 um: the second half of the mismatch, on the bearing side.
    q_jets = 4 * float(jets.discharge_coefficient(re_implied, 25.0)) * math.pi / 4 * 0.002 ** 2 \
        * math.sqrt(2 * DP_GALLERY / rho_w)
    h_factor = q_jets * h_per_jet * 1000 / (5 * float(bearings.martin_hydrodynamic_flow(1000.0)))
    assert 0.4 <= h_factor <= 0.7

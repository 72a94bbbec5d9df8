"""Engine friction: Patton-Nitschke-Heywood (PNH) terms, local-temperature and legacy bulk-oil models.

Every term returns a friction mean effective pressure, FMEP [kPa], at the reference
(fully warm) viscosity. The viscosity correction is separate: a term's warm-up value is
``fmep * viscosity_ratio_factor(mu, mu_0, n)`` with the index n and the temperature
that sets mu listed in :data:`FRICTION_TERMS` (the declarative table the compiler
reads). The pumps (Eq. 4.10) scale only their speed terms, so they take the factor as
an argument. Engine speed N is in [rev/min] as in the correlations; geometry is in [m].

Units of the constants (checked against the original PNH model)
----------------------------------------------------------------
Patton, Nitschke and Heywood (SAE 890836) use B, S, D, L in mm, S_p in m/s, N in rpm,
FMEP in kPa. The thesis (Table 4.1, and the nomenclature) restates the constants for
lengths in m, FMEP in kPa; e.g. PNH's 3.03e-4 kPa min/(rev mm) for the main bearings
is 0.303 kPa min/(rev m) and Table 4.1 "Original" gives 0.273 for C_cb and 0.303 for
C_be. Two printing errors were found by this comparison:

- C_ps and C_pr are swapped in Table 4.1. The skirt term C_ps S_p/B needs
  [kPa s] (nomenclature: "C_ps (kPa.s)"): PNH 2.94e2 kPa mm s/m = 0.294 kPa s; the ring
  term C_pr (1 + 500/N)/B^2 needs [kPa m^2]: PNH 4.06e4 kPa mm^2 = 0.0406 kPa m^2. The
  table prints C_ps = 0.0406 -> 0.0438 and C_pr = 0.294 -> 0.318; used here:
  **C_ps = 0.318 kPa s, C_pr = 0.0438 kPa m^2** (revised). Unswapped, the rings alone
  would be 52 kPa at 2000 rpm for the VIPER, 93 % of the 0.56 bar rubbing total.
- C_oh is in PNH's mm units. Table 4.1's "Original" valvetrain constants are exactly
  0.42 x PNH's DOHC direct-acting values (C_ff 0.0559 = 0.42 x 0.133 kPa m,
  C_om 4.49 = 0.42 x 10.7, C_vb 1.025e-7 = 0.42 x 2.44e-7 kPa m^3 min) except C_oh:
  0.210 = 0.42 x 0.5, PNH's value in kPa mm^0.5 min^0.5, not converted to m (which
  divides by 1000^0.5 = 31.6). So C_oh (0.105 revised) is applied with L_v, B, S in
  mm. Applied in m it would be 31.6 times larger (1.9 kPa instead of 0.06 kPa for the
  VIPER at 2000 rpm).

Sources: thesis Eq. 3.27-3.32 (legacy, after Patton et al. [25]), Eq. 4.1-4.10 and
Table 4.1 (local model, after Shayler, Leong et al. [26], [27], [71]); PNH SAE 890836;
Sandoval and Heywood SAE 2003-01-0725 (1 + 500/N, (mu/mu0)^0.5).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from thermograph.physics import _math as m
from thermograph.physics import oil as _oil

# ---------------------------------------------------------------------------
# Constants
# ---------------------------------------------------------------------------

#: Thesis Table 4.1 "Revised" constants (VIPER, University of Nottingham rig), length in m,
#: FMEP in kPa; C_ps/C_pr swapped back to their terms (module docstring). C_vs is the
#: camshaft-seal constant 4.12 kPa of Eq. 4.9. C_oh is in mm units (module docstring).
REVISED = {
    "C_cs": 0.156,      # [kPa m^2]
    "C_cb": 0.388,      # [kPa min/(rev m)]
    "C_td": 0.000172,   # [kPa (min/(rev m))^2]
    "C_ps": 0.318,      # [kPa s]
    "C_pr": 0.0438,     # [kPa m^2]
    "C_be": 0.327,      # [kPa min/(rev m)]
    "C_vs": 4.12,       # [kPa]
    "C_vb": 5.12e-8,    # [kPa m^3 min/rev]
    "C_ff": 0.0279,     # [kPa m]
    "C_oh": 0.105,      # [kPa (mm min/rev)^0.5]
    "C_om": 2.25,       # [kPa]
}

#: Thesis Table 4.1 "Original" column (Leong's constants, used by the legacy model), same units.
ORIGINAL = {
    "C_cs": 0.110,
    "C_cb": 0.273,
    "C_td": 0.000122,
    "C_ps": 0.294,
    "C_pr": 0.0406,
    "C_be": 0.303,
    "C_vs": 4.12,
    "C_vb": 1.025e-7,
    "C_ff": 0.0559,
    "C_oh": 0.210,
    "C_om": 4.49,
}

#: PNH (SAE 890836) constants restated in the same units (mm -> m), DOHC direct-acting
#: valvetrain from pnh_valvetrain_constants.csv (Sandoval 2002 Table 4.2). C_rf in
#: [kPa m min/rev] (0.005 kPa mm min/rev). Gas loading: C_gl = 6.89 kPa, K = 2.38e-2 s/m.
PNH_1989 = {
    "C_cs": 0.122,
    "C_cb": 0.303,
    "C_td": 0.000135,
    "C_ps": 0.294,
    "C_pr": 0.0406,
    "C_be": 0.303,
    "C_vs": 4.12,
    "C_vb": 2.44e-7,
    "C_ff": 0.133,
    "C_rf": 0.005e-3,
    "C_oh": 0.5,
    "C_om": 10.7,
}

#: Thesis Table 4.1 (pump table, Eq. 4.10): alpha [kPa], beta [kPa min/rev],
#: gamma [kPa (min/rev)^2], n [-], and the temperature that sets the viscosity.
PUMPS = {
    "coolant_pump": {"alpha": 1.3, "beta": 0.003, "gamma": 7e-8, "n": 0.0, "temperature": None},
    "oil_pump": {"alpha": 8.0, "beta": 0.004, "gamma": -1e-6, "n": 0.6, "temperature": "sump_oil"},
    "fuel_pump": {"alpha": 1.72, "beta": 0.00069, "gamma": 1.2e-7, "n": 0.5, "temperature": "sump_oil"},
}

#: Fully warm reference temperature of mu_0: 90 degC (thesis Sec. 3.9). [K]
T_REF = _oil.T_REF_FULLY_WARM

_MM = 1e3  # m -> mm


def _piston_speed(N, S):
    # Mean piston speed S_p = 2 S N / 60 [m/s].
    return 2.0 * S * N / 60.0


# ---------------------------------------------------------------------------
# Viscosity correction and cold-start correction
# ---------------------------------------------------------------------------

def viscosity_ratio_factor(mu, mu_0, n):
    """Viscosity correction factor of a friction term.

    Parameters
    ----------
    mu
        Dynamic viscosity of the oil at the term's temperature. [Pa s]
    mu_0
        Dynamic viscosity at the fully warm reference temperature (90 degC). [Pa s]
    n
        Viscosity index of the term (Table in :data:`FRICTION_TERMS`). [-]

    Returns
    -------
    ``(mu/mu_0)^n``. [-]

    Notes
    -----
    Thesis Eq. 4.1 (bulk) and the factors of Eq. 4.5, 4.7, 4.9, 4.10 (local), after
    Shayler et al. [26], [27]. Kinematic viscosities may be used in the ratio (legacy
    model, Walther) if both are kinematic.
    """
    return (mu / mu_0) ** n


def vogel_viscosity_factor(T, n, T_0=T_REF, B=_oil.FORD_913C.B, C=_oil.FORD_913C.C):
    """Viscosity correction factor from temperatures, Vogel oil.

    Parameters
    ----------
    T
        Temperature that sets the term's viscosity. [K]
    n
        Viscosity index. [-]
    T_0
        Fully warm reference temperature. [K]
    B
        Vogel temperature constant. [K]
    C
        Vogel asymptote temperature, absolute. [K]

    Returns
    -------
    ``(mu(T)/mu(T_0))^n = exp(n B (1/(T - C) - 1/(T_0 - C)))``. [-]

    Notes
    -----
    Eq. 4.12 in Eq. 4.1; the pre-factor A cancels. Defaults: Ford 913c (Table 4.4),
    T_0 = 90 degC.
    """
    return m.exp(n * B * (1.0 / (T - C) - 1.0 / (T_0 - C)))


def cold_start_factor(t, T_oil, C_f=0.55, T_scale=35.0, tau=50.0):
    """Cold-start friction correction of the legacy bulk-oil model.

    Parameters
    ----------
    t
        Time since engine start. [s]
    T_oil
        Oil temperature at start. [K]
    C_f
        Amplitude of the initial correction. [-]
    T_scale
        Temperature scale of Eq. 4.4, in degC. [K]
    tau
        Decay time constant. [s]

    Returns
    -------
    Multiplier C_f on the bulk-corrected FMEP (Eq. 4.1). [-]

    Notes
    -----
    Thesis Eq. 4.3-4.4, after Burrows (thesis ref. [72]):
    ``C_f = (C_f0 - 1) exp(-t/tau) + 1``, ``C_f0 = 1 + 0.55 exp(-T_oil/35)``, tau = 50 s.
    Corrections: Eq. 4.3 is printed ``exp(-1/tau)``, a constant; the correction must
    decay with time since start (the thesis: tau "defines the rate of decay"), so the
    exponent is -t/tau. T_oil in Eq. 4.4 is in degC: in K, exp(-293/35) = 2e-4 would make
    the correction vanish for every real start; in degC a 20 degC start gives
    C_f0 = 1.31 and a fully warm (90 degC) start 1.04. The oil temperature at start is
    used (C_f0 is the value at t = 0). Not used by the local-temperature model (Sec. 4.7).
    """
    T_C = T_oil - _oil.T_ZERO_C
    C_f0 = 1.0 + C_f * m.exp(-T_C / T_scale)
    return (C_f0 - 1.0) * m.exp(-t / tau) + 1.0


# ---------------------------------------------------------------------------
# Crankshaft group, Eq. 4.5 (and 3.27)
# ---------------------------------------------------------------------------

def crankshaft_seal_fmep(D_b, B, S, n_c, C_cs=REVISED["C_cs"]):
    """Crankshaft front and rear seal friction (boundary lubrication).

    Parameters
    ----------
    D_b
        Main bearing diameter. [m]
    B
        Bore. [m]
    S
        Stroke. [m]
    n_c
        Number of cylinders. [-]
    C_cs
        Seal constant, Table 4.1 revised (C_bs in the table). [kPa m^2]

    Returns
    -------
    FMEP. [kPa]

    Notes
    -----
    First term of Eq. 4.5 / 3.27, ``C_cs D_b/(B^2 S n_c)``; PNH: 1.22e5 kPa mm^2 =
    0.122 kPa m^2. No viscosity scaling (Leong [71]: seal friction barely depends on
    temperature).
    """
    return C_cs * D_b / (B ** 2 * S * n_c)


def crankshaft_main_bearing_fmep(N, D_b, L_b, n_b, B, S, n_c, C_cb=REVISED["C_cb"]):
    """Main bearing hydrodynamic (film shear) friction at the reference viscosity.

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    D_b
        Main bearing diameter. [m]
    L_b
        Main bearing length. [m]
    n_b
        Number of main bearings. [-]
    B
        Bore. [m]
    S
        Stroke. [m]
    n_c
        Number of cylinders. [-]
    C_cb
        Constant, Table 4.1 revised. [kPa min/(rev m)]

    Returns
    -------
    FMEP at mu_0. [kPa]

    Notes
    -----
    Second term of Eq. 4.5, ``C_cb N D_b^3 L_b n_b/(B^2 S n_c)`` (Petroff, Eq. 4.6);
    scale by ``(mu_b/mu_0)^1`` with mu_b at the main bearing film temperature T_b1.
    PNH: 3.03e-4 kPa min/(rev mm) = 0.303 kPa min/(rev m).
    """
    return C_cb * N * D_b ** 3 * L_b * n_b / (B ** 2 * S * n_c)


def crankshaft_turbulent_dissipation_fmep(N, D_b, n_b, n_c, C_td=REVISED["C_td"]):
    """Turbulent dissipation of the oil pumped through the main bearings.

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    D_b
        Main bearing diameter. [m]
    n_b
        Number of main bearings. [-]
    n_c
        Number of cylinders. [-]
    C_td
        Constant, Table 4.1 revised. [kPa (min/(rev m))^2]

    Returns
    -------
    FMEP. [kPa]

    Notes
    -----
    Third term of Eq. 4.5 / 3.27, ``C_td D_b^2 N^2 n_b/n_c``; PNH 1.35e-10 kPa
    (min/(rev mm))^2 = 1.35e-4 in m. Not viscosity scaled (inertial losses).
    """
    return C_td * D_b ** 2 * N ** 2 * n_b / n_c


# ---------------------------------------------------------------------------
# Reciprocating group, Eq. 4.7 (and 3.28)
# ---------------------------------------------------------------------------

def piston_skirt_fmep(N, B, S, C_ps=REVISED["C_ps"]):
    """Piston skirt friction at the reference viscosity (hydrodynamic).

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    B
        Bore. [m]
    S
        Stroke. [m]
    C_ps
        Constant: Table 4.1's revised value printed against C_pr (swap, see module
        docstring). [kPa s]

    Returns
    -------
    FMEP at mu_0. [kPa]

    Notes
    -----
    First term of Eq. 4.7, ``C_ps S_p/B``, S_p = 2 S N/60 the mean piston speed [m/s];
    scale by ``(mu_r/mu_0)^0.5`` with mu_r at the mid-stroke liner temperature
    (slider bearing, Eq. 4.8). PNH: 2.94e2 kPa mm s/m = 0.294 kPa s.
    """
    return C_ps * _piston_speed(N, S) / B


def piston_ring_fmep(N, B, C_pr=REVISED["C_pr"], N_0=500.0):
    """Piston ring tension friction at the reference viscosity.

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    B
        Bore. [m]
    C_pr
        Constant: Table 4.1's revised value printed against C_ps (swap). [kPa m^2]
    N_0
        Speed of the boundary-friction function ``1 + N_0/N``: 500 in Eq. 4.7 (Sandoval
        and Heywood), 1000 in the legacy Eq. 3.28 (PNH). [rev/min]

    Returns
    -------
    FMEP at mu_0. [kPa]

    Notes
    -----
    Second term of Eq. 4.7, ``C_pr (1 + 500/N)/B^2``; Eq. 3.28 prints it "(1+1000)/N"
    (a typo for 1 + 1000/N, PNH's form). Scaled by ``(mu_r/mu_0)^0.5`` in the local
    model (the thesis treats the rings as hydrodynamic, Sec. 4.2.2). PNH: 4.06e4 kPa
    mm^2 = 0.0406 kPa m^2.
    """
    return C_pr * (1.0 + N_0 / N) / B ** 2


def ring_gas_loading_fmep(N, S, p_i, p_a, r_c, C_gl=6.89, K=2.38e-2):
    """Ring friction from gas pressure loading (legacy model only).

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    S
        Stroke. [m]
    p_i
        Intake manifold pressure. [Pa]
    p_a
        Ambient pressure. [Pa]
    r_c
        Compression ratio. [-]
    C_gl
        Gas loading constant. [kPa]
    K
        Piston speed constant of the exponent. [s/m]

    Returns
    -------
    FMEP. [kPa]

    Notes
    -----
    Third term of Eq. 3.28, ``C_gl (p_i/p_a)(0.088 r_c + 0.182 r_c^(1.33 - K S_p))``.
    The thesis prints K = 0.0283 and no value for C_gl; PNH (SAE 890836) give
    C_gl = 6.89 kPa and K = 2.38e-2 s/m, taken here (0.0283 reads as a digit
    transposition of 0.0238). Removed from the local model (Eq. 4.7; Shayler and Leong
    [26] attribute it to pumping work).
    """
    S_p = _piston_speed(N, S)
    return C_gl * (p_i / p_a) * (0.088 * r_c + 0.182 * r_c ** (1.33 - K * S_p))


def big_end_bearing_fmep(N, D_be, L_be, n_be, B, S, n_c, C_be=REVISED["C_be"]):
    """Big-end (connecting rod) bearing friction at the reference viscosity.

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    D_be
        Big-end bearing diameter. [m]
    L_be
        Big-end bearing length. [m]
    n_be
        Number of big-end bearings. [-]
    B
        Bore. [m]
    S
        Stroke. [m]
    n_c
        Number of cylinders. [-]
    C_be
        Constant: Table 4.1's revised value printed for C_be. [kPa min/(rev m)]

    Returns
    -------
    FMEP at mu_0. [kPa]

    Notes
    -----
    Last term of Eq. 4.7, ``C_be N D^3 L n/(B^2 S n_c)``. The thesis writes it with the
    main-bearing symbols D_b, L_b, n_b; PNH use the rod bearing dimensions, as here.
    Scaled by ``(mu_c/mu_0)^1`` with the main bearing film temperature T_b1.
    PNH: 3.03e-4 kPa min/(rev mm).
    """
    return C_be * N * D_be ** 3 * L_be * n_be / (B ** 2 * S * n_c)


# ---------------------------------------------------------------------------
# Valvetrain group, Eq. 4.9 (and 3.29)
# ---------------------------------------------------------------------------

def camshaft_seal_fmep(C_vs=REVISED["C_vs"]):
    """Camshaft seal friction, the constant of Eq. 4.9.

    Parameters
    ----------
    C_vs
        Constant. [kPa]

    Returns
    -------
    FMEP. [kPa]

    Notes
    -----
    Eq. 4.9 "4.12" (C_vs in Eq. 3.29); PNH's valvetrain constant 4.12 kPa, not scaled
    with geometry or viscosity.
    """
    return C_vs


def cam_bearing_fmep(N, n_cb, B, S, n_c, C_vb=REVISED["C_vb"]):
    """Camshaft bearing friction at the reference viscosity.

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    n_cb
        Number of camshaft bearings (all camshafts). [-]
    B
        Bore. [m]
    S
        Stroke. [m]
    n_c
        Number of cylinders. [-]
    C_vb
        Constant, Table 4.1 revised. [kPa m^3 min/rev]

    Returns
    -------
    FMEP at mu_0. [kPa]

    Notes
    -----
    Second term of Eq. 4.9, ``C_vb N n_b/(B^2 S n_c)``; scaled by ``(mu_v/mu_0)^1``
    with mu_v at the mean of the intake- and exhaust-side head metal temperatures.
    PNH: 244 kPa mm^3 min/rev = 2.44e-7 kPa m^3 min/rev.
    """
    return C_vb * N * n_cb / (B ** 2 * S * n_c)


def flat_follower_fmep(N, n_v, S, n_c, C_ff=REVISED["C_ff"], N_0=500.0):
    """Flat (bucket) follower friction (mixed lubrication).

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    n_v
        Number of valves. [-]
    S
        Stroke. [m]
    n_c
        Number of cylinders. [-]
    C_ff
        Constant, Table 4.1 revised. [kPa m]
    N_0
        Speed of ``1 + N_0/N``: 500 (Eq. 4.9) or 1000 (Eq. 3.29, PNH). [rev/min]

    Returns
    -------
    FMEP. [kPa]

    Notes
    -----
    Third term of Eq. 4.9, ``C_ff (1 + 500/N) n_v/(S n_c)``; not viscosity scaled.
    PNH DOHC direct-acting: 133 kPa mm = 0.133 kPa m (pnh_valvetrain_constants.csv).
    """
    return C_ff * (1.0 + N_0 / N) * n_v / (S * n_c)


def roller_follower_fmep(N, n_v, S, n_c, C_rf=PNH_1989["C_rf"]):
    """Roller follower friction (rolling contact).

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    n_v
        Number of valves. [-]
    S
        Stroke. [m]
    n_c
        Number of cylinders. [-]
    C_rf
        Constant. [kPa m min/rev]

    Returns
    -------
    FMEP. [kPa]

    Notes
    -----
    Eq. 3.29 term ``C_rf N n_v/(S n_c)`` (used instead of the flat follower term for
    roller-follower engines). The thesis gives no revised value; default PNH DOHC
    direct-acting 0.005 kPa mm min/rev = 5e-6 kPa m min/rev (pnh_valvetrain_constants.csv,
    Sandoval 2002 Table 4.2; DOHC finger 0.0227 kPa mm min/rev). Not viscosity scaled.
    """
    return C_rf * N * n_v / (S * n_c)


def oscillating_hydrodynamic_fmep(N, L_v, n_v, B, S, n_c, C_oh=REVISED["C_oh"]):
    """Valvetrain oscillating-element friction, hydrodynamic part, at the reference viscosity.

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    L_v
        Maximum valve lift. [m]
    n_v
        Number of valves. [-]
    B
        Bore. [m]
    S
        Stroke. [m]
    n_c
        Number of cylinders. [-]
    C_oh
        Constant, Table 4.1 revised, in PNH mm units. [kPa (mm min/rev)^0.5]

    Returns
    -------
    FMEP at mu_0. [kPa]

    Notes
    -----
    Fourth term of Eq. 4.9, ``C_oh L_v^1.5 N^0.5 n_v/(B S n_c)``, evaluated with L_v, B,
    S in mm because Table 4.1's C_oh is 0.42 x PNH's mm-unit 0.5 (module docstring);
    the thesis nomenclature claims m units, which would make the term 31.6 x larger
    than the rest of the recalibrated valvetrain implies. Scaled by ``(mu_v/mu_0)^1``.
    """
    return C_oh * (L_v * _MM) ** 1.5 * m.sqrt(N) * n_v / (B * _MM * S * _MM * n_c)


def oscillating_mixed_fmep(N, L_v, n_v, S, n_c, C_om=REVISED["C_om"], N_0=500.0):
    """Valvetrain oscillating-element friction, mixed lubrication part.

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    L_v
        Maximum valve lift. [m]
    n_v
        Number of valves. [-]
    S
        Stroke. [m]
    n_c
        Number of cylinders. [-]
    C_om
        Constant, Table 4.1 revised. [kPa]
    N_0
        Speed of ``1 + N_0/N``: 500 (Eq. 4.9) or 1000 (Eq. 3.29). [rev/min]

    Returns
    -------
    FMEP. [kPa]

    Notes
    -----
    Last term of Eq. 4.9, ``C_om (1 + 500/N) L_v n_v/(S n_c)``; dimensionless length
    ratio, so C_om is the same in mm or m (PNH DOHC direct-acting 10.7 kPa). Not
    viscosity scaled.
    """
    return C_om * (1.0 + N_0 / N) * L_v * n_v / (S * n_c)


# ---------------------------------------------------------------------------
# Ancillary pumps, Eq. 4.10 (Table 4.1 pump table) and legacy Eq. 3.30
# ---------------------------------------------------------------------------

def pump_fmep(N, alpha, beta, gamma, factor=1.0):
    """Crankshaft load of driving an ancillary pump.

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    alpha
        Constant part. [kPa]
    beta
        Linear speed coefficient. [kPa min/rev]
    gamma
        Quadratic speed coefficient. [kPa (min/rev)^2]
    factor
        Viscosity factor ``(mu/mu_0)^n`` applied to the speed terms. [-]

    Returns
    -------
    FMEP. [kPa]

    Notes
    -----
    Thesis Eq. 4.10, ``alpha + (beta N + gamma N^2)(mu/mu_0)^n``, form of Shayler and
    Leong [26]; coefficients in Table 4.1 (pump table, :data:`PUMPS`).
    """
    return alpha + (beta * N + gamma * N ** 2) * factor


def coolant_pump_fmep(N, alpha=1.3, beta=0.003, gamma=7e-8):
    """Coolant pump drive FMEP (no viscosity dependence).

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    alpha
        Constant. [kPa]
    beta
        Linear coefficient. [kPa min/rev]
    gamma
        Quadratic coefficient. [kPa (min/rev)^2]

    Returns
    -------
    FMEP. [kPa]

    Notes
    -----
    Eq. 4.10 with Table 4.1 (pump table); the thesis removes ``(mu/mu_0)^n`` for the
    coolant pump (measured power independent of temperature). 7.58 kPa at 2000 rpm.
    """
    return pump_fmep(N, alpha, beta, gamma, 1.0)


def oil_pump_fmep(N, factor=1.0, alpha=8.0, beta=0.004, gamma=-1e-6):
    """Oil pump drive FMEP.

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    factor
        ``(mu/mu_0)^0.6`` at the bulk (sump) oil temperature. [-]
    alpha
        Constant. [kPa]
    beta
        Linear coefficient. [kPa min/rev]
    gamma
        Quadratic coefficient. [kPa (min/rev)^2]

    Returns
    -------
    FMEP. [kPa]

    Notes
    -----
    Eq. 4.10 with Table 4.1 (pump table), n = 0.6 on bulk oil: 12 kPa at 2000 rpm,
    8 kPa at 4000 rpm fully warm. The negative gamma makes the fitted speed part fall
    beyond 2000 rpm and turn negative beyond -beta/gamma = 4000 rpm, outside the
    tested range; a pump does not give the crankshaft work, so thermograph holds the
    speed part at zero there (the pump draws alpha; the viscosity factor of a cold
    start would otherwise multiply a negative part, -64 kPa at 6500 rpm and 20 degC).
    """
    return alpha + m.maximum(beta * N + gamma * N ** 2, 0.0) * factor


def fuel_pump_fmep(N, factor=1.0, alpha=1.72, beta=0.00069, gamma=1.2e-7):
    """High-pressure fuel pump drive FMEP.

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    factor
        ``(mu/mu_0)^0.5`` at the bulk (sump) oil temperature. [-]
    alpha
        Constant. [kPa]
    beta
        Linear coefficient. [kPa min/rev]
    gamma
        Quadratic coefficient. [kPa (min/rev)^2]

    Returns
    -------
    FMEP. [kPa]

    Notes
    -----
    Eq. 4.10 with Table 4.1 (pump table), n = 0.5 on bulk oil (the cam-driven pump is
    oil lubricated).
    """
    return pump_fmep(N, alpha, beta, gamma, factor)


def auxiliary_pnh_fmep(N, a=6.23, b=5.22e-3, c=-1.79e-7):
    """Legacy auxiliary FMEP (oil and coolant pumps, non-charging alternator).

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    a
        Constant. [kPa]
    b
        Linear coefficient. [kPa min/rev]
    c
        Quadratic coefficient. [kPa (min/rev)^2]

    Returns
    -------
    FMEP. [kPa]

    Notes
    -----
    Thesis Eq. 3.30 after PNH: ``6.23 + 5.22e-3 N - 1.79e-7 N^2``. The thesis prints
    5.22e-5; PNH's value is 5.22e-3 (with 5.22e-5 the pump load would fall with speed
    to 0.1 kPa at 6000 rpm). 15.95 kPa at 2000 rpm.
    """
    return a + b * N + c * N ** 2


# ---------------------------------------------------------------------------
# Group sums (local model) and the declarative table
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class PNHGeometry:
    """Engine geometry for the PNH terms, SI units.

    Attributes
    ----------
    B
        Bore. [m]
    S
        Stroke. [m]
    n_c
        Number of cylinders. [-]
    D_b, L_b, n_b
        Main bearing diameter [m], length [m], count [-].
    D_be, L_be, n_be
        Big-end bearing diameter [m], length [m], count [-].
    n_cb
        Number of camshaft bearings. [-]
    n_v
        Number of valves. [-]
    L_v
        Maximum valve lift. [m]
    r_c
        Compression ratio (legacy gas-loading term). [-]
    """

    B: float
    S: float
    n_c: int
    D_b: float
    L_b: float
    n_b: int
    D_be: float
    L_be: float
    n_be: int
    n_cb: int
    n_v: int
    L_v: float
    r_c: float = 10.0


@dataclass(frozen=True)
class FrictionTerm:
    """One row of the friction term table.

    Attributes
    ----------
    name
        Term name (the FMEP column ``FMEP:<name>``).
    group
        ``crankshaft``, ``reciprocating``, ``valvetrain`` or ``auxiliary``.
    regime
        Lubrication regime assumed by the thesis: ``hydrodynamic``, ``mixed``,
        ``boundary``, ``turbulent`` (inertial), ``rolling`` or ``drive`` (pump load).
    n
        Viscosity index of ``(mu/mu_0)^n``; 0 means no viscosity dependence.
    temperature
        What sets the viscosity: ``bearing_film`` (main bearing film T_b1),
        ``liner_mid`` (mid-stroke liner metal), ``head_mean`` (mean of intake- and
        exhaust-side head metal), ``sump_oil`` (bulk oil), or None.
    function
        The FMEP function [kPa] at mu_0.
    arguments
        Its geometric/operating argument names (PNHGeometry fields and ``N``).
    scaling
        ``whole``: multiply the function's result by the factor; ``argument``: pass the
        factor as the function's ``factor`` argument (pumps, Eq. 4.10).
    equation
        Thesis equation.
    """

    name: str
    group: str
    regime: str
    n: float
    temperature: str | None
    function: Callable
    arguments: tuple[str, ...]
    scaling: str = "whole"
    equation: str = ""
    constants: dict = field(default_factory=dict)


#: Local-temperature friction model (thesis Ch. 4): one row per term. Flat followers
#: (VIPER); use ``roller_follower`` in place of ``flat_follower`` for roller engines.
FRICTION_TERMS: tuple[FrictionTerm, ...] = (
    FrictionTerm("crank_seals", "crankshaft", "boundary", 0.0, None, crankshaft_seal_fmep,
                 ("D_b", "B", "S", "n_c"), equation="4.5"),
    FrictionTerm("main_bearings", "crankshaft", "hydrodynamic", 1.0, "bearing_film", crankshaft_main_bearing_fmep,
                 ("N", "D_b", "L_b", "n_b", "B", "S", "n_c"), equation="4.5"),
    FrictionTerm("turbulent_dissipation", "crankshaft", "turbulent", 0.0, None, crankshaft_turbulent_dissipation_fmep,
                 ("N", "D_b", "n_b", "n_c"), equation="4.5"),
    FrictionTerm("piston_skirt", "reciprocating", "hydrodynamic", 0.5, "liner_mid", piston_skirt_fmep,
                 ("N", "B", "S"), equation="4.7"),
    FrictionTerm("piston_rings", "reciprocating", "hydrodynamic", 0.5, "liner_mid", piston_ring_fmep,
                 ("N", "B"), equation="4.7"),
    FrictionTerm("big_ends", "reciprocating", "hydrodynamic", 1.0, "bearing_film", big_end_bearing_fmep,
                 ("N", "D_be", "L_be", "n_be", "B", "S", "n_c"), equation="4.7"),
    FrictionTerm("cam_seals", "valvetrain", "boundary", 0.0, None, camshaft_seal_fmep, (), equation="4.9"),
    FrictionTerm("cam_bearings", "valvetrain", "hydrodynamic", 1.0, "head_mean", cam_bearing_fmep,
                 ("N", "n_cb", "B", "S", "n_c"), equation="4.9"),
    FrictionTerm("flat_follower", "valvetrain", "mixed", 0.0, None, flat_follower_fmep,
                 ("N", "n_v", "S", "n_c"), equation="4.9"),
    FrictionTerm("oscillating_hydrodynamic", "valvetrain", "hydrodynamic", 1.0, "head_mean",
                 oscillating_hydrodynamic_fmep, ("N", "L_v", "n_v", "B", "S", "n_c"), equation="4.9"),
    FrictionTerm("oscillating_mixed", "valvetrain", "mixed", 0.0, None, oscillating_mixed_fmep,
                 ("N", "L_v", "n_v", "S", "n_c"), equation="4.9"),
    FrictionTerm("coolant_pump", "auxiliary", "drive", 0.0, None, coolant_pump_fmep, ("N",), equation="4.10"),
    FrictionTerm("oil_pump", "auxiliary", "drive", 0.6, "sump_oil", oil_pump_fmep, ("N",),
                 scaling="argument", equation="4.10"),
    FrictionTerm("fuel_pump", "auxiliary", "drive", 0.5, "sump_oil", fuel_pump_fmep, ("N",),
                 scaling="argument", equation="4.10"),
)

#: Alternative valvetrain row for roller-follower engines (replaces ``flat_follower``).
ROLLER_FOLLOWER_TERM = FrictionTerm("roller_follower", "valvetrain", "rolling", 0.0, None, roller_follower_fmep,
                                    ("N", "n_v", "S", "n_c"), equation="3.29")

GROUPS = ("crankshaft", "reciprocating", "valvetrain", "auxiliary")


def term_fmep(term: FrictionTerm, N, geometry: PNHGeometry, factor=1.0):
    """FMEP of one table row with its viscosity factor applied.

    Parameters
    ----------
    term
        A row of :data:`FRICTION_TERMS`.
    N
        Engine speed. [rev/min]
    geometry
        Engine geometry.
    factor
        ``(mu/mu_0)^n`` for this term (ignored when ``term.n == 0``). [-]

    Returns
    -------
    FMEP. [kPa]
    """
    values = {"N": N, **{k: getattr(geometry, k) for k in geometry.__dataclass_fields__}}
    args = [values[a] for a in term.arguments]
    if term.n == 0:
        return term.function(*args)
    if term.scaling == "argument":
        return term.function(*args, factor=factor)
    return term.function(*args) * factor


def local_fmep_breakdown(N, geometry: PNHGeometry, T=None, terms: tuple = FRICTION_TERMS, T_0=T_REF,
                         B_vogel=_oil.FORD_913C.B, C_vogel=_oil.FORD_913C.C):
    """All terms and group sums of the local-temperature model.

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    geometry
        Engine geometry.
    T
        Mapping from temperature key (``bearing_film``, ``liner_mid``, ``head_mean``,
        ``sump_oil``) to temperature [K]; missing keys are taken fully warm (T_0).
    terms
        The term table.
    T_0
        Fully warm reference temperature. [K]
    B_vogel, C_vogel
        Vogel constants of the oil [K] (A cancels in the ratio).

    Returns
    -------
    dict
        FMEP [kPa] by term name, by group, plus ``rubbing`` (crankshaft +
        reciprocating + valvetrain) and ``total``.
    """
    T = dict(T or {})
    out = {}
    for term in terms:
        factor = 1.0
        if term.n != 0:
            T_term = T.get(term.temperature, T_0)
            factor = vogel_viscosity_factor(T_term, term.n, T_0, B_vogel, C_vogel)
        out[term.name] = term_fmep(term, N, geometry, factor)
    for g in GROUPS:
        out[g] = sum(out[t.name] for t in terms if t.group == g)
    out["rubbing"] = out["crankshaft"] + out["reciprocating"] + out["valvetrain"]
    out["total"] = out["rubbing"] + out["auxiliary"]
    return out


# ---------------------------------------------------------------------------
# Legacy bulk-oil model, Eq. 3.27-3.32 (+ cold start, Eq. 4.3-4.4)
# ---------------------------------------------------------------------------

def legacy_fmep_breakdown(N, geometry: PNHGeometry, T_oil, p_i, p_a, t=None, T_oil_start=None,
                          constants: dict = ORIGINAL, follower: str = "flat", n=0.24, T_0=T_REF,
                          W1=_oil.SAE_5W30_WALTHER.W1, W2=_oil.SAE_5W30_WALTHER.W2):
    """Legacy PROMETS friction: PNH terms at fully warm, scaled by bulk oil viscosity.

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    geometry
        Engine geometry.
    T_oil
        Bulk (sump) oil temperature. [K]
    p_i
        Intake manifold pressure (gas-loading term). [Pa]
    p_a
        Ambient pressure. [Pa]
    t
        Time since start for the cold-start correction, or None to omit it. [s]
    T_oil_start
        Oil temperature at start for Eq. 4.4 (defaults to T_oil). [K]
    constants
        C constants (default Table 4.1 "Original"; ``C_rf`` from PNH if absent).
    follower
        ``"flat"`` or ``"roller"``: which follower term of Eq. 3.29 is used.
    n
        Bulk viscosity index, 0.24 (Eq. 3.32). [-]
    T_0
        Fully warm reference temperature, 90 degC. [K]
    W1, W2
        Walther constants of the oil (Eq. 4.11, Table 4.3; default 5W-30). [-]

    Returns
    -------
    dict
        Fully warm FMEP [kPa] of each term, the groups, ``fully_warm`` (Eq. 3.31),
        ``factor`` (viscosity x cold start) and ``total`` (Eq. 3.32 x C_f).

    Notes
    -----
    Eq. 3.27-3.31 with ``1 + 1000/N`` and the gas-loading term (PNH form), auxiliary
    Eq. 3.30 (corrected to PNH's 5.22e-3), Eq. 3.32 ``FMEP_wu = FMEP_fw (mu/mu_0)^0.24``
    applied to the whole total with the Walther (kinematic) viscosity of the bulk oil
    (Sec. 3.9: PROMETS used Eq. 4.11); the kinematic ratio differs from the dynamic one
    by the density ratio (< 3 % between 40 and 90 degC, < 1 % after the 0.24 power).
    Optional cold-start correction C_f (Eq. 4.3-4.4) multiplies the result (Sec. 4.1).
    """
    c = {**PNH_1989, **constants}
    g = geometry
    out = {
        "crank_seals": crankshaft_seal_fmep(g.D_b, g.B, g.S, g.n_c, c["C_cs"]),
        "main_bearings": crankshaft_main_bearing_fmep(N, g.D_b, g.L_b, g.n_b, g.B, g.S, g.n_c, c["C_cb"]),
        "turbulent_dissipation": crankshaft_turbulent_dissipation_fmep(N, g.D_b, g.n_b, g.n_c, c["C_td"]),
        "piston_skirt": piston_skirt_fmep(N, g.B, g.S, c["C_ps"]),
        "piston_rings": piston_ring_fmep(N, g.B, c["C_pr"], N_0=1000.0),
        "ring_gas_loading": ring_gas_loading_fmep(N, g.S, p_i, p_a, g.r_c),
        "big_ends": big_end_bearing_fmep(N, g.D_be, g.L_be, g.n_be, g.B, g.S, g.n_c, c["C_be"]),
        "cam_seals": camshaft_seal_fmep(c["C_vs"]),
        "cam_bearings": cam_bearing_fmep(N, g.n_cb, g.B, g.S, g.n_c, c["C_vb"]),
        "oscillating_hydrodynamic": oscillating_hydrodynamic_fmep(N, g.L_v, g.n_v, g.B, g.S, g.n_c, c["C_oh"]),
        "oscillating_mixed": oscillating_mixed_fmep(N, g.L_v, g.n_v, g.S, g.n_c, c["C_om"], N_0=1000.0),
        "auxiliary": auxiliary_pnh_fmep(N),
    }
    if follower == "roller":
        out["roller_follower"] = roller_follower_fmep(N, g.n_v, g.S, g.n_c, c["C_rf"])
    else:
        out["flat_follower"] = flat_follower_fmep(N, g.n_v, g.S, g.n_c, c["C_ff"], N_0=1000.0)
    out["crankshaft"] = out["crank_seals"] + out["main_bearings"] + out["turbulent_dissipation"]
    out["reciprocating"] = out["piston_skirt"] + out["piston_rings"] + out["ring_gas_loading"] + out["big_ends"]
    out["valvetrain"] = (out["cam_seals"] + out["cam_bearings"] + out.get("flat_follower", 0.0)
                         + out.get("roller_follower", 0.0) + out["oscillating_hydrodynamic"]
                         + out["oscillating_mixed"])
    out["fully_warm"] = out["crankshaft"] + out["reciprocating"] + out["valvetrain"] + out["auxiliary"]
    factor = viscosity_ratio_factor(_oil.walther(T_oil, W1, W2), _oil.walther(T_0, W1, W2), n)
    if t is not None:
        factor = factor * cold_start_factor(t, T_oil if T_oil_start is None else T_oil_start)
    out["factor"] = factor
    out["total"] = out["fully_warm"] * factor
    return out

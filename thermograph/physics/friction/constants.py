"""The friction constants: thesis Table 4.1 (revised and original), PNH 1989, the pump table (Eq. 4.10).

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
"""

from __future__ import annotations

from thermograph.physics import oil as _oil

#: Thesis Table 4.1 "Revised" constants (VIPER, University of Nottingham rig), length in m,
#: FMEP in kPa; C_ps/C_pr swapped back to their terms (this module's docstring). C_vs is the
#: camshaft-seal constant 4.12 kPa of Eq. 4.9. C_oh is in mm units (this module's docstring).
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

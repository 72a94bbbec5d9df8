"""Valvetrain group: camshaft seals and bearings, flat and roller followers, the oscillating hydrodynamic
and mixed terms (thesis Eq. 4.9, legacy 3.29).

FMEP [kPa] at the reference viscosity; N [rev/min], lengths [m]; C_oh is in PNH's mm units
(:mod:`~thermograph.physics.friction.constants`).
"""

from __future__ import annotations

from thermograph.physics import _math as m
from thermograph.physics.friction.constants import _MM, PNH_1989, REVISED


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
    S in mm because Table 4.1's C_oh is 0.42 x PNH's mm-unit 0.5 (:mod:`~thermograph.physics.friction.constants`);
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

"""Reciprocating group: piston skirt, rings, ring gas loading, big-end bearings (thesis Eq. 4.7, legacy 3.28).

FMEP [kPa] at the reference viscosity; N [rev/min], lengths [m]."""

from __future__ import annotations

from thermograph.physics.friction.constants import REVISED, _piston_speed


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
        Constant: Table 4.1's revised value printed against C_pr (the swap:
        :mod:`~thermograph.physics.friction.constants`). [kPa s]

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

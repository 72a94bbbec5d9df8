"""Crankshaft group: front and rear seals, main bearings, turbulent dissipation (thesis Eq. 4.5, legacy 3.27).

FMEP [kPa] at the reference viscosity; N [rev/min], lengths [m]."""

from __future__ import annotations

from thermograph.physics.friction.constants import REVISED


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

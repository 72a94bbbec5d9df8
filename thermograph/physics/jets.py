"""Piston cooling jets: flow through the jet, its opening valve, and jet heat transfer.

Thesis Sec. 5.4 and 5.8 (VIPER oil circuit). Every formula is written over
:mod:`thermograph.physics._math`, so numbers give floats/arrays and sympy symbols give
sympy expressions.

- :func:`hydraulic_reynolds` -- Eq. 5.8, Reynolds number from the pressure drop.
- :func:`cdu_lichtarowicz`, :func:`cdu_thesis` -- Eq. 5.9, upper-limit discharge
  coefficient, in Lichtarowicz et al.'s original form and as printed in the thesis.
- :func:`discharge_coefficient` -- Eq. 5.10 (Lichtarowicz, Duggins and Markland 1965).
- :func:`jet_volume_flow` -- Eq. 5.7, volume flow of one jet.
- :func:`jet_opening_factor` -- the jet valve, open above 2.7 bar absolute gallery
  pressure (thesis Sec. 5.2), as a smooth step.
- :func:`jet_velocity`, :func:`jet_reynolds` -- Eq. 5.12.
- :func:`nusselt_easter`, :func:`h_easter` -- Eq. 5.10/5.11 of Sec. 5.8 (the thesis
  numbers two equations 5.10 and 5.11), Easter et al., Table 5.4 constants.

Pressure convention: every *flow* function takes the pressure difference across the
jet [Pa] (gallery minus crankcase, i.e. the gallery gauge pressure when the crankcase
is at ambient); the *valve* function takes the absolute gallery pressure [Pa].
"""

from __future__ import annotations

from thermograph.physics import _math as m

#: Jet passage length, Table 5.2. [m]
L_JET_TABLE_5_2 = 0.05
#: Jet orifice diameter, Table 5.2. [m]
D_JET_TABLE_5_2 = 0.002
#: Absolute gallery pressure above which the jets open (thesis Sec. 5.2). [Pa]
P_OPEN_ABS_VIPER = 2.7e5
#: Width of the smooth jet opening (a valve opens over a pressure band, not at a
#: point; 5 kPa puts 1 % to 99 % open within +-11.5 kPa of 2.7 bar). [Pa]
P_OPEN_WIDTH = 5.0e3
#: Easter et al. constants, thesis Table 5.4 (nozzle 1.7 mm). [-]
EASTER_W = 0.028
EASTER_X = -0.034
EASTER_Y = 0.652
EASTER_Z = 0.4


def hydraulic_reynolds(dP, rho, mu, d_o=D_JET_TABLE_5_2):
    """Hydraulic Reynolds number of an orifice, from its pressure drop.

    Parameters
    ----------
    dP
        Pressure drop across the orifice. [Pa]
    rho
        Oil density. [kg/m^3]
    mu
        Oil dynamic viscosity. [Pa s]
    d_o
        Orifice diameter. [m]

    Returns
    -------
    Hydraulic Reynolds number ``Re_h``. [-]

    Notes
    -----
    Thesis Eq. 5.8, ``Re_h = (d_o / nu) sqrt(2 dP / rho)`` with ``nu = mu / rho``: the
    Reynolds number of the ideal (Bernoulli) jet velocity, after Lichtarowicz, Duggins
    and Markland (1965, thesis ref. [97]) as used by Mian (ref. [96]). Valid for dP > 0.
    The ideal velocity, not the jet's actual one, is both what the thesis says ("based on
    orifice diameter and pressure drop (as opposed to flow velocity)") and what the
    correlation of :func:`discharge_coefficient` was fitted with (users of it who start
    from the actual flow convert with ``Re_h = Re_actual sqrt(1 - m^2) / C_d``).

    VIPER, Table 5.2 d_o 2 mm, 4 bar, Ford 913c (Vogel) at 90 degC: Re_h = 5443, against
    the thesis's "region of 2000" (Sec. 5.4). The thesis's flow shares imply 1000-1900
    (tests/physics/test_jets.py); no reading of the text reaches that (d_o 1.4 mm, the
    nozzle outlet of Sec. 5.8: 3810; Walther 5W-30: 4989; 100 degC: 6769).
    """
    return d_o * rho / mu * m.sqrt(2.0 * dP / rho)


def cdu_lichtarowicz(l_over_d):
    """Upper-limit (turbulent) discharge coefficient of a long orifice, original form.

    Parameters
    ----------
    l_over_d
        Orifice length over diameter. [-]

    Returns
    -------
    ``C_du``. [-]

    Notes
    -----
    Lichtarowicz, Duggins and Markland (1965), J. Mech. Eng. Sci. 7(2): ``C_du = 0.827 -
    0.0085 l/d``, fitted for 2 <= l/d <= 10; the same form is used by later
    implementations of the correlation (e.g. the long-orifice element of the CalculiX
    fluid networks). The thesis prints Eq. 5.9 as ``0.827 - 0.085 (l/d)^0.5``
    (:func:`cdu_thesis`), read as a transcription slip. This form is the default of
    :func:`discharge_coefficient` because it is the cited source's; it also comes closer
    to the thesis's fully warm jet shares (Sec. 5.4, tests/physics/test_jets.py). The
    VIPER jet has l/d = 25 (Table 5.2), outside the fitted range: extrapolated (C_du =
    0.6145).
    """
    return 0.827 - 0.0085 * l_over_d


def cdu_thesis(l_over_d):
    """Upper-limit discharge coefficient as printed in the thesis, Eq. 5.9.

    Parameters
    ----------
    l_over_d
        Orifice length over diameter. [-]

    Returns
    -------
    ``C_du``. [-]

    Notes
    -----
    Thesis Eq. 5.9, ``C_du = 0.827 - 0.085 (l/d)^0.5`` (0.402 at l/d = 25). This is not the
    form of the cited source (Lichtarowicz et al. 1965: :func:`cdu_lichtarowicz`); kept so
    a user can compare. At l/d = 2 the two differ by 0.10.
    """
    return 0.827 - 0.085 * m.sqrt(l_over_d)


def discharge_coefficient(Re_h, l_over_d, C_du=None):
    """Discharge coefficient of a long orifice below the turbulent limit.

    Parameters
    ----------
    Re_h
        Hydraulic Reynolds number (:func:`hydraulic_reynolds`). [-]
    l_over_d
        Orifice length over diameter. [-]
    C_du
        Upper-limit discharge coefficient [-]; default :func:`cdu_lichtarowicz` of
        ``l_over_d``.

    Returns
    -------
    Discharge coefficient ``C_d``. [-]

    Notes
    -----
    Thesis Eq. 5.10 in the original form of Lichtarowicz, Duggins and Markland (1965)::

        1/C_d = 1/C_du + (20/Re_h)(1 + 2.25 l/d)
                - 0.005 (l/d) / (1 + 7.5 (log10(0.00015 Re_h))^2)

    Correction: the PDF conversion prints the last denominator as ``1.75 (log 0.00015
    Re_h)^2``, which is singular at Re_h = 6667; the source has ``1 + 7.5 (...)^2``.
    Published check values at l/d = 2: Re_h 10 -> 0.0817, 100 -> 0.4284, 1000 -> 0.7446,
    1e4 -> 0.8081. Valid 10 <= Re_h <= 2e4, 2 <= l/d <= 10 (the source's range); the
    thesis uses l/d = 25.
    """
    if C_du is None:
        C_du = cdu_lichtarowicz(l_over_d)
    inv = (1.0 / C_du + 20.0 / Re_h * (1.0 + 2.25 * l_over_d)
           - 0.005 * l_over_d / (1.0 + 7.5 * m.log10(0.00015 * Re_h) ** 2))
    return 1.0 / inv


def jet_volume_flow(dP, rho, mu, d_o=D_JET_TABLE_5_2, l=L_JET_TABLE_5_2, area_ratio=0.0, C_du=None):
    """Volume flow through one piston cooling jet (fully open).

    Parameters
    ----------
    dP
        Pressure drop across the jet, gallery minus crankcase. [Pa]
    rho
        Oil density. [kg/m^3]
    mu
        Oil dynamic viscosity. [Pa s]
    d_o
        Orifice diameter. [m]
    l
        Orifice (jet passage) length. [m]
    area_ratio
        Orifice area over supply-pipe area, ``(d_o/D_pipe)^2``. [-]
    C_du
        Upper-limit discharge coefficient [-]; default :func:`cdu_lichtarowicz`.

    Returns
    -------
    Volume flow rate of one jet. [m^3/s]

    Notes
    -----
    Thesis Eq. 5.7, ``Q = C_d A_o / (1 - m^2)^0.5 sqrt(2 dP / rho)`` after Mian (ref. [96]),
    C_d from Eq. 5.8-5.10. The thesis calls m "the ratio of diameters"; for the usual
    velocity-of-approach factor ``1/sqrt(1 - (d/D)^4)`` m must be the area ratio
    ``(d/D)^2``, which is what ``area_ratio`` is. Default 0: the jets draw from the
    main gallery, much wider than the orifice (the thesis gives no supply diameter).
    Multiply by :func:`jet_opening_factor` for the valve.
    """
    Re_h = hydraulic_reynolds(dP, rho, mu, d_o)
    C_d = discharge_coefficient(Re_h, l / d_o, C_du)
    A_o = m.pi * d_o ** 2 / 4.0
    return C_d * A_o / m.sqrt(1.0 - area_ratio ** 2) * m.sqrt(2.0 * dP / rho)


def jet_opening_factor(P_gallery_abs, P_open=P_OPEN_ABS_VIPER, width=P_OPEN_WIDTH):
    """Fraction open of the piston-cooling-jet valve.

    Parameters
    ----------
    P_gallery_abs
        Absolute main gallery pressure. [Pa]
    P_open
        Opening pressure, absolute; 2.7 bar for VIPER (thesis Sec. 5.2). [Pa]
    width
        Pressure scale of the opening. [Pa]

    Returns
    -------
    Opening factor between 0 (closed) and 1 (open). [-]

    Notes
    -----
    The thesis says only that the jets supply oil when the gallery pressure exceeds 2.7
    bar absolute. A sharp step makes the right-hand side of the ODEs discontinuous, which
    stalls implicit integrators, so the valve is a smooth step
    ``0.5 (1 + tanh((P - P_open) / width))``: 0.5 at P_open, 1 to double precision at 4
    bar absolute.
    As width -> 0 it tends to the sharp step.
    """
    return 0.5 * (1.0 + m.tanh((P_gallery_abs - P_open) / width))


def jet_velocity(Q, d_o=D_JET_TABLE_5_2):
    """Mean outlet velocity of a jet.

    Parameters
    ----------
    Q
        Jet volume flow rate. [m^3/s]
    d_o
        Outlet diameter. [m]

    Returns
    -------
    Mean velocity. [m/s]

    Notes
    -----
    ``v = Q / (pi d_o^2 / 4)``. The thesis (Sec. 5.8) takes the velocity from the Eq. 5.7
    flow and assumes no slowing between the jet outlet and the piston underside at
    mid-stroke.
    """
    return Q / (m.pi * d_o ** 2 / 4.0)


def jet_reynolds(rho, v, mu, d_o=D_JET_TABLE_5_2):
    """Jet Reynolds number at the outlet.

    Parameters
    ----------
    rho
        Oil density. [kg/m^3]
    v
        Jet velocity (:func:`jet_velocity`). [m/s]
    mu
        Oil dynamic viscosity. [Pa s]
    d_o
        Outlet diameter. [m]

    Returns
    -------
    ``Re_o``. [-]

    Notes
    -----
    Thesis Eq. 5.12, ``Re_o = rho_o v_o d_o / mu_o``.
    """
    return rho * v * d_o / mu


def nusselt_easter(Re_o, Pr_o, z_over_d, W=EASTER_W, X=EASTER_X, Y=EASTER_Y, Z=EASTER_Z):
    """Average Nusselt number of an oil jet impinging on the piston underside.

    Parameters
    ----------
    Re_o
        Jet Reynolds number (:func:`jet_reynolds`). [-]
    Pr_o
        Oil Prandtl number. [-]
    z_over_d
        Jet-to-piston distance over outlet diameter. [-]
    W, X, Y, Z
        Correlation constants, Table 5.4. [-]

    Returns
    -------
    ``Nu_avg = h_avg d_o / k``. [-]

    Notes
    -----
    Thesis Sec. 5.8 (first "Eq. 5.10"), ``Nu = W (z/d_o)^X Re_o^Y Pr_o^Z``, Easter et al.
    (thesis ref. [100]), constants of Table 5.4 (W 0.028, X -0.034, Y 0.652, Z 0.4) fitted
    for a 1.7 mm nozzle; the VIPER nozzle is 1.4 mm, for which the thesis expects a
    slight under-prediction.
    """
    return W * z_over_d ** X * Re_o ** Y * Pr_o ** Z


def h_easter(k, d_o, z, Re_o, Pr_o, W=EASTER_W, X=EASTER_X, Y=EASTER_Y, Z=EASTER_Z):
    """Average heat transfer coefficient between a cooling jet and the piston underside.

    Parameters
    ----------
    k
        Oil thermal conductivity. [W/(m K)]
    d_o
        Jet outlet diameter. [m]
    z
        Distance from the jet outlet to the piston underside (mid-stroke). [m]
    Re_o
        Jet Reynolds number. [-]
    Pr_o
        Oil Prandtl number. [-]
    W, X, Y, Z
        Correlation constants, Table 5.4. [-]

    Returns
    -------
    ``h_avg``. [W/(m^2 K)]

    Notes
    -----
    Thesis Eq. 5.11, ``h = (k / d_o) W (z/d_o)^X Re_o^Y Pr_o^Z`` (Easter et al.).
    """
    return k / d_o * nusselt_easter(Re_o, Pr_o, z / d_o, W, X, Y, Z)

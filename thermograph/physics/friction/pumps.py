"""Ancillary pumps: the coolant, oil and fuel pumps' FMEP (thesis Eq. 4.10, Table 4.1 pump table) and the
legacy auxiliary term (Eq. 3.30).

FMEP [kPa]; N [rev/min].
"""

from __future__ import annotations

from thermograph.physics import _math as m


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
    Leong [26]; coefficients in Table 4.1 (pump table,
    :data:`~thermograph.physics.friction.constants.PUMPS`).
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

"""Viscosity and cold-start corrections of a friction term (thesis Eq. 4.1-4.4, 3.32).

Lengths [m], temperatures [K]; each factor multiplies a term's fully warm FMEP."""

from __future__ import annotations

from thermograph.physics import _math as m
from thermograph.physics import oil as _oil
from thermograph.physics.friction.constants import T_REF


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

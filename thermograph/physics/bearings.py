"""Crankshaft bearings: oil flow through the mains and big ends, and the main bearing film.

Thesis Sec. 5.4 (flows) and 5.6 (film energy balance). Formulas are written over
:mod:`thermograph.physics._math` (numbers, arrays or sympy alike); only
:func:`solve_film_temperature` is numeric-only.

- :func:`martin_hydrodynamic_flow` -- Eq. 5.2, flow pumped by the rotating journal.
- :func:`martin_groove_angles`, :func:`martin_f1`, :func:`martin_f2` -- Eq. 5.4-5.5.
- :func:`martin_pressure_flow` -- Eq. 5.3, flow driven by the feed pressure (corrected:
  the viscosity divides).
- :func:`main_bearing_flow` -- Eq. 5.2 + 5.3 for one main bearing with a 180 deg groove.
- :func:`mian_big_end_flow` -- Eq. 5.6, big end with a single feed hole.
- :func:`film_energy_residual` -- Eq. 5.16-5.17, whose root is the film temperature.
- :func:`solve_film_temperature` -- numeric root of the residual.

Table 5.1 (main bearings, used as defaults): eccentricity 0.8, attitude angle 32 deg,
feed pressure 4e5 Pa, length 0.018 m, diameter 0.053 m, groove length 0.004 m;
clearance 30 microns (thesis text, Sec. 5.4).
"""

from __future__ import annotations

import math

from scipy.optimize import brentq

from thermograph.errors import SimulationError
from thermograph.physics import _math as m

#: Table 5.1 and Sec. 5.4 main-bearing values.
ECCENTRICITY_TABLE_5_1 = 0.8
ATTITUDE_ANGLE_TABLE_5_1 = math.radians(32.0)  # [rad]
FEED_PRESSURE_TABLE_5_1 = 4.0e5  # [Pa], gauge (above crankcase)
LENGTH_TABLE_5_1 = 0.018  # [m]
DIAMETER_TABLE_5_1 = 0.053  # [m]
GROOVE_LENGTH_TABLE_5_1 = 0.004  # [m]
CLEARANCE_SEC_5_4 = 30e-6  # radial clearance [m]
#: Film-to-metal thermal resistance found to match data best (thesis Sec. 5.6). [K/W]
R_FILM_METAL_VIPER = 0.035


def martin_hydrodynamic_flow(N, D=DIAMETER_TABLE_5_1, L=LENGTH_TABLE_5_1, C=CLEARANCE_SEC_5_4,
                             eps=ECCENTRICITY_TABLE_5_1):
    """Hydrodynamic (journal-pumped) side-leakage flow of a journal bearing.

    Parameters
    ----------
    N
        Relative speed of journal and bearing (crankshaft speed for a main). [rev/min]
    D
        Bearing diameter. [m]
    L
        Bearing length. [m]
    C
        Radial clearance. [m]
    eps
        Eccentricity ratio. [-]

    Returns
    -------
    Volume flow rate. [m^3/s]

    Notes
    -----
    Thesis Eq. 5.2, after Martin (thesis ref. [94]):
    ``Q_h = pi n D eps C L [1 - 0.22 (L/D)^1.9 eps^0.02]`` with n the speed in rev/s
    (N/60). ``pi n D eps C L`` is the short-bearing side leakage ``U eps C L`` with surface
    speed U = pi D n; the bracket corrects for finite length. Valid 0.25 <= L/D <= 1.0 and
    0.2 <= eps <= 0.9 (the thesis prints the upper bounds as ">=", a conversion slip).
    """
    n = N / 60.0
    return m.pi * n * D * eps * C * L * (1.0 - 0.22 * (L / D) ** 1.9 * eps ** 0.02)


def martin_groove_angles(attitude_angle=ATTITUDE_ANGLE_TABLE_5_1, groove_extent=m.pi):
    """Start and end angles of a feed groove centred opposite the load line.

    Parameters
    ----------
    attitude_angle
        Attitude angle, from the load line to the line of centres. [rad]
    groove_extent
        Circumferential extent of the groove; pi for the 180 deg groove. [rad]

    Returns
    -------
    (phi_1, phi_2), measured from the position of maximum film thickness in the
    direction of rotation. [rad]

    Notes
    -----
    Martin's flow functions (thesis Eq. 5.4-5.5) integrate the film thickness
    ``h = C (1 + eps cos phi)`` over the groove, phi measured from the maximum film. The
    minimum film lies the attitude angle downstream of the load line, so the maximum film
    lies the attitude angle downstream of the top (unloaded) position on which the groove
    is centred: ``phi_1 = -extent/2 - psi``, ``phi_2 = extent/2 - psi``; for Table 5.1
    (psi = 32 deg, 180 deg groove) -122 deg and 58 deg. Choice: the thesis says only "in
    relation to the attitude angle". Mirroring the convention (+122/-58 or -58/+122) gives
    the same f1 and f2.
    """
    return -groove_extent / 2.0 - attitude_angle, groove_extent / 2.0 - attitude_angle


def martin_f1(eps, phi1, phi2):
    """Martin's groove-end flow function.

    Parameters
    ----------
    eps
        Eccentricity ratio. [-]
    phi1, phi2
        Groove start and end angles from the maximum film. [rad]

    Returns
    -------
    ``f1 = (1 + eps cos phi1)^3 + (1 + eps cos phi2)^3``: the cubed film thickness over
    C^3 at the two groove ends. [-]

    Notes
    -----
    Thesis Eq. 5.4, Martin (thesis ref. [95]).
    """
    return (1.0 + eps * m.cos(phi1)) ** 3 + (1.0 + eps * m.cos(phi2)) ** 3


def _martin_F(eps, phi):
    # Antiderivative of (1 + eps cos phi)^3.
    s = m.sin(phi)
    return (phi + 3.0 * eps * s + eps ** 2 * (1.5 * phi + 0.75 * m.sin(2.0 * phi))
            + eps ** 3 * (s - s ** 3 / 3.0))


def martin_f2(eps, phi1, phi2):
    """Martin's axial (groove-length) flow function.

    Parameters
    ----------
    eps
        Eccentricity ratio. [-]
    phi1, phi2
        Groove start and end angles from the maximum film. [rad]

    Returns
    -------
    ``f2 = integral of (1 + eps cos phi)^3 dphi`` from phi1 to phi2. [-]

    Notes
    -----
    Thesis Eq. 5.5, Martin (thesis ref. [95]); the printed bracket is exactly the
    antiderivative ``phi + 3 eps sin phi + eps^2 (1.5 phi + 0.75 sin 2phi) +
    eps^3 (sin phi - sin^3 phi / 3)``, evaluated between the groove ends.
    """
    return _martin_F(eps, phi2) - _martin_F(eps, phi1)


def martin_pressure_flow(P, mu, D=DIAMETER_TABLE_5_1, L=LENGTH_TABLE_5_1, C=CLEARANCE_SEC_5_4,
                         a=GROOVE_LENGTH_TABLE_5_1, eps=ECCENTRICITY_TABLE_5_1, phi1=None, phi2=None):
    """Feed-pressure-driven flow out of a grooved journal bearing.

    Parameters
    ----------
    P
        Feed pressure above the bearing outlet (crankcase). [Pa]
    mu
        Oil dynamic viscosity. [Pa s]
    D
        Bearing diameter. [m]
    L
        Bearing length. [m]
    C
        Radial clearance. [m]
    a
        Axial length (width) of the feed groove. [m]
    eps
        Eccentricity ratio. [-]
    phi1, phi2
        Groove start and end angles from the maximum film [rad]; default
        :func:`martin_groove_angles` with the Table 5.1 attitude angle.

    Returns
    -------
    Volume flow rate. [m^3/s]

    Notes
    -----
    Thesis Eq. 5.3, Martin (thesis ref. [95])::

        Q_p = [ (1.23 - 0.25 a/L) / (6 (L/a - 1)^(1/3)) f1
                + (D/L) / (6 (1 - a/L)) f2 ] C^3 P / mu

    Correction: the thesis prints ``mu C^3 P``; pressure flow through a film goes as
    ``C^3 P / mu`` (only this is a volume flow: m^3 Pa / (Pa s) = m^3/s). Check of the
    second term: Poiseuille flow from a groove of length a through two lands of length
    (L - a)/2 gives exactly ``(D/L) f2 C^3 P / (6 mu (1 - a/L))``.
    """
    if phi1 is None or phi2 is None:
        phi1, phi2 = martin_groove_angles()
    end_term = (1.23 - 0.25 * (a / L)) / (6.0 * (L / a - 1.0) ** (1.0 / 3.0)) * martin_f1(eps, phi1, phi2)
    axial_term = (D / L) / (6.0 * (1.0 - a / L)) * martin_f2(eps, phi1, phi2)
    return (end_term + axial_term) * C ** 3 * P / mu


def main_bearing_flow(N, P, mu, D=DIAMETER_TABLE_5_1, L=LENGTH_TABLE_5_1, C=CLEARANCE_SEC_5_4,
                      a=GROOVE_LENGTH_TABLE_5_1, eps=ECCENTRICITY_TABLE_5_1,
                      attitude_angle=ATTITUDE_ANGLE_TABLE_5_1):
    """Total oil flow through one main bearing with a 180 deg feed groove.

    Parameters
    ----------
    N
        Crankshaft speed. [rev/min]
    P
        Feed pressure above the crankcase (gallery gauge pressure). [Pa]
    mu
        Oil dynamic viscosity. [Pa s]
    D, L, C, a
        Diameter, length, radial clearance, groove length. [m]
    eps
        Eccentricity ratio. [-]
    attitude_angle
        Attitude angle. [rad]

    Returns
    -------
    Volume flow rate. [m^3/s]

    Notes
    -----
    Thesis Sec. 5.4: the sum of the hydrodynamic flow (Eq. 5.2) and the pressure flow
    (Eq. 5.3-5.5), Martin (refs. [94], [95]), Table 5.1 defaults. Fully warm Ford 913c
    (90 degC, 9.31 mPa s), 4 bar: 3.5e-6 (hydrodynamic, 3000 rev/min) + 8.4e-6 (pressure)
    m^3/s per bearing.

    Against the jet shares of thesis Sec. 5.4 (tests/physics/test_jets.py): read with the
    Table 5.2 jets at the Re_h the shares imply, they need 0.43-0.69 of this Eq. 5.2 flow.
    Eq. 5.2 with Table 5.1, eps 0.8 and C 30 um leaves no free input (it is the short-
    bearing side leakage ``U eps C L`` with a finite-length bracket), so it is kept.
    """
    phi1, phi2 = martin_groove_angles(attitude_angle)
    return (martin_hydrodynamic_flow(N, D, L, C, eps)
            + martin_pressure_flow(P, mu, D, L, C, a, eps, phi1, phi2))


def mian_big_end_flow(P, mu, D, l, C):
    """Oil flow through a big-end bearing fed by a single hole, no groove.

    Parameters
    ----------
    P
        Feed pressure above the crankcase. [Pa]
    mu
        Oil dynamic viscosity. [Pa s]
    D
        Bearing (crankpin) diameter. [m]
    l
        Bearing length. [m]
    C
        Radial clearance. [m]

    Returns
    -------
    Volume flow rate. [m^3/s]

    Notes
    -----
    Thesis Eq. 5.6, Mian (thesis ref. [96]): ``Q = 0.675 (C^3 P / mu) (D/l + 0.4)^1.75``.
    The thesis gives no big-end dimensions (and none were found public), so there are no
    defaults; the VIPER sub-assembly must state them. The feed pressure excludes the
    centrifugal head in the crank drillings, as in the thesis.
    """
    return 0.675 * (C ** 3 * P / mu) * (D / l + 0.4) ** 1.75


def film_energy_residual(T_f, P_f, m_dot, cp, T_in, T_shell, T_journal,
                         R_shell=R_FILM_METAL_VIPER, R_journal=R_FILM_METAL_VIPER):
    """Energy-balance residual of a main bearing oil film; zero at the film temperature.

    Parameters
    ----------
    T_f
        Film temperature (the unknown). [K]
    P_f
        Friction power dissipated in the film (may itself depend on T_f). [W]
    m_dot
        Oil mass flow through the bearing. [kg/s]
    cp
        Oil specific heat capacity. [J/(kg K)]
    T_in
        Oil inlet (gallery feed) temperature. [K]
    T_shell
        Bearing shell element temperature. [K]
    T_journal
        Crankshaft journal element temperature. [K]
    R_shell, R_journal
        Film-to-shell and film-to-journal thermal resistances. [K/W]

    Returns
    -------
    ``P_f - m_dot cp (T_f - T_in) - (T_f - T_shell)/R_shell - (T_f - T_journal)/R_journal``. [W]

    Notes
    -----
    Thesis Eq. 5.16-5.17 after Zammit (thesis ref. [70]). Choice: the oil leaves at the
    film temperature (T_o = T_f), the well-mixed film assumption that closes Eq. 5.17,
    which has both T_o and T_f but one equation. Both resistances default to 0.035 K/W,
    the value the thesis found to match data better than Zammit's 0.07 K/W; the heat is
    "distributed equally" to shell and journal, hence equal resistances.
    """
    return (P_f - m_dot * cp * (T_f - T_in)
            - (T_f - T_shell) / R_shell - (T_f - T_journal) / R_journal)


def solve_film_temperature(P_f, m_dot, cp, T_in, T_shell, T_journal,
                           R_shell=R_FILM_METAL_VIPER, R_journal=R_FILM_METAL_VIPER,
                           bracket=(200.0, 600.0)):
    """Film temperature of a main bearing: root of :func:`film_energy_residual` (numeric only).

    Parameters
    ----------
    P_f
        Friction power [W], a number or a callable ``P_f(T_f)`` (e.g. Eq. 4.5 with the
        film viscosity).
    m_dot
        Oil mass flow. [kg/s]
    cp
        Oil specific heat capacity. [J/(kg K)]
    T_in
        Oil inlet temperature. [K]
    T_shell, T_journal
        Shell and journal temperatures. [K]
    R_shell, R_journal
        Film-to-metal resistances. [K/W]
    bracket
        Temperatures that bracket the root. [K]

    Returns
    -------
    Film temperature. [K]

    Raises
    ------
    SimulationError
        When the residual does not change sign over ``bracket``.

    Notes
    -----
    Replaces the thesis's fixed-point loop (Sec. 5.6, stopped at 0.5 degC) by Brent's
    method to 1e-9 K. Numbers only; the compiler treats the film as an algebraic node.
    """
    f = P_f if callable(P_f) else (lambda T: P_f)

    def g(T):
        return float(film_energy_residual(T, f(T), m_dot, cp, T_in, T_shell, T_journal, R_shell, R_journal))

    lo, hi = bracket
    g_lo, g_hi = g(lo), g(hi)
    if not (math.isfinite(g_lo) and math.isfinite(g_hi)) or g_lo * g_hi > 0:
        raise SimulationError(
            f"main bearing film temperature: the energy balance (Eq. 5.17) has no root between "
            f"{lo} K and {hi} K (residual {g_lo:.4g} W and {g_hi:.4g} W); widen the bracket or check "
            "the friction power, oil flow and metal temperatures")
    return brentq(g, lo, hi, xtol=1e-9)

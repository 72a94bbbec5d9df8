"""Pumping mean effective pressure of the turbocharged VIPER over the NEDC (thesis Sec. 6.2).

Pressures at the interface are in [Pa], mass flows in [kg/s], engine speed N in
[rev/min]; Eq. 6.5 and 6.6 are fits in bar and are converted inside.

- :func:`intake_manifold_density` -- Eq. 6.4, volumetric efficiency 0.75.
- :func:`intake_manifold_pressure` -- Eq. 6.2-6.3.
- :func:`exhaust_manifold_pressure` -- Eq. 6.5.
- :func:`pumping_mep` -- Eq. 6.6.
- :func:`fuel_and_pumping` -- the algebraic loop fuel -> air -> PMEP -> fuel, solved
  by a fixed number of Newton steps (an explicit expression for the compiler).
- :func:`fuel_and_pumping_exact` -- the same loop solved to round-off (numeric only),
  the reference for the error of the fixed-step form.
- :func:`overrun_fuel_flow`, :func:`delivered_bmep` -- negative torque demands (overrun,
  motoring): less fuel, then none, and the brake torque the engine can deliver.
"""

from __future__ import annotations

from thermograph.physics import _math as m
from thermograph.physics import fuel as _fuel

#: Volumetric efficiency, 0.75 (thesis Sec. 6.2, estimated from VIPER data). [-]
ETA_V = 0.75
#: Specific gas constant of air. [J/(kg K)]
R_AIR = 287.05
_BAR = 1e5
#: Eq. 6.5 coefficients: bar s^2/kg^2, bar s/kg, bar.
EQ_6_5 = (174.0, 0.36, 1.1325)
#: Default Newton steps of :func:`fuel_and_pumping` (relative error < 1e-7, see there).
NEWTON_STEPS = 3


def intake_manifold_density(m_air, V_s, N, eta_v=ETA_V):
    """Intake manifold air density from the air mass flow.

    Parameters
    ----------
    m_air
        Air mass flow. [kg/s]
    V_s
        Swept volume of the engine. [m^3]
    N
        Engine speed. [rev/min]
    eta_v
        Volumetric efficiency referred to manifold conditions. [-]

    Returns
    -------
    Density. [kg/m^3]

    Notes
    -----
    Thesis Eq. 6.4, ``rho = m_air / (V_s (N/120) eta_v)``, eta_v = 0.75.
    """
    return m_air / (V_s * N / 120.0 * eta_v)


def intake_manifold_pressure(m_air, V_s, N, T_man, eta_v=ETA_V, R=R_AIR):
    """Intake manifold pressure from the air mass flow (ideal gas).

    Parameters
    ----------
    m_air
        Air mass flow. [kg/s]
    V_s
        Swept volume of the engine. [m^3]
    N
        Engine speed. [rev/min]
    T_man
        Intake manifold air temperature. [K]
    eta_v
        Volumetric efficiency. [-]
    R
        Gas constant of the charge. [J/(kg K)]

    Returns
    -------
    Manifold pressure (absolute). [Pa]

    Notes
    -----
    Thesis Eq. 6.2-6.4, ``P_man = rho R T_man``. The thesis does not say which
    temperature; the manifold air temperature (after compressor and intercooler) is
    the consistent one.
    """
    return intake_manifold_density(m_air, V_s, N, eta_v) * R * T_man


def exhaust_manifold_pressure(m_exh, a=EQ_6_5[0], b=EQ_6_5[1], c=EQ_6_5[2]):
    """Exhaust manifold (pre-turbine) pressure from the exhaust mass flow.

    Parameters
    ----------
    m_exh
        Exhaust mass flow, air plus fuel. [kg/s]
    a
        Quadratic coefficient. [bar s^2/kg^2]
    b
        Linear coefficient. [bar s/kg]
    c
        Zero-flow pressure. [bar]

    Returns
    -------
    Exhaust manifold pressure (absolute). [Pa]

    Notes
    -----
    Thesis Eq. 6.5, ``P_ex = 174 m^2 + 0.36 m + 1.1325``, a fit to VIPER NEDC data. Units
    (not stated): P in bar and m in kg/s. With g/s an idle flow of 3 g/s would give
    1570 bar; with kg/s it gives 1.134 bar at idle and 1.59 bar at 0.05 kg/s, and the
    constant is ambient plus a 0.12 bar back-pressure. Fitted to NEDC loads; the thesis
    warns it degrades at high speed and load.
    """
    return (a * m_exh ** 2 + b * m_exh + c) * _BAR


def pumping_mep(P_ex, P_man, P_amb):
    """Pumping MEP from manifold pressures.

    Parameters
    ----------
    P_ex
        Exhaust manifold pressure. [Pa]
    P_man
        Intake manifold pressure. [Pa]
    P_amb
        Ambient pressure. [Pa]

    Returns
    -------
    PMEP (positive: work absorbed by pumping). [Pa]

    Notes
    -----
    Thesis Eq. 6.6, ``PMEP = 0.3 (P_ex - P_man) + 0.03 P_amb/P_man + 0.2``, in bar (a fit
    to the measured pumping loops; the constant 0.2 bar is in bar, so the pressure
    difference is too).
    """
    return (0.3 * (P_ex - P_man) / _BAR + 0.03 * P_amb / P_man + 0.2) * _BAR


def _pmep_of_fuel(m_f, V_s, N, T_man, P_amb, phi, eta_v, AFR_s):
    m_air = _fuel.air_mass_flow(m_f, phi, AFR_s)
    P_man = intake_manifold_pressure(m_air, V_s, N, T_man, eta_v)
    P_ex = exhaust_manifold_pressure(m_air + m_f)
    return pumping_mep(P_ex, P_man, P_amb), m_air, P_man, P_ex


def _pmep_slope(m_f, m_air, P_man, P_amb):
    # d PMEP / d m_f [Pa s/kg] of Eq. 6.4-6.6 by the chain rule: P_man is proportional
    # to m_f, P_ex quadratic in m_exh = m_air + m_f (Eq. 6.5 coefficients EQ_6_5).
    a, b, _ = EQ_6_5
    m_exh = m_air + m_f
    dP_ex = (2.0 * a * m_exh + b) * _BAR * (m_exh / m_f)
    dP_man = P_man / m_f
    return 0.3 * (dP_ex - dP_man) - 0.03 * P_amb * _BAR / P_man ** 2 * dP_man


def fuel_and_pumping(bmep, fmep, amep, N, V_s, T_man, P_amb, phi=1.0, eta_c=_fuel.ETA_C_LEAN,
                     eta_gi=_fuel.ETA_GI_ANEDC, Q_LHV=_fuel.Q_LHV_GASOLINE, eta_v=ETA_V,
                     AFR_s=_fuel.AFR_STOICH, steps=NEWTON_STEPS):
    """Fuel flow and pumping MEP together: a fixed number of Newton steps.

    Parameters
    ----------
    bmep
        Brake MEP. [Pa]
    fmep
        Friction MEP. [Pa]
    amep
        Auxiliary MEP. [Pa]
    N
        Engine speed. [rev/min]
    V_s
        Swept volume. [m^3]
    T_man
        Intake manifold air temperature. [K]
    P_amb
        Ambient pressure. [Pa]
    phi
        Fuel-air equivalence ratio. [-]
    eta_c
        Combustion efficiency. [-]
    eta_gi
        Gross indicated efficiency. [-]
    Q_LHV
        Lower heating value. [J/kg]
    eta_v
        Volumetric efficiency. [-]
    AFR_s
        Stoichiometric air-fuel ratio. [-]
    steps
        Number of Newton steps (a Python int, not a value). [-]

    Returns
    -------
    dict
        ``m_f`` [kg/s], ``pmep`` [Pa], ``m_air`` [kg/s], ``P_man`` [Pa], ``P_ex`` [Pa],
        ``imep_g`` [Pa], consistent with each other after the last step.

    Notes
    -----
    The loop (Eq. 3.37 with 3.35, 6.4-6.6): ``g(m_f) = m_f - k (IMEP_0 + PMEP(m_f)) = 0``,
    k = V_s N/(120 Q_LHV eta_c eta_gi), IMEP_0 = BMEP + FMEP + AMEP. Start: m_f with
    PMEP = 0.2 bar (the constant of Eq. 6.6); then Newton steps
    ``m_f <- m_f - g/g'`` with the hand-derived slope of PMEP (chain rule through
    Eq. 6.4-6.6). The fixed-point form m_f <- k(IMEP_0 + PMEP(m_f)) contracts only by
    |k PMEP'| (up to 0.2 at idle: 0.1 % error after 4 steps), Newton squares the error
    each step. Measured against :func:`fuel_and_pumping_exact` over 700-4500 rpm,
    0-250 N m, FMEP 50-250 kPa (tests/physics/test_pumping.py): relative error in m_f
    below 1e-7 with the default 3 steps (5e-4 with 2, 1e-11 with 4); the worst point is
    4500 rpm at zero torque, where P_man is lowest. A closed form exists (a
    cubic in m_f after multiplying by P_man) but is far longer as an expression. The
    step count is a Python int, so the expression has no value-dependent branch.
    """
    base = _fuel.gross_imep(bmep, fmep, amep, 0.0)
    k = _fuel.fuel_mass_flow(1.0, V_s, N, eta_c, eta_gi, Q_LHV)  # kg/s per Pa of IMEP_g
    m_f = k * (base + 0.2 * _BAR)
    for _ in range(int(steps)):
        pmep, m_air, P_man, _P_ex = _pmep_of_fuel(m_f, V_s, N, T_man, P_amb, phi, eta_v, AFR_s)
        g = m_f - k * (base + pmep)
        dg = 1.0 - k * _pmep_slope(m_f, m_air, P_man, P_amb)
        m_f = m_f - g / dg
    pmep, m_air, P_man, P_ex = _pmep_of_fuel(m_f, V_s, N, T_man, P_amb, phi, eta_v, AFR_s)
    return {"m_f": m_f, "pmep": pmep, "m_air": m_air, "P_man": P_man, "P_ex": P_ex, "imep_g": base + pmep}


def fuel_and_pumping_exact(bmep, fmep, amep, N, V_s, T_man, P_amb, phi=1.0, eta_c=_fuel.ETA_C_LEAN,
                           eta_gi=_fuel.ETA_GI_ANEDC, Q_LHV=_fuel.Q_LHV_GASOLINE, eta_v=ETA_V,
                           AFR_s=_fuel.AFR_STOICH):
    """Fuel flow and pumping MEP solved to round-off (numeric scalars only).

    Parameters
    ----------
    bmep, fmep, amep
        Brake, friction and auxiliary MEP. [Pa]
    N
        Engine speed. [rev/min]
    V_s
        Swept volume. [m^3]
    T_man
        Intake manifold air temperature. [K]
    P_amb
        Ambient pressure. [Pa]
    phi, eta_c, eta_gi, Q_LHV, eta_v, AFR_s
        As :func:`fuel_and_pumping`: [-], [-], [-], [J/kg], [-], [-].

    Returns
    -------
    dict
        As :func:`fuel_and_pumping`.

    Notes
    -----
    Brent's method on ``g(m_f) = m_f - k (IMEP_g0 + PMEP(m_f))``, bracketed between
    1e-9 kg/s (where the 1/P_man term makes g negative) and 10 times the flow without
    pumping work plus 1 g/s. Reference for the fixed-step error.
    """
    from scipy.optimize import brentq

    base = float(_fuel.gross_imep(bmep, fmep, amep, 0.0))

    def g(mf):
        pm = _pmep_of_fuel(mf, V_s, N, T_man, P_amb, phi, eta_v, AFR_s)[0]
        return mf - float(_fuel.fuel_mass_flow(base + pm, V_s, N, eta_c, eta_gi, Q_LHV))

    hi = 10.0 * max(float(_fuel.fuel_mass_flow(base, V_s, N, eta_c, eta_gi, Q_LHV)), 0.0) + 1e-3
    m_f = brentq(g, 1e-9, hi, xtol=1e-15, rtol=1e-14)
    pmep, m_air, P_man, P_ex = _pmep_of_fuel(m_f, V_s, N, T_man, P_amb, phi, eta_v, AFR_s)
    return {"m_f": m_f, "pmep": pmep, "m_air": m_air, "P_man": P_man, "P_ex": P_ex, "imep_g": base + pmep}


def fuel_flow_first_guess(bmep, fmep, amep, N, V_s, eta_c=_fuel.ETA_C_LEAN, eta_gi=_fuel.ETA_GI_ANEDC,
                          Q_LHV=_fuel.Q_LHV_GASOLINE):
    """Starting fuel flow of the fuel-pumping loop: Eq. 3.37 with PMEP at Eq. 6.6's constant 0.2 bar.

    Parameters
    ----------
    bmep, fmep, amep
        Brake, friction and auxiliary MEP. [Pa]
    N
        Engine speed. [rev/min]
    V_s
        Swept volume. [m^3]
    eta_c, eta_gi, Q_LHV
        Combustion efficiency [-], gross indicated efficiency [-], lower heating value [J/kg].

    Returns
    -------
    Fuel mass flow. [kg/s]

    Notes
    -----
    The start of :func:`fuel_and_pumping`, as its own function so that an engine can
    write the Newton steps as separate named quantities (expressions stay small).
    """
    k = _fuel.fuel_mass_flow(1.0, V_s, N, eta_c, eta_gi, Q_LHV)
    return k * (_fuel.gross_imep(bmep, fmep, amep, 0.0) + 0.2 * _BAR)


def fuel_newton_step(m_f, bmep, fmep, amep, N, V_s, T_man, P_amb, phi=1.0, eta_c=_fuel.ETA_C_LEAN,
                     eta_gi=_fuel.ETA_GI_ANEDC, Q_LHV=_fuel.Q_LHV_GASOLINE, eta_v=ETA_V, AFR_s=_fuel.AFR_STOICH):
    """One Newton step of the fuel-pumping loop, from the fuel flow ``m_f`` to the next iterate.

    Parameters
    ----------
    m_f
        Current fuel flow. [kg/s]
    bmep, fmep, amep
        Brake, friction and auxiliary MEP. [Pa]
    N
        Engine speed. [rev/min]
    V_s
        Swept volume. [m^3]
    T_man
        Intake manifold air temperature. [K]
    P_amb
        Ambient pressure. [Pa]
    phi, eta_c, eta_gi, Q_LHV, eta_v, AFR_s
        As :func:`fuel_and_pumping`: [-], [-], [-], [J/kg], [-], [-].

    Returns
    -------
    Next fuel flow. [kg/s]

    Notes
    -----
    ``m_f - g/g'`` with ``g = m_f - k (IMEP_0 + PMEP(m_f))`` (Eq. 3.37, 3.35, 6.4-6.6);
    three steps from :func:`fuel_flow_first_guess` are :func:`fuel_and_pumping`.
    """
    base = _fuel.gross_imep(bmep, fmep, amep, 0.0)
    k = _fuel.fuel_mass_flow(1.0, V_s, N, eta_c, eta_gi, Q_LHV)
    pmep, m_air, P_man, _P_ex = _pmep_of_fuel(m_f, V_s, N, T_man, P_amb, phi, eta_v, AFR_s)
    g = m_f - k * (base + pmep)
    dg = 1.0 - k * _pmep_slope(m_f, m_air, P_man, P_amb)
    return m_f - g / dg


def pmep_of_fuel(m_f, V_s, N, T_man, P_amb, phi=1.0, eta_v=ETA_V, AFR_s=_fuel.AFR_STOICH):
    """Pumping MEP at a fuel flow (Eq. 6.4-6.6 with the stoichiometric air flow).

    Parameters
    ----------
    m_f
        Fuel flow. [kg/s]
    V_s
        Swept volume. [m^3]
    N
        Engine speed. [rev/min]
    T_man
        Intake manifold air temperature. [K]
    P_amb
        Ambient pressure. [Pa]
    phi, eta_v, AFR_s
        Equivalence ratio, volumetric efficiency, stoichiometric AFR. [-]

    Returns
    -------
    Pumping MEP. [Pa]

    Notes
    -----
    Thesis Eq. 6.4-6.6.
    """
    return _pmep_of_fuel(m_f, V_s, N, T_man, P_amb, phi, eta_v, AFR_s)[0]


def overrun_fuel_flow(m_f0, bmep, N, V_s, eta_c=_fuel.ETA_C_LEAN, eta_gi=_fuel.ETA_GI_ANEDC,
                      Q_LHV=_fuel.Q_LHV_GASOLINE):
    """Fuel flow for a brake demand that may be negative (overrun): less fuel, then fuel cut-off.

    Parameters
    ----------
    m_f0
        Fuel flow of the fuel-pumping loop solved at ``max(bmep, 0)``: at zero brake load for
        a negative demand. [kg/s]
    bmep
        Brake MEP the driveline demands, negative when the wheels would drive the engine. [Pa]
    N
        Engine speed. [rev/min]
    V_s
        Swept volume. [m^3]
    eta_c, eta_gi, Q_LHV
        Combustion efficiency [-], gross indicated efficiency [-], lower heating value [J/kg].

    Returns
    -------
    Fuel mass flow, >= 0. [kg/s]

    Notes
    -----
    ``max(m_f0 + k min(bmep, 0), 0)`` with ``k = V_s N / (120 Q_LHV eta_c eta_gi)`` the
    fuel per pascal of gross IMEP (Eq. 3.37). For ``bmep >= 0`` it is ``m_f0``: the
    thesis's model (Eq. 3.35-3.37, 6.4-6.6) unchanged. Below zero load the throttle is held
    where it is at zero load, so PMEP keeps its zero-load value and the indicated work,
    and the fuel, fall with the demand (Eq. 3.35 with a negative BMEP). At
    ``bmep = -(FMEP + PMEP)``, minus the motoring MEP, the fuel reaches zero: a fuel
    cut-off; below it the engine is motored and the vehicle's brakes take the rest
    (:func:`delivered_bmep`). The thesis's cycles have no overrun (its aNEDC holds
    torque >= 0 for an eddy-current dynamometer, Section 1.1), so this extension is
    thermograph's: it makes an engine fuelled by its demand stop burning fuel where the
    wheels drive it, as a vehicle's engine management does.
    """
    k = _fuel.fuel_mass_flow(1.0, V_s, N, eta_c, eta_gi, Q_LHV)
    return m.maximum(m_f0 + k * m.minimum(bmep, 0.0), 0.0)


def delivered_bmep(bmep, fmep, amep, pmep):
    """Brake MEP the engine delivers: the demand, or minus its motoring MEP when it is motored.

    Parameters
    ----------
    bmep
        Brake MEP the driveline demands (negative in overrun). [Pa]
    fmep, amep, pmep
        Friction, auxiliary and pumping MEP of the motored engine. [Pa]

    Returns
    -------
    ``max(bmep, -(fmep + amep + pmep))``. [Pa]

    Notes
    -----
    Eq. 3.35 with zero gross indicated work: a motored engine absorbs its friction and
    pumping work and no more; a more negative demand is braking that the vehicle's brakes
    (or a dynamometer) supply. Equal to the demand whenever fuel flows
    (:func:`overrun_fuel_flow`).
    """
    return m.maximum(bmep, -(fmep + amep + pmep))

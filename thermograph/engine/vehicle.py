"""Vehicle longitudinal model: road speed -> engine speed and brake torque.

Turns a vehicle speed trace (the NEDC) into the engine operating points of the
VIPER engine in its vehicle, a Jaguar XF 2.0 i4 saloon (X250, 2012-2015) with a
first-generation ZF 8-speed automatic. The thesis gives only the outcome:
a loaded idle of 30 N m "required to run a combination of the automatic
gearbox and the FEAD" (Section 6.4.1) and an engine speed that "never reaches
2000rpm through the cycle" (Section 4.5). Everything else is stated here,
with its source or the reason for the choice, in :data:`VIPER_XF`.

Model (quasi-static, one point per sample, no state):

- tractive force ``F = m_eff a + F0 + F1 v + F2 v^2`` (no grade);
- wheel torque ``F r``; gearbox input torque ``F r / (i_g i_fd eta)`` in
  traction and ``F r eta / (i_g i_fd)`` when the wheels drive the engine;
- torque converter: locked from ``lockup_min_gear`` up when the turbine speed
  is at least ``lockup_min_rpm``; otherwise a generic converter (capacity
  factor and torque ratio, :func:`converter_engine_speed`);
- shift rule: the highest gear whose engine speed is at least
  ``shift_rpm_light + shift_rpm_per_load * (T_e / T_max(N))`` and whose torque
  stays within ``torque_reserve * T_max(N)`` (an economy schedule); in overrun
  the highest locked gear that keeps the engine at or above
  ``overrun_min_rpm``;
- engine brake torque = gearbox input torque + accessory torque
  ``P_acc / omega``; at standstill the engine idles at ``idle_rpm`` with the
  thesis's ``idle_torque``;
- overrun (the wheels would have to drive the engine): brake torque is set to
  0 and the sample is flagged ``overrun = 1``. A vehicle cuts fuel there and the
  engine is motored (its brake torque is then minus its own friction and
  pumping, which only the engine model knows); an eddy-current dynamometer
  cannot motor, so the aNEDC holds zero torque instead.

Everything here is NumPy; the functions accept arrays and return arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from thermograph.errors import ThermographError

G = 9.80665  # standard gravity [m/s2]
RPM = 60.0 / (2.0 * np.pi)  # rad/s -> rev/min


@dataclass(frozen=True)
class Vehicle:
    """A rear-drive car with a stepped automatic gearbox and a torque converter.

    All quantities SI except engine speeds in rev/min (the thesis's unit for N).

    Parameters
    ----------
    name
        What the vehicle is.
    test_mass
        Test (inertia-class) mass. [kg]
    rotating_mass_factor
        Effective mass over test mass, for the wheels and driveline that the
        tractive force also accelerates. [-]
    crr
        Rolling resistance coefficient, F0 = crr m g. [-]
    cd
        Aerodynamic drag coefficient. [-]
    frontal_area
        Frontal area. [m2]
    air_density
        Air density at the test conditions. [kg/m3]
    f1
        Linear road-load coefficient. [N s/m]
    wheel_radius
        Dynamic rolling radius of the driven tyres. [m]
    gear_ratios
        Gearbox ratios, first gear first. [-]
    final_drive
        Axle ratio. [-]
    driveline_efficiency
        Gearbox and axle mechanical efficiency, applied in both directions. [-]
    idle_rpm
        Engine idle speed. [rev/min]
    idle_torque
        Brake torque at idle with the vehicle standing in drive. [N m]
    accessory_power
        Front-end accessory drive and gearbox oil pump power while driving. [W]
    converter_k_stall
        Torque converter capacity factor N / sqrt(T_pump) up to the coupling
        point. [rev/min / sqrt(N m)]
    converter_torque_ratio_stall
        Converter torque multiplication at stall. [-]
    converter_coupling_ratio
        Speed ratio at the coupling point, above which the torque ratio is 1. [-]
    lockup_min_gear
        Lowest gear in which the lock-up clutch closes. [-]
    lockup_min_rpm
        Lowest turbine speed at which the lock-up clutch closes. [rev/min]
    shift_rpm_light
        Lowest engine speed the shift rule accepts at zero load. [rev/min]
    shift_rpm_per_load
        Rise of that speed per unit load fraction T_e / T_max. [rev/min]
    torque_reserve
        Largest load fraction T_e / T_max the shift rule accepts. [-]
    overrun_min_rpm
        Lowest engine speed held in gear when coasting (fuel-cut re-entry). [rev/min]
    max_cycle_rpm
        Upper engine speed the shift rule accepts. [rev/min]
    full_load_rpm, full_load_torque
        Full-load brake torque curve (piecewise linear, held beyond the ends),
        used only by the shift rule. [rev/min], [N m]
    sources
        Where each value comes from (name -> text).
    """

    name: str
    test_mass: float
    rotating_mass_factor: float
    crr: float
    cd: float
    frontal_area: float
    air_density: float
    f1: float
    wheel_radius: float
    gear_ratios: tuple[float, ...]
    final_drive: float
    driveline_efficiency: float
    idle_rpm: float
    idle_torque: float
    accessory_power: float
    converter_k_stall: float
    converter_torque_ratio_stall: float
    converter_coupling_ratio: float
    lockup_min_gear: int
    lockup_min_rpm: float
    shift_rpm_light: float
    shift_rpm_per_load: float
    torque_reserve: float
    overrun_min_rpm: float
    max_cycle_rpm: float
    full_load_rpm: tuple[float, ...]
    full_load_torque: tuple[float, ...]
    sources: dict = field(default_factory=dict, compare=False)

    def __post_init__(self):
        problems = []
        positive = ("test_mass", "rotating_mass_factor", "cd", "frontal_area", "air_density",
                    "wheel_radius", "final_drive", "idle_rpm", "converter_k_stall",
                    "converter_torque_ratio_stall", "max_cycle_rpm")
        for key in positive:
            value = getattr(self, key)
            if not (np.isfinite(value) and value > 0):
                problems.append(f"{key} must be a positive number, got {value!r}")
        for key in ("crr", "f1", "idle_torque", "accessory_power"):
            value = getattr(self, key)
            if not (np.isfinite(value) and value >= 0):
                problems.append(f"{key} must be a number >= 0, got {value!r}")
        if not 0 < self.driveline_efficiency <= 1:
            problems.append(f"driveline_efficiency must be in (0, 1], got {self.driveline_efficiency!r}")
        if not 0 < self.converter_coupling_ratio < 1:
            problems.append(f"converter_coupling_ratio must be in (0, 1), got {self.converter_coupling_ratio!r}")
        ratios = np.asarray(self.gear_ratios, float)
        if ratios.size == 0 or np.any(ratios <= 0) or np.any(np.diff(ratios) >= 0):
            problems.append(f"gear_ratios must be positive and falling from first gear, got {self.gear_ratios!r}")
        if len(self.full_load_rpm) != len(self.full_load_torque) or len(self.full_load_rpm) < 1 \
                or np.any(np.diff(self.full_load_rpm) <= 0):
            problems.append("full_load_rpm must rise and have as many points as full_load_torque")
        if problems:
            raise ThermographError("; ".join(problems), f"vehicle {self.name!r}")

    # -- road load ---------------------------------------------------------

    @property
    def f0(self) -> float:
        """Constant road-load term crr m g. [N]"""
        return self.crr * self.test_mass * G

    @property
    def f2(self) -> float:
        """Quadratic road-load term rho cd A / 2. [N s2/m2]"""
        return 0.5 * self.air_density * self.cd * self.frontal_area

    def road_load(self, v):
        """Road-load force at steady speed (rolling plus aerodynamic drag).

        Parameters
        ----------
        v
            Vehicle speed. [m/s]

        Returns
        -------
        Force, zero at standstill. [N]
        """
        v = np.asarray(v, float)
        return np.where(v > 0, self.f0 + self.f1 * v + self.f2 * v * v, 0.0)

    def tractive_force(self, v, a):
        """Force at the tyres to follow speed ``v`` with acceleration ``a`` on the level.

        Parameters
        ----------
        v
            Vehicle speed. [m/s]
        a
            Acceleration. [m/s2]

        Returns
        -------
        ``m_eff a + F0 + F1 v + F2 v^2``; negative when the car must brake. [N]
        """
        v = np.asarray(v, float)
        a = np.asarray(a, float)
        return self.rotating_mass_factor * self.test_mass * a + self.road_load(v)

    def full_load(self, n_rpm):
        """Full-load brake torque (shift-rule use only). [N m] at ``n_rpm`` [rev/min]."""
        return np.interp(n_rpm, self.full_load_rpm, self.full_load_torque)


def converter_engine_speed(vehicle: Vehicle, n_turbine, t_turbine, iterations: int = 60):
    """Engine (pump) speed and torque of an open torque converter.

    Generic converter: pump torque ``T_p = (N_p / K)^2`` with capacity factor
    ``K = K_stall`` up to the coupling speed ratio ``SR_c`` and
    ``K_stall sqrt((1 - SR_c) / (1 - SR))`` above it (no torque at zero slip);
    torque ratio ``TR`` falling linearly from ``TR_stall`` at SR = 0 to 1 at
    SR_c. Solved for the pump speed that delivers ``t_turbine`` at
    ``n_turbine`` by bisection (``TR T_p`` rises monotonically with N_p).

    Parameters
    ----------
    vehicle
        Supplies the converter constants.
    n_turbine
        Turbine (gearbox input) speed, >= 0. [rev/min]
    t_turbine
        Turbine torque demanded, > 0. [N m]
    iterations
        Bisection steps.

    Returns
    -------
    (n_pump, t_pump)
        Pump speed [rev/min] and pump torque [N m]; not yet limited to idle.

    Notes
    -----
    The constants are generic (see :data:`VIPER_XF`), not a measured 8HP
    converter map; only launches in first gear use this branch on the NEDC.
    """
    n_t = np.maximum(np.asarray(n_turbine, float), 0.0)
    t_t = np.maximum(np.asarray(t_turbine, float), 1e-9)
    k0 = vehicle.converter_k_stall
    tr0 = vehicle.converter_torque_ratio_stall
    src = vehicle.converter_coupling_ratio

    def delivered(n_p):
        sr = np.clip(n_t / n_p, 0.0, 1.0 - 1e-12)
        k = np.where(sr <= src, k0, k0 * np.sqrt((1.0 - src) / (1.0 - sr)))
        tr = np.where(sr <= src, tr0 - (tr0 - 1.0) * sr / src, 1.0)
        t_p = (n_p / k) ** 2
        return tr * t_p, t_p

    lo = np.maximum(n_t, 1e-6) * (1.0 + 1e-12)
    hi = lo + k0 * np.sqrt(t_t) + 10.0  # stall speed for this torque bounds the slip
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        too_much = delivered(mid)[0] > t_t
        hi = np.where(too_much, mid, hi)
        lo = np.where(too_much, lo, mid)
    n_p = 0.5 * (lo + hi)
    return n_p, delivered(n_p)[1]


def engine_operating_points(vehicle: Vehicle, time, speed) -> dict[str, np.ndarray]:
    """Engine speed, brake torque, gear and overrun flag along a speed trace.

    Parameters
    ----------
    vehicle
        The vehicle and driveline.
    time
        Sample times, strictly increasing. [s]
    speed
        Vehicle speed at those times, >= 0. [m/s]

    Returns
    -------
    dict
        ``N`` [rev/min], ``torque`` [N m] (brake torque, >= 0), ``gear`` (0 when
        standing in drive with the converter decoupled), ``locked`` (1 when the
        lock-up clutch is closed), ``overrun`` (1 when the wheels would drive the
        engine: fuel cut in a vehicle), ``torque_demand`` [N m] (the engine
        torque the driveline asks for, negative in overrun), ``accel`` [m/s2]
        and ``tractive_power`` [W] at the wheels.

    Notes
    -----
    The acceleration at a sample is the central difference of the trace (one
    sided at the ends), so a step in acceleration spreads over two samples.
    A sample is standing when the speed is zero and the car is not pulling
    away. The thesis's requirements are checked by the tests, not here.
    """
    t = np.asarray(time, float)
    v = np.asarray(speed, float)
    if t.ndim != 1 or t.shape != v.shape or t.size < 2:
        raise ThermographError("time and speed must be 1-D arrays of the same length (>= 2 samples)",
                               f"vehicle {vehicle.name!r}")
    if np.any(np.diff(t) <= 0) or np.any(~np.isfinite(v)) or np.any(v < 0):
        raise ThermographError("time must increase strictly and speed must be finite and >= 0",
                               f"vehicle {vehicle.name!r}")
    a = np.gradient(v, t)
    standing = (v <= 0) & (a <= 0)
    force = vehicle.tractive_force(v, a)
    t_wheel = force * vehicle.wheel_radius
    w_wheel = v / vehicle.wheel_radius  # rad/s

    ratios = np.asarray(vehicle.gear_ratios, float)[:, None] * vehicle.final_drive  # (gears, samples)
    eta = vehicle.driveline_efficiency
    n_turb = w_wheel[None, :] * ratios * RPM
    t_turb = np.where(t_wheel >= 0, t_wheel / (ratios * eta), t_wheel * eta / ratios)
    gear_no = np.arange(1, ratios.shape[0] + 1)[:, None]
    locked = (gear_no >= vehicle.lockup_min_gear) & (n_turb >= vehicle.lockup_min_rpm)

    n_open, t_open = converter_engine_speed(vehicle, n_turb, np.maximum(t_turb, 1e-9))
    n_open = np.maximum(n_open, vehicle.idle_rpm)
    n_eng = np.where(locked, n_turb, n_open)
    t_gearbox = np.where(locked, t_turb, t_open)
    t_acc = vehicle.accessory_power / (n_eng / RPM)
    t_eng = t_gearbox + t_acc

    # Traction: highest gear meeting the economy rule.
    # Only first gear may pull with the converter open (launch); higher gears must be locked.
    frac = t_eng / vehicle.full_load(n_eng)
    ok = ((n_eng >= vehicle.shift_rpm_light + vehicle.shift_rpm_per_load * np.clip(frac, 0, 1))
          & (frac <= vehicle.torque_reserve) & (n_eng <= vehicle.max_cycle_rpm)
          & (locked | (gear_no == 1)))
    # Nothing meets the rule (e.g. a speed that needs more than max_cycle_rpm in top gear):
    # the highest gear that can deliver the torque at all, else first.
    feasible = (frac <= 1.0) & (n_eng >= vehicle.idle_rpm) & (locked | (gear_no == 1))
    fallback = np.where(feasible.any(axis=0), ratios.shape[0] - np.argmax(feasible[::-1], axis=0), 1)
    traction_gear = np.where(ok.any(axis=0), ratios.shape[0] - np.argmax(ok[::-1], axis=0), fallback)

    # Coasting: highest locked gear at or above the overrun speed, else converter open at idle.
    coast_ok = locked & (n_turb >= vehicle.overrun_min_rpm) & (n_turb <= vehicle.max_cycle_rpm)
    coast_locked = coast_ok.any(axis=0)
    coast_gear = np.where(coast_locked, ratios.shape[0] - np.argmax(coast_ok[::-1], axis=0),
                          np.maximum(1, np.sum(n_turb >= vehicle.idle_rpm, axis=0)))

    coasting = t_wheel < 0
    gear = np.where(coasting, coast_gear, traction_gear)
    idx = gear - 1
    cols = np.arange(t.size)
    n_sel = n_eng[idx, cols]
    locked_sel = locked[idx, cols]
    demand = t_eng[idx, cols]
    # Coasting with the converter open: the engine idles and drives the accessories.
    open_coast = coasting & ~(coast_locked & locked_sel)
    n_sel = np.where(open_coast, vehicle.idle_rpm, n_sel)
    demand = np.where(open_coast, vehicle.accessory_power / (vehicle.idle_rpm / RPM), demand)
    locked_sel = locked_sel & ~open_coast

    n_out = np.where(standing, vehicle.idle_rpm, n_sel)
    demand = np.where(standing, vehicle.idle_torque, demand)
    gear = np.where(standing, 0, gear)
    locked_sel = locked_sel & ~standing
    overrun = demand < 0
    return {
        "N": n_out,
        "torque": np.maximum(demand, 0.0),
        "gear": gear.astype(float),
        "locked": locked_sel.astype(float),
        "overrun": overrun.astype(float),
        "torque_demand": demand,
        "accel": a,
        "tractive_power": force * v,
    }


#: The VIPER engine's vehicle. Values and their sources (facts only; the
#: choices are explained so that a better figure can replace them).
VIPER_XF = Vehicle(
    name="Jaguar XF 2.0 i4 (X250) with ZF 8HP, NEDC type-approval setting",
    test_mass=1810.0,
    rotating_mass_factor=1.03,
    crr=0.010,
    cd=0.29,
    frontal_area=2.30,
    air_density=1.204,
    f1=0.0,
    wheel_radius=0.329,
    gear_ratios=(4.714, 3.143, 2.106, 1.667, 1.285, 1.000, 0.839, 0.667),
    final_drive=2.80,
    driveline_efficiency=0.92,
    idle_rpm=750.0,
    idle_torque=30.0,
    accessory_power=950.0,
    converter_k_stall=130.0,
    converter_torque_ratio_stall=1.8,
    converter_coupling_ratio=0.85,
    lockup_min_gear=2,
    lockup_min_rpm=1000.0,
    shift_rpm_light=1000.0,
    shift_rpm_per_load=600.0,
    torque_reserve=0.85,
    overrun_min_rpm=1000.0,
    max_cycle_rpm=2000.0,
    full_load_rpm=(750.0, 1000.0, 1750.0),
    full_load_torque=(150.0, 200.0, 340.0),
    sources={
        "test_mass": "NEDC equivalent-inertia class 1810 kg (reference mass 1760-1870 kg; reference "
                     "mass = unladen mass + 100 kg, 70/220/EEC as amended); XF 2.0 i4 unladen about "
                     "1.66-1.7 t (shared/reference/README: about 1.6-1.7 t). The class boundary is "
                     "close: the 1700 kg class is possible.",
        "rotating_mass_factor": "3 % for wheels, axle and propshaft (engineering estimate; engine "
                                "and gearbox inertia neglected).",
        "crr": "0.010, typical of 2012 premium 245/45 R18 tyres (EU label classes C-E span "
               "0.008-0.011); estimate, no published XF coast-down found.",
        "cd": "0.29 (shared/reference/README, Jaguar figure for the XF).",
        "frontal_area": "2.30 m2 = about 0.84 x width 1.877 m x height 1.46 m of the X250 "
                        "(estimate from body dimensions; the X260 is 1.455 m high, 5 mm lower "
                        "than the X250).",
        "air_density": "1.204 kg/m3, dry air at 20 degC and 101.325 kPa.",
        "f1": "0: no linear term without a coast-down fit.",
        "wheel_radius": "0.329 m dynamic radius of a 245/45 R18 tyre (unloaded 0.339 m, x 0.97).",
        "gear_ratios": "ZF 8HP first generation (shared/reference/README).",
        "final_drive": "2.80: no published XF 2.0 i4 axle ratio found; chosen in the 2.8-3.2 range "
                       "of 8HP rear-drive 2.0 l turbo saloons so that 120 km/h in 8th is about "
                       "1800 rpm, consistent with the thesis (Section 4.5: the engine never reaches "
                       "2000 rpm on the cycle). A ratio above 3.1 would break that statement.",
        "driveline_efficiency": "0.92 gearbox x axle (typical 0.95 x 0.97), constant.",
        "idle_rpm": "750 rpm, a typical warm idle in drive for this engine; not stated in the "
                    "thesis. Cold fast idle is not modelled.",
        "idle_torque": "30 N m loaded idle (thesis Section 6.4.1, gearbox + FEAD).",
        "accessory_power": "0.95 kW while driving: CALIBRATED (the one calibration of the shipped engine, "
                           "engines/README.md). Estimate first: alternator about 0.35 kW electrical at about 50 % efficiency"
                           " (thesis Section 6.4.1, ref. [108]) = 0.7 kW, plus hydraulic steering and the gearbox pump, "
                           "0.5-1.5 kW in all. Set within that range so that the aNEDC's brake plus pumping work is the "
                           "thesis's: Eq. 6.12 with 96 kJ = 1 % of (W_f + W_b + W_p) and 96 kJ = 7 % of W_f gives W_b + W_p "
                           "= 9.60 - 1.37 = 8.23 MJ (thermograph, VIPER, cold start at 25 degC: 8.23 MJ; with 1.5 kW it was "
                           "8.63 MJ). The rest of the 30 N m idle load (about 18 N m) is taken as converter drag with the "
                           "car held on the brakes, which the lock-up removes when driving.",
        "converter": "Generic converter: K = 130 rpm/sqrt(N m) (stall about 2250 rpm at 300 N m), "
                     "stall torque ratio 1.8, coupling point 0.85; lock-up from 2nd gear above "
                     "1000 rpm turbine speed (8HP locks up early). Estimates.",
        "shift_rule": "Economy schedule: highest gear with N >= 1000 + 600 T/Tmax rpm and "
                      "T <= 0.85 Tmax; coasting held in gear down to 1000 rpm. Chosen, not "
                      "published.",
        "full_load": "340 N m from 1750 rpm (177 kW / 340 N m version, shared/reference/README); "
                     "150 N m at 750 rpm and 200 N m at 1000 rpm are estimates of the turbo "
                     "low-speed torque. Used by the shift rule only.",
    },
)


def vehicle_from_operating(op: dict, base: Vehicle = VIPER_XF) -> Vehicle | None:
    """The vehicle a workbook's Operating sheet describes, or None when it is ``base`` itself.

    Each key of :data:`thermograph.sheets.schema.VEHICLE_KEYS` present replaces one field of ``base`` (the
    VIPER's Jaguar XF); the rest keep its values and sources. The shift rule's full-load curve is the engine's,
    not the car's: ``base``'s scaled to the workbook's rated torque (Operating ``max_torque_Nm``), so a smaller
    engine is not shifted as if it had the VIPER's 340 N m, with vehicle rows or without. None (the shipped
    cycles) when there is no vehicle row and the rated torque is ``base``'s.

    Parameters
    ----------
    op
        The Operating sheet as read (``graph.metadata["operating"]``).
    base
        The vehicle whose values the absent keys keep.

    Raises
    ------
    ThermographError
        A value that is not what its key expects, naming the key.
    """
    from dataclasses import replace

    from thermograph.sheets.schema import VEHICLE_KEYS, vehicle_value

    keys = [k for k in VEHICLE_KEYS if k in op]
    try:  # the reader has checked it is a number > 0 where given (typed as text, it is still one)
        rated = float(op["max_torque_Nm"]) if not isinstance(op.get("max_torque_Nm"), bool) else None
    except (KeyError, TypeError, ValueError):
        rated = None
    rated = rated if rated is not None and math.isfinite(rated) and rated > 0 else None
    full = max(base.full_load_torque)
    if not keys and (rated is None or abs(rated - full) <= 1e-9 * full):
        return None
    changes, sources = {}, dict(base.sources)
    for key in keys:
        field_name = VEHICLE_KEYS[key][0]
        try:
            changes[field_name] = vehicle_value(key, op[key])
        except ValueError as exc:
            raise ThermographError(str(exc), f"Operating {key}") from None
        sources[field_name] = f"{op[key]} (workbook, Operating {key})"
    if rated is not None and abs(rated - full) > 1e-9 * full:
        scale = rated / full
        changes["full_load_torque"] = tuple(scale * t for t in base.full_load_torque)
        sources["full_load"] = (f"{base.name}'s full-load curve x{scale:.3g}, to the workbook's rated "
                                f"{rated:g} N m (Operating max_torque_Nm)")
    changed = keys + (["full-load curve"] if "full_load_torque" in changes else [])
    changes.setdefault("name", f"{base.name}, changed by the workbook ({', '.join(changed)})")
    return replace(base, sources=sources, **changes)


def vehicle_of(graph) -> Vehicle | None:
    """The vehicle of an engine graph read from a workbook (:func:`vehicle_from_operating`), or None."""
    op = graph.metadata.get("operating") if graph is not None else None
    return vehicle_from_operating(op) if isinstance(op, dict) else None


def vehicle_name(graph) -> str:
    """The car an engine graph's NEDC-based cycles are computed for: its workbook's, else the XF."""
    return (vehicle_of(graph) or VIPER_XF).name

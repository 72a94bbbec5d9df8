"""A new engine from its main dimensions, on one of the shipped circuits (``thermograph generate``).

The PROGEN-like structure (:mod:`thermograph.engine.progen`) is built from the
Table 3.1-3.2 variables; the oil circuit, cooling, friction and combustion rows
are those of a shipped engine (``viper``: Section 5.2-5.3; ``cvh``: Section 3.7),
so the result is a workbook the engineer then edits row by row.

What does not follow from the dimensions is said, not hidden:

- the engine's name and rated range are its own: full-load torque at the VIPER's
  full-load BMEP (340 N m from 1.999 l, 21.4 bar) times the new swept volume, and
  the speed limit at the VIPER's mean piston speed (6500 rev/min with an 83.1 mm
  stroke, 18 m/s) unless given;
- the radiator conductance and the coolant flow through the oil cooler, sized
  for the VIPER, are scaled with the swept volume (heat rejection goes with power,
  power with displacement at the same BMEP and piston speed), a first sizing; so is
  the sump oil OIL_VOL (4.5 l for the VIPER's 2.0 l), refused where it does not fit
  the generated oil pan (BLOCK_LEN x CC_WIDTH x PAN_DEPTH);
- counts and lengths that follow the layout are formula rows of the workbook, so
  they follow NUM_CYL, BORE_SPACE and VT_CONFIG (and an edit of them): one piston
  cooling jet per cylinder (NUM_JETS = NUM_CYL), NUM_CAMS (NUM_CYL + 1) camshaft
  bearings, and the main and head gallery lengths 95/108 and 25/27 BLOCK_LEN (the
  VIPER's 380 and 400 mm at its 432 mm block);
- everything else keeps the shipped engine's value and origin: the friction
  constants of Table 4.1 (FMEP, so they scale with the swept volume already), the
  gas-side constants, the vehicle of the aNEDC.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import fields

from thermograph.engine.dimensions import VIPER_DIMENSIONS, EngineDimensions
from thermograph.errors import GraphError, ThermographError

#: The circuits a new engine can take, by the shipped engine that has them.
LIKE = ("viper", "cvh")
#: Parameters sized for the VIPER that scale with the swept volume.
SCALED_WITH_DISPLACEMENT = ("UA_radiator", "m_coolant_cooler")


def viper_rating() -> tuple[float, float]:
    """The VIPER's full-load BMEP [Pa] (4 pi T / V_d) and mean piston speed at its speed limit [m/s]
    (2 STROKE N / 60), from its rated range (:data:`~thermograph.engine.viper.RATED_RANGE`)."""
    from thermograph.engine.viper import RATED_RANGE
    bmep = 4 * math.pi * RATED_RANGE["max_torque_Nm"] / swept_volume(VIPER_DIMENSIONS)
    return bmep, 2 * VIPER_DIMENSIONS.stroke * RATED_RANGE["max_speed_rpm"] / 60


def swept_volume(dims: EngineDimensions) -> float:
    """Swept volume [m^3]: pi/4 BORE^2 STROKE NUM_CYL."""
    return math.pi / 4 * dims.bore ** 2 * dims.stroke * dims.num_cyl


#: Dimensions that follow the bore and stroke in a real engine but that generate keeps at the VIPER's values
#: unless set (valves, ports, spacing, crank and rod): listed when BORE or STROKE changes.
BORE_STROKE_SIZED = ("BORE_SPACE", "HEAD_WIDTH", "IN_VALVE_DIA", "EX_VALVE_DIA", "MAX_VALVE_LIFT", "PISTON_DEPTH",
                     "CON_ROD", "BRG_DIA", "BRG_LEN", "CRANKPIN_DIA", "CRANKPIN_LEN", "COOL_LEN")


#: Swept volume per cylinder [m^3] and bore [m] of passenger-car gasoline engines, about the VIPER's 0.50 l and
#: 87.5 mm (an estimate of the class, not a published limit): the engines behind the friction model (Patton,
#: Nitschke and Heywood 1989, spark-ignition engines; Table 4.1's constants re-fitted on the VIPER, thesis
#: Section 4.5) and the gas-side constants C1, C2 of QC1C2 chosen for the VIPER (Section 3.5).
SI_CAR_RANGE = {"swept volume per cylinder": (0.25e-3, 0.75e-3, "l", 1e3), "bore": (0.065, 0.100, "mm", 1e3)}


def correlation_range_note(dims: EngineDimensions) -> str | None:
    """A sentence where the new engine lies outside the passenger-car gasoline engines the correlations come
    from (:data:`SI_CAR_RANGE`), else None: a 12 l diesel-like layout generates, but its friction and gas-side
    heat are the SI correlations' extrapolated."""
    values = {"swept volume per cylinder": swept_volume(dims) / dims.num_cyl, "bore": dims.bore}
    out = []
    for what, (lo, hi, unit, k) in SI_CAR_RANGE.items():
        v = values[what]
        if not lo <= v <= hi:
            out.append(f"{what} {v * k:.3g} {unit} (passenger-car gasoline engines: about {lo * k:g}-{hi * k:g} "
                       f"{unit})")
    if not out:
        return None
    return ("outside the engines the correlations were fitted on: " + "; ".join(out) + ". The friction model "
            "(Patton et al. 1989 for spark-ignition engines, Table 4.1's constants fitted on the VIPER) and the "
            "gas-side constants C1, C2 (chosen for the VIPER) are extrapolated there; calibrate the C_ rows against "
            "the engine's own friction data")


def dimensions_with(changes: dict[str, float], base: EngineDimensions = VIPER_DIMENSIONS):
    """``base`` with Table 3.1-3.2 variables changed by their PROMETS names (``{"BORE": 0.0719}``), in SI units.

    A new cylinder count without a bearing count gets NUM_CYL + 1 main bearings (an inline engine).
    Returns the dimensions and the notes on what was assumed."""
    by_promets = {p: f for f, p in EngineDimensions.promets_names().items()}
    unknown = [k for k in changes if k not in by_promets]
    if unknown:
        hints = []
        for k in unknown:
            close = difflib.get_close_matches(k.upper(), by_promets, n=2, cutoff=0.6)
            hints.append(f"{k!r}" + (f" (did you mean {', '.join(close)}?)" if close else ""))
        raise ThermographError(f"unknown dimension {', '.join(hints)}: the Table 3.1-3.2 variables are "
                               f"{', '.join(by_promets)}", location="--set")
    kinds = {f.metadata.get("promets"): f.metadata.get("kind") for f in fields(EngineDimensions)}
    values = {by_promets[k]: int(v) if kinds[k] in ("count", "material", "code") and v == int(v) else v
              for k, v in changes.items()}
    notes = []
    if "NUM_CYL" in changes and "NUM_BEARINGS" not in changes:
        values["num_bearings"] = int(changes["NUM_CYL"]) + 1
        notes.append(f"NUM_BEARINGS = {values['num_bearings']} (NUM_CYL + 1, an inline engine; --set to change)")
    try:
        dims = base.replace(**values)
    except GraphError as exc:
        raise ThermographError("; ".join(exc.problems), location="--set") from None
    ratio = swept_volume(dims) / swept_volume(base)
    if {"BORE", "STROKE"} & set(changes):
        kept = [p for p in BORE_STROKE_SIZED if p not in changes and getattr(base, by_promets[p]) > 0]
        if kept:
            notes.append("kept the VIPER's " + ", ".join(f"{p} {getattr(base, by_promets[p]) * 1e3:g} mm"
                                                         for p in kept)
                         + f" (sized for its {base.bore * 1e3:g} x {base.stroke * 1e3:g} mm bore and stroke; "
                           "--set NAME=M for this engine's)")
    if "OIL_VOL" not in changes and ratio != 1.0:
        # the sump oil goes with the swept volume: 4.5 l for the VIPER's 2.0 l (2.25 l per litre swept)
        dims = dims.replace(oil_vol=base.oil_vol * ratio)
        notes.append(f"OIL_VOL = {dims.oil_vol * 1e3:.4g} l (the VIPER's {base.oil_vol * 1e3:g} l x{ratio:.3g}, "
                     f"with the swept volume; --set OIL_VOL=M3 to change)")
    return dims, notes


def generate(like: str = "viper", changes: dict[str, float] | None = None, *, name: str | None = None,
             cylinders: str = "single", max_speed_rpm: float | None = None, max_torque_Nm: float | None = None):
    """The graph of a new engine and the notes on what was sized or kept.

    Parameters
    ----------
    like
        The shipped engine whose circuit, friction and combustion rows it takes (:data:`LIKE`).
    changes
        Table 3.1-3.2 variables by PROMETS name, SI units (lengths in m, VALVE_ANGLE in rad).
    name
        The engine's name (default: its swept volume and cylinder count).
    cylinders
        ``"single"`` (one representative cylinder) or ``"multi"`` (per cylinder; viper only).
    max_speed_rpm, max_torque_Nm
        Its rated range [rev/min, N m] (default: VIPER's mean piston speed and full-load BMEP).
    """
    if like not in LIKE:
        raise ThermographError(f"unknown engine {like!r} to generate like: expected {' or '.join(LIKE)}",
                               location="--like")
    if cylinders not in ("single", "multi"):
        raise ThermographError(f"expected single or multi, found {cylinders!r}", location="--cylinders")
    dims, notes = dimensions_with(changes or {})
    if like == "viper":
        from thermograph.engine.viper import viper_engine
        g = viper_engine(dims, cylinders=cylinders)
    elif cylinders == "multi":
        raise ThermographError("the cvh circuit has one representative cylinder: use --like viper for "
                               "--cylinders multi", location="--cylinders")
    else:
        from thermograph.engine.cvh import cvh_engine
        g = cvh_engine(dims)
    vd = swept_volume(dims)
    ratio = vd / swept_volume(VIPER_DIMENSIONS)
    g.name = name or f"{vd * 1e3:.1f} l {dims.num_cyl}-cylinder (generated like {like})"
    sized = {}
    for p in SCALED_WITH_DISPLACEMENT:
        if p in g.parameters and g.parameters[p].value.is_Number and ratio != 1.0:
            sized[p] = float(g.parameters[p].value) * ratio
    if sized:
        g = g.with_parameters(**sized)
        notes.append("sized with the swept volume (x" + f"{ratio:.3g}" + "): "
                     + ", ".join(f"{p} {v:.4g} {g.parameters[p].unit}" for p, v in sized.items()))
    bmep, piston_speed = viper_rating()
    torque = max_torque_Nm if max_torque_Nm is not None else bmep * vd / (4 * math.pi)
    speed = max_speed_rpm if max_speed_rpm is not None else piston_speed * 60 / (2 * dims.stroke)
    for what, v in (("--max-speed", speed), ("--max-torque", torque)):
        if not (math.isfinite(v) and v > 0):
            raise ThermographError(f"expected a positive number, found {v:g}", location=what)
    g.metadata["operating"] = {**g.metadata.get("operating", {}), "max_speed_rpm": round(speed, 0),
                               "max_torque_Nm": round(torque, 1)}
    if max_torque_Nm is None or max_speed_rpm is None:
        notes.append(f"rated range {speed:.0f} rev/min, {torque:.0f} N m (the VIPER's mean piston speed and "
                     f"full-load BMEP; --max-speed, --max-torque or the Operating sheet to change)")
    outside = correlation_range_note(dims)
    if outside:
        notes.append(outside)
    notes.append("kept from the shipped engine: the Table 4.1 friction and pump constants, the gas-side "
                 "constants, the thermostat and the aNEDC's vehicle (the VIPER's Jaguar XF; Operating rows "
                 "vehicle_mass_kg, vehicle_gear_ratios ... describe another car)")
    return g, notes

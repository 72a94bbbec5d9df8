"""The declarative schema of an engine workbook: every sheet, its columns, their kinds.

One table (:data:`SHEETS`) describes the workbook; one generic reader
(:func:`thermograph.sheets.workbook.read_workbook`) checks every sheet against it
and one writer writes it back. A header row names the columns (any order, case
and an optional unit in brackets are ignored: ``area [m^2]`` is ``area``);
every following non-empty row is one item.

Column kinds
------------
``name``     an identifier (letters, digits, underscores) usable in formulas.
``number``   a plain number cell (``"0.05 m"`` is an error: units live in the header).
``formula``  a number, an Excel formula ``=PI()*BORE^2/4`` or a bare expression
             ``0.3*N``, parsed safely (never eval'ed) into sympy; names are
             parameters, inputs (N, torque, T_amb, those of Inputs and the time
             ``t`` [s], whose switches ``IF(t<300, ...)`` the run stops at),
             node temperatures ``T_<node>``, switches, signals, ``FMEP_total``
             (the sum of every Friction row's FMEP in kPa, rebuilt at each
             compile: a fuel model that reads it follows added friction rows)
             and the correlation functions (sheet Functions lists them).
``text``     free text, kept verbatim (a description starting with "=" stays text).
``enum``     one of ``values``.
``node``     the name of a node of the Nodes sheet.
``shares``   ``node: fraction; node: fraction`` (fractions are formulas summing
             to 1), or a single node name (fraction 1).
``assign``   ``switch: value; switch: value`` (Events).

Design decisions
----------------
- Parameters: each parameter gets a workbook-scoped defined name pointing at its
  value cell, so Excel and LibreOffice compute ``=PI()*BORE^2/4`` as thermograph
  does; formulas stay symbolic in the graph.
- Materials are lookup rows, not parameters: a node or link using a material
  gets the material's cell expression (a number or a formula over parameters)
  substituted, so the graph keeps the parameters symbolic. The reader keeps the
  rows in ``graph.metadata["materials"]`` so the writer writes them back.
- Heat capacity of solid/fluid nodes, by precedence: ``capacity`` [J/K] if
  given; else ``mass`` [kg] x cp; else ``volume`` [m^3] x density x cp, where cp
  is the row's ``cp`` cell or else the material's cp, and density the
  material's. A fluid's, stream's or film's ``cp`` is the row's cell or else
  the material's cp. The writer always writes the resulting ``capacity``
  expression (and the material name), which reads back to the same graph.
- Conduction links take ``k_a``/``k_b`` from the materials of nodes a/b when the
  cells are empty.
- Oil: rows ``key | value | unit | description``. The row ``name`` gives the
  oil's name (``graph.metadata["oil"]``); every other row is a parameter
  (``oil_A`` [Pa s], ``oil_B`` [K], ``oil_C`` [K], optional ``oil_D``,
  ``oil_F``, ``oil_rho15`` [kg/m^3]) that formulas use by name, e.g.
  ``vogel(T_sump, oil_A, oil_B, oil_C)``. The reader records which parameters
  came from Oil (``graph.metadata["oil_parameters"]``) so they are written back there.
- Operating: ``key | value``; stored in ``graph.metadata["operating"]``; the keys
  ``engine`` (graph name) and ``displacement`` (name of the swept-volume
  parameter, sets ``graph.displacement``) are used by the reader; ``cycle``,
  ``start``, ``ambient_degC`` and ``hot_start`` (``fixed:RPM:NM``) are the
  command line's defaults; ``max_speed_rpm`` and ``max_torque_Nm`` (the rated
  range) make ``run`` warn where a cycle leaves it; ``structural`` (``NUM_CYL=4;
  NUM_BEARINGS=5``) names parameters whose values the rows were generated for (a
  multi-cylinder layout), so that editing one is an error. The optional ``vehicle_*``
  keys of :data:`VEHICLE_KEYS` describe the car the NEDC-based cycles (``nedc``,
  ``anedc``, ``anedc-stop-start``) are computed for; without them those cycles are
  the VIPER's Jaguar XF's (the shipped traces). No other key is accepted.
- Events: one sheet for switches (``type`` = switch: name, initial,
  description) and events (``type`` = event: name, condition, assign, direction).
- Standard inputs (N, torque, T_amb) used by a formula are declared
  automatically; others must be rows of Inputs.
- Sheets ``Functions`` (written by the template) and any unknown sheet are ignored.
- Merged cells read as the sheet shows them in columns of words (``text``,
  ``enum``): a group over six rows is each row's group, a description merged wide
  is that row's description. In any other column a merge is an error, since
  Excel keeps the value in the first cell only and computes the others as empty.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

from thermograph.graph.elements import FRICTION_GROUPS, LINK_KINDS, NODE_KINDS


@dataclass(frozen=True)
class Column:
    """One column of a sheet: header name, kind, whether required, unit and allowed values."""

    name: str
    kind: str
    required: bool = False
    unit: str = ""
    doc: str = ""
    values: tuple[str, ...] = ()

    def header(self) -> str:
        """The header text the writer uses: ``name [unit]``."""
        return f"{self.name} [{self.unit}]" if self.unit else self.name


@dataclass(frozen=True)
class Sheet:
    """One sheet: name, columns, whether the workbook must have it, and what a row is."""

    name: str
    columns: tuple[Column, ...]
    required: bool = False
    doc: str = ""
    key: str = "name"
    extra: dict = field(default_factory=dict)

    def column(self, name: str) -> Column:
        return next(c for c in self.columns if c.name == name)


C = Column
KINDS = ("name", "number", "formula", "text", "enum", "node", "shares", "assign")
FILM_TEMPERATURES = ("outlet", "mean")
EVENT_TYPES = ("switch", "event")
DIRECTIONS = ("-1", "0", "1")

SHEETS: tuple[Sheet, ...] = (
    Sheet("Parameters", (
        C("name", "name", True, doc="parameter name, used in formulas and as an Excel defined name"),
        C("value", "formula", True, doc="a number or a formula over other parameters (=PI()*BORE^2/4)"),
        C("unit", "text", doc="unit of the value, SI (rev/min for speeds, kPa for FMEP)"),
        C("description", "text", doc="what the parameter is"),
        C("origin", "text", doc="where the value comes from (thesis table, teardown, estimate)"),
    ), required=True, doc="named constants: numbers or formulas over other parameters"),
    Sheet("Materials", (
        C("name", "name", True, doc="material name, referenced by Nodes"),
        C("density", "formula", unit="kg/m^3", doc="density"),
        C("cp", "formula", unit="J/(kg K)", doc="specific heat"),
        C("k", "formula", unit="W/(m K)", doc="thermal conductivity"),
        C("description", "text", doc="what the material is"),
    ), doc="material properties used by nodes (capacity from mass or volume) and conduction links"),
    Sheet("Nodes", (
        C("name", "name", True, doc="node name; its temperature is T_<name> in formulas"),
        C("kind", "enum", True, values=NODE_KINDS,
          doc="solid | fluid (states), stream | film (algebraic), boundary (prescribed)"),
        C("material", "text", doc="a row of Materials (cp, density and k when cells are empty)"),
        C("volume", "formula", unit="m^3", doc="volume: capacity = volume x density x cp"),
        C("mass", "formula", unit="kg", doc="mass: capacity = mass x cp (before volume)"),
        C("capacity", "formula", unit="J/K", doc="heat capacity of a solid or fluid (before mass)"),
        C("cp", "formula", unit="J/(kg K)", doc="specific heat of the node's fluid"),
        C("temperature", "formula", unit="K", doc="prescribed temperature of a boundary"),
        C("film_temperature", "enum", values=FILM_TEMPERATURES,
          doc="streams: temperature convective links see (outlet or mean)"),
        C("group", "text", doc="label for audits and reports (block, head, oil ...)"),
        C("initial", "formula", unit="K", doc="own start temperature (else the run's start)"),
        C("description", "text", doc="what the node models"),
    ), required=True, doc="thermal nodes, one per row"),
    Sheet("Links", (
        C("name", "name", True, doc="link name"),
        C("kind", "enum", True, values=LINK_KINDS, doc="conduction | convection | resistance | heat | exchanger"),
        C("a", "node", True, doc="node at end a (Q positive from a to b)"),
        C("b", "node", True, doc="node at end b"),
        C("area", "formula", unit="m^2", doc="area (conduction, convection)"),
        C("dx", "formula", unit="m", doc="distance between element centres (conduction)"),
        C("dx_a", "formula", unit="m", doc="distance from a's centre to the interface (default dx/2)"),
        C("dx_b", "formula", unit="m", doc="distance from b's centre to the interface (default dx/2)"),
        C("k_a", "formula", unit="W/(m K)", doc="conductivity on side a (default: a's material k)"),
        C("k_b", "formula", unit="W/(m K)", doc="conductivity on side b (default: b's material k, else k_a)"),
        C("h", "formula", unit="W/(m^2 K)", doc="heat transfer coefficient (convection)"),
        C("R", "formula", unit="K/W", doc="thermal resistance (resistance)"),
        C("Q", "formula", unit="W", doc="heat flow from a to b (heat)"),
        C("effectiveness", "formula", doc="exchanger effectiveness (Eq. 5.15)"),
        C("mdot_a", "formula", unit="kg/s", doc="exchanger: mass flow on side a"),
        C("mdot_b", "formula", unit="kg/s", doc="exchanger: mass flow on side b"),
        C("cp_b", "formula", unit="J/(kg K)", doc="exchanger: specific heat on side b"),
        C("group", "text", doc="label for audits"),
        C("description", "text", doc="what the link models"),
    ), doc="heat paths between two nodes"),
    Sheet("Flows", (
        C("name", "name", True, doc="flow name"),
        C("from", "node", True, doc="node the mass leaves"),
        C("to", "node", True, doc="node the mass enters"),
        C("mdot", "formula", True, unit="kg/s", doc="mass flow"),
        C("description", "text", doc="what the flow is"),
    ), doc="mass flows carrying enthalpy mdot cp T_from"),
    Sheet("Sources", (
        C("name", "name", True, doc="source name"),
        C("power", "formula", True, unit="W", doc="heat released; may read the time t [s]: IF(t<300,1000,0) is "
                                                   "1 kW for the first 300 s (the run stops at the switch)"),
        C("to", "shares", True, doc="node, or node: fraction; node: fraction (summing to 1)"),
        C("group", "text", doc="label for audits (gas, ...)"),
        C("description", "text", doc="what the source is"),
    ), doc="heat sources shared between nodes"),
    Sheet("Friction", (
        C("name", "name", True, doc="friction term name"),
        C("group", "enum", True, values=FRICTION_GROUPS, doc="crankshaft | reciprocating | valvetrain | auxiliary"),
        C("fmep", "formula", True, unit="kPa", doc="friction mean effective pressure (Eq. 4.5-4.10)"),
        C("heat_to", "shares", doc="node(s) receiving the friction heat; empty: the work leaves the model"),
        C("viscosity_node", "node", doc="node whose temperature sets the viscosity"),
        C("regime", "text", doc="lubrication regime (hydrodynamic, boundary/mixed ...)"),
        C("description", "text", doc="what the term is"),
    ), doc="friction terms; power fmep*1e3*V_d*N/120 [W]"),
    Sheet("Oil", (
        C("key", "name", True, doc="'name' for the oil's name, else a parameter (oil_A, oil_B, oil_C ...)"),
        C("value", "formula", True, doc="the oil's name (row 'name') or a number/formula"),
        C("unit", "text", doc="unit (oil_A [Pa s], oil_B [K], oil_C [K], oil_rho15 [kg/m^3])"),
        C("description", "text", doc="what the constant is"),
    ), key="key", doc="the oil: Vogel constants used as parameters by vogel(T, oil_A, oil_B, oil_C)"),
    Sheet("Operating", (
        C("key", "name", True, doc="engine, displacement, cycle, start, ambient_degC, hot_start, max_speed_rpm, "
                                   "max_torque_Nm, structural; vehicle_mass_kg, vehicle_crr, vehicle_cd, "
                                   "vehicle_frontal_area_m2, vehicle_wheel_radius_m, vehicle_gear_ratios, "
                                   "vehicle_final_drive, vehicle_idle_rpm, vehicle_idle_torque_Nm, "
                                   "vehicle_accessory_power_W, vehicle_name (the car of the NEDC-based cycles)"),
        C("value", "text", True, doc="its value (displacement: name of the swept-volume parameter [m^3])"),
    ), key="key", doc="how the engine is run by default"),
    Sheet("Inputs", (
        C("name", "name", True, doc="input name (N, torque, T_amb are standard)"),
        C("unit", "text", doc="unit"),
        C("nominal", "number", doc="representative value, used when a run has no schedule for it"),
        C("description", "text", doc="what the input is"),
    ), doc="time-varying operating inputs"),
    Sheet("Events", (
        C("name", "name", True, doc="switch or event name"),
        C("type", "enum", True, values=EVENT_TYPES, doc="switch (a discrete variable) or event"),
        C("initial", "number", doc="switch: start value"),
        C("condition", "formula", doc="event: fires when this crosses zero"),
        C("assign", "assign", doc="event: switch: value; switch: value"),
        C("direction", "enum", values=DIRECTIONS, doc="event: 1 rising, -1 falling, 0 both"),
        C("description", "text", doc="what it models"),
    ), doc="switches and the events that change them"),
    Sheet("Signals", (
        C("name", "name", True, doc="signal name, usable in other formulas"),
        C("expression", "formula", True, doc="its value"),
        C("unit", "text", doc="unit"),
    ), doc="named output quantities (fuel flow, exhaust temperature ...); FMEP_total, the sum of every "
           "Friction row's FMEP [kPa], is built in"),
)

#: Operating keys of the vehicle the NEDC is turned into engine speed and torque for (engine layer,
#: :func:`thermograph.engine.vehicle.vehicle_from_operating`): key -> (Vehicle field, unit, what it is, lowest,
#: highest). The ranges catch a slipped unit (a radius in mm, a power in kW), not a design choice. Absent keys keep
#: the VIPER's Jaguar XF values; ``vehicle_gear_ratios`` is text, ratios from first gear separated by ``;``.
VEHICLE_KEYS = {
    "vehicle_name": ("name", "", "what the vehicle is", None, None),
    "vehicle_mass_kg": ("test_mass", "kg", "test (inertia-class) mass", 300.0, 60000.0),
    "vehicle_crr": ("crr", "", "rolling resistance coefficient", 0.0, 0.05),
    "vehicle_cd": ("cd", "", "aerodynamic drag coefficient", 0.05, 2.0),
    "vehicle_frontal_area_m2": ("frontal_area", "m^2", "frontal area", 0.5, 15.0),
    "vehicle_wheel_radius_m": ("wheel_radius", "m", "dynamic rolling radius of the driven tyres", 0.15, 1.0),
    "vehicle_gear_ratios": ("gear_ratios", "", "gearbox ratios from first gear, e.g. 4.714; 3.143; 2.106", 0.3, 10.0),
    "vehicle_final_drive": ("final_drive", "", "axle ratio", 1.0, 10.0),
    "vehicle_idle_rpm": ("idle_rpm", "rev/min", "engine idle speed standing in drive", 300.0, 1500.0),
    "vehicle_idle_torque_Nm": ("idle_torque", "N m", "brake torque at idle standing in drive", 0.0, 500.0),
    "vehicle_accessory_power_W": ("accessory_power", "W", "accessory and gearbox pump power while driving",
                                  0.0, 20000.0),
}


def _constant_formula(value):
    """A formula of numbers alone (``=0.29``, ``=1810*0.98``) as a float; the value itself otherwise. Operating
    values are not parameters, so a formula there may not name one."""
    if not (isinstance(value, str) and value.strip().startswith("=")):
        return value
    from thermograph.errors import ExpressionError
    from thermograph.sheets.formula import parse_formula
    try:
        e = parse_formula(value, names={})
    except ExpressionError:
        raise ValueError(f"a formula in the Operating sheet may hold numbers only (its values are not "
                         f"parameters), found {value!r}") from None
    if not e.is_Number:
        raise ValueError(f"a formula in the Operating sheet must give a number, found {value!r}")
    return float(e)


def vehicle_value(key: str, value):
    """The Operating value of vehicle key ``key`` as the Vehicle field takes it (str, float or a tuple of gear
    ratios); ValueError saying what was expected if it is not one."""
    field, unit, what, lo, hi = VEHICLE_KEYS[key]
    if value is None or (isinstance(value, str) and not value.strip()):
        subject = "the vehicle's " if lo is not None else ""
        raise ValueError(f"the cell is empty: expected {subject}{what}{f' [{unit}]' if unit else ''}; delete the "
                         "row to keep the default car's value")
    if lo is None:
        return str(value).strip()
    unit_text = f" {unit}" if unit else ""
    if key == "vehicle_gear_ratios":
        parts = [p.strip() for p in str(value).split(";")]
        try:
            ratios = tuple(float(p) for p in parts)
        except ValueError:
            ratios = ()
        if not ratios or not all(lo <= r <= hi for r in ratios) or any(b >= a for a, b in zip(ratios, ratios[1:])):
            raise ValueError(f"expected the {what}: numbers in {lo:g}-{hi:g}, falling from first gear, separated by "
                             f"';', found {value!r}")
        return ratios
    value = _constant_formula(value)
    try:
        x = float(value) if not isinstance(value, bool) else math.nan
    except (TypeError, ValueError):
        x = math.nan
    if not (math.isfinite(x) and lo <= x <= hi):
        raise ValueError(f"expected the vehicle's {what} in {lo:g}-{hi:g}{unit_text}, found {value!r}")
    if key == "vehicle_accessory_power_W" and 0 < x < 20:  # no car's accessories draw a few watts: kW typed
        raise ValueError(f"expected the vehicle's {what} in W, found {value!r}: {x:g} kW is {1000 * x:g} W")
    return x


BY_NAME = {s.name: s for s in SHEETS}
#: Rows per sheet: the reader refuses more, the writer's drop-down validation covers as many.
MAX_ROWS = 20000
#: Excel refuses these as defined names (R1C1 row and column references).
EXCEL_RESERVED = ("r", "c")
#: Sheets the reader ignores (documentation written by the template).
IGNORED = ("Functions", "README")

_UNIT_SUFFIX = re.compile(r"\s*\[[^\]]*\]\s*$")


def header_unit(text) -> str | None:
    """The unit a header cell gives in brackets (``area [m^2]`` -> ``m^2``), None without one."""
    m = re.search(r"\[([^\]]*)\]\s*$", str(text))
    return m.group(1).strip() if m else None


def _unit_spelling(unit: str) -> str:
    u = unit.lower().replace("²", "2").replace("³", "3").replace("°", "deg")
    return re.sub(r"[\s^*·.()]", "", u)


def same_unit(written: str, wanted: str) -> bool:
    """Whether a header's unit is the column's, spelt another way (``W/m2K`` is ``W/(m^2 K)``); an empty
    bracket counts as the column's."""
    return not written.strip() or _unit_spelling(written) == _unit_spelling(wanted)


def header_key(text) -> str:
    """The column a header cell names: lower case, unit in brackets dropped."""
    return _UNIT_SUFFIX.sub("", str(text)).strip().lower()


__all__ = ["Column", "Sheet", "SHEETS", "BY_NAME", "IGNORED", "KINDS", "header_key", "header_unit", "same_unit"]

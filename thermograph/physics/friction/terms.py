"""The local-temperature friction model as a table: one :class:`FrictionTerm` per PNH term (thesis Ch. 4,
Eq. 4.5, 4.7, 4.9, 4.10), its viscosity index and the temperature that sets its viscosity, and the per-term
breakdown the compiler and the tests read.

FMEP [kPa]; N [rev/min]; geometry [m] (:class:`PNHGeometry`); temperatures [K].
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from thermograph.physics import oil as _oil
from thermograph.physics.friction.constants import T_REF
from thermograph.physics.friction.crankshaft import (crankshaft_main_bearing_fmep, crankshaft_seal_fmep,
                                                     crankshaft_turbulent_dissipation_fmep)
from thermograph.physics.friction.pumps import coolant_pump_fmep, fuel_pump_fmep, oil_pump_fmep
from thermograph.physics.friction.reciprocating import big_end_bearing_fmep, piston_ring_fmep, piston_skirt_fmep
from thermograph.physics.friction.valvetrain import (cam_bearing_fmep, camshaft_seal_fmep, flat_follower_fmep,
                                                     oscillating_hydrodynamic_fmep, oscillating_mixed_fmep,
                                                     roller_follower_fmep)
from thermograph.physics.friction.viscosity import vogel_viscosity_factor


@dataclass(frozen=True)
class PNHGeometry:
    """Engine geometry for the PNH terms, SI units.

    Attributes
    ----------
    B
        Bore. [m]
    S
        Stroke. [m]
    n_c
        Number of cylinders. [-]
    D_b, L_b, n_b
        Main bearing diameter [m], length [m], count [-].
    D_be, L_be, n_be
        Big-end bearing diameter [m], length [m], count [-].
    n_cb
        Number of camshaft bearings. [-]
    n_v
        Number of valves. [-]
    L_v
        Maximum valve lift. [m]
    r_c
        Compression ratio (legacy gas-loading term). [-]
    """

    B: float
    S: float
    n_c: int
    D_b: float
    L_b: float
    n_b: int
    D_be: float
    L_be: float
    n_be: int
    n_cb: int
    n_v: int
    L_v: float
    r_c: float = 10.0


@dataclass(frozen=True)
class FrictionTerm:
    """One row of the friction term table.

    Attributes
    ----------
    name
        Term name (the FMEP column ``FMEP:<name>``).
    group
        ``crankshaft``, ``reciprocating``, ``valvetrain`` or ``auxiliary``.
    regime
        Lubrication regime assumed by the thesis: ``hydrodynamic``, ``mixed``,
        ``boundary``, ``turbulent`` (inertial), ``rolling`` or ``drive`` (pump load).
    n
        Viscosity index of ``(mu/mu_0)^n``; 0 means no viscosity dependence.
    temperature
        What sets the viscosity: ``bearing_film`` (main bearing film T_b1),
        ``liner_mid`` (mid-stroke liner metal), ``head_mean`` (mean of intake- and
        exhaust-side head metal), ``sump_oil`` (bulk oil), or None.
    function
        The FMEP function [kPa] at mu_0.
    arguments
        Its geometric/operating argument names (PNHGeometry fields and ``N``).
    scaling
        ``whole``: multiply the function's result by the factor; ``argument``: pass the
        factor as the function's ``factor`` argument (pumps, Eq. 4.10).
    equation
        Thesis equation.
    """

    name: str
    group: str
    regime: str
    n: float
    temperature: str | None
    function: Callable
    arguments: tuple[str, ...]
    scaling: str = "whole"
    equation: str = ""
    constants: dict = field(default_factory=dict)


#: Local-temperature friction model (thesis Ch. 4): one row per term. Flat followers
#: (VIPER); use ``roller_follower`` in place of ``flat_follower`` for roller engines.
FRICTION_TERMS: tuple[FrictionTerm, ...] = (
    FrictionTerm("crank_seals", "crankshaft", "boundary", 0.0, None, crankshaft_seal_fmep,
                 ("D_b", "B", "S", "n_c"), equation="4.5"),
    FrictionTerm("main_bearings", "crankshaft", "hydrodynamic", 1.0, "bearing_film", crankshaft_main_bearing_fmep,
                 ("N", "D_b", "L_b", "n_b", "B", "S", "n_c"), equation="4.5"),
    FrictionTerm("turbulent_dissipation", "crankshaft", "turbulent", 0.0, None, crankshaft_turbulent_dissipation_fmep,
                 ("N", "D_b", "n_b", "n_c"), equation="4.5"),
    FrictionTerm("piston_skirt", "reciprocating", "hydrodynamic", 0.5, "liner_mid", piston_skirt_fmep,
                 ("N", "B", "S"), equation="4.7"),
    FrictionTerm("piston_rings", "reciprocating", "hydrodynamic", 0.5, "liner_mid", piston_ring_fmep,
                 ("N", "B"), equation="4.7"),
    FrictionTerm("big_ends", "reciprocating", "hydrodynamic", 1.0, "bearing_film", big_end_bearing_fmep,
                 ("N", "D_be", "L_be", "n_be", "B", "S", "n_c"), equation="4.7"),
    FrictionTerm("cam_seals", "valvetrain", "boundary", 0.0, None, camshaft_seal_fmep, (), equation="4.9"),
    FrictionTerm("cam_bearings", "valvetrain", "hydrodynamic", 1.0, "head_mean", cam_bearing_fmep,
                 ("N", "n_cb", "B", "S", "n_c"), equation="4.9"),
    FrictionTerm("flat_follower", "valvetrain", "mixed", 0.0, None, flat_follower_fmep,
                 ("N", "n_v", "S", "n_c"), equation="4.9"),
    FrictionTerm("oscillating_hydrodynamic", "valvetrain", "hydrodynamic", 1.0, "head_mean",
                 oscillating_hydrodynamic_fmep, ("N", "L_v", "n_v", "B", "S", "n_c"), equation="4.9"),
    FrictionTerm("oscillating_mixed", "valvetrain", "mixed", 0.0, None, oscillating_mixed_fmep,
                 ("N", "L_v", "n_v", "S", "n_c"), equation="4.9"),
    FrictionTerm("coolant_pump", "auxiliary", "drive", 0.0, None, coolant_pump_fmep, ("N",), equation="4.10"),
    FrictionTerm("oil_pump", "auxiliary", "drive", 0.6, "sump_oil", oil_pump_fmep, ("N",),
                 scaling="argument", equation="4.10"),
    FrictionTerm("fuel_pump", "auxiliary", "drive", 0.5, "sump_oil", fuel_pump_fmep, ("N",),
                 scaling="argument", equation="4.10"),
)

#: Alternative valvetrain row for roller-follower engines (replaces ``flat_follower``).
ROLLER_FOLLOWER_TERM = FrictionTerm("roller_follower", "valvetrain", "rolling", 0.0, None, roller_follower_fmep,
                                    ("N", "n_v", "S", "n_c"), equation="3.29")

GROUPS = ("crankshaft", "reciprocating", "valvetrain", "auxiliary")


def term_fmep(term: FrictionTerm, N, geometry: PNHGeometry, factor=1.0):
    """FMEP of one table row with its viscosity factor applied.

    Parameters
    ----------
    term
        A row of :data:`FRICTION_TERMS`.
    N
        Engine speed. [rev/min]
    geometry
        Engine geometry.
    factor
        ``(mu/mu_0)^n`` for this term (ignored when ``term.n == 0``). [-]

    Returns
    -------
    FMEP. [kPa]
    """
    values = {"N": N, **{k: getattr(geometry, k) for k in geometry.__dataclass_fields__}}
    args = [values[a] for a in term.arguments]
    if term.n == 0:
        return term.function(*args)
    if term.scaling == "argument":
        return term.function(*args, factor=factor)
    return term.function(*args) * factor


def local_fmep_breakdown(N, geometry: PNHGeometry, T=None, terms: tuple = FRICTION_TERMS, T_0=T_REF,
                         B_vogel=_oil.FORD_913C.B, C_vogel=_oil.FORD_913C.C):
    """All terms and group sums of the local-temperature model.

    Parameters
    ----------
    N
        Engine speed. [rev/min]
    geometry
        Engine geometry.
    T
        Mapping from temperature key (``bearing_film``, ``liner_mid``, ``head_mean``,
        ``sump_oil``) to temperature [K]; missing keys are taken fully warm (T_0).
    terms
        The term table.
    T_0
        Fully warm reference temperature. [K]
    B_vogel, C_vogel
        Vogel constants of the oil [K] (A cancels in the ratio).

    Returns
    -------
    dict
        FMEP [kPa] by term name, by group, plus ``rubbing`` (crankshaft +
        reciprocating + valvetrain) and ``total``.
    """
    T = dict(T or {})
    out = {}
    for term in terms:
        factor = 1.0
        if term.n != 0:
            T_term = T.get(term.temperature, T_0)
            factor = vogel_viscosity_factor(T_term, term.n, T_0, B_vogel, C_vogel)
        out[term.name] = term_fmep(term, N, geometry, factor)
    for g in GROUPS:
        out[g] = sum(out[t.name] for t in terms if t.group == g)
    out["rubbing"] = out["crankshaft"] + out["reciprocating"] + out["valvetrain"]
    out["total"] = out["rubbing"] + out["auxiliary"]
    return out

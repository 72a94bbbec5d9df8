"""Main engine dimensions for the PROGEN-like generator (thesis Tables 3.1 and 3.2).

:class:`EngineDimensions` holds every block variable of Table 3.1 and head variable
of Table 3.2 of the thesis, in SI units (lengths in m, angles in rad), plus the few
bearing and oil-gallery dimensions the generator also needs (Table 5.1 and
Section 5.2-5.6) and the ten PROGEN scaling factors (Section 3.2: "wall
thicknesses in the coolant jacket, cylinders and crankcase, coolant volume in the
head, block and auxiliaries and thickness of the piston ring pack"; the thesis has
ten and names seven, the other three are chosen here).

:func:`thermograph.engine.progen.build_structure` turns them into graph parameters
named like the PROMETS names (``BORE``, ``STROKE``, ``WALL_TH1`` ...), and every
element volume, area and distance into formulas of those.

``VIPER_DIMENSIONS`` is the thesis's engine, the 2.0 l I4 GTDI ("VIPER", Ford
2.0 EcoBoost / JLR 2.0 Si4). The thesis says its Table 3.1/3.2 values were measured
in a teardown but does not print them, so each value here says where it comes from:
public data (cited), the thesis, a comparable engine, or an estimate stated as such.

The ten scaling factors (all 1 by default; "not required to be altered before
PROGEN runs", Section 3.2):

==================  ==========================================================
SF_CYL_WALL         cylinder wall thickness (WALL_TH1): liner element volumes and
                    the wall conduction areas
SF_JACKET_WALL      thickness of the block's outer coolant-jacket wall
SF_CRANKCASE_WALL   crankcase wall thickness (upper and lower crankcase)
SF_COOL_HEAD        coolant volume in the head
SF_COOL_BLOCK       coolant volume in the block jacket
SF_COOL_AUX         coolant volume in the auxiliaries (pump, hoses, heater circuit)
SF_RING_PACK        radial thickness of the piston ring belt (ring pack)
SF_HEAD_WALL        head metal: fire-deck thickness and metal share of the port and
                    cam-carrier zones
SF_PISTON_WALL      piston crown and skirt wall thickness
SF_CRANKSHAFT       crankshaft webs and counterweights (volume)
==================  ==========================================================
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import Mapping

from thermograph.errors import GraphError


def _f(promets: str, unit: str, description: str, table: str = "", kind: str = "length"):
    return field(metadata={"promets": promets, "unit": unit, "description": description,
                           "table": table, "kind": kind})


#: Largest length of Tables 3.1-3.2 taken as meant [m]; a main gallery of a large engine is about 1.5 m.
MAX_LENGTH_M = 3.0


@dataclass(frozen=True)
class EngineDimensions:
    """Table 3.1 and 3.2 variables of an engine, bearings, galleries and scaling factors.

    Lengths are in m, angles in rad, conductivities in W/(m K). A value of -1 means
    "unknown" where the thesis allows it (LINER_TH: no liner; HEAD_WIDTH,
    IN_VALVE_DIA, EX_VALVE_DIA: the generator uses its template formula instead).
    Material codes: 1 = aluminium alloy, 2 = cast iron. ``sources`` maps a field
    name to where its value comes from (it becomes the parameter's origin).
    Each field's metadata gives its PROMETS name, unit and description.
    """

    # --- Table 3.1, block variables
    bore: float = _f("BORE", "m", "cylinder bore", "3.1")
    stroke: float = _f("STROKE", "m", "engine stroke", "3.1")
    num_cyl: int = _f("NUM_CYL", "", "number of cylinders", "3.1", "count")
    wall_th1: float = _f("WALL_TH1", "m", "total wall thickness surrounding the cylinder (liner plus block "
                         "wall, bore to coolant jacket)", "3.1")
    cool_len: float = _f("COOL_LEN", "m", "mean coolant passage height of the jacket surrounding the "
                         "cylinders", "3.1")
    cool_th: float = _f("COOL_TH", "m", "mean coolant passage width of the jacket surrounding the "
                        "cylinders", "3.1")
    bore_space: float = _f("BORE_SPACE", "m", "distance between bore centres", "3.1")
    liner_th: float = _f("LINER_TH", "m", "liner thickness (-1 for no liner)", "3.1", "optional")
    head_width: float = _f("HEAD_WIDTH", "m", "head width: mean distance between intake and exhaust "
                           "manifold faces (-1 for unknown)", "3.1", "optional")
    liner_mat: int = _f("LINER_MAT", "", "liner material (1 aluminium alloy, 2 cast iron)", "3.1", "material")
    head_mat: int = _f("HEAD_MAT", "", "head material (1 aluminium alloy, 2 cast iron)", "3.1", "material")
    blk_mat: int = _f("BLK_MAT", "", "block material (1 aluminium alloy, 2 cast iron)", "3.1", "material")
    ptn_mat: int = _f("PTN_MAT", "", "piston material (1 aluminium alloy, 2 cast iron)", "3.1", "material")
    piston_depth: float = _f("PISTON_DEPTH", "m", "piston depth, crown face to skirt bottom", "3.1")
    con_rod: float = _f("CON_ROD", "m", "connecting rod length between the bearing centres", "3.1")
    ring1top: float = _f("RING1TOP", "m", "distance from the piston crown to the top of the 1st ring", "3.1")
    pack_hgt: float = _f("PACK_HGT", "m", "ring pack height", "3.1")
    deltac: float = _f("DELTAC", "m", "distance between the inside and outside edge of a ring (radial "
                       "width, mean of the 3 rings)", "3.1")
    ring_thk: float = _f("RING_THK", "m", "piston ring (axial) thickness, mean of the 3 rings", "3.1")
    rings_k: float = _f("RINGS_K", "W/(m K)", "piston ring thermal conductivity", "3.1", "conductivity")
    num_bearings: int = _f("NUM_BEARINGS", "", "number of main bearings", "3.1", "count")
    # --- Table 3.2, head variables
    a2in: float = _f("A2IN", "m", "intake port vertical dimension", "3.2")
    b2in: float = _f("B2IN", "m", "intake port horizontal dimension", "3.2")
    fin: float = _f("FIN", "m", "distance between head gasket and intake port bottom", "3.2")
    in_valve_dia: float = _f("IN_VALVE_DIA", "m", "intake valve diameter (-1 for unknown)", "3.2", "optional")
    ex_port_length: float = _f("EX_PORT_LENGTH", "m", "exhaust port length", "3.2")
    a2ex: float = _f("A2EX", "m", "exhaust port vertical dimension", "3.2")
    b2ex: float = _f("B2EX", "m", "exhaust port horizontal dimension", "3.2")
    fex: float = _f("FEX", "m", "distance between head gasket and exhaust port exit bottom", "3.2")
    ex_valve_dia: float = _f("EX_VALVE_DIA", "m", "exhaust valve diameter (-1 for unknown)", "3.2", "optional")
    valve_angle: float = _f("VALVE_ANGLE", "rad", "valve included angle", "3.2", "angle")
    max_valve_lift: float = _f("MAX_VALVE_LIFT", "m", "maximum valve lift", "3.2")
    num_in_valve: int = _f("NUM_IN_VALVE", "", "number of intake valves per cylinder", "3.2", "count")
    num_ex_valve: int = _f("NUM_EX_VALVE", "", "number of exhaust valves per cylinder", "3.2", "count")
    vt_config: int = _f("VT_CONFIG", "", "valvetrain configuration: 1 SOHC finger follower, 2 SOHC rocker "
                        "arm, 3 direct-acting SOHC, 4 direct-acting DOHC, 5 OHV", "3.2", "code")
    follower_type: int = _f("FOLLOWER_TYPE", "", "follower type: 1 flat, 2 roller", "3.2", "code")
    # --- bearings and oil galleries (thesis Table 5.1, Sections 5.2-5.6)
    brg_dia: float = _f("BRG_DIA", "m", "main bearing journal diameter", "5.1")
    brg_len: float = _f("BRG_LEN", "m", "main bearing length", "5.1")
    shell_th: float = _f("SHELL_TH", "m", "main bearing shell wall thickness", "5.4")
    crankpin_dia: float = _f("CRANKPIN_DIA", "m", "crankpin (big-end bearing) diameter")
    crankpin_len: float = _f("CRANKPIN_LEN", "m", "crankpin (big-end bearing) length")
    main_gal_len: float = _f("MAIN_GAL_LEN", "m", "main oil gallery length (-1: template 95/108 BLOCK_LEN, the "
                             "VIPER's 380 mm at its 432 mm block)", "", "optional")
    main_gal_dia: float = _f("MAIN_GAL_DIA", "m", "main oil gallery diameter")
    head_gal_len: float = _f("HEAD_GAL_LEN", "m", "length of one head oil gallery (-1: template 25/27 "
                             "BLOCK_LEN, the VIPER's 400 mm at its 432 mm block)", "", "optional")
    head_gal_dia: float = _f("HEAD_GAL_DIA", "m", "head oil gallery diameter")
    num_head_gal: int = _f("NUM_HEAD_GAL", "", "number of head oil galleries", "", "count")
    oil_vol: float = _f("OIL_VOL", "m^3", "sump oil volume in circulation", "", "volume")
    # --- the ten scaling factors (Section 3.2)
    sf_cyl_wall: float = _f("SF_CYL_WALL", "", "scales the cylinder wall thickness WALL_TH1", "", "factor")
    sf_jacket_wall: float = _f("SF_JACKET_WALL", "", "scales the outer coolant-jacket wall thickness", "",
                               "factor")
    sf_crankcase_wall: float = _f("SF_CRANKCASE_WALL", "", "scales the crankcase wall thickness", "", "factor")
    sf_cool_head: float = _f("SF_COOL_HEAD", "", "scales the coolant volume in the head", "", "factor")
    sf_cool_block: float = _f("SF_COOL_BLOCK", "", "scales the coolant volume in the block", "", "factor")
    sf_cool_aux: float = _f("SF_COOL_AUX", "", "scales the coolant volume in the auxiliaries", "", "factor")
    sf_ring_pack: float = _f("SF_RING_PACK", "", "scales the radial thickness of the ring belt", "", "factor")
    sf_head_wall: float = _f("SF_HEAD_WALL", "", "scales the head deck thickness and the head metal share",
                             "", "factor")
    sf_piston_wall: float = _f("SF_PISTON_WALL", "", "scales the piston crown and skirt thickness", "",
                               "factor")
    sf_crankshaft: float = _f("SF_CRANKSHAFT", "", "scales the crankshaft web and counterweight volume", "",
                              "factor")
    sources: Mapping[str, str] = field(default_factory=dict, compare=False,
                                       metadata={"kind": "meta"})

    def __post_init__(self):
        problems = self.problems()
        if problems:
            raise GraphError(problems, location="EngineDimensions")

    # ------------------------------------------------------------------ checks
    def problems(self) -> list[str]:
        """Every inconsistency of the dimensions (empty when they are usable)."""
        out = []
        for f in fields(self):
            kind = f.metadata.get("kind")
            if kind == "meta":
                continue
            v = getattr(self, f.name)
            name = f.metadata["promets"]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                out.append(f"{name} = {v!r}: expected a finite number [{f.metadata['unit'] or '-'}]")
                continue
            if kind in ("count",) and (v != int(v) or v < 1):
                out.append(f"{name} = {v!r}: expected a whole number >= 1")
            elif kind == "material" and v not in (1, 2):
                out.append(f"{name} = {v!r}: expected 1 (aluminium alloy) or 2 (cast iron), as in Table 3.1")
            elif kind == "code":
                top = 5 if name == "VT_CONFIG" else 2
                if v != int(v) or not 1 <= v <= top:
                    out.append(f"{name} = {v!r}: expected a code 1..{top} (Table 3.2)")
            elif kind == "optional" and not (v > 0 or v == -1):
                out.append(f"{name} = {v!r}: expected a positive length [m] or -1 for "
                           f"{'no liner' if name == 'LINER_TH' else 'the template formula'}")
            elif kind in ("length", "conductivity", "volume", "factor", "angle") and not v > 0:
                out.append(f"{name} = {v!r}: expected a positive value [{f.metadata['unit'] or '-'}]")
            elif kind in ("length", "optional") and v > MAX_LENGTH_M:  # mm typed as m: 87.5 for 0.0875
                out.append(f"{name} = {v!r} m: no engine dimension is {MAX_LENGTH_M:g} m or more; lengths are in m "
                           f"(did you mean {v / 1000:g} m, {v:g} mm?)")
        if out:
            return out
        # geometric consistency the generator's templates rely on
        if self.liner_th >= self.wall_th1:
            out.append(f"LINER_TH = {self.liner_th:g} m must be less than WALL_TH1 = {self.wall_th1:g} m "
                       f"(WALL_TH1 is the liner plus the block wall)")
        if self.ring1top + self.pack_hgt >= self.piston_depth:
            out.append(f"RING1TOP + PACK_HGT = {self.ring1top + self.pack_hgt:g} m must be less than "
                       f"PISTON_DEPTH = {self.piston_depth:g} m (the skirt lies below the ring pack)")
        if self.ring1top + self.pack_hgt / 2 > self.stroke / 3:
            out.append(f"the ring pack centre RING1TOP + PACK_HGT/2 = {self.ring1top + self.pack_hgt / 2:g} m "
                       f"lies more than STROKE/3 = {self.stroke / 3:g} m below the crown: the liner "
                       f"elements (thirds of the ring travel) would reach below the stroke")
        if self.piston_depth >= self.ring1top + 4 * self.stroke / 3:
            out.append(f"PISTON_DEPTH = {self.piston_depth:g} m: the skirt centre would stay below the mid-stroke "
                       f"liner element over the whole stroke (needs PISTON_DEPTH < RING1TOP + 4/3 STROKE)")
        if self.deltac >= self.bore / 4:
            out.append(f"DELTAC = {self.deltac:g} m is not a ring radial width for BORE = {self.bore:g} m")
        if not self.valve_angle < math.pi / 2:
            out.append(f"VALVE_ANGLE = {self.valve_angle:g} rad: an included angle of a pent roof is below "
                       f"pi/2 rad (90 deg); the value is in radians")
        if self.shell_th >= self.brg_dia / 4:
            out.append(f"SHELL_TH = {self.shell_th:g} m is not a shell wall for BRG_DIA = {self.brg_dia:g} m")
        return out

    # ------------------------------------------------------------------ helpers
    def replace(self, **changes) -> "EngineDimensions":
        """A copy with some fields changed (checked again)."""
        return replace(self, **changes)

    def scaled(self, bore: float = 1.0, stroke: float = 1.0) -> "EngineDimensions":
        """A copy with bore and stroke multiplied by the given factors (everything else kept)."""
        return replace(self, bore=self.bore * bore, stroke=self.stroke * stroke)

    @staticmethod
    def promets_names() -> dict[str, str]:
        """Field name -> PROMETS (parameter) name."""
        return {f.name: f.metadata["promets"] for f in fields(EngineDimensions) if f.metadata.get("promets")}

    def rows(self) -> list[tuple[str, float, str, str, str]]:
        """(PROMETS name, value, unit, description, origin) for every variable, in table order."""
        out = []
        for f in fields(self):
            if f.metadata.get("kind") == "meta":
                continue
            table = f.metadata["table"]
            desc = f.metadata["description"] + (f" (thesis Table {table})" if table in ("3.1", "3.2") else "")
            out.append((f.metadata["promets"], getattr(self, f.name), f.metadata["unit"], desc,
                        self.sources.get(f.name, "")))
        return out


#: Source notes for the VIPER values.
_PUBLIC = "public data: Ford 2.0 EcoBoost / JLR 2.0 GTDI (shared/reference/README.md)"
_EST = "estimate (not published for VIPER; the thesis's teardown values are not printed)"
_VIPER_SOURCES = {
    "bore": f"{_PUBLIC}: 87.5 mm",
    "stroke": f"{_PUBLIC}: 83.1 mm",
    "num_cyl": f"{_PUBLIC}: inline 4",
    "wall_th1": f"{_EST}: 2 mm liner plus 4 mm aluminium to the jacket; the siamesed bore bridge leaves "
                f"(BORE_SPACE - BORE)/2 = 4.25 mm each side",
    "cool_len": f"{_EST}: jacket a little deeper than the stroke, covering the ring travel",
    "cool_th": f"{_EST}: 7 mm, typical of die-cast jackets",
    "bore_space": f"{_EST}: 96 mm, the spacing of the Ford Duratec HE / Mazda L family the engine derives "
                  f"from (not confirmed for VIPER)",
    "liner_th": f"{_EST}: 2 mm cast-in iron liner (cast-in liners: public data)",
    "head_width": f"{_EST}: about 2.35 bores, typical of DOHC 4-valve heads",
    "liner_mat": f"{_PUBLIC}: cast-in iron liners",
    "head_mat": f"{_PUBLIC}: aluminium head",
    "blk_mat": f"{_PUBLIC}: aluminium block",
    "ptn_mat": "aluminium pistons (universal for this class of engine)",
    "piston_depth": "comparable engine: Mazda LF (87.5 x 83.1 mm, same family) piston height 51.0 mm, "
                    "Mazda workshop data; estimate for VIPER",
    "con_rod": f"{_EST}: 155 mm, connecting-rod to crank-radius ratio 3.7 (typical 3.5-4.5)",
    "ring1top": f"{_EST}: 5.5 mm top land (turbocharged direct injection)",
    "pack_hgt": f"{_EST}: rings 1.2 + 1.2 + 2.0 mm with two 3.3 mm lands",
    "deltac": f"{_EST}: ring radial width about BORE/25 (groove depths of 87.5 mm bore pistons are 4-4.7 mm)",
    "ring_thk": f"{_EST}: mean of 1.2, 1.2 and 2.0 mm rings",
    "rings_k": f"{_EST}: nitrided steel and grey-iron rings, 40-50 W/(m K)",
    "num_bearings": f"{_PUBLIC}: 5 main bearings",
    "a2in": f"{_EST}", "b2in": f"{_EST}", "fin": f"{_EST}",
    "in_valve_dia": f"{_EST}: 35 mm (0.40 bore, typical of 4-valve heads)",
    "ex_port_length": f"{_EST}: individual exhaust ports to a separate manifold",
    "a2ex": f"{_EST}", "b2ex": f"{_EST}", "fex": f"{_EST}",
    "ex_valve_dia": f"{_EST}: 30 mm (0.34 bore)",
    "valve_angle": f"{_EST}: 40 deg included angle",
    "max_valve_lift": f"{_EST}: 8.5 mm",
    "num_in_valve": f"{_PUBLIC}: 4 valves per cylinder",
    "num_ex_valve": f"{_PUBLIC}: 4 valves per cylinder",
    "vt_config": f"{_PUBLIC}: DOHC with direct-acting mechanical buckets",
    "follower_type": f"{_PUBLIC}: flat (mechanical bucket) followers",
    "brg_dia": f"{_PUBLIC}: 52 mm main journal; thesis Table 5.1 uses 53 mm for the flow model; 52 mm x "
               f"18 mm reproduces the Table 5.4 journal volume 3.82e-5 m^3",
    "brg_len": "thesis Table 5.1: 18 mm",
    "shell_th": "chosen so that the shell volume equals thesis Table 5.4 (4.16e-6 m^3) for the 52 x 18 mm "
                "bearing; real shells of this size are 1.5-2.5 mm",
    "crankpin_dia": f"{_EST}: 47 mm (about 0.9 of the main journal)",
    "crankpin_len": f"{_EST}: 20 mm",
    "main_gal_len": "-1: the template 95/108 BLOCK_LEN, 380 mm at the VIPER's 432 mm block: thesis Section "
                    "2.4.2 (Roberts et al. [47]), a 380 mm gallery 'representative of the VIPER oil gallery'",
    "main_gal_dia": f"{_EST}: 12 mm drilling",
    "head_gal_len": f"-1: the template 25/27 BLOCK_LEN, 400 mm at the VIPER's 432 mm head ({_EST})",
    "head_gal_dia": f"{_EST}: 8 mm drilling",
    "num_head_gal": "thesis Section 5.2: two parallel head galleries",
    "oil_vol": f"{_EST}: public fill volumes of the 2.0 EcoBoost disagree (4.1 l and 5.4 l with filter); "
               f"4.5 l taken as the sump oil in circulation",
}
_VIPER_SOURCES.update({f"sf_{n}": "PROGEN default 1 (thesis Section 3.2)" for n in (
    "cyl_wall", "jacket_wall", "crankcase_wall", "cool_head", "cool_block", "cool_aux", "ring_pack",
    "head_wall", "piston_wall", "crankshaft")})

#: The VIPER engine (2.0 l I4 GTDI of the thesis), SI units; sources in ``.sources``.
VIPER_DIMENSIONS = EngineDimensions(
    bore=0.0875, stroke=0.0831, num_cyl=4, wall_th1=0.006, cool_len=0.095, cool_th=0.007,
    bore_space=0.096, liner_th=0.002, head_width=0.205, liner_mat=2, head_mat=1, blk_mat=1, ptn_mat=1,
    piston_depth=0.051, con_rod=0.155, ring1top=0.0055, pack_hgt=0.011, deltac=0.0035, ring_thk=0.0015,
    rings_k=45.0, num_bearings=5,
    a2in=0.030, b2in=0.040, fin=0.035, in_valve_dia=0.035, ex_port_length=0.065, a2ex=0.026, b2ex=0.034,
    fex=0.030, ex_valve_dia=0.030, valve_angle=math.radians(40.0), max_valve_lift=0.0085, num_in_valve=2,
    num_ex_valve=2, vt_config=4, follower_type=1,
    brg_dia=0.052, brg_len=0.018, shell_th=0.00138, crankpin_dia=0.047, crankpin_len=0.020,
    main_gal_len=-1, main_gal_dia=0.012, head_gal_len=-1, head_gal_dia=0.008, num_head_gal=2,
    oil_vol=4.5e-3,
    sf_cyl_wall=1.0, sf_jacket_wall=1.0, sf_crankcase_wall=1.0, sf_cool_head=1.0, sf_cool_block=1.0,
    sf_cool_aux=1.0, sf_ring_pack=1.0, sf_head_wall=1.0, sf_piston_wall=1.0, sf_crankshaft=1.0,
    sources=_VIPER_SOURCES,
)

__all__ = ["EngineDimensions", "VIPER_DIMENSIONS"]

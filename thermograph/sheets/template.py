"""The empty, documented engine workbook that ``thermograph new PATH`` writes.

Every sheet of :data:`thermograph.sheets.schema.SHEETS` with its header row
(a comment on each header cell says what the column holds, its unit and
whether it is required), drop-down lists for kinds, link kinds, friction
groups, materials and node names, one example row per sheet (a tiny engine
that reads and runs), and a sheet ``Functions`` listing every function a
formula may call with its argument units. The example values are round
illustrative numbers, not a calibrated engine.
"""

from __future__ import annotations

from pathlib import Path

import sympy as sp

from thermograph.errors import WorkbookError
from thermograph.graph import EngineGraph
from thermograph.physics import registry
from thermograph.sheets.functions import REGISTRY

R = dict(real=True)


def example_graph() -> EngineGraph:
    """The one-row-per-sheet example engine of the template."""
    g = EngineGraph("my_engine", displacement="V_d")
    N = g.input("N")
    g.input("torque")
    T_amb = g.input("T_amb")
    P = g.parameter
    bore = P("BORE", 0.0875, "m", "cylinder bore", "example value")
    stroke = P("STROKE", 0.083, "m", "piston stroke", "example value")
    cyl = P("NUM_CYL", 4, "", "number of cylinders", "example value")
    P("V_d", sp.pi * bore ** 2 / 4 * stroke * cyl, "m^3", "swept volume of all cylinders", "formula")
    for name, value, unit, doc in (("oil_A", 6.9e-5, "Pa s", "Vogel A"), ("oil_B", 979.0, "K", "Vogel B"),
                                   ("oil_C", 158.15, "K", "Vogel C")):
        P(name, value, unit, doc, "example oil (Vogel equation, thesis Eq. 4.12)")
    A, B, C = (sp.Symbol(n, **R) for n in ("oil_A", "oil_B", "oil_C"))
    g.solid("block", 20.0 * sp.Integer(900), "block", "engine block (mass x aluminium cp)")
    g.fluid("sump", 4.5 * sp.Integer(2000), 2000, "oil", "sump oil")
    g.stream("gallery", 2000, "mean", "oil", "main oil gallery")
    g.boundary("ambient", T_amb, description="surrounding air")
    g.convection("block_air", "block", "ambient", area=0.5, h=10, group="ambient",
                 description="natural convection to the air (thesis Section 3.8)")
    g.resistance("radiator", "block", "ambient", sp.Rational(1, 60), group="coolant",
                 description="coolant and radiator lumped into one conductance, 60 W/K (illustrative)")
    g.convection("gallery_wall", "block", "gallery", area=0.012, h=300, group="oil")
    g.resistance("sump_block", "sump", "block", 0.05)
    mdot = sp.Rational(1, 150000) * N + sp.Rational(1, 500)  # 0.022 kg/s at 3000 rev/min
    g.flow("pump", "sump", "gallery", mdot, "oil pump")
    g.flow("drain", "gallery", "sump", mdot, "return to the sump")
    g.source("gas_heat", 3.0 * N, {"block": sp.Rational(7, 10), "sump": sp.Rational(3, 10)}, "gas",
             "heat from the working gas (illustrative)")
    T_blk = sp.Symbol("T_block", **R)
    g.friction("bearings", 0.004 * N * registry.call("vogel", T_blk, A, B, C) / registry.call(
        "vogel", 363.15, A, B, C), "crankshaft", "sump", viscosity_node="block", regime="hydrodynamic",
        description="viscosity ratio to the fully warm state")
    g.switch("warm", 0.0, "1 once the block passed 80 degC (an example: formulas may read a switch, e.g. a "
                          "thermostat that opens once)")
    g.event("warmed_up", T_blk - 353.15, {"warm": 1.0}, direction=1)
    g.signal("oil_flow", mdot, "kg/s")
    g.metadata.update(materials={"aluminium": {"density": 2700, "cp": 900, "k": 160,
                                               "description": "cast aluminium alloy"}},
                      node_materials={"block": "aluminium"}, oil="example 5W-30",
                      oil_parameters=["oil_A", "oil_B", "oil_C"],
                      operating={"cycle": "anedc", "start": "cold", "max_speed_rpm": 6500, "max_torque_Nm": 340})
    return g


def new_workbook(path, *, force: bool = False) -> Path:
    """Write the documented template workbook.

    Parameters
    ----------
    path
        Target ``.xlsx`` file.
    force
        Overwrite an existing file.

    Returns
    -------
    Path

    Raises
    ------
    WorkbookError
        If the file exists and not ``force``.
    """
    from openpyxl.styles import Font

    from thermograph.sheets.workbook_writer import build_workbook, save_atomic

    path = Path(path)
    if path.exists() and not force:
        raise WorkbookError("the file exists; pass --force to overwrite it", str(path))
    wb = build_workbook(example_graph())
    # show the mass form of the capacity: mass [kg] x the material's cp
    nodes = wb["Nodes"]
    cols = {c.value.split(" [")[0]: c.column for c in nodes[1]}
    nodes.cell(row=2, column=cols["mass"]).value = 20
    nodes.cell(row=2, column=cols["capacity"]).value = None  # ws.cell(..., value=None) would leave it
    ws = wb.create_sheet("Functions")
    for c, head in enumerate(("function", "arguments", "description (argument units in brackets)"), 1):
        ws.cell(row=1, column=c, value=head).font = Font(bold=True)
    for r, f in enumerate(sorted(REGISTRY, key=lambda f: (f.origin != "excel", f.name.lower())), start=2):
        for c, v in enumerate((f.name, f.args, f.doc), 1):
            ws.cell(row=r, column=c, value=v).data_type = "s"
    ws.column_dimensions["A"].width, ws.column_dimensions["C"].width = 32, 100
    return save_atomic(wb, path)


__all__ = ["new_workbook", "example_graph"]

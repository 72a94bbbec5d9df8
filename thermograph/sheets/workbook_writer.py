"""Engine graphs -> workbooks: the writer of the workbook contract (DESIGN.md).

:func:`write_workbook` writes a graph as the workbook :func:`~thermograph.sheets.workbook.read_workbook`
reads back to the same fingerprint: parameters as numbers or Excel formulas over defined names (so that
Excel and LibreOffice compute what thermograph does), expressions as formula text, drop-down validation
for kinds and materials. :func:`build_workbook` makes the openpyxl workbook (the template uses it too).
"""

from __future__ import annotations

from pathlib import Path

import sympy as sp

from thermograph.errors import ExpressionError, WorkbookError
from thermograph.files import atomic_save_workbook
from thermograph.graph import EngineGraph
from thermograph.sheets import schema
from thermograph.sheets.excel_print import to_excel
from thermograph.sheets.functions import REGISTRY
from thermograph.sheets.schema import EXCEL_RESERVED as _EXCEL_RESERVED
from thermograph.sheets.schema import MAX_ROWS

def _cell_value(e, formula_ok: bool):
    """What the writer puts in a cell for expression ``e``: a number, a formula or formula text."""
    if e is None:
        return None
    e = sp.sympify(e, strict=True)  # graph values are numbers or sympy; text is refused, never parsed
    if e.is_Integer and abs(int(e)) < 2**53:
        return int(e)
    if e.is_Number and e.is_real:
        f = float(e)
        if e.is_Float or sp.Rational(repr(f)) == e:
            return f
    return to_excel(e, functions=REGISTRY)


def _share_text(shares) -> str:
    items = list(shares.items())
    if len(items) == 1 and items[0][1] == 1:
        return items[0][0]
    return "; ".join(f"{k}: {to_excel(sp.sympify(v, strict=True), functions=REGISTRY)[1:]}" for k, v in items)


def _put(ws, r, c, value, parameter_names=frozenset()):
    cell = ws.cell(row=r, column=c)
    if value is None:
        return cell
    cell.value = value
    if isinstance(value, str):
        # a formula Excel can evaluate only if it uses nothing but parameters (defined names)
        if not (value.startswith("=") and _only_parameters(value, parameter_names)):
            cell.data_type = "s"
    return cell


def _only_parameters(text: str, parameter_names) -> bool:
    from thermograph.sheets.formula import free_names
    try:
        return all(n in parameter_names for n in free_names(text))
    except ExpressionError:
        return False


def _rows(graph: EngineGraph) -> dict[str, list[dict]]:
    V = _cell_value
    meta = graph.metadata
    oil_params = list(meta.get("oil_parameters", []))
    node_mat = meta.get("node_materials", {})
    out: dict[str, list[dict]] = {s.name: [] for s in schema.SHEETS}
    for p in graph.parameters.values():
        row = {"name": p.name, "value": V(p.value, True), "unit": p.unit, "description": p.description,
               "origin": p.origin}
        if p.name in oil_params:
            out["Oil"].append({"key": p.name, "value": row["value"], "unit": p.unit, "description": p.description})
        else:
            out["Parameters"].append(row)
    if meta.get("oil") is not None:
        out["Oil"].insert(0, {"key": "name", "value": meta["oil"]})
    for name, m in meta.get("materials", {}).items():
        out["Materials"].append({"name": name, **m})
    for n in graph.nodes.values():
        out["Nodes"].append({"name": n.name, "kind": n.kind, "material": node_mat.get(n.name),
                             "capacity": V(n.capacity, False), "cp": V(n.cp, False),
                             "temperature": V(n.temperature, False),
                             "film_temperature": n.film_temperature if n.kind == "stream" else None,
                             "group": n.group, "initial": V(graph.initial.get(n.name), False),
                             "description": n.description})
    for lk in graph.links.values():
        row = {"name": lk.name, "kind": lk.kind, "a": lk.a, "b": lk.b, "group": lk.group,
               "description": lk.description}
        row.update({k: V(v, False) for k, v in lk.params.items()})
        if lk.kind == "conduction" and "k_b" not in lk.params:
            row["k_b"] = row.get("k_a")
        out["Links"].append(row)
    for f in graph.flows.values():
        out["Flows"].append({"name": f.name, "from": f.a, "to": f.b, "mdot": V(f.mdot, False),
                             "description": f.description})
    for s in graph.sources.values():
        out["Sources"].append({"name": s.name, "power": V(s.power, False), "to": _share_text(s.to),
                               "group": s.group, "description": s.description})
    for fr in graph.frictions.values():
        out["Friction"].append({"name": fr.name, "group": fr.group, "fmep": V(fr.fmep, False),
                                "heat_to": _share_text(fr.heat_to) if fr.heat_to else None,
                                "viscosity_node": fr.viscosity_node, "regime": fr.regime,
                                "description": fr.description})
    op = dict(meta.get("operating", {}))
    op["engine"] = graph.name
    if graph.displacement:
        op["displacement"] = graph.displacement
    else:
        op.pop("displacement", None)
    out["Operating"] = [{"key": k, "value": v if isinstance(v, (int, float)) else str(v)} for k, v in op.items()]
    for i in graph.inputs.values():
        out["Inputs"].append({"name": i.name, "unit": i.unit, "nominal": i.nominal, "description": i.description})
    for s in graph.switches.values():
        out["Events"].append({"name": s.name, "type": "switch", "initial": s.initial, "description": s.description})
    for e in graph.events.values():
        out["Events"].append({"name": e.name, "type": "event", "condition": V(e.condition, False),
                              "assign": "; ".join(f"{k}: {v:g}" for k, v in e.assign.items()),
                              "direction": str(e.direction)})
    for n, (e, unit) in graph.signals.items():
        out["Signals"].append({"name": n, "expression": V(e, False), "unit": unit})
    return out


def build_workbook(graph: EngineGraph, *, examples: bool = False):
    """An openpyxl workbook of ``graph`` (header comments, drop-downs, defined names)."""
    import openpyxl
    from openpyxl.comments import Comment
    from openpyxl.styles import Font
    from openpyxl.workbook.defined_name import DefinedName
    from openpyxl.worksheet.datavalidation import DataValidation

    wb = openpyxl.Workbook()
    wb.remove(wb.active)
    rows = _rows(graph)
    pnames = set(graph.parameters)
    for spec in schema.SHEETS:
        ws = wb.create_sheet(spec.name)
        for c, col in enumerate(spec.columns, start=1):
            cell = ws.cell(row=1, column=c, value=col.header())
            cell.font = Font(bold=True)
            doc = col.doc + (f" ({'required' if col.required else 'optional'})")
            if col.values:
                doc += f"; one of: {', '.join(col.values)}"
            cell.comment = Comment(doc, "thermograph")
            ws.column_dimensions[cell.column_letter].width = max(12, len(col.header()) + 2)
            lists = {"node": ("Nodes!$A$2:$A$5000", "expected the name of a node of sheet Nodes"),
                     "material": ("Materials!$A$2:$A$500", "expected a material of sheet Materials")}
            if col.kind == "enum" and col.values:
                lists["enum"] = ('"' + ",".join(col.values) + '"', f"expected one of {', '.join(col.values)}")
            key = "material" if (spec.name, col.name) == ("Nodes", "material") else col.kind
            if key in lists:
                dv = DataValidation(type="list", formula1=lists[key][0], allow_blank=True, showErrorMessage=True)
                dv.error, dv.errorTitle = lists[key][1], "thermograph"
                ws.add_data_validation(dv)
                dv.add(f"{cell.column_letter}2:{cell.column_letter}{MAX_ROWS}")
        for r, row in enumerate(rows[spec.name], start=2):
            for c, col in enumerate(spec.columns, start=1):
                v = row.get(col.name)
                if v == "" or v is None:
                    continue
                _put(ws, r, c, v, pnames if col.kind == "formula" else frozenset())
                if col.kind not in ("formula",) and isinstance(v, str):
                    ws.cell(row=r, column=c).data_type = "s"
        if spec.name in ("Parameters", "Oil"):
            key = "name" if spec.name == "Parameters" else "key"
            for r, row in enumerate(rows[spec.name], start=2):
                if row[key] in pnames:
                    wb.defined_names[row[key]] = DefinedName(row[key], attr_text=f"'{spec.name}'!$B${r}")
        ws.freeze_panes = "A2"
    return wb


def write_workbook(graph: EngineGraph, path, *, force: bool = False) -> Path:
    """Write ``graph`` as an engine workbook.

    Parameters
    ----------
    graph
        The engine graph.
    path
        Target ``.xlsx`` file; written to a temporary file in the same folder and renamed.
    force
        Overwrite an existing file.

    Returns
    -------
    Path

    Raises
    ------
    WorkbookError
        If the file exists and not ``force``, or an expression cannot be written as a formula.
    """
    path = Path(path)
    if path.exists() and not force:
        raise WorkbookError("the file exists; pass force=True (--force) to overwrite it", str(path))
    _check_names(graph, path)
    try:
        wb = build_workbook(graph)
    except ExpressionError as exc:
        raise WorkbookError(f"an expression cannot be written as a formula: {exc.message}", str(path)) from None
    return save_atomic(wb, path)


def _check_names(graph: EngineGraph, path: Path):
    """Names a workbook cannot hold: case-only clashes (defined names ignore case) and R/C."""
    seen: dict[str, str] = {}
    bad = []
    for n in [*graph.parameters, *graph.inputs, *graph.switches, *graph.signals]:
        if n.lower() in seen and seen[n.lower()] != n:
            bad.append(f"{seen[n.lower()]!r} and {n!r} differ only in case (Excel's names ignore case)")
        seen.setdefault(n.lower(), n)
        if n in graph.parameters and n.lower() in _EXCEL_RESERVED:
            bad.append(f"parameter {n!r} is reserved by Excel (row/column reference)")
    if bad:
        raise WorkbookError("the graph has names a workbook cannot hold; rename them: " + "; ".join(bad),
                            str(path))


def save_atomic(wb, path: Path) -> Path:
    """Save an openpyxl workbook to a temporary file next to ``path``, then rename."""
    return atomic_save_workbook(wb, path)


__all__ = ["write_workbook", "build_workbook", "save_atomic"]

"""Warnings for formulas that mix a signal in degC with thermograph's kelvins.

Node temperatures ``T_<node>``, ``T_amb`` and the Nodes sheet's temperature column are in K;
a few signals are in degC because measurements are (``T_exhaust``, the VIPER's exhaust gas,
thesis Eq. 3.38). A formula that reads such a signal where kelvins are meant, without
``+ 273.15``, is 273 K off and still plausible-looking (``=T_exhaust`` as a boundary
temperature reads 1007 "K" for 1007 degC), so the reader warns about it.
"""

from __future__ import annotations

import sympy as sp

KELVIN = 273.15
_CELSIUS_UNITS = ("degc", "°c", "c")


def _offset_everywhere(expr: sp.Basic, s: sp.Symbol) -> bool:
    """True if every occurrence of ``s`` in ``expr`` sits in a sum with its 273.15 (``c*s + c*273.15 + ...``)."""
    if expr == s:
        return False
    if isinstance(expr, sp.Add):
        constant = sum(float(t) for t in expr.args if t.is_Number)
        for term in expr.args:
            c, rest = term.as_coeff_Mul()
            if rest == s:
                if abs(constant - float(c) * KELVIN) > 1e-6 * KELVIN * abs(float(c)):
                    return False
            elif term.has(s) and not _offset_everywhere(term, s):
                return False
        return True
    return all(_offset_everywhere(a, s) for a in expr.args if a.has(s))


def celsius_read_as_kelvin(g, cells: dict) -> list[str]:
    """Warnings naming the cell of every expression that reads a degC signal where K is meant.

    An expression is checked where it is a node's temperature, or where it also reads a temperature in K
    (a node's, an input's, a parameter's or a signal's whose unit is K); it passes if the degC signal appears
    only as ``signal + 273.15`` (times anything)."""
    celsius = {sp.Symbol(k, real=True): (k, u) for k, (_, u) in g.signals.items()
               if (u or "").replace(" ", "").lower() in _CELSIUS_UNITS}
    if not celsius:
        return []
    kelvin = {n.T for n in g.nodes.values()}
    for table in (g.inputs, g.parameters):
        kelvin |= {sp.Symbol(k, real=True) for k, item in table.items() if (item.unit or "").strip() == "K"}
    kelvin |= {sp.Symbol(k, real=True) for k, (_, u) in g.signals.items() if (u or "").strip() == "K"}
    out = []
    for label, expr in g.expressions():
        if not isinstance(expr, sp.Basic) or label.startswith("event "):
            continue
        read = expr.free_symbols & set(celsius)
        in_kelvin = label.startswith("node ") and label.endswith(", temperature")
        if not read or not (in_kelvin or expr.free_symbols & kelvin):
            continue
        for s in sorted(read, key=lambda x: x.name):
            if _offset_everywhere(expr, s):
                continue
            name, unit = celsius[s]
            item = label.split(",")[0]
            where = cells.get(f"signal {name}")
            out.append(f"{cells.get(item, item)}: {label} reads {name}, a signal in {unit}"
                       f"{f' ({where})' if where else ''}, where temperatures are in K: write ({name} + 273.15)")
    return out


__all__ = ["celsius_read_as_kelvin"]

"""Symbolic inspection: any node's balance exactly as compiled, as text or LaTeX.

The balance is printed in the names of the model (parameters, inputs, node
temperatures), term by term, with the values of the parameters it uses.
"""

from __future__ import annotations

import sympy as sp
from sympy.printing.latex import LatexPrinter

from thermograph.compile.equations import SymbolicSystem
from thermograph.errors import GraphError
from thermograph.graph import TIME, temperature_symbol


class _LatexNames(LatexPrinter):
    """sympy's LaTeX with the model's names kept whole: sympy splits ``Nu_gallery`` into a Greek N with subscript
    "gallery" and ``MAIN_GAL_LEN`` into MAIN with "GAL LEN"; here every name prints as written (upright, underscores escaped),
    a node temperature ``T_<node>`` as T with the node as its subscript, and products with a centred dot."""

    def __init__(self):
        super().__init__({"mul_symbol": "dot"})

    def _deal_with_super_sub(self, string, style="plain"):
        name = string.replace("_", r"\_")
        if string.startswith("T_") and len(string) > 2:
            return r"T_{\mathrm{%s}}" % name[3:]
        return string if len(string) == 1 else r"\mathrm{%s}" % name


def latex(expr) -> str:
    """``expr`` as LaTeX in the model's names (:class:`_LatexNames`)."""
    return _LatexNames().doprint(expr)


def balance(system: SymbolicSystem, node: str) -> tuple[sp.Eq, dict[str, sp.Expr]]:
    """The energy balance of ``node`` as a sympy equation, and its terms by name [W].

    State nodes: ``C dT/dt = sum of terms``; stream and film nodes: ``0 = sum of terms``.
    """
    g = system.graph
    if node not in g.nodes:
        import difflib
        close = difflib.get_close_matches(node, list(g.nodes), n=3)
        raise GraphError(f"no node named {node!r}" + (f" (did you mean {', '.join(close)}?)" if close else ""),
                         location=f"node {node}")
    n = g.nodes[node]
    if n.kind == "boundary":
        return sp.Eq(n.T, n.temperature), {}
    terms = system.balances[node]
    rhs = sp.Add(*terms.values())
    if n.is_state:
        lhs = n.capacity * sp.Derivative(sp.Function(f"T_{node}")(TIME), TIME)
        rhs = rhs.subs(temperature_symbol(node), sp.Function(f"T_{node}")(TIME))
        return sp.Eq(lhs, rhs, evaluate=False), terms
    return sp.Eq(sp.Integer(0), rhs, evaluate=False), terms


def _used_parameters(system, exprs):
    g = system.graph
    used = set()
    for e in exprs:
        used |= {s.name for s in sp.sympify(e).free_symbols if s.name in g.parameters}
    return sorted(used)


def balance_text(system: SymbolicSystem, node: str, fmt: str = "text") -> str:
    """The balance of ``node`` as plain text (``fmt='text'``) or LaTeX (``fmt='latex'``)."""
    if fmt not in ("text", "latex"):
        raise GraphError(f"unknown format {fmt!r}: expected text or latex")
    eq, terms = balance(system, node)
    g = system.graph
    kind = g.nodes[node].kind
    pr = latex if fmt == "latex" else sp.sstr
    lines = []
    if fmt == "latex":
        lines.append(f"% energy balance of {kind} node {node} [W]")
        lines.append(latex(eq))
        for name, expr in terms.items():
            lines.append(f"% {name}: " + latex(expr))
    else:
        lines.append(f"energy balance of {kind} node {node} [W]:")
        lines.append(f"  {sp.sstr(eq.lhs)} = {' + '.join(names for names in terms) or '0'}")
        for name, expr in terms.items():
            lines.append(f"  {name} = {pr(expr)}")
    alg = {a.name: a for a in system.algebraic}
    if node in alg and alg[node].explicit is not None:
        sol = alg[node].explicit
        lines.append(("% closed form: " + latex(sp.Eq(temperature_symbol(node), sol))) if fmt == "latex"
                     else f"  closed form: T_{node} = {sp.sstr(sol)}")
    elif node in alg:
        lines.append("% solved by Newton's method" if fmt == "latex" else "  solved by Newton's method")
    from thermograph.graph import parameters as parammod
    values = parammod.resolve(g.parameters)
    used = _used_parameters(system, list(terms.values()) + [eq.lhs])
    if used:
        lines.append("% parameters:" if fmt == "latex" else "  parameters:")
        for name in used:
            p = g.parameters[name]
            val = values.get(name)
            formula = "" if p.value.is_Number else f" = {pr(p.value)}"
            lines.append(("%   " if fmt == "latex" else "    ") + f"{name}{formula} = {val:.6g} {p.unit}".rstrip())
    return "\n".join(lines)

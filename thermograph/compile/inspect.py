"""Symbolic inspection: any node's balance exactly as compiled, as text or LaTeX.

The balance is printed in the names of the model (parameters, inputs, node
temperatures, signals), term by term, and everything it uses is defined below it:
the friction terms' FMEP and heat shares, the signals, the inputs and the values
of the parameters. Two choices keep the workbook's numbers visible:

- a friction term is printed as its share of the term's power,
  ``0.6*P:piston_skirt`` with ``P:piston_skirt = FMEP:piston_skirt * 1000 *
  V_SWEPT * N / 120``, instead of sympy's product of the share and the
  conversion (``5*N*V_SWEPT*...`` for 0.6 x 1000/120);
- a number typed as a decimal prints as one (0.294, 1.025e-07), not as the exact
  fraction the parser keeps (147/500).

Both are printing only: the expressions are the compiler's own, and a friction
term is shown as a share only where it is that share times the term's power.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from fractions import Fraction

import sympy as sp
from sympy.printing.latex import LatexPrinter
from sympy.printing.precedence import precedence
from sympy.printing.str import StrPrinter

from thermograph.compile.equations import SymbolicSystem, friction_power
from thermograph.errors import GraphError
from thermograph.graph import TIME, temperature_symbol
from thermograph.sheets.functions import decimal_digits


def decimal(r) -> str | None:
    """A non-integer rational as the decimal it was typed as (147/500 -> '0.294'), or None if it is none
    (1/3) or needs more digits than a float keeps."""
    if not isinstance(r, sp.Rational) or r.is_Integer or decimal_digits(r) is None:
        return None
    text = repr(float(r))
    return text if Fraction(text) == Fraction(int(r.p), int(r.q)) else None


def _decimal_coefficient(expr):
    """(decimal text, the rest) of a product whose coefficient is a typed decimal, else None. Halves and
    quarters stay fractions: ``pi*BORE**2/4`` was typed as a division, 0.6 or 0.294 as decimals."""
    c, rest = expr.as_coeff_Mul()
    d = decimal(c) if isinstance(c, sp.Rational) and c.q > 4 else None
    return None if d is None or rest == 1 else (d, rest)


class _DecimalStr(StrPrinter):
    """sympy's text with typed decimals as decimals (``0.294*x``, ``f(x, 0.5)``)."""

    def _print_Rational(self, expr):
        return decimal(expr) or super()._print_Rational(expr)

    def _print_Mul(self, expr):
        split = _decimal_coefficient(expr)
        if split is None:
            return super()._print_Mul(expr)
        return f"{split[0]}*{self.parenthesize(split[1], precedence(expr))}"


def text(expr) -> str:
    """``expr`` as text, typed decimals kept (:class:`_DecimalStr`)."""
    return _DecimalStr().doprint(expr)


def _latex_decimal(d: str) -> str:
    mant, _, exp = d.partition("e")
    return mant if not exp else r"%s \cdot 10^{%d}" % (mant, int(exp))


class _LatexNames(LatexPrinter):
    """sympy's LaTeX with the model's names kept whole: sympy splits ``Nu_gallery`` into a Greek N with subscript
    "gallery" and ``MAIN_GAL_LEN`` into MAIN with "GAL LEN"; here every name prints as written (upright, underscores escaped),
    a node temperature ``T_<node>`` as T with the node as its subscript, products with a centred dot, and typed
    decimals as decimals."""

    def __init__(self):
        super().__init__({"mul_symbol": "dot"})

    def _deal_with_super_sub(self, string, style="plain"):
        name = string.replace("_", r"\_")
        if string.startswith("T_") and len(string) > 2:
            return r"T_{\mathrm{%s}}" % name[3:]
        return string if len(string) == 1 else r"\mathrm{%s}" % name

    def _print_Rational(self, expr):
        d = decimal(expr)
        return _latex_decimal(d) if d else super()._print_Rational(expr)

    def _print_Mul(self, expr):
        split = _decimal_coefficient(expr)
        if split is None:
            return super()._print_Mul(expr)
        return r"%s \cdot %s" % (_latex_decimal(split[0]), self.parenthesize(split[1], precedence(expr)))


def latex(expr) -> str:
    """``expr`` as LaTeX in the model's names (:class:`_LatexNames`)."""
    return _LatexNames().doprint(expr)


@dataclass(frozen=True)
class Definition:
    """A name a balance uses that is not a parameter: a friction term's power or FMEP, a signal, an input.

    ``expr`` is its expression (None for an input, or for a friction power, whose ``formula`` is the
    FMEP-to-power conversion written out); ``note`` says where a friction term's heat goes."""

    name: str
    kind: str
    expr: sp.Expr | None
    unit: str
    formula: str = ""
    note: str = ""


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


def display_terms(system: SymbolicSystem, node: str) -> dict[str, sp.Expr]:
    """The terms of :func:`balance` to print: a friction term as its share of the term's power
    (``0.6*P:piston_skirt``, a symbol defined by :func:`definitions`) where the compiled term is exactly that
    share times the compiled power; every other term as compiled."""
    g = system.graph
    _, terms = balance(system, node)
    out = {}
    for key, expr in terms.items():
        name = key[2:] if key.startswith("P:") else None
        fr = g.frictions.get(name) if name else None
        if fr is not None and node in fr.heat_to:
            share = sp.sympify(fr.heat_to[node])
            if sp.Mul(share, friction_power(g, fr.fmep)).xreplace(system.boundary_T) == expr:
                out[key] = sp.Mul(share, sp.Symbol(key, real=True))
                continue
        out[key] = expr
    return out


def _names(exprs) -> set[str]:
    out = set()
    for e in exprs:
        if e is not None:
            out |= {x.name for x in sp.sympify(e).free_symbols}
    return out


def definitions(system: SymbolicSystem, exprs) -> list[Definition]:
    """What the expressions use that is not a parameter or a node temperature, each defined once: friction
    powers with their FMEP and heat shares, the signals and inputs they read.

    Signals are defined where the expressions or their friction terms read them; the signals those read in
    turn are listed by name only (kind ``"further"``): a node's dependence on the fuel model would otherwise
    print the whole fuel model under every balance (``thermograph equations --term NAME`` prints one)."""
    g = system.graph
    signals = g.signal_rows()
    out: list[Definition] = []
    direct = list(exprs)
    for n in sorted(_names(direct)):
        if n.startswith("P:") and n[2:] in g.frictions:
            fr = g.frictions[n[2:]]
            heat = ", ".join(f"{k} {text(sp.sympify(v))}" for k, v in fr.heat_to.items()) or "none (work done outside)"
            out.append(Definition(n, "friction", None, "W", _power_formula(g, fr.name, "text"),
                                  f"four-stroke, FMEP in kPa, N in rev/min; its heat: {heat}"))
            fmep = sp.sympify(fr.fmep).xreplace(system.boundary_T)  # as in the balances: correlations unexpanded
            out.append(Definition(f"FMEP:{fr.name}", "friction", fmep, "kPa",
                                  note=f"group {fr.group}" + (f", {fr.description}" if fr.description else "")))
            direct.append(fmep)
    names = _names(direct)
    for n in sorted(names):
        if n in signals:
            out.append(Definition(n, "signal", *signals[n]))
    for n in sorted(names | _names(d.expr for d in out if d.kind == "signal")):
        if n in g.inputs:
            out.append(Definition(n, "input", None, g.inputs[n].unit, note=g.inputs[n].description))
    further, todo = set(), [d.expr for d in out if d.kind == "signal"]
    while todo:
        new = {n for n in _names(todo) if n in signals} - names - further
        further |= new
        todo = [signals[n][0] for n in new]
    out += [Definition(n, "further", None, signals[n][1]) for n in sorted(further)]
    return out


def _used_parameters(system, exprs):
    g = system.graph
    return sorted(n for n in _names(exprs) if n in g.parameters)


def _parameter_values(system) -> dict:
    """Every parameter's value, resolved once per system (0.17 s on the VIPER: once per node was 7 s)."""
    values = getattr(system, "_inspect_values", None)
    if values is None:
        from thermograph.graph import parameters as parammod
        values = parammod.resolve(system.graph.parameters)
        object.__setattr__(system, "_inspect_values", values)
    return values


def _check_format(fmt):
    if fmt not in ("text", "latex"):
        raise GraphError(f"unknown format {fmt!r}: expected text or latex")


def _defined_lines(system, exprs, fmt) -> list[str]:
    """The definitions and parameter values of everything ``exprs`` use, as lines."""
    g = system.graph
    pr = latex if fmt == "latex" else text
    pad = "%   " if fmt == "latex" else "    "
    lines = []
    defs = definitions(system, exprs)
    kinds = (("friction", "friction terms:"), ("signal", "signals:"), ("input", "inputs:"))
    for kind, title in kinds:
        rows = [d for d in defs if d.kind == kind]
        if not rows:
            continue
        lines.append(("% " if fmt == "latex" else "  ") + title)
        for d in rows:
            body = d.formula or (pr(d.expr) if d.expr is not None else "")
            unit = f" [{d.unit}]" if d.unit else ""
            note = f" ({d.note})" if d.note else ""
            lines.append(pad + (f"{d.name} = {body}{unit}{note}" if body else f"{d.name}{unit}{note}"))
    further = [d.name for d in defs if d.kind == "further"]
    if further:
        lines.append(("% " if fmt == "latex" else "  ") + "the signals above read: " + ", ".join(further)
                     + " (--term NAME prints one)")
    values = _parameter_values(system)
    # a friction power's formula text names the swept volume (P = FMEP * 1000 * V_SWEPT * N / 120): define it too
    swept = [sp.Symbol(g.displacement)] if g.displacement and any(d.formula for d in defs) else []
    used = _used_parameters(system, [*exprs, *(d.expr for d in defs), *swept])
    if used:
        lines.append("% parameters:" if fmt == "latex" else "  parameters:")
        for name in used:
            p = g.parameters[name]
            formula = "" if p.value.is_Number else f" = {pr(p.value)}"
            lines.append(pad + f"{name}{formula} = {values.get(name):.6g} {p.unit}".rstrip())
    return lines


def balance_text(system: SymbolicSystem, node: str, fmt: str = "text") -> str:
    """The balance of ``node`` as plain text (``fmt='text'``) or LaTeX (``fmt='latex'``), with the definition
    of every friction term, signal, input and parameter it uses."""
    _check_format(fmt)
    eq, _ = balance(system, node)
    g = system.graph
    kind = g.nodes[node].kind
    pr = latex if fmt == "latex" else text
    terms = display_terms(system, node) if kind != "boundary" else {}
    lines = []
    if fmt == "latex":
        lines.append(f"% boundary node {node} [K]" if kind == "boundary" else
                     f"% energy balance of {kind} node {node} [W]")
        lines.append(latex(eq) if kind == "boundary" else
                     latex(sp.Eq(eq.lhs, sp.Add(*terms.values(), evaluate=False), evaluate=False)))
        for name, expr in terms.items():
            lines.append(f"% {name}: " + latex(expr))
    elif kind == "boundary":
        lines.append(f"boundary node {node} [K]:")
        lines.append(f"  {text(eq.lhs)} = {text(eq.rhs)}")
    else:
        # a friction term's share is written in the sum (0.6*P:piston_skirt), its power under "friction terms"
        shares = {k: v for k, v in terms.items() if k.startswith("P:") and sp.Symbol(k, real=True) in v.free_symbols}
        lines.append(f"energy balance of {kind} node {node} [W]:")
        lines.append(f"  {text(eq.lhs)} = {' + '.join(text(shares[k]) if k in shares else k for k in terms) or '0'}")
        for name, expr in terms.items():
            if name not in shares:
                lines.append(f"  {name} = {pr(expr)}")
    alg = {a.name: a for a in system.algebraic}
    closed = alg[node].explicit if node in alg else None
    if closed is not None:
        lines.append(("% closed form: " + latex(sp.Eq(temperature_symbol(node), closed))) if fmt == "latex"
                     else f"  closed form: T_{node} = {text(closed)}")
    elif node in alg:
        lines.append("% solved by Newton's method" if fmt == "latex" else "  solved by Newton's method")
    lines += _defined_lines(system, [*terms.values(), eq.lhs, eq.rhs if kind == "boundary" else None, closed], fmt)
    return "\n".join(lines)


def term_names(system: SymbolicSystem) -> dict[str, str]:
    """Every name :func:`term_text` prints, with what it is: friction terms, links, sources, flows, signals."""
    g = system.graph
    out = {}
    out.update({n: "friction term" for n in g.frictions})
    out.update({n: "link" for n in g.links})
    out.update({n: "source" for n in g.sources})
    out.update({n: "flow" for n in g.flows})
    out.update({n: "signal" for n in g.signal_rows()})
    return out


def _name(name: str, fmt: str) -> str:
    """A term's name as the left side of its equation: as written in text, in the model's LaTeX names in LaTeX."""
    return latex(sp.Symbol(name, real=True)) if fmt == "latex" else name


def _power_formula(g, friction: str, fmt: str) -> str:
    """A friction term's power from its FMEP, written out (four-stroke, FMEP in kPa, N in rev/min)."""
    if fmt == "latex":
        return (rf"{_name('FMEP:' + friction, fmt)} \cdot 1000 \cdot {_name(g.displacement, fmt)} \cdot N / 120")
    return f"FMEP:{friction} * 1000 * {g.displacement} * N / 120"


def term_text(system: SymbolicSystem, name: str, fmt: str = "text", expand: bool = False) -> str:
    """One friction term, link, source, flow or signal by name: its expression, where its heat goes, and the
    definitions and parameter values it uses (``thermograph equations --term NAME``).

    ``expand`` adds the expression with every correlation call replaced by the physics function's own
    expression (``--expand``): the constants of Table 4.1 and the correlations' bodies, as compiled."""
    _check_format(fmt)
    g = system.graph
    pr = latex if fmt == "latex" else text
    known = term_names(system)
    bare = name.split(":", 1)[1] if ":" in name else name
    if bare not in known:
        close = difflib.get_close_matches(bare, list(known), n=3)
        hint = f" (did you mean {', '.join(close)}?)" if close else ""
        raise GraphError(f"no friction term, link, source, flow or signal named {name!r}{hint}; nodes are printed "
                         f"with --node", location=f"term {name}")
    what = known[bare]
    c = "% " if fmt == "latex" else ""
    if what == "friction term":
        fr = g.frictions[bare]
        key = f"P:{bare}"
        lines = [f"{c}friction term {bare} [W], heat into the balances of "
                 f"{', '.join(fr.heat_to) or 'no node (work done outside)'}:"]
        exprs = [sp.Symbol(key, real=True)]
        main = (f"FMEP:{bare}", sp.sympify(fr.fmep).xreplace(system.boundary_T))
        if fmt == "latex":  # the term itself as an equation; the definitions below are comments
            lines.append(f"{_name(key, fmt)} = {_power_formula(g, bare, fmt)}")
            lines.append(f"{_name(main[0], fmt)} = {latex(main[1])}")
    else:
        prefix = {"link": "Q:", "source": "Q:", "flow": "H:", "signal": ""}[what]
        item = g.links.get(bare) if what == "link" else g.flows.get(bare) if what == "flow" else None
        if item is not None:  # as the receiving node's balance has it (correlations unexpanded)
            expr = system.balances.get(item.b, {}).get(prefix + bare)
            if expr is None:  # into a boundary: the giving node's term, turned around
                expr = -system.balances[item.a][prefix + bare]
        elif what == "source":
            expr = sp.sympify(g.sources[bare].power).xreplace(system.boundary_T)
        else:
            expr = g.signal_rows()[bare][0]
        ends = f" from {item.a} to {item.b}" if item is not None else ""
        if what == "source":
            ends = f" into {', '.join(g.sources[bare].to)}"
        unit = g.signal_rows()[bare][1] if what == "signal" else {"flow": "W, enthalpy carried"}.get(what, "W")
        lines = [f"{c}{what} {bare}{ends} [{unit}]:" if unit else f"{c}{what} {bare}{ends}:"]
        lines.append(("" if fmt == "latex" else "  ") + f"{_name(prefix + bare, fmt)} = {pr(expr)}")
        exprs = [expr]
        main = (f"{prefix}{bare}", expr)
    if expand:
        from thermograph.physics import registry
        lines.append(f"{c}  {main[0]}, its correlations expanded as compiled:")
        lines.append(("" if fmt == "latex" else "    ") + f"{_name(main[0], fmt)} = {pr(registry.expand(main[1]))}")
    lines += _defined_lines(system, exprs, fmt)
    return "\n".join(lines)

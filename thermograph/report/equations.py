"""Every node's energy balance as compiled, term by term, with parameter values and cycle energies.

The balances are the compiler's own symbolic terms (read through
:func:`thermograph.compile.inspect.balance`, the inspection API; nothing is
recompiled), printed as MathML for the HTML report and as text for Excel and
the command line. Parameter values are the compiled model's (so a variant
made by ``with_parameters`` shows its own values).
"""

from __future__ import annotations

import sympy as sp

from thermograph.compile.inspect import balance, balance_text, definitions, display_terms, text
from thermograph.simulate.balances import Term
from thermograph.report.mathml import to_mathml

#: MathML longer than this is left out (the text form is always there). [characters]
MAX_MATHML = 40_000
_PREFIX = {"link": "Q:", "flow": "H:", "source": "Q:", "friction": "P:"}


def _mathml(expr, display="inline") -> str | None:
    s = to_mathml(expr, display)
    return s if len(s) <= MAX_MATHML else None


def node_equations(result, terms: list[Term] | None = None, nodes=None) -> list[dict]:
    """One document per node: its balance as MathML and text, terms with cycle energies [kJ], parameters.

    Parameters
    ----------
    result
        A finished run.
    terms
        Its balance terms (:func:`~thermograph.simulate.balances.node_terms`), for the energy of each term.
    nodes
        Node names (default: every state, then every algebraic node, in the model's order).
    """
    model = result.model
    system = model.system
    g = model.graph
    energy = {}
    for x in terms or ():
        key = (x.node, _PREFIX[x.kind] + x.name)
        energy[key] = energy.get(key, 0.0) + x.total / 1e3
    alg = {a.name: a for a in system.algebraic}
    docs = []
    for name in nodes if nodes is not None else (*model.states, *model.algebraic_nodes):
        node = g.nodes[name]
        eq, _ = balance(system, name)
        node_terms = display_terms(system, name)  # a friction term as its share of the term's power
        closed = alg[name].explicit if name in alg else None
        defs = definitions(system, [*node_terms.values(), closed])
        used = set()
        for e in [eq.lhs, *node_terms.values(), closed, *(d.expr for d in defs)]:
            if e is not None:
                used |= {s.name for s in sp.sympify(e).free_symbols if s.name in g.parameters}
        rows = [{"term": k, "text": text(v), "mathml": _mathml(v), "energy_kJ": energy.get((name, k))}
                for k, v in node_terms.items()]
        # a flow's term is the enthalpy it carries above 0 K (17 MJ into a bearing film over an aNEDC): only
        # the flows' net is a heat the node gains or loses
        flows = [r["energy_kJ"] for r in rows if r["term"].startswith("H:") and r["energy_kJ"] is not None]
        net_flow = sum(flows) if len(flows) > 1 else None
        defined = [{"name": d.name, "kind": d.kind, "unit": d.unit, "note": d.note,
                    "text": d.formula or (text(d.expr) if d.expr is not None else ""),
                    "mathml": _mathml(d.expr) if d.expr is not None and not d.formula else None}
                   for d in defs if d.kind != "further"]
        further = [d.name for d in defs if d.kind == "further"]
        params = []
        for p in sorted(used):
            par = g.parameters[p]
            params.append({"name": p, "value": model.parameter(p), "unit": par.unit,
                           "formula": None if par.value.is_Number else text(par.value),
                           "description": par.description, "origin": par.origin})
        docs.append({
            "node": name, "kind": node.kind, "group": node.group, "description": node.description,
            "lhs_mathml": _mathml(eq.lhs), "lhs_text": text(eq.lhs),
            "terms": rows,
            "net_flow_kJ": net_flow,
            "defined": defined,
            "further": further,
            "closed_form_mathml": _mathml(sp.Eq(node.T, closed, evaluate=False), "block") if closed is not None
            else None,
            "closed_form_text": text(closed) if closed is not None else None,
            "newton": name in alg and closed is None,
            "parameters": params,
            "text": balance_text(system, name),
        })
    return docs

"""Parameters as a dependency graph: order, cycles and nominal values.

A parameter is a number or a formula of other parameters (spreadsheet style).
Formulas stay symbolic in the model; their numbers are computed here by
substituting in dependency order.
"""

from __future__ import annotations

import math
from typing import Mapping

import networkx as nx
import sympy as sp

from thermograph.errors import GraphError
from thermograph.graph.elements import Parameter
from thermograph.physics import registry


def dependency_order(params: Mapping[str, Parameter]) -> list[str]:
    """Parameter names ordered so every formula comes after what it uses.

    Raises :class:`GraphError` naming the parameters of any circular definition.
    """
    G = nx.DiGraph()
    G.add_nodes_from(params)
    for p in params.values():
        for s in p.value.free_symbols:
            if s.name in params:
                G.add_edge(s.name, p.name)
    if not nx.is_directed_acyclic_graph(G):  # (listing the cycles costs more than the check)
        cycles = [c for c in nx.simple_cycles(G)]
        raise GraphError([f"circular parameter definition: {' -> '.join(c + [c[0]])}" for c in cycles[:5]],
                         location=f"parameter {cycles[0][0]}")
    position = {name: i for i, name in enumerate(params)}
    return list(nx.lexicographical_topological_sort(G, key=position.__getitem__))


def resolve(params: Mapping[str, Parameter], overrides: Mapping[str, float] | None = None,
            order: list[str] | None = None) -> dict[str, float]:
    """Numeric value of every parameter (formulas evaluated in dependency order).

    Parameters whose formula uses something other than parameters (an input, a
    temperature) are left out; the model treats them as expressions. ``order`` is
    :func:`dependency_order` of ``params`` when the caller has it already.
    """
    overrides = dict(overrides or {})
    values: dict[str, float] = {}
    for name in (dependency_order(params) if order is None else order):
        if name in overrides:
            values[name] = float(overrides[name])
            continue
        expr = params[name].value
        subs = {s: values[s.name] for s in expr.free_symbols if s.name in values}
        if len(subs) != len(expr.free_symbols):
            continue
        try:
            # numbers in first, then correlation calls evaluated on numbers (an alias =OTHER gives a bare float)
            val = complex(registry.expand(sp.sympify(expr.xreplace(subs))).evalf())
        except (TypeError, ValueError, ZeroDivisionError, KeyError):
            raise GraphError(f"parameter {name} does not evaluate to a number: {expr}",
                             location=f"parameter {name}") from None
        if abs(val.imag) > 1e-12 * max(1.0, abs(val.real)) or not math.isfinite(val.real):
            raise GraphError(f"parameter {name} = {expr} evaluates to {val}, not a finite real number",
                             location=f"parameter {name}")
        values[name] = val.real
    return values


def base_and_derived(params: Mapping[str, Parameter], order: list[str] | None = None
                     ) -> tuple[list[str], list[str]]:
    """Split parameters into those holding a plain number and those holding a formula (in dependency order)."""
    order = dependency_order(params) if order is None else order
    base = [n for n in order if params[n].value.is_Number]
    derived = [n for n in order if not params[n].value.is_Number]
    return base, derived

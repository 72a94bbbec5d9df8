"""Whole-graph validation: collect every problem, raise once.

Structural checks (names, references, kinds) are exact. Checks on values
(positive capacities and areas, fractions summing to one, mass conserved at a
node) are done symbolically where sympy can decide and otherwise numerically
at the nominal operating point: parameters at their values, inputs at their
nominal values, temperatures at a few warm-up values, switches at their
initial values.
"""

from __future__ import annotations

import difflib
import math

import sympy as sp

from thermograph.errors import GraphError
from thermograph.graph import parameters as parammod
from thermograph.graph.elements import FRICTION_GROUPS, LINK_KINDS, NODE_KINDS
from thermograph.physics import registry

#: Physical bounds of a node temperature [K]: below any engine's cold start, above any metal's melting point.
#: Every run is checked against them (simulate.guard); set temperatures are checked before it.
T_MIN, T_MAX = 150.0, 1500.0
# Temperatures [K] at which value checks are made: a cold start, mid warm-up, fully warm.
_CHECK_TEMPERATURES = (263.15, 320.0, 375.0)
_FLOW_KINDS = ("fluid", "stream", "film", "boundary")


def _suggest(name, candidates) -> str:
    close = difflib.get_close_matches(name, list(candidates), n=3)
    return f" (did you mean {', '.join(close)}?)" if close else ""


def temperatures_read(g, expr) -> set[str]:
    """The node temperatures ``T_<node>`` an expression reads, directly or through signals."""
    seen, out, todo = set(), set(), [expr]
    while todo:
        for sym in todo.pop().free_symbols:
            name = sym.name
            if name.startswith("T_") and name[2:] in g.nodes:
                out.add(name)
            elif name in g.signals and name not in seen:
                seen.add(name)
                todo.append(g.signals[name][0])
    return out


class _Checker:
    def __init__(self, g):
        self.g = g
        self.problems: list[str] = []
        self.symbols = g.symbols()
        self.order: list[str] | None = None       # parameters in dependency order, once known
        self.varying: set = set()                 # symbols whose value differs between the check points

    def bad(self, msg: str):
        self.problems.append(msg)

    # ---------------------------------------------------------- names and references
    def names(self):
        from thermograph.graph.model import valid_name
        g = self.g
        value_names = [*g.parameters, *g.inputs, *g.switches, *g.signals]
        for label, names in (("node", g.nodes), ("parameter", g.parameters), ("input", g.inputs),
                             ("switch", g.switches), ("link", g.links), ("flow", g.flows),
                             ("source", g.sources), ("friction term", g.frictions), ("event", g.events),
                             ("signal", g.signals)):
            for n in names:
                if not valid_name(n):
                    self.bad(f"{label} {n!r}: a name must be an identifier (letters, digits, underscores, "
                             f"not starting with a digit or a double underscore)")
        from thermograph.graph.model import FRICTION_TOTAL, FRICTION_TOTAL_SYMBOL
        for n in value_names:
            if n == FRICTION_TOTAL:
                self.bad(f"{n!r} is a built-in name (the sum of every friction term's FMEP, kPa); choose another")
            if n == "time_s" and n in g.signals:
                self.bad(f"signal {n!r}: that is the time column of every output file; choose another name")
        for fr in g.frictions.values():
            if FRICTION_TOTAL_SYMBOL in fr.fmep.free_symbols:
                self.bad(f"friction {fr.name}, fmep: cannot use {FRICTION_TOTAL}, the sum of every friction term's "
                         f"FMEP, which includes this one")
        seen: dict[str, str] = {}
        for n in value_names:
            if n in seen:
                self.bad(f"duplicate name {n!r}: used by two parameters/inputs/switches/signals")
            seen[n] = "value"
            if n == "t" or (n.startswith("T_") and n[2:] in g.nodes):
                kind = ("parameter" if n in g.parameters else "input" if n in g.inputs else
                        "switch" if n in g.switches else "signal")
                self.bad(f"{kind} {n!r} clashes with "
                         f"{'the time t' if n == 't' else 'the temperature of node ' + n[2:]}: rename one of them")
        seen = {}
        for kind, names in (("link", g.links), ("flow", g.flows), ("source", g.sources),
                            ("friction term", g.frictions)):
            for n in names:
                if n in seen:
                    self.bad(f"duplicate name {n!r}: used by a {seen[n]} and a {kind}")
                seen[n] = kind  # nodes are a namespace of their own (T:<node> vs Q:/FMEP:<term> signals)

    def node_fields(self):
        for n in self.g.nodes.values():
            if n.kind not in NODE_KINDS:
                self.bad(f"node {n.name}: unknown kind {n.kind!r}; expected one of {', '.join(NODE_KINDS)}")
                continue
            need = {"solid": ("capacity",), "fluid": ("capacity", "cp"), "stream": ("cp",), "film": ("cp",),
                    "boundary": ("temperature",)}[n.kind]
            for attr in need:
                if getattr(n, attr) is None:
                    self.bad(f"node {n.name} ({n.kind}) needs a {attr}")
            if n.kind == "stream" and n.film_temperature not in ("mean", "outlet"):
                self.bad(f"node {n.name}: film_temperature must be 'mean' or 'outlet', not {n.film_temperature!r}")

    def references(self):
        g = self.g
        for label, expr in g.expressions():
            for app in registry.applications(expr):
                msg = registry.check_call(app)
                if msg:
                    self.bad(f"{label}: {msg}")
            unknown = sorted(s.name for s in expr.free_symbols if s.name not in self.symbols)
            for u in unknown:
                hint = _suggest(u, self.symbols)
                if u.startswith("T_") and u[2:] not in g.nodes:
                    hint = f" (no node {u[2:]!r}{_suggest(u[2:], g.nodes)[:-1] + ')' if _suggest(u[2:], g.nodes) else ''})"
                self.bad(f"{label}: unknown name {u!r}{hint}")
        for lk in g.links.values():
            if lk.kind not in LINK_KINDS:
                self.bad(f"link {lk.name}: unknown kind {lk.kind!r}; expected one of {', '.join(LINK_KINDS)}")
            self._ends(f"link {lk.name}", lk.a, lk.b)
        for f in g.flows.values():
            self._ends(f"flow {f.name}", f.a, f.b)
            for end in (f.a, f.b):
                node = g.nodes.get(end)
                if node is not None and node.kind not in _FLOW_KINDS:
                    self.bad(f"flow {f.name}: node {end} is a {node.kind}; mass can only flow through "
                             f"fluid, stream, film or boundary nodes")
        for s in g.sources.values():
            for target in s.to:
                if target not in g.nodes:
                    self.bad(f"source {s.name}: unknown node {target!r}{_suggest(target, g.nodes)}")
        for fr in g.frictions.values():
            if fr.group not in FRICTION_GROUPS:
                self.bad(f"friction term {fr.name}: unknown group {fr.group!r}; expected one of "
                         f"{', '.join(FRICTION_GROUPS)}")
            for target in fr.heat_to:
                if target not in g.nodes:
                    self.bad(f"friction term {fr.name}: unknown node {target!r}{_suggest(target, g.nodes)}")
            if fr.viscosity_node is not None and fr.viscosity_node not in g.nodes:
                self.bad(f"friction term {fr.name}: viscosity node {fr.viscosity_node!r} is not a node"
                         f"{_suggest(fr.viscosity_node, g.nodes)}")
            elif fr.viscosity_node is not None:
                read = temperatures_read(g, fr.fmep)
                # the studies' +10 K and bulk-oil variants go by it; a constant FMEP has no viscosity to move
                if read and f"T_{fr.viscosity_node}" not in read:
                    self.bad(f"friction {fr.name}: its viscosity_node is {fr.viscosity_node}, but its FMEP "
                             f"reads {', '.join(sorted(read))}")
        if g.frictions:
            if not g.displacement:
                self.bad("friction terms need the engine's swept volume: set EngineGraph(displacement=...)")
            elif g.displacement not in g.parameters:
                self.bad(f"displacement parameter {g.displacement!r} is not a parameter"
                         f"{_suggest(g.displacement, g.parameters)}")
            if "N" not in g.inputs:
                self.bad("friction terms need the engine speed input 'N' [rev/min]: declare it with graph.input('N')")
        for e in g.events.values():
            for sw in e.assign:
                if sw not in g.switches:
                    self.bad(f"event {e.name}: {sw!r} is not a switch{_suggest(sw, g.switches)}")
        for node in g.initial:
            if node not in g.nodes:
                self.bad(f"initial temperature given for unknown node {node!r}{_suggest(node, g.nodes)}")

    def _ends(self, label, a, b):
        for end in (a, b):
            if end not in self.g.nodes:
                self.bad(f"{label}: unknown node {end!r}{_suggest(end, self.g.nodes)}")
        if a == b:
            self.bad(f"{label} connects node {a} to itself")

    def connectivity(self):
        g = self.g
        touched = set()
        for lk in g.links.values():
            touched.update((lk.a, lk.b))
        for f in g.flows.values():
            touched.update((f.a, f.b))
        for s in g.sources.values():
            touched.update(s.to)
        for fr in g.frictions.values():
            touched.update(fr.heat_to)
        for n in g.nodes:
            if n not in touched:
                self.bad(f"node {n} has no path to anything: no link, flow, source or friction term touches it")
        for n in g.nodes.values():
            if n.kind == "stream" and not g.flows_into(n.name):
                self.bad(f"node {n.name} is a stream but no flow enters it; a stream's temperature is set by "
                         f"its inflow (make it a film or fluid, or add a flow)")

    # ---------------------------------------------------------- value checks
    def _points(self):
        """Substitution dictionaries for numeric checks.

        The points differ only in the node temperatures and the signals that depend on
        them (``self.varying``); everything else has the same value at every point.
        """
        g = self.g
        try:
            pvals = parammod.resolve(g.parameters, order=self.order)
        except GraphError as exc:
            self.problems.extend(exc.problems)
            return []
        base = {sp.Symbol(k, real=True): v for k, v in pvals.items()}
        base.update({sp.Symbol(k, real=True): i.nominal for k, i in g.inputs.items()})
        base.update({sp.Symbol(k, real=True): s.initial for k, s in g.switches.items()})
        base[sp.Symbol("t", real=True)] = 100.0
        base = {k: sp.Float(v) for k, v in base.items()}
        self.varying = {n.T for n in g.nodes.values()}
        pts = []
        for T in _CHECK_TEMPERATURES:
            pt = dict(base)
            pt.update({n.T: sp.Float(T) for n in g.nodes.values()})
            pts.append(pt)
        rows = g.signal_rows()
        for name in self._signal_order(rows):  # signals in dependency order, like spreadsheet helper cells
            sym = sp.Symbol(name, real=True)
            expr = rows[name][0]
            if expr.free_symbols & self.varying:
                self.varying.add(sym)
            for pt, v in zip(pts, self._at(expr, pts)):
                if v is not None:
                    pt[sym] = sp.Float(v)
        return pts

    def _at(self, expr, pts):
        """Values of ``expr`` at the points, lazily; computed once when it depends on nothing that varies."""
        if not (sp.sympify(expr).free_symbols & self.varying):
            v = self._num(expr, pts[0])
            return (v for _ in pts)
        return (self._num(expr, pt) for pt in pts)

    @staticmethod
    def _signal_order(rows) -> list[str]:
        import networkx as nx
        D = nx.DiGraph()
        D.add_nodes_from(rows)
        for name, (expr, _) in rows.items():
            for s in expr.free_symbols:
                if s.name in rows and s.name != name:
                    D.add_edge(s.name, name)
        try:
            return list(nx.topological_sort(D))
        except nx.NetworkXUnfeasible:
            return list(rows)  # the compiler reports the loop

    @staticmethod
    def _num(expr, point):
        try:
            e = sp.sympify(expr)
            # numbers first (only the expression's own symbols: the whole point costs O(graph size)),
            # then the correlation calls on numbers: far cheaper than expanding them symbolically
            e = e.xreplace({s: point[s] for s in e.free_symbols if s in point})
            e = registry.expand(e)
            val = complex(e) if e.is_Number else complex(e.evalf())
        except (TypeError, ValueError, ZeroDivisionError, AttributeError, KeyError):
            return None
        if not (math.isfinite(val.real) and math.isfinite(val.imag)) or abs(val.imag) > 1e-9 * max(1, abs(val.real)):
            return None
        return val.real

    def values(self):
        g = self.g
        pts = self._points()
        if not pts:
            return

        def positive(label, expr, allow_zero=False):
            for i, v in enumerate(self._at(expr, pts)):
                if v is None:
                    self.bad(f"{label} = {expr} does not evaluate to a finite real number {self._where(expr, i)}")
                    return
                if v < 0 or (v == 0 and not allow_zero):
                    shown = "" if sp.sympify(expr).is_Number else f" ({expr})"  # a number is its value already
                    self.bad(f"{label} must be positive, found {v:g} {self._where(expr, i)}{shown}")
                    return

        for n in g.nodes.values():
            if n.capacity is not None:
                positive(f"node {n.name}: heat capacity [J/K]", n.capacity)
            if n.cp is not None:
                positive(f"node {n.name}: specific heat [J/(kg K)]", n.cp)
            if n.temperature is not None:
                positive(f"node {n.name}: temperature [K]", n.temperature)
                self._in_bounds(f"node {n.name}: temperature", n.temperature, pts)
        for node, expr in g.initial.items():
            if node in g.nodes:
                self._in_bounds(f"node {node}: start temperature (initial)", expr, pts)
        for lk in g.links.values():
            for k, v in lk.params.items():
                if k in ("area", "dx", "dx_a", "dx_b", "k_a", "k_b", "R", "cp_b"):
                    positive(f"link {lk.name}: {k}", v)
                elif k in ("h", "mdot_a", "mdot_b"):
                    positive(f"link {lk.name}: {k}", v, allow_zero=True)
                elif k == "effectiveness":
                    for e in self._at(v, pts):
                        if e is None or not 0 <= e <= 1:
                            self.bad(f"link {lk.name}: effectiveness must lie in [0, 1], found {e} ({v})")
                            break
            need = {"conduction": ("area", "dx", "k_a"), "convection": ("area", "h"), "resistance": ("R",),
                    "heat": ("Q",), "exchanger": ("effectiveness",)}.get(lk.kind, ())
            for k in need:
                if k not in lk.params:
                    self.bad(f"link {lk.name} ({lk.kind}) needs {k}")
            if lk.kind == "exchanger":
                self._exchanger(lk)
        for f in g.flows.values():
            positive(f"flow {f.name}: mass flow [kg/s]", f.mdot, allow_zero=True)
        for fr in g.frictions.values():  # a negative FMEP would be a motor, and its "heat" would cool the engine
            positive(f"friction {fr.name}: fmep [kPa]", fr.fmep, allow_zero=True)
        for label, fr_map in ([(f"source {s.name}", s.to) for s in g.sources.values()]
                              + [(f"friction term {f.name}", f.heat_to) for f in g.frictions.values() if f.heat_to]):
            total = sum(fr_map.values(), sp.Integer(0))
            for k, v in fr_map.items():
                positive(f"{label}: fraction to {k}", v, allow_zero=True)
            for v in self._at(total, pts):
                if v is None or abs(v - 1) > 1e-9:
                    self.bad(f"{label}: heat fractions must sum to 1, they sum to {v if v is None else round(v, 12)}")
                    break
        self._mass(pts)
        self._cp()

    def _where(self, expr, i) -> str:
        """Where a value check failed: the check temperature when the expression follows the nodes'."""
        point = "at the nominal point (inputs at their nominal values"
        if sp.sympify(expr).free_symbols & self.varying:
            return f"{point}, every node at {_CHECK_TEMPERATURES[i]:g} K)"
        return point + ")"

    def _in_bounds(self, label, expr, pts):
        """A set temperature [K] outside T_MIN-T_MAX fails every run at t = 0: say so before, with the likely slip."""
        for v in self._at(expr, pts):
            if v is not None and not T_MIN <= v <= T_MAX:
                hint = (f"; temperatures are in K: did you mean {v:g} degC, {v + 273.15:g} K?"
                        if T_MIN <= v + 273.15 <= T_MAX else "")
                self.bad(f"{label} {v:g} K lies outside the physical bounds of a run, {T_MIN:g}-{T_MAX:g} K{hint}")
                return

    def _exchanger(self, lk):
        g = self.g
        for end, key in ((lk.a, "mdot_a"), (lk.b, "mdot_b")):
            node = g.nodes.get(end)
            if node is None:
                continue
            if node.kind in ("solid", "boundary"):
                self.bad(f"link {lk.name}: an exchanger joins two fluids; node {end} is a {node.kind}")
            elif node.kind == "fluid" and key not in lk.params:
                self.bad(f"link {lk.name}: node {end} is a well-mixed fluid; give the exchanger's {key} [kg/s]")
        b = g.nodes.get(lk.b)
        if b is not None and b.cp is None and "cp_b" not in lk.params:
            self.bad(f"link {lk.name}: node {lk.b} has no cp; give cp_b")

    def _mass(self, pts):
        g = self.g
        for n in g.nodes.values():
            if n.kind not in ("fluid", "stream", "film"):
                continue
            ins, outs = g.flows_into(n.name), g.flows_out_of(n.name)
            if not ins and not outs:
                continue
            if n.kind == "stream" and not outs:
                continue  # reported elsewhere if it matters; a stream may end in a boundary only
            balance = sum((f.mdot for f in ins), sp.Integer(0)) - sum((f.mdot for f in outs), sp.Integer(0))
            scales = zip(*(self._at(f.mdot, pts) for f in ins + outs))
            for v, flows in zip(self._at(balance, pts), scales):
                scale = max([abs(m or 0) for m in flows] + [1e-30])
                if v is None or abs(v) > 1e-9 * scale:
                    if sp.simplify(balance) == 0:  # zero symbolically: conserved whatever the numbers say
                        break
                    self.bad(f"node {n.name}: mass flow is not conserved: in {' + '.join(f.name for f in ins) or '0'}"
                             f" - out {' + '.join(f.name for f in outs) or '0'} = {v:.6g} kg/s at the nominal point"
                             if v is not None else f"node {n.name}: mass balance cannot be evaluated")
                    break

    def _cp(self):
        g = self.g
        for f in g.flows.values():
            a, b = g.nodes.get(f.a), g.nodes.get(f.b)
            if a is None or b is None or a.cp is None or b.cp is None:
                continue
            if sp.simplify(a.cp - b.cp) != 0:
                self.bad(f"flow {f.name}: nodes {a.name} and {b.name} carry fluids of different cp "
                         f"({a.cp} vs {b.cp}); energy would not be conserved along the flow")

    def run(self):
        self.names()
        self.node_fields()
        self.references()
        for p in self.g.parameters.values():
            other = sorted(s.name for s in p.value.free_symbols if s.name not in self.g.parameters)
            if other and all(o in self.symbols for o in other):
                self.bad(f"parameter {p.name} uses {', '.join(other)}: a parameter is a formula of other "
                         f"parameters only; put expressions of inputs or temperatures in the link, source "
                         f"or friction term that needs them")
        if not self.problems:
            try:
                self.order = parammod.dependency_order(self.g.parameters)
            except GraphError as exc:
                self.problems.extend(exc.problems)
        # values can be checked only when every name resolves; connectivity never blocks them
        blocked = bool(self.problems)
        self.connectivity()
        if not blocked:
            self.values()
        if self.problems:
            raise GraphError(self.problems, location=f"engine {self.g.name}")


def validate(graph) -> None:
    """Validate ``graph``; raise one :class:`~thermograph.errors.GraphError` listing every problem."""
    _Checker(graph).run()


def unbounded_components(graph) -> list[list[str]]:
    """Groups of state nodes with no thermal path to any boundary node.

    Such a group has no steady state (with heat sources it heats up for ever);
    a hot start cannot be found for it.
    """
    import networkx as nx
    G = nx.Graph()
    G.add_nodes_from(graph.nodes)
    for lk in graph.links.values():
        G.add_edge(lk.a, lk.b)
    for f in graph.flows.values():
        G.add_edge(f.a, f.b)
    out = []
    for comp in nx.connected_components(G):
        if not any(graph.nodes[n].kind == "boundary" for n in comp):
            states = sorted(n for n in comp if graph.nodes[n].is_state)
            if states:
                out.append(states)
    return out


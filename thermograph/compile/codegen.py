"""Symbolic system -> NumPy source code.

Symbols are replaced by vector entries (states ``x_i``, algebraic temperatures
``y_k``, parameters ``p_j``, inputs ``u_k``, switches ``s_l``, time ``t``), common
subexpressions are eliminated per block (see ``_Writer.block``), and every function works element-wise,
so the same code evaluates one state vector ``(n,)`` or a block of them
``(n, B)`` (batches of variants, or all output times at once).

No user text reaches the generated code: names become indices, and the
metadata that maps them back is kept beside the source.
"""

from __future__ import annotations

import re

import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter

from thermograph.compile.equations import SymbolicSystem
from thermograph.compile.subexpressions import Block, nothing_to_share

#: Bump when the generated code changes shape: it invalidates cached models.
CODEGEN_VERSION = 10

NEWTON_MAX_ITER = 50
NEWTON_TOL = 1e-9        # K
NEWTON_MAX_STEP = 50.0   # K, damping of the first iterations from a poor guess


_INTERNAL = re.compile(r"^(c\d+_\d+|[kv]_\d+|[xypus]_\d+|t)$")


def _print_symbol(printer, expr):
    """Model symbols print as their code names (no user text reaches the code); internal ones as is."""
    name = printer.code_names.get(expr)
    if name is None:
        if not (_INTERNAL.match(expr.name) and expr.is_real is None):  # ours carry no assumptions, model ones are real
            raise ValueError(f"symbol {expr.name!r} is not a state, algebraic node, parameter, input or switch")
        name = expr.name
    return name


class _Named:
    """Printer mixin: a subexpression equal to an assigned temporary prints as its name (see subexpressions)."""

    code_names: dict = {}
    named: dict = {}
    term_orders: dict = {}

    def _as_ordered_terms(self, expr, order=None):
        # the NumPy and the plain-Python printer order the same sums: sort each once per model
        key = (expr, order or self.order)
        hit = self.term_orders.get(key)
        if hit is None:
            hit = self.term_orders[key] = super()._as_ordered_terms(expr, order)
        return hit

    def _print(self, expr, **kwargs):
        name = self.named.get(expr) if isinstance(expr, sp.Basic) else None
        return name if name is not None else super()._print(expr, **kwargs)

    def parenthesize(self, item, level, strict=False):
        name = self.named.get(item) if isinstance(item, sp.Basic) else None
        return name if name is not None else super().parenthesize(item, level, strict)

    def statement(self, expr) -> str:
        """The code of one expression (what ``doprint`` gives, without its whole-tree ``re`` rewrite walk)."""
        self._not_supported = set()
        self._number_symbols = set()
        text = self._print(expr)
        if self._number_symbols:  # never with inline=True; keep doprint's declarations if it happens
            return self.doprint(expr)
        return text


class _Printer(_Named, NumPyPrinter):
    """NumPy printer whose Min/Max broadcast scalars against arrays."""

    def _print_Symbol(self, expr):
        return _print_symbol(self, expr)

    def _nested(self, func, args):
        args = [self._print(a) for a in args]
        out = args[0]
        for a in args[1:]:
            out = f"numpy.{func}({out}, {a})"
        return out

    def _print_Max(self, expr):
        return self._nested("maximum", expr.args)

    def _print_Min(self, expr):
        return self._nested("minimum", expr.args)

    def _print_Heaviside(self, expr):
        return f"numpy.heaviside({self._print(expr.args[0])}, 0.5)"


class _ScalarPrinter(_Named, PythonCodePrinter):
    """Plain-Python printer (``math`` on floats) for the one-state-vector fast path.

    A NumPy ufunc on a NumPy scalar costs about a microsecond; the same call of
    ``math`` on a Python float costs a tenth of that, and the right-hand side is
    evaluated thousands of times per cycle on one state vector.
    """

    def _print_Heaviside(self, expr):
        return f"_heaviside({self._print(expr.args[0])})"

    def _print_Symbol(self, expr):
        return _print_symbol(self, expr)


class Names:
    """The map from model symbols to code names, and back."""

    def __init__(self, system: SymbolicSystem, params: list[str], inputs: list[str], switches: list[str]):
        self.sub: dict[sp.Symbol, sp.Symbol] = {}
        for i, s in enumerate(system.state_symbols):
            self.sub[s] = sp.Symbol(f"x_{i}")
        for k, a in enumerate(system.algebraic):
            self.sub[a.symbol] = sp.Symbol(f"y_{k}")
        for j, name in enumerate(params):
            self.sub[sp.Symbol(name, real=True)] = sp.Symbol(f"p_{j}")
        for k, name in enumerate(inputs):
            self.sub[sp.Symbol(name, real=True)] = sp.Symbol(f"u_{k}")
        for k, name in enumerate(switches):
            self.sub[sp.Symbol(name, real=True)] = sp.Symbol(f"s_{k}")
        self.sub[sp.Symbol("t", real=True)] = sp.Symbol("t")
        self.n_x, self.n_y = len(system.state_symbols), len(system.algebraic)
        self.n_p, self.n_u, self.n_s = len(params), len(inputs), len(switches)
        # the printers write every model symbol under its code name: renaming the expressions themselves
        # (xreplace rebuilds every node) took a third of the code generation
        self.code: dict[sp.Symbol, str] = {s: c.name for s, c in self.sub.items()}
        self.params = {s for s, c in self.sub.items() if c.name.startswith("p_")}
        self.x = list(system.state_symbols)
        self.y = [a.symbol for a in system.algebraic]

    def __call__(self, expr) -> sp.Expr:
        return sp.sympify(expr)


class _Cse:
    """Common-subexpression blocks shared by the writers of one model (NumPy and plain-Python code
    print the same blocks), with one counter so that every block's temporaries have their own names."""

    def __init__(self):
        self.done: dict[tuple, Block] = {}
        self.counter = 0
        self.term_orders: dict = {}

    def __call__(self, exprs, thorough: bool = False) -> Block:
        key = (tuple(exprs), thorough)
        hit = self.done.get(key)
        if hit is None:
            tag = f"c{self.counter}_"
            if thorough and len(exprs) == 1 and nothing_to_share(exprs[0]):
                hit = Block.of([], list(exprs))  # what cse would return (most parameter formulas)
            elif thorough:
                # no "basic" optimizations: their factor_terms pass took most of the cold compile for little gain
                reps, reduced = sp.cse(list(exprs), symbols=sp.numbered_symbols(tag))
                hit = Block.of(reps, reduced)
            else:
                hit = Block(exprs, tag)
            self.done[key] = hit
            self.counter += 1
        return hit


class _Writer:
    def __init__(self, names: "Names", scalar: bool = False, cse: _Cse | None = None):
        self.lines: list[str] = []
        settings = {"fully_qualified_modules": True, "inline": True, "allow_unknown_functions": False}
        self.printer = _ScalarPrinter(settings) if scalar else _Printer(settings)
        self.printer.code_names = names.code
        self.cse = cse or _Cse()
        self.printer.term_orders = self.cse.term_orders
        self._rendered: dict[int, tuple[Block, list[str]]] = {}

    def emit(self, line: str, indent: int = 1):
        self.lines.append("    " * indent + line)

    def code(self, expr) -> str:
        return self.printer.statement(expr)

    def _render(self, blk: Block) -> list[str]:
        """Code of the temporaries, then of the expressions; each sees only the names assigned before it."""
        # algebraic() and rhs() print the same blocks: render each once per writer
        hit = self._rendered.get(id(blk))
        if hit is None:
            pr, out = self.printer, []
            pr.named = {}
            try:
                for name, e in blk.temps:
                    out.append(pr.statement(e))
                    if blk.by_equality:
                        pr.named[e] = name
                out.extend(pr.statement(e) for e in blk.exprs)
            finally:
                pr.named = {}
            hit = self._rendered[id(blk)] = (blk, out)
        return hit[1]

    def block(self, targets: list[str], exprs: list[sp.Expr], indent: int = 1, thorough: bool = False):
        """Assign ``targets[i] = exprs[i]`` with common subexpressions pulled out.

        ``thorough``: by sympy's ``cse``, which also shares common factors of products and
        sums (its ``opt_cse`` pass): used for what the solver evaluates (parameters, constants,
        right-hand side, Jacobian), whose code is as before. Otherwise (observables, events,
        initial values) shared subexpressions are found without rebuilding the expressions
        (:mod:`thermograph.compile.subexpressions`), at a fraction of the cost.
        """
        if not exprs:
            return
        blk = self.cse(exprs, thorough)
        code = self._render(blk)
        for (name, _), text in zip(blk.temps, code):
            self.emit(f"{name} = {text}", indent)
        for tgt, text in zip(targets, code[len(blk.temps):]):
            self.emit(f"{tgt} = {text}", indent)

    def unpack(self, prefix: str, vec: str, n: int, indent: int = 1):
        if n == 1:
            self.emit(f"{prefix}_0 = {vec}[0]", indent)
        elif n > 1:
            self.emit(", ".join(f"{prefix}_{i}" for i in range(n)) + f" = {vec}", indent)


def _header(w: _Writer, names: Names, with_y: bool):
    w.unpack("x", "x", names.n_x)
    if with_y:
        w.unpack("y", "y", names.n_y)
    w.unpack("p", "p", names.n_p)
    w.unpack("u", "u", names.n_u)
    w.unpack("s", "s", names.n_s)


def _only_used(lines: list[str], prefixes) -> list[str]:
    """``lines`` of one function with its unpacking of ``p`` and ``k`` cut to the names the body uses.

    A call's frame holds every local, and the plain-Python right-hand side unpacked all 527 VIPER
    parameters (it uses about 150). Measured on the VIPER aNEDC: with the hoisting of
    :meth:`_Hoist._grouped` and :class:`_InputHoist` (296 constants, ~90 input terms) the function
    alone ran 22 % faster on the recorded calls but the whole run 15 % slower, and with the frame
    cut to the names used (711 locals) the run is 6 % faster than without either; CPython places
    frames on a chunked stack, and the large frame is the likely cost.
    """
    body = "\n".join(lines[1:])
    out = []
    for line in lines:
        head = line.strip()
        for pre in prefixes:
            if head.startswith(f"{pre}_0") and head.endswith(f" = {pre}"):
                used = sorted({int(m) for m in re.findall(rf"\b{pre}_(\d+)\b", body.replace(head, ""))})
                indent = line[: len(line) - len(line.lstrip())]
                if not used:
                    line = None
                elif len(used) == 1:
                    line = f"{indent}{pre}_{used[0]} = {pre}[{used[0]}]"
                else:
                    line = (f"{indent}{', '.join(f'{pre}_{i}' for i in used)} = "
                            f"_operator.itemgetter({', '.join(map(str, used))})({pre})")
                break
        if line is not None:
            out.append(line)
    return out


def _stack(w: _Writer, name: str, values: list[str], indent: int = 1):
    w.emit(f"{name} = numpy.empty(({len(values)},) + _shape)", indent)
    for i, v in enumerate(values):
        w.emit(f"{name}[{i}] = {v}", indent)


class _Hoist:
    """Replaces the largest subexpressions that depend on parameters only by symbols ``k_i``.

    Every subtree is rewritten once per model (memoised), so a link's heat flow that sits in
    two balances and an energy integral is rebuilt once, not three times.
    """

    #: name of the hoisted symbols; whether sums and products hoist their parameter-only arguments together
    prefix, grouped = "k", True

    def __init__(self, params: set, fast: set | None = None):
        # ``params``: the symbols a hoisted term may contain; ``fast``: those it may not (default: all others)
        self.params, self.fast = params, fast
        self.table: dict[sp.Expr, sp.Symbol] = {}
        self.order: list[tuple[sp.Symbol, sp.Expr]] = []
        self._memo: dict[sp.Basic, int] = {}
        self._done: dict[sp.Basic, sp.Basic] = {}

    def _kind(self, e) -> int:
        """0: nothing that matters, 1: hoistable symbols only, 2: depends on something else."""
        r = self._memo.get(e)
        if r is None:
            if e.is_Symbol:
                varies = e not in self.params if self.fast is None else e in self.fast
                r = 2 if varies else (1 if e in self.params else 0)
            elif e.is_Atom:
                r = 0
            else:
                r = max((self._kind(a) for a in e.args), default=0)
            self._memo[e] = r
        return r

    def _replace(self, e):
        """``e`` with its maximal parameter-only subexpressions replaced (numbered in first-seen order)."""
        out = self._done.get(e)
        if out is not None:
            return out
        kind = 0 if e.is_Atom else self._kind(e)
        if kind == 1 and isinstance(e, sp.Expr):
            out = self.table.get(e)
            if out is None:
                out = self.table[e] = sp.Symbol(f"{self.prefix}_{len(self.order)}")
                self.order.append((out, e))
        elif kind and self.grouped and isinstance(e, (sp.Mul, sp.Add)) and self._grouped(e) is not None:
            out = self._grouped(e)
        elif kind:
            args = [self._replace(a) for a in e.args]
            out = e.func(*args) if any(a is not b for a, b in zip(args, e.args)) else e
        else:
            out = e
        self._done[e] = out
        return out

    def _grouped(self, e):
        """A sum or product of parameter-only and other arguments with its parameter-only ones hoisted as one
        constant (``0.0083*p_159*k_50*k_51*x`` -> ``k_9*x``: three multiplications fewer at every call), or None
        when fewer than two arguments are parameter-only."""
        fixed = [a for a in e.args if self._kind(a) <= 1]
        if len(fixed) < 2 or not any(self._kind(a) == 1 for a in fixed):
            return None
        group = self._replace(e.func(*fixed))
        rest = [self._replace(a) for a in e.args if self._kind(a) == 2]
        return e.func(group, *rest)

    def __call__(self, expr):
        return self._replace(sp.sympify(expr))


class _InputHoist(_Hoist):
    """Subexpressions of the inputs, switches, time and parameters alone (``max(N, N_min)``, the fuel
    loop's ``T_amb/N`` terms), computed once at the top of a right-hand-side call as ``v_i``: the
    per-block CSE would compute them again in every block and at every Newton iteration.
    ``params`` are the inputs, switches and time; ``fast`` the states and algebraic nodes."""

    prefix, grouped = "v", False


def _rates(system: SymbolicSystem, names: Names) -> list[sp.Expr]:
    """dT/dt of every state node, ``net heat / capacity`` [K/s] (built once: with a numeric capacity the
    division multiplies every term of the sum)."""
    return [names(q / c) for q, c in zip(system.net_heat, system.capacities)]


def _rhs_plan(system: SymbolicSystem, names: Names, hoist: _Hoist, rates: list[sp.Expr]):
    """Algebraic solve steps and state derivatives of the right-hand side, parameter constants hoisted."""
    alg = []
    for k, a in enumerate(system.algebraic):
        if a.explicit is not None:
            alg.append((k, hoist(names(a.explicit)), None))
            continue
        R = names(a.residual)
        dR = sp.diff(R, a.symbol)
        alg.append((k, hoist(names(a.guess)), (hoist(R), hoist(dR))))
    ders = [hoist(r) for r in rates]
    ders += [hoist(names(e)) for e in system.quadratures.values()]
    # then what depends on the inputs but not on the states, once per call
    slow = {sym for sym, code in names.code.items() if code.startswith(("u_", "s_")) or code == "t"}
    fast = set(names.x) | set(names.y)
    ih = _InputHoist(slow, fast=fast)
    alg = [(k, ih(first), None if newton is None else (ih(newton[0]), ih(newton[1]))) for k, first, newton in alg]
    ders = [ih(d) for d in ders]
    return ih.order, alg, ders


def _rhs_body(w: _Writer, slow, alg, ders, scalar: bool):
    """Input-only terms, algebraic nodes in solve order (closed form or Newton), then the derivatives into ``_out``."""
    if slow:
        w.block([str(v) for v, _ in slow], [e for _, e in slow], thorough=True)
    for k, first, newton in alg:
        w.block([f"y_{k}"], [first], thorough=True)
        if newton is None:
            continue
        if not scalar:
            w.emit(f"y_{k} = y_{k} + numpy.zeros(_shape)")
        w.emit(f"for _it in range({NEWTON_MAX_ITER}):")
        w.block(["_r", "_dr"], list(newton), indent=2, thorough=True)
        if scalar:
            w.emit("_step = min(%r, max(-%r, _r / _dr)) if _r == _r and _dr == _dr else _r / _dr"
                   % (NEWTON_MAX_STEP, NEWTON_MAX_STEP), 2)
            w.emit(f"y_{k} = y_{k} - _step", 2)
            w.emit(f"if abs(_step) < {NEWTON_TOL!r}:", 2)
        else:
            w.emit("_step = numpy.clip(_r / _dr, -%r, %r)" % (NEWTON_MAX_STEP, NEWTON_MAX_STEP), 2)
            w.emit(f"y_{k} = y_{k} - _step", 2)
            w.emit(f"if numpy.all(numpy.abs(_step) < {NEWTON_TOL!r}):", 2)
        w.emit("break", 3)
        w.emit("else:")
        w.emit(f"raise FilmNotConverged({k}, y_{k})", 2)
    if not ders:
        return
    targets = [f"_d{i}" for i in range(len(ders))]
    w.block(targets, ders, thorough=True)
    if scalar:
        w.emit("_out = [" + ", ".join(targets) + "]")
    else:
        _stack(w, "_out", targets)



def _derivatives(system: SymbolicSystem, names: Names, rates: list[sp.Expr], analytic: bool = True):
    """Sparse Jacobian blocks: (block, row, col, expr) for every structural non-zero.

    The structure comes from the free symbols alone (cheap); the symbolic
    derivatives are taken only when ``analytic`` (expr is None otherwise).
    """
    xs, ys = names.x, names.y
    x_index = {x: j for j, x in enumerate(xs)}
    y_index = {y: k for k, y in enumerate(ys)}
    entries = []

    def add(block, row, e):
        # columns in index order, found from the expression's own symbols (not by testing every state)
        fs = e.free_symbols
        for j in sorted(x_index[s] for s in fs if s in x_index):
            entries.append((block + "x", row, j, sp.diff(e, xs[j]) if analytic else None))
        for k in sorted(y_index[s] for s in fs if s in y_index):
            entries.append((block + "y", row, k, sp.diff(e, ys[k]) if analytic else None))

    for i, r in enumerate(rates):
        add("F", i, r)
    for k, a in enumerate(system.algebraic):
        add("G", k, ys[k] - names(a.explicit) if a.explicit is not None else names(a.residual))
    for q, expr in enumerate(system.quadratures.values()):
        add("Q", q, names(expr))
    if not analytic:
        return entries
    return [(b, i, j, e) for b, i, j, e in entries if e != 0]


def generate(system: SymbolicSystem, params: list[str], derived: dict[str, sp.Expr], inputs: list[str],
             switches: list[str], events: list[sp.Expr], initial: list[sp.Expr], analytic_jacobian: bool = True):
    """Python source of the compiled model and the sparsity pattern of its Jacobian.

    Returns ``(source, pattern)`` where pattern is a list of (block, row, col).
    """
    names = Names(system, params, inputs, switches)
    w = _Writer(names)
    w.emit("# generated by thermograph.compile.codegen; do not edit", 0)
    w.emit("import math", 0)
    w.emit("import operator as _operator", 0)
    w.emit("import numpy", 0)
    w.emit("", 0)
    w.emit("class FilmNotConverged(ArithmeticError):", 0)
    w.emit("pass", 1)
    w.emit("", 0)
    w.emit("def _shape_of(t, x):", 0)
    w.emit("return numpy.shape(x[0]) if len(x) else numpy.shape(t)")
    w.emit("", 0)

    # parameters: formulas evaluated in dependency order from the base values
    w.emit("def parameters(p):", 0)
    w.emit("p = numpy.array(p, dtype=float)")
    w.emit("_shape = numpy.shape(p[0]) if len(p) else ()")
    w.unpack("p", "p", names.n_p)
    index = {name: j for j, name in enumerate(params)}
    for name, expr in derived.items():
        w.block([f"p_{index[name]}"], [names(expr)], thorough=True)
        w.emit(f"p[{index[name]}] = p_{index[name]}")
    w.emit("return p")
    w.emit("", 0)

    # parameter-only subexpressions are computed once per parameter vector (``constants``), not per call
    hoist = _Hoist(names.params)
    rates = _rates(system, names)
    slow, alg, ders = _rhs_plan(system, names, hoist, rates)
    n_q = len(system.quadratures)
    w.emit("def constants(p):", 0)
    w.emit("_shape = numpy.shape(p[0]) if len(p) else ()")
    w.unpack("p", "p", names.n_p)
    targets = [str(sym) for sym, _ in hoist.order]
    w.block(targets, [e for _, e in hoist.order], thorough=True)
    w.emit("return [" + ", ".join(targets) + "]")
    w.emit("", 0)

    w.emit("def algebraic(t, x, p, u, s, k):", 0)
    w.emit("_shape = _shape_of(t, x)")
    _header(w, names, with_y=False)
    w.unpack("k", "k", len(hoist.order))
    _rhs_body(w, slow, alg, [], scalar=False)
    _stack(w, "_y", [f"y_{k}" for k in range(names.n_y)])
    w.emit("return _y")
    w.emit("", 0)

    w.emit("def rhs(t, x, p, u, s, k):", 0)
    w.emit("_shape = _shape_of(t, x)")
    _header(w, names, with_y=False)
    w.unpack("k", "k", len(hoist.order))
    _rhs_body(w, slow, alg, ders, scalar=False)
    w.emit("return _out")
    w.emit("", 0)

    # the same right-hand side on Python floats (one state vector): see _ScalarPrinter
    ws = _Writer(names, scalar=True, cse=w.cse)
    ws.emit("def rhs_scalar(t, x, p, u, s, k):", 0)
    _header(ws, names, with_y=False)
    ws.unpack("k", "k", len(hoist.order))
    _rhs_body(ws, slow, alg, ders, scalar=True)
    ws.emit("return _out")
    ws.emit("", 0)
    w.lines += _only_used(ws.lines, ("p", "k"))
    w.emit("def _heaviside(v):", 0)
    w.emit("return v if v != v else (0.5 if v == 0 else (1.0 if v > 0 else 0.0))")
    w.emit("", 0)

    entries = _derivatives(system, names, rates, analytic_jacobian)
    w.emit("def jacobian_values(t, x, y, p, u, s):", 0)
    w.emit("_shape = _shape_of(t, x)")
    _header(w, names, with_y=True)
    targets = [f"_j{i}" for i in range(len(entries))] if analytic_jacobian else []
    w.block(targets, [e for *_, e in entries] if analytic_jacobian else [], thorough=True)
    _stack(w, "_out", targets)
    w.emit("return _out")
    w.emit("", 0)

    obs_names = list(system.observables)
    w.emit("def observe(t, x, y, p, u, s):", 0)
    w.emit("_shape = _shape_of(t, x)")
    _header(w, names, with_y=True)
    targets = [f"_o{i}" for i in range(len(obs_names))]
    w.block(targets, [names(system.observables[o]) for o in obs_names])
    _stack(w, "_out", targets)
    w.emit("return _out")
    w.emit("", 0)

    w.emit("def events(t, x, y, p, u, s):", 0)
    w.emit("_shape = _shape_of(t, x)")
    _header(w, names, with_y=True)
    targets = [f"_e{i}" for i in range(len(events))]
    w.block(targets, [names(e) for e in events])
    _stack(w, "_out", targets)
    w.emit("return _out")
    w.emit("", 0)

    # initial temperatures given per node: expressions of parameters and inputs at t = 0
    w.emit("def initial(t, p, u, s):", 0)
    w.emit("_shape = numpy.shape(p[0]) if len(p) else ()")
    w.unpack("p", "p", names.n_p)
    w.unpack("u", "u", names.n_u)
    w.unpack("s", "s", names.n_s)
    targets = [f"_i{i}" for i in range(len(initial))]
    w.block(targets, [names(e) for e in initial])
    _stack(w, "_out", targets)
    w.emit("return _out")
    w.emit("", 0)

    pattern = [(b, i, j) for b, i, j, _ in entries]
    meta = {"observables": obs_names, "quadratures": list(system.quadratures), "n_q": n_q,
            "analytic_jacobian": bool(analytic_jacobian), "n_constants": len(hoist.order)}
    return "\n".join(w.lines) + "\n", pattern, meta

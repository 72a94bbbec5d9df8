"""Common subexpressions of a block of expressions, found on the expression DAG without rebuilding it.

sympy's ``cse`` returns the expressions rewritten over new symbols: every node above a
shared subexpression is constructed again (``Add``/``Mul`` flattening, assumption
queries, ``Max`` re-simplification), and its ``opt_cse`` pass builds negated copies of
sums and products. Here nothing is rebuilt: a subexpression that occurs more than once
gets a name, and the printer writes that name wherever it meets an equal subexpression
already assigned (``codegen._Named``). Equal subexpressions have equal values, so the
code computes the same numbers; only the rounding of a sum or product may differ from
sympy's rewritten form, and products that merely share some factors are not shared.
The code generator uses it for the blocks the solver does not evaluate (observables,
events, initial values): VIPER's 260 observables take 1 ms here, 100 ms in ``sympy.cse``.
:func:`nothing_to_share` tells when ``sympy.cse`` would return a formula unchanged.
"""

from __future__ import annotations

import sympy as sp


class Block:
    """Shared subexpressions of ``exprs``: ``temps`` in evaluation order as (name, expr) pairs.

    A temporary's children come before it, so each definition uses only names
    assigned earlier.
    """

    #: the printer writes a temporary's name for every equal subexpression (False: the names sit in ``exprs``)
    by_equality = True

    def __init__(self, exprs, prefix: str):
        self.exprs = list(exprs)
        repeated = _repeated(self.exprs)
        self.temps: list[tuple[str, sp.Expr]] = []
        done: set = set()
        for e in self.exprs:
            for sub in _postorder(e, done):
                if sub in repeated:
                    self.temps.append((f"{prefix}{len(self.temps)}", sub))

    @classmethod
    def of(cls, reps, reduced) -> "Block":
        """The block of a ``sympy.cse`` result (temporaries as symbols inside the reduced expressions)."""
        blk = cls.__new__(cls)
        blk.exprs = list(reduced)
        blk.temps = [(str(sym), e) for sym, e in reps]
        blk.by_equality = False
        return blk


def _shareable(e) -> bool:
    # a sum, product, power or function value; not a condition pair, tuple or relational
    return isinstance(e, sp.Expr) and not e.is_Atom


def _repeated(exprs) -> set:
    """Subexpressions met more than once (below a repeated one, occurrences are not counted again)."""
    seen: set = set()
    repeated: set = set()
    stack = list(reversed(exprs))
    while stack:
        e = stack.pop()
        if e.is_Atom:
            continue
        if e in seen:
            if _shareable(e):
                repeated.add(e)
                continue
            # a repeated condition pair or relational is not a value: share what is inside it instead
        seen.add(e)
        stack.extend(reversed(e.args))
    return repeated


def _postorder(e, done: set):
    """Non-atomic subexpressions of ``e`` not yet in ``done``, children before parents."""
    if e.is_Atom or e in done:
        return
    done.add(e)
    for a in e.args:
        yield from _postorder(a, done)
    yield e


def nothing_to_share(expr, limit: int = 60) -> bool:
    """True when ``sympy.cse([expr])`` has nothing to do: it would return ``([], [expr])``.

    Conservative (a False only costs the call of ``cse``): no subexpression occurs twice,
    no sum or product carries a sign that ``cse``'s ``opt_cse`` pass would pull out, no
    power has a negative exponent other than ``x**-1`` (``opt_cse`` would look at its
    reciprocal), and no two sums or two products have two arguments in common
    (``opt_cse`` would factor them out). Larger expressions are left to ``cse``.
    Most parameter formulas (``pi*BORE**2/4``) pass (312 of VIPER's 403); ``cse`` costs 0.1-0.3 ms on each.
    """
    seen: set = set()
    groups: list[tuple[type, frozenset]] = []
    stack = [expr]
    while stack:
        e = stack.pop()
        if e.is_Atom:
            continue
        if e in seen or len(seen) >= limit or not e.is_commutative:
            return False
        seen.add(e)
        if isinstance(e, sp.Add):
            # opt_cse rewrites a sum with as many signed terms as others as -1 times its negation
            signed = sum(1 for a in e.args if _signed(a))
            if 2 * signed >= len(e.args):
                return False
            groups.append((sp.Add, frozenset(e.args)))
        elif isinstance(e, sp.Mul):
            # ... and a signed product the same way, unless its negation is an atom (-x)
            if _signed(e) and not (len(e.args) == 2 and e.args[0] is sp.S.NegativeOne and e.args[1].is_Atom):
                return False
            groups.append((sp.Mul, frozenset(e.args)))
        elif isinstance(e, sp.Pow) and e.exp.could_extract_minus_sign() and not (e.exp == -1 and e.base.is_Atom):
            return False  # opt_cse looks at base**-exp, which may occur elsewhere (exp(x**-2) + exp(x**2))
        stack.extend(e.args)
    for i, (kind, args) in enumerate(groups):
        for kind2, args2 in groups[i + 1:]:
            if kind is kind2 and len(args & args2) >= 2:
                return False
    return True


def _signed(e) -> bool:
    """At least as often True as ``e.could_extract_minus_sign()`` and cheaper for a product (no negation built)."""
    if isinstance(e, sp.Mul):
        return e.args[0].is_Number and bool(e.args[0].is_extended_negative)
    return isinstance(e, sp.Add) or e.could_extract_minus_sign()

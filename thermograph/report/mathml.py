"""Equations as presentation MathML (renders offline in current browsers, MathML Core).

sympy's presentation printer splits names at underscores into sub- and
superscripts (``cp_oil`` becomes cp with subscript oil, ``T_bearing_film``
becomes T with subscript "bearing film"), which hides the names of the model.
Here names are printed as they are in the workbook, except that a node
temperature ``T_<node>`` shows the node name as the subscript of T, and factors are
joined by a centred dot.
"""

from __future__ import annotations

import sympy as sp
from sympy.printing.mathml import MathMLPresentationPrinter

from thermograph.compile.inspect import decimal

_NS = "http://www.w3.org/1998/Math/MathML"


class _Printer(MathMLPresentationPrinter):
    def _name(self, name: str):
        if name.startswith("T_") and len(name) > 2:
            x = self.dom.createElement("msub")
            base = self.dom.createElement("mi")
            base.appendChild(self.dom.createTextNode("T"))
            sub = self.dom.createElement("mi")
            sub.appendChild(self.dom.createTextNode(name[2:]))
            x.appendChild(base)
            x.appendChild(sub)
            return x
        mi = self.dom.createElement("mi")
        mi.appendChild(self.dom.createTextNode(name))
        return mi

    def _print_Symbol(self, sym, style="plain"):
        return self._name(sym.name)

    def _print_Rational(self, e):
        d = decimal(e)  # a typed 0.294 as the decimal, not 147/500
        if d is None:
            return super()._print_Rational(e)
        mn = self.dom.createElement("mn")
        mn.appendChild(self.dom.createTextNode(d))
        return mn

    def _print_Mul(self, expr):
        c, rest = expr.as_coeff_Mul()
        if not (isinstance(c, sp.Rational) and c.q > 4 and decimal(c)) or rest == 1:
            return super()._print_Mul(expr)
        mrow = self.dom.createElement("mrow")
        mrow.appendChild(self._print_Rational(c))
        dot = self.dom.createElement("mo")
        dot.appendChild(self.dom.createTextNode("\u00b7"))
        mrow.appendChild(dot)
        inner = self._print(rest)
        if rest.is_Add:
            fenced = self.dom.createElement("mrow")
            for ch in ("(", None, ")"):
                if ch is None:
                    fenced.appendChild(inner)
                else:
                    mo = self.dom.createElement("mo")
                    mo.appendChild(self.dom.createTextNode(ch))
                    fenced.appendChild(mo)
            inner = fenced
        mrow.appendChild(inner)
        return mrow

    def _print_Function(self, e):
        head = self._name(type(e).__name__)
        mrow = self.dom.createElement("mrow")
        mrow.appendChild(head)
        inner = self.dom.createElement("mrow")
        lp = self.dom.createElement("mo")
        lp.appendChild(self.dom.createTextNode("("))
        inner.appendChild(lp)
        for i, arg in enumerate(e.args):
            if i:
                comma = self.dom.createElement("mo")
                comma.appendChild(self.dom.createTextNode(","))
                inner.appendChild(comma)
            inner.appendChild(self._print(arg))
        rp = self.dom.createElement("mo")
        rp.appendChild(self.dom.createTextNode(")"))
        inner.appendChild(rp)
        mrow.appendChild(inner)
        return mrow


def to_mathml(expr, display: str = "block") -> str:
    """``expr`` (a sympy expression or equation) as a ``<math>`` element (text, XML-escaped by the printer)."""
    # a visible dot between factors: the names are words, and side by side they would read as one
    body = _Printer({"mat_symbol_style": "plain", "mul_symbol": "dot"}).doprint(sp.sympify(expr) if not isinstance(expr, sp.Basic)
                                                           else expr)
    # displaystyle: a fraction's parts at text size, not script size, inline too; the conduction terms'
    # denominators (dx_a/k_a + dx_b/k_b) were about 6 px at 1280 px
    return f'<math xmlns="{_NS}" display="{display}" displaystyle="true">{body}</math>'

"""The syntax of thermograph's formulas: Excel's grammar tokenized and parsed into a tree, no evaluation.

:func:`syntax_tree` turns a formula's text into the nodes :mod:`thermograph.sheets.formula` builds
sympy expressions from; every refusal of the text itself (a character, a cell reference, Python
syntax, a misplaced operator, a limit exceeded) is an :class:`~thermograph.errors.ExpressionError`
here, with a caret under the offending character. The grammar and the limits are documented in
:mod:`thermograph.sheets.formula`.
"""

from __future__ import annotations

import keyword
import re
from dataclasses import dataclass, field

from thermograph.errors import ExpressionError
from thermograph.sheets.functions import FunctionRegistry

#: Excel's limit on the length of a formula [characters].
MAX_LENGTH = 8192
#: Tokens in one formula (about one per two characters of a dense formula of Excel's length).
MAX_TOKENS = 4096
#: Nested parentheses and function calls; Excel allows 64 nested levels of functions.
MAX_NESTING = 64
#: Levels of the parsed expression (operators, calls, chained powers); keeps sympy's
#: own recursion on the result far from Python's limit.
MAX_DEPTH = 128

#: Excel's sheet size, to tell a cell reference (XFD1048576) from a name.
_EXCEL_COLUMNS = 16384
_EXCEL_ROWS = 1048576

_NUMBER = re.compile(r"(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")
IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_CELL = re.compile(r"([A-Za-z]{1,3})([0-9]+)")
_R1C1 = re.compile(r"[Rr][0-9]*[Cc][0-9]*")
_WHITESPACE = " \t\r\n"
_DIGITS = "0123456789"
_LOOKALIKES = {"\u2212": "-", "\u2013": "-", "\u00d7": "*", "\u00b7": "*", "\u22c5": "*",
               "\u00f7": "/", "\u00b2": "^2", "\u00b3": "^3", "\u2264": "<=", "\u2265": ">=",
               "\u2260": "<>", "\u00a0": "a plain space"}
_OPERAND_HINT = "a number, a name, a function call or '('"
_COMPARISONS = ("=", "<>", "<", ">", "<=", ">=")
_BINDING = {"=": 1, "<>": 1, "<": 1, ">": 1, "<=": 1, ">=": 1, "+": 3, "-": 3, "*": 4, "/": 4,
            "^": 5}


#: Parameter units that are not the SI unit thermograph computes in: unit -> (SI unit, factor to it).
NOT_SI = {"mm": ("m", 1e-3), "cm": ("m", 1e-2), "km": ("m", 1e3), "mm^2": ("m^2", 1e-6), "mm2": ("m^2", 1e-6),
          "cm^2": ("m^2", 1e-4), "cm2": ("m^2", 1e-4), "mm^3": ("m^3", 1e-9), "cm^3": ("m^3", 1e-6),
          "cm3": ("m^3", 1e-6), "cc": ("m^3", 1e-6), "l": ("m^3", 1e-3), "litre": ("m^3", 1e-3),
          "liter": ("m^3", 1e-3), "ml": ("m^3", 1e-6), "g": ("kg", 1e-3), "mg": ("kg", 1e-6), "bar": ("Pa", 1e5),
          "mbar": ("Pa", 100.0), "mpa": ("Pa", 1e6), "kw": ("W", 1e3), "mw": ("W", 1e6), "degc": ("K", 1.0),
          "°c": ("K", 1.0), "min": ("s", 60.0), "h": ("s", 3600.0), "ms": ("s", 1e-3), "l/min": ("m^3/s", 1 / 60000),
          "kg/h": ("kg/s", 1 / 3600), "g/s": ("kg/s", 1e-3)}

#: The SI units thermograph computes in, as a unit column writes them (lower case, no spaces).
SI_UNITS = frozenset({"m", "m^2", "m2", "m^3", "m3", "kg", "k", "w", "s", "j", "pa", "kg/s", "m/s", "j/k", "w/k",
                      "k/w", "j/(kgk)", "w/(mk)", "w/(m^2k)", "pas", "pa*s", "kg/m^3", "rev/min", "rpm", "nm"})


def unit_hint(text: str, end: int) -> str | None:
    """The message for a number followed by a unit and nothing else (``71.9 mm``), or None.

    A cell holds a number or a formula: its unit belongs to the row's unit column, in SI."""
    number, unit = text[:end].strip().lstrip("="), text[end:].strip()
    key = unit.replace(" ", "").lower()
    si = NOT_SI.get(key) or ((unit, 1.0) if key in SI_UNITS else None)
    if si is None or not number:
        return None
    try:
        value = float(number)
    except ValueError:
        return None
    lead = "a cell holds a number or a formula without a unit (the unit is the row's unit column or the column's, in SI)"
    if si[0] == "K" and key in ("degc", "°c"):
        return f"{lead}: write {value + 273.15:g} for {number} {unit} (K = degC + 273.15)"
    if si[1] == 1.0:
        return f"{lead}: write {number}"
    return f"{lead}: write {value * si[1]:g} for {number} {unit} ({si[0]})"


# --- errors -----------------------------------------------------------------------------

def _excerpt(text: str, pos: int, width: int = 70) -> tuple[str, int]:
    """The part of ``text`` around ``pos`` that fits ``width``, and the caret column in it."""
    shown = "".join(c if c.isprintable() and c not in "\t\r\n" else " " for c in text)
    if len(shown) <= width:
        return shown, pos
    start = max(0, min(pos - width // 2, len(shown) - width))
    piece = shown[start:start + width]
    column = pos - start
    if start > 0:
        piece, column = "..." + piece, column + 3
    if start + width < len(shown):
        piece += "..."
    return piece, column


def error_at(text: str, pos: int, message: str, location: str | None) -> ExpressionError:
    """An ExpressionError at character ``pos`` (0-based) of ``text``, with a caret line."""
    where = f"character {pos + 1}"
    line, column = _excerpt(text, min(pos, len(text)))
    return ExpressionError(f"{message}\n    {line}\n    {' ' * column}^",
                           f"{location}, {where}" if location else where)


def clip(text: str, width: int = 24) -> str:
    """User text quoted in a message, shortened (a name or number can be 8000 characters)."""
    return text if len(text) <= width else text[:width - 4] + "..."


def _describe_char(ch: str) -> str:
    return repr(ch) if ch.isprintable() and ch != " " else f"U+{ord(ch):04X}"


# --- tokens -----------------------------------------------------------------------------

@dataclass(frozen=True)
class _Token:
    kind: str          # NUM, NAME, FUNC, OP, LPAREN, RPAREN, COMMA, END
    text: str
    pos: int

    def describe(self) -> str:
        return {"NUM": f"the number {clip(self.text)}", "NAME": f"the name {clip(self.text)}",
                "FUNC": f"the function {clip(self.text)}", "END": "the end of the formula"
                }.get(self.kind, f"'{self.text}'")


def is_cell_reference(word: str) -> bool:
    """True for A1-style (within Excel's grid) and R1C1-style references, as Excel decides."""
    m = _CELL.fullmatch(word)
    if m:
        column = 0
        for ch in m.group(1).upper():
            column = column * 26 + ord(ch) - 64
        return column <= _EXCEL_COLUMNS and 1 <= int(m.group(2)) <= _EXCEL_ROWS
    return bool(_R1C1.fullmatch(word)) and any(c.isdigit() for c in word)


PYTHON_KEYWORDS = frozenset(keyword.kwlist) - {"True", "False"}


def _tokenize(text: str, start: int, location: str | None):
    """Yield the tokens of ``text[start:]``; anything outside the grammar is an error.

    A generator, so that the parser reports the first error from the left.
    """
    def fail(pos: int, message: str):
        raise error_at(text, pos, message, location)

    count = 0
    i, n = start, len(text)
    while i < n:
        ch = text[i]
        if ch in _WHITESPACE:
            i += 1
            continue
        count += 1
        if count > MAX_TOKENS:
            fail(i, f"the formula has more than {MAX_TOKENS} tokens (numbers, names, operators); "
                    "split it into several parameters")
        nxt = text[i + 1] if i + 1 < n else ""
        if ch in _DIGITS or (ch == "." and nxt in _DIGITS and nxt):
            m = _NUMBER.match(text, i)
            j = m.end()
            after = text[j] if j < n else ""
            literal = clip(text[i:j + 1])
            if after in "eE" and after:
                fail(j, f"malformed number {literal!r}: an exponent needs digits, e.g. 1E-3")
            if after == ".":
                fail(j, f"malformed number {literal!r}: a number has one decimal point")
            if (after.isalnum() or after == "_") and unit_hint(text, j):
                fail(j, unit_hint(text, j))
            if after.isalnum() or after == "_":
                fail(j, f"expected an operator after the number {clip(text[i:j])}, found "
                        f"{after!r} (Excel needs * to multiply: write {clip(text[i:j])}*"
                        f"{after}...)")
            if after == ":":
                fail(j, "ranges (1:1, A1:B2) are not supported: use a defined name")
            yield _Token("NUM", text[i:j], i)
            i = j
            continue
        if ch.isalpha() or ch == "_":
            m = IDENT.match(text, i)
            if m is None or (m.end() < n and text[m.end()].isalpha()):
                bad = i if m is None else m.end()
                fail(bad, f"unexpected character {_describe_char(text[bad])}: names are ASCII "
                          "letters, digits and underscores")
            word, j = m.group(), m.end()
            after = text[j] if j < n else ""
            shown = clip(word)
            if "__" in word:
                fail(i, f"names containing '__' ({shown}) are not allowed")
            if word in PYTHON_KEYWORDS and after != "(":
                fail(i, f"{word!r} is Python, not part of an Excel formula")
            if after == ".":
                fail(j, f"'.' after the name {shown}: attribute access is not part of a formula, "
                        "and thermograph names are letters, digits and underscores")
            if text[j:j + 2] == "!=":
                fail(j, "'!=' is Python: Excel writes 'not equal' as <>")
            if after == "!":
                fail(i, f"sheet references ({shown}!...) are not supported: refer to a "
                        "parameter by its defined name (the workbook contract)")
            if after == ":" or (after != "(" and is_cell_reference(word)):
                what = "a range" if after == ":" else "a cell reference"
                fail(i, f"{shown} is {what}; formulas refer to parameters by defined name "
                        "(the workbook contract): define a name for the cell and use it")
            if after == "$":
                fail(j, f"{shown}$... is a cell reference; formulas refer to parameters by "
                        "defined name (the workbook contract)")
            yield _Token("FUNC" if after == "(" else "NAME", word, i)
            i = j
            continue
        two = text[i:i + 2]
        if two in ("<>", "<=", ">="):
            yield _Token("OP", two, i)
            i += 2
            continue
        if two == "**":
            fail(i, "'**' is Python: Excel writes powers with ^ (x^2)")
        if two == "==":
            fail(i, "'==' is Python: Excel compares with a single '='")
        if two == "!=":
            fail(i, "'!=' is Python: Excel writes 'not equal' as <>")
        if two == "//":
            fail(i, "'//' is Python: Excel divides with '/' (and rounds down with INT)")
        if two in ("<<", ">>"):
            fail(i, f"{two!r} is Python, not an Excel operator")
        kind = {"(": "LPAREN", ")": "RPAREN", ",": "COMMA"}.get(ch, "OP")
        if kind == "OP" and ch not in "+-*/^%=<>":
            fail(i, _unexpected_character(text, i))
        yield _Token(kind, ch, i)
        i += 1
    yield _Token("END", "", n)


def _unexpected_character(text: str, i: int) -> str:
    ch = text[i]
    reasons = {
        '"': "text (\"...\") is not supported: formulas compute numbers",
        "&": "'&' joins text in Excel; formulas compute numbers",
        "'": "quotes are not part of a formula (sheet references like 'Sheet 1'!A1 are not "
             "supported: use a defined name)",
        "$": "'$' marks a cell reference; formulas refer to parameters by defined name "
             "(the workbook contract)",
        ":": "':' is not supported (ranges like A1:B2, Python slices or lambdas)",
        "!": "'!' is not supported (sheet references like Sheet1!A1: use a defined name)",
        "#": "'#' starts an Excel error value (#DIV/0!, #REF!, ...): fix the formula that "
             "produced it",
        "{": "array constants ({1,2,3}) are not supported",
        "}": "array constants ({1,2,3}) are not supported",
        "[": "brackets are not part of a formula (no indexing, lists or structured references)",
        "]": "brackets are not part of a formula (no indexing, lists or structured references)",
        ";": "';' is not part of a formula: separate function arguments with ','",
        "@": "'@' is not supported (implicit intersection)",
        "`": "backticks are not part of a formula",
        ".": "'.' must be part of a number (0.5 or .5); attribute access is not part of a formula",
        "\\": "backslashes are not part of a formula",
    }
    if ch in reasons:
        return f"unexpected {_describe_char(ch)}: {reasons[ch]}"
    if ch in _LOOKALIKES:
        return f"unexpected character {_describe_char(ch)}: use {_LOOKALIKES[ch]!r} instead" \
            if ch != "\u00a0" else "unexpected non-breaking space: use a plain space"
    return (f"unexpected character {_describe_char(ch)}: expected {_OPERAND_HINT}, "
            "an operator (+ - * / ^ % = <> < > <= >=), ')' or ','")


# --- syntax tree ------------------------------------------------------------------------

@dataclass
class Node:
    pos: int
    depth: int


@dataclass
class Num(Node):
    text: str


@dataclass
class Name(Node):
    name: str


@dataclass
class Call(Node):
    name: str
    args: list


@dataclass
class Prefix(Node):
    negations: int
    percents: int
    operand: Node
    percent_pos: int


@dataclass
class Chain(Node):
    """Left-associative chain of one precedence level: operands[0] op[0] operands[1] ..."""
    level: int
    operands: list
    ops: list = field(default_factory=list)       # (operator, position)


@dataclass
class Compare(Node):
    op: str
    left: Node
    right: Node


class _Parser:
    """Precedence climbing over the token list; one frame per nesting level, bounded."""

    def __init__(self, text: str, tokens, location: str | None, functions: FunctionRegistry):
        self.text, self.location, self.functions = text, location, functions
        self.stream = tokens
        self.tokens: list[_Token] = []
        self.i = 0
        self.nesting = 0
        self.open_parens: list[_Token] = []

    def fail(self, pos: int, message: str):
        raise error_at(self.text, pos, message, self.location)

    def peek(self) -> _Token:
        while len(self.tokens) <= self.i:
            self.tokens.append(next(self.stream))
        return self.tokens[self.i]

    def take(self) -> _Token:
        tok = self.peek()
        self.i += 1
        return tok

    def check_depth(self, node: Node) -> Node:
        if node.depth > MAX_DEPTH:
            self.fail(node.pos, f"the formula is nested more than {MAX_DEPTH} operators deep; "
                                "split it into several parameters")
        return node

    def parse(self) -> Node:
        tree = self.expression(0, "at the start of the formula")
        tok = self.peek()
        if tok.kind != "END":
            self.fail(tok.pos, self.expected_operator(tok))
        return tree

    def expected_operator(self, tok: _Token) -> str:
        prev = self.tokens[self.i - 1]
        if tok.kind == "RPAREN" and not self.open_parens:
            return "unmatched ')': there is no '(' to close"
        inside = self.open_parens[-1] if self.open_parens else None
        if inside is None:
            wanted = "an operator or the end of the formula"
        elif inside.kind == "FUNC":
            wanted = f"an operator, ',' or ')' in the arguments of {inside.text}"
        else:
            wanted = "an operator or ')'"
        message = f"expected {wanted} after {prev.describe()}, found {tok.describe()}"
        function = self.functions.lookup(prev.text) if prev.kind == "NAME" else None
        if function is not None and tok.kind == "LPAREN":
            message += " (no space is allowed between a function name and its '(')"
        elif function is not None:
            message += f" ({function.name} is a function: write {function.name}(...))"
        elif prev.kind == "NUM" and tok.kind == "NAME" and unit_hint(self.text, prev.pos + len(prev.text)):
            return unit_hint(self.text, prev.pos + len(prev.text))
        elif tok.kind == "COMMA" and inside is None and prev.kind == "NUM":
            message += " (write decimals with '.', e.g. 0.5; ',' separates function arguments)"
        elif tok.kind in ("NUM", "NAME", "FUNC", "LPAREN"):
            message += " (Excel needs * to multiply)"
        return message

    def expression(self, min_binding: int, context: str) -> Node:
        left = self.operand(context)
        while True:
            tok = self.peek()
            binding = _BINDING.get(tok.text) if tok.kind == "OP" else None
            if binding is None or binding < min_binding:
                return left
            self.take()
            right = self.expression(binding + 1, f"after '{tok.text}'")
            if tok.text in _COMPARISONS:
                left = self.check_depth(Compare(tok.pos, 1 + max(left.depth, right.depth),
                                                tok.text, left, right))
            elif isinstance(left, Chain) and left.level == binding:
                left.operands.append(right)
                left.ops.append((tok.text, tok.pos))
                # sums and products stay flat; chained powers nest, (a^b)^c
                left.depth = max(left.depth + (binding == 5), right.depth + 1)
                self.check_depth(left)
            else:
                left = self.check_depth(Chain(left.pos, 1 + max(left.depth, right.depth),
                                              binding, [left, right], [(tok.text, tok.pos)]))

    def operand(self, context: str) -> Node:
        start = self.peek()
        negations = signs = 0
        while self.peek().kind == "OP" and self.peek().text in "+-":
            negations += self.take().text == "-"
            signs += 1
        node = self.primary(f"after '{self.tokens[self.i - 1].text}'" if signs else context)
        percents, percent_pos = 0, -1
        while self.peek().kind == "OP" and self.peek().text == "%":
            tok = self.take()
            percent_pos = tok.pos if percents == 0 else percent_pos
            percents += 1
        if signs or percents:
            node = self.check_depth(Prefix(start.pos, node.depth + 1, negations, percents, node,
                                           percent_pos))
        return node

    def open(self, tok: _Token) -> None:
        self.nesting += 1
        if self.nesting > MAX_NESTING:
            self.fail(tok.pos, f"more than {MAX_NESTING} nested parentheses and function calls "
                               f"(Excel allows {MAX_NESTING} nested levels of functions)")
        self.open_parens.append(tok)

    def close(self, opening: _Token, what: str) -> None:
        tok = self.peek()
        if tok.kind != "RPAREN":
            if tok.kind == "END":
                where = opening.pos + 1 + (len(opening.text) if opening.kind == "FUNC" else 0)
                self.fail(tok.pos, f"expected ')' to close the '('{what} at character {where}, "
                                   "found the end of the formula")
            self.fail(tok.pos, self.expected_operator(tok))
        self.take()
        self.open_parens.pop()
        self.nesting -= 1

    def primary(self, context: str) -> Node:
        tok = self.take()
        if tok.kind == "NUM":
            return Num(tok.pos, 1, tok.text)
        if tok.kind == "NAME":
            return Name(tok.pos, 1, tok.text)
        if tok.kind == "LPAREN":
            self.open(tok)
            inner = self.expression(0, "after '('")
            self.close(tok, "")
            return inner
        if tok.kind == "FUNC":
            self.take()                      # the '(' right after the name
            self.open(tok)
            args: list[Node] = []
            if self.peek().kind == "RPAREN":
                self.close(tok, f" of {tok.text}")
                return Call(tok.pos, 1, tok.text, args)
            while True:
                where = "after '('" if not args else "after ','"
                if self.peek().kind in ("COMMA", "RPAREN"):
                    self.fail(self.peek().pos,
                              f"expected an argument {where} in {tok.text}(...), found "
                              f"{self.peek().describe()} (Excel reads an empty argument as 0: "
                              "write the value)")
                args.append(self.expression(0, f"{where} in {tok.text}(...)"))
                if len(args) > 255:
                    self.fail(args[-1].pos, f"{tok.text} has more than 255 arguments "
                                            "(Excel's limit)")
                if self.peek().kind == "COMMA":
                    self.take()
                    continue
                self.close(tok, f" of {tok.text}")
                depth = 1 + max(a.depth for a in args)
                return self.check_depth(Call(tok.pos, depth, tok.text, args))
        self.i -= 1
        message = f"expected {_OPERAND_HINT} {context}, found {tok.describe()}"
        if tok.kind == "OP" and tok.text == "%":
            message += " ('%' follows a number, as in 50%)"
        self.fail(tok.pos, message)


def formula_source(text) -> tuple[str, int]:
    """The formula text and where its expression starts (after an optional leading '=')."""
    start = 0
    while start < len(text) and text[start] in _WHITESPACE:
        start += 1
    if start < len(text) and text[start] == "=":
        start += 1
    return text, start


def syntax_tree(text: str, location: str | None, functions: FunctionRegistry) -> Node:
    if len(text) > MAX_LENGTH:
        raise error_at(text, MAX_LENGTH, f"the formula is {len(text)} characters long; Excel's "
                                         f"limit is {MAX_LENGTH}", location)
    text, start = formula_source(text)
    if not text[start:].strip(_WHITESPACE):
        what = "an empty formula" if text.strip(_WHITESPACE) == "=" else "an empty cell"
        raise error_at(text, len(text), f"expected a number or a formula, found {what}", location)
    tokens = _tokenize(text, start, location)
    try:
        return _Parser(text, tokens, location, functions).parse()
    except RecursionError:   # bounded by MAX_NESTING; only a very deep caller could get here
        raise error_at(text, start, "the formula is nested too deeply", location) from None

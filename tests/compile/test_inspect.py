"""Symbolic inspection (thermograph/compile/inspect.py): what is printed is what is integrated, with the
workbook's numbers and every name it uses defined.

The shipped engines are the cases: the VIPER spreads piston friction 0.2/0.6/0.2 over the liner, the CVH sends
1/3 and 2/3 of friction to the oil, and its Friction sheet has typed constants such as 0.294 (Table 4.1 style).
"""

import re
import subprocess
import sys
from pathlib import Path

import pytest
import sympy as sp

from thermograph.compile import compile_graph
from thermograph.compile.equations import friction_power
from thermograph.compile.inspect import balance, balance_text, decimal, definitions, display_terms, term_text, text
from thermograph.engine.sources import load_engine
from thermograph.errors import GraphError

ENGINES = Path(__file__).parents[2] / "engines"


@pytest.fixture(scope="module", params=["viper", "cvh"])
def model(request):
    return compile_graph(load_engine(str(ENGINES / f"{request.param}.xlsx")))


def test_typed_decimals_print_as_decimals_and_divisions_as_divisions():
    x = sp.Symbol("x")
    assert text(sp.Rational(147, 500) * x) == "0.294*x"
    assert text(sp.Rational(41, 400000000)) == "1.025e-07"
    assert text(sp.Function("f")(x, sp.Rational(1, 2))) == "f(x, 0.5)"
    assert text(sp.pi * x ** 2 / 4) == "pi*x**2/4"  # a quarter is a division in a formula, not a typed 0.25
    assert text(sp.Rational(2, 3) * x) == "2*x/3"  # no decimal: the exact fraction
    assert text(-sp.Rational(3, 5) * x * sp.exp(x)) == "-0.6*x*exp(x)"
    assert decimal(sp.Rational(1, 3)) is None and decimal(sp.Integer(2)) is None


def test_every_friction_term_prints_as_its_share_of_the_terms_power_exactly(model):
    system, g = model.system, model.graph
    shares = 0
    for node in model.states + model.algebraic_nodes:
        _, compiled = balance(system, node)
        shown = display_terms(system, node)
        assert list(shown) == list(compiled)
        for key, expr in shown.items():
            if key.startswith("P:") and key[2:] in g.frictions:
                fr = g.frictions[key[2:]]
                symbol = sp.Symbol(key, real=True)
                # every friction term is shown as share * P (none fell back to the folded product) ...
                assert expr == sp.sympify(fr.heat_to[node]) * symbol, (node, key, expr)
                # ... and putting the term's power back gives the compiled term itself
                power = friction_power(g, fr.fmep).xreplace(system.boundary_T)
                assert expr.xreplace({symbol: power}) == compiled[key]
                shares += 1
            else:
                assert expr == compiled[key]
    assert shares >= 14  # VIPER: 22 friction heat terms, CVH: 30 (the audit's count of folded ones)


def test_no_printed_balance_folds_a_share_or_types_a_fraction(model):
    out = "\n".join(balance_text(model.system, n) for n in model.states + model.algebraic_nodes)
    assert "25/3" not in out and "25/9" not in out and "50/9" not in out  # 1000/120 times a share, folded
    assert not re.search(r"\b(147/500|203/5000|41/400000000|11/100)\b", out)  # CVH's typed constants


def test_everything_a_printed_balance_uses_is_defined_or_named(model):
    # closure: every name in a balance's terms, and in the definitions printed under it, is a node temperature,
    # the time, a parameter listed with its value, or itself printed as a definition or named as a further signal
    g, system = model.graph, model.system
    for node in model.states + model.algebraic_nodes:
        out = balance_text(system, node)
        terms = display_terms(system, node)
        closed = next((a.explicit for a in system.algebraic if a.name == node), None)
        defs = definitions(system, [*terms.values(), closed])
        named = {d.name for d in defs}
        further = next((ln for ln in out.splitlines() if ln.startswith("  the signals above read: ")), "")
        for d in defs:
            line = f"\n    {d.name} = " if d.kind in ("friction", "signal") else f"\n    {d.name} ["
            assert (line in out) if d.kind != "further" else (d.name in further), (node, d.name)
        for e in [*terms.values(), closed, *(d.expr for d in defs)]:
            for x in (sp.sympify(e).free_symbols if e is not None else ()):
                n = x.name
                if n in g.parameters:
                    assert re.search(rf"\n    {re.escape(n)}( = .*)? = ", out), (node, n)
                else:
                    assert n.startswith("T_") or n == "t" or n in named, (node, n)
        # and the parameters a definition's formula text names (a friction power's V_SWEPT)
        for n in {w for d in defs for w in re.findall(r"[A-Za-z_]\w*", d.formula or "")} & set(g.parameters):
            assert re.search(rf"\n    {re.escape(n)}( = .*)? = ", out), (node, n)


def test_a_boundary_prints_its_temperature():
    model = compile_graph(load_engine(str(ENGINES / "viper.xlsx")))
    out = balance_text(model.system, "ambient")
    assert out.splitlines()[:2] == ["boundary node ambient [K]:", "  T_ambient = T_amb"]
    assert "T_amb [K] (ambient temperature)" in out


def test_one_term_by_name():
    model = compile_graph(load_engine(str(ENGINES / "viper.xlsx")))
    s = model.system
    out = term_text(s, "P:piston_skirt")
    assert out.splitlines()[0] == ("friction term piston_skirt [W], heat into the balances of liner_top, liner_mid, "
                                   "liner_bottom:")
    assert "its heat: liner_top 0.2, liner_mid 0.6, liner_bottom 0.2" in out
    assert "FMEP:piston_skirt = piston_skirt_fmep(" in out and "STROKE = 0.0831 m" in out
    out = term_text(s, "piston_skirt_to_liner_mid")
    assert out.splitlines()[:2] == ["link piston_skirt_to_liner_mid from piston_skirt to liner_mid [W]:",
                                    "  Q:piston_skirt_to_liner_mid = (-T_liner_mid + T_piston_skirt)/"
                                    "R_piston_skirt_to_liner_mid"]
    assert term_text(s, "m_pump").startswith("signal m_pump [kg/s]:\n  m_pump = ")
    with pytest.raises(GraphError, match=r"no friction term, link, source, flow or signal named 'm_pmp' "
                                         r"\(did you mean m_pump"):
        term_text(s, "m_pmp")


def test_the_command_line_prints_terms_and_survives_a_closed_pipe(capsys):
    from thermograph.cli import main
    viper = str(ENGINES / "viper.xlsx")
    assert main(["equations", viper, "--node", "m_pump"]) == 2
    assert capsys.readouterr().err == ("thermograph: error: node m_pump: 'm_pump' is a signal, not a node: "
                                       "--term m_pump prints it\n")
    assert main(["equations", viper, "--term", "m_pump"]) == 0
    assert capsys.readouterr().out.startswith("signal m_pump [kg/s]:")
    # `| head -1`: the reader closes the pipe after one line; no "Broken pipe" error, no traceback
    head = subprocess.Popen([sys.executable, "-m", "thermograph.cli", "equations", viper],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    head.stdout.readline()
    head.stdout.close()
    err = head.stderr.read().decode()
    assert head.wait(timeout=120) == 0 and err == "", err


def test_a_term_expanded_is_the_physics_functions_value():
    from thermograph.graph import parameters as parammod
    from thermograph.physics import friction
    model = compile_graph(load_engine(str(ENGINES / "viper.xlsx")))
    out = term_text(model.system, "piston_skirt", expand=True)
    line = out.splitlines()[2]
    assert line.startswith("    FMEP:piston_skirt = ") and "piston_skirt_fmep(" not in line
    from thermograph.physics import registry
    expanded = registry.expand(model.graph.frictions["piston_skirt"].fmep)
    assert line == f"    FMEP:piston_skirt = {text(expanded)}"  # the printed line is that expression
    p = parammod.resolve(model.graph.parameters)
    at = {sp.Symbol("N", real=True): 2000.0, sp.Symbol("T_liner_mid", real=True): 380.0}
    value = float(expanded.subs({**{sp.Symbol(k, real=True): v for k, v in p.items()}, **at}))
    vf = friction.vogel_viscosity_factor(380.0, 0.5, p["T_ref_friction"], p["oil_B"], p["oil_C"])
    assert value == pytest.approx(friction.piston_skirt_fmep(2000.0, p["BORE"], p["STROKE"]) * vf, rel=1e-12)


@pytest.mark.parametrize("name, expand", [("piston_skirt", False), ("piston_skirt", True), ("m_fuel", False),
                                          ("oil_cooler", False)])
def test_a_term_in_latex_is_an_equation_with_its_names_escaped(name, expand):
    # outside the % comments every line is LaTeX: a name's underscores escaped (m\_fuel; a bare m_fuel sets
    # "f" as a subscript), only T_{node} subscripted, and a friction term printed as its equations, not comments
    model = compile_graph(load_engine(str(ENGINES / "viper.xlsx")))
    out = term_text(model.system, name, "latex", expand=expand)
    body = [ln for ln in out.splitlines() if not ln.startswith("%")]
    assert body and all(" = " in ln for ln in body)
    for ln in body:
        assert not re.search(r"(?<!\\)_(?!\{)", ln), ln
    if name == "piston_skirt":
        assert body[0] == (r"\mathrm{P:piston\_skirt} = \mathrm{FMEP:piston\_skirt} \cdot 1000 \cdot "
                           r"\mathrm{V\_SWEPT} \cdot N / 120")

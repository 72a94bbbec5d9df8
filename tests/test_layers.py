"""The layering of DESIGN.md: imports point down only.

Order, bottom to top (DESIGN.md "Layers"): physics, graph, sheets, engine, compile, simulate, studies,
validate, report, cli; errors.py and files.py sit below them all. A module may import its own layer and
the layers below it, never one above (lazy imports inside functions count too).
"""

import ast
from pathlib import Path

import thermograph

ORDER = ["errors", "files", "physics", "graph", "sheets", "engine", "compile", "simulate", "studies", "validate",
         "report", "cli"]
RANK = {name: i for i, name in enumerate(ORDER)}
PACKAGE = Path(thermograph.__file__).parent


def _imports(tree, package: str = ""):
    """(line, absolute module) of every import; a relative one (``from ..report import x``) is resolved
    against ``package``, the dotted package of the file, so it cannot slip past the layer check."""
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = package.split(".")[: len(package.split(".")) - node.level + 1]
            yield node.lineno, ".".join(base + ([node.module] if node.module else []))
        elif isinstance(node, ast.ImportFrom) and node.module:
            yield node.lineno, node.module
        elif isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name


def test_every_layer_imports_only_its_own_and_lower_layers():
    upward = []
    files = [f for f in PACKAGE.rglob("*.py") if f.relative_to(PACKAGE).with_suffix("").parts[0] in RANK]
    assert len(files) > 100  # the package, not an empty folder
    for f in files:
        layer = f.relative_to(PACKAGE).with_suffix("").parts[0]
        package = ".".join(("thermograph", *f.relative_to(PACKAGE).parts[:-1]))  # the file's own package
        for lineno, module in _imports(ast.parse(f.read_text(encoding="utf-8")), package):
            parts = module.split(".")
            if parts[0] == "thermograph" and len(parts) > 1 and RANK.get(parts[1], -1) > RANK[layer]:
                upward.append(f"{f.relative_to(PACKAGE)}:{lineno} ({layer}) imports {module}")
    assert not upward, "\n".join(upward)


def test_the_check_sees_an_upward_import(tmp_path):
    # the same walk on a made-up physics module that imports the compiler must flag it
    tree = ast.parse("def f():\n    from thermograph.compile import compile_graph\n")
    found = [m for _, m in _imports(tree) if RANK[m.split(".")[1]] > RANK["physics"]]
    assert found == ["thermograph.compile"]


def test_relative_imports_are_resolved_for_the_layer_check():
    # physics/friction/terms.py importing ..report would be an upward import spelled relatively
    tree = ast.parse("from ...report import html\nfrom . import constants\nfrom .crankshaft import x")
    assert [m for _, m in _imports(tree, "thermograph.physics.friction")] == [
        "thermograph.report", "thermograph.physics.friction", "thermograph.physics.friction.crankshaft"]


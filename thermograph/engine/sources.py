"""An engine graph from what a user names: a workbook path or a shipped engine."""

from __future__ import annotations

from pathlib import Path

from thermograph.errors import ThermographError

#: The engines built in code, by the name a command line accepts.
SHIPPED = ("viper", "cvh", "demo")


def load_engine(source: str):
    """The engine graph of a workbook (``.xlsx``/``.xlsm``) or of a shipped engine (``viper``, ``cvh``, ``demo``)."""
    if source == "demo":
        from thermograph.engine.demo import demo_engine
        return demo_engine()
    if source == "viper":
        from thermograph.engine.viper import viper_engine
        return viper_engine()
    if source == "cvh":
        from thermograph.engine.cvh import cvh_engine
        return cvh_engine()
    path = Path(source)
    if path.suffix.lower() in (".xlsx", ".xlsm"):
        if not path.exists():
            raise ThermographError("no such workbook", location=str(path))
        from thermograph.sheets.workbook import read_workbook
        return read_workbook(path)
    raise ThermographError("expected an engine workbook (.xlsx) or the name of a shipped engine "
                           f"({', '.join(SHIPPED)})", location=source)

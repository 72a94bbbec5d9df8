"""On-disk cache of generated model code, keyed by the graph's structural fingerprint.

A second compile of the same graph (same structure and expressions; parameter
values may differ, they are arguments) loads the generated module instead of
redoing the symbolic work. The folder is ``$THERMOGRAPH_CACHE`` or
``~/.cache/thermograph``; set ``THERMOGRAPH_CACHE=off`` to disable.
Files are written to a temporary name and renamed, so a crash never leaves a
half-written entry.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
from pathlib import Path

import thermograph
from thermograph.files import atomic_write_text


def cache_dir() -> Path | None:
    env = os.environ.get("THERMOGRAPH_CACHE")
    if env and env.lower() in ("off", "0", "none", "false"):
        return None
    return Path(env) if env else Path.home() / ".cache" / "thermograph"


def key(fingerprint: str, codegen_version: int) -> str:
    return f"{fingerprint[:40]}-g{codegen_version}-v{thermograph.__version__}-{code_digest()}"


@functools.lru_cache(maxsize=1)
def code_digest() -> str:
    """Digest of the source of the layers whose code the generated module contains.

    A graph's fingerprint spells a correlation by its name (``oil_pump_fmep(...)``), not by its body, so an
    edited correlation, compiler or graph module must not load code generated before the edit."""
    root = Path(thermograph.__file__).parent
    h = hashlib.sha256()
    for layer in ("physics", "compile", "graph"):
        for f in sorted((root / layer).rglob("*.py")):
            h.update(f.relative_to(root).as_posix().encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:12]


def load(k: str):
    d = cache_dir()
    if d is None:
        return None
    src, meta = d / f"{k}.py", d / f"{k}.json"
    try:
        source, doc = src.read_text(), json.loads(meta.read_text())
    except (OSError, ValueError):
        return None
    # an entry damaged or edited since it was stored (a truncated module) is compiled again, not executed
    if not isinstance(doc, dict) or doc.get("source_sha256") != _digest(source):
        return None
    return source, doc


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _atomic_write(path: Path, text: str):
    atomic_write_text(path, text)


def store(k: str, source: str, meta: dict) -> None:
    d = cache_dir()
    if d is None:
        return
    try:
        d.mkdir(parents=True, exist_ok=True)
        _atomic_write(d / f"{k}.py", source)
        _atomic_write(d / f"{k}.json", json.dumps({**meta, "source_sha256": _digest(source)}))
    except OSError:
        pass  # a cache that cannot be written only costs time


def has_marker(k: str) -> bool:
    """True when ``k`` was recorded (e.g. a graph with these exact values has validated)."""
    d = cache_dir()
    return d is not None and (d / f"{k}.ok").exists()


def set_marker(k: str) -> None:
    d = cache_dir()
    if d is None:
        return
    try:
        d.mkdir(parents=True, exist_ok=True)
        _atomic_write(d / f"{k}.ok", "validated\n")
    except OSError:
        pass

"""Chronicle recognition (paper Sec. 6): qualitative activations, chronicles, clingo matching.

Pipeline, one module each: ``qualitative`` (levels, runs, edges) -> ``language`` (the
chronicle files) -> ``compiler`` (chronicles to ASP) -> ``matching`` (offline: clingo
decides) and ``online`` (tick by tick) -> ``plot``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

# imported when first used, so that ``ddp replay`` loads only what it runs (start-up)
_LAZY = {
    "Chronicle": "ddp.recognizer.language",
    "ChronicleSet": "ddp.recognizer.language",
    "SignalParams": "ddp.recognizer.language",
    "load_chronicles": "ddp.recognizer.language",
    "parse_text": "ddp.recognizer.language",
    "recognize": "ddp.recognizer.matching",
    "FactInterval": "ddp.recognizer.occurrence",
    "Occurrence": "ddp.recognizer.occurrence",
    "OnlineRecognizer": "ddp.recognizer.online",
    "FactSpan": "ddp.recognizer.spans",
    "fact_spans": "ddp.recognizer.spans",
}

if TYPE_CHECKING:
    from ddp.recognizer.language import (  # noqa: F401
        Chronicle,
        ChronicleSet,
        SignalParams,
        load_chronicles,
        parse_text,
    )
    from ddp.recognizer.matching import recognize  # noqa: F401
    from ddp.recognizer.occurrence import FactInterval, Occurrence  # noqa: F401
    from ddp.recognizer.online import OnlineRecognizer  # noqa: F401
    from ddp.recognizer.spans import FactSpan, fact_spans  # noqa: F401


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'ddp.recognizer' has no attribute {name!r}")


__all__ = sorted(_LAZY)

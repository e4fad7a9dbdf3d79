"""Chronicle recognition (paper Sec. 6): qualitative activations, chronicles, clingo matching.

Pipeline, one module each: ``qualitative`` (levels, runs, edges) -> ``language`` (the
chronicle files) -> ``compiler`` (chronicles to ASP) -> ``matching`` (offline: clingo
decides) and ``online`` (tick by tick) -> ``plot``.
"""

from __future__ import annotations

from ddp.recognizer.language import (
    Chronicle,
    ChronicleSet,
    SignalParams,
    load_chronicles,
    parse_text,
)
from ddp.recognizer.matching import recognize
from ddp.recognizer.occurrence import FactInterval, Occurrence
from ddp.recognizer.online import OnlineRecognizer
from ddp.recognizer.spans import FactSpan, fact_spans

__all__ = [
    "Chronicle",
    "ChronicleSet",
    "FactInterval",
    "FactSpan",
    "Occurrence",
    "OnlineRecognizer",
    "SignalParams",
    "load_chronicles",
    "parse_text",
    "fact_spans",
    "recognize",
]

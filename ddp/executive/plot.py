"""The executor's operators over an activation plot: when each operator was current.

``operator_spans`` reads plan.jsonl events; ``shade_operators`` draws them as bands on
every axis of a matplotlib figure (e.g. the Fig. 3-style activations plot), labelled on
the top one, so that the bias an operator put on the behaviors can be seen.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any, NamedTuple

from ddp.executive.executor import PlanEvent

ENDS = {PlanEvent.DONE, PlanEvent.REPLAN, PlanEvent.GOAL_REACHED, PlanEvent.GOAL_UNREACHABLE}
COLORS = ("#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3", "#937860")


class Span(NamedTuple):
    start_s: float
    end_s: float
    operator: str


def operator_spans(events: Iterable[dict[str, Any]], end_s: float) -> list[Span]:
    """Intervals during which an operator was current (symbolic ones last 0 s)."""
    spans: list[Span] = []
    current: tuple[float, str] | None = None
    for event in events:
        kind, t = event.get("event"), float(event.get("time", 0.0))
        closes = kind == PlanEvent.OPERATOR or kind in ENDS
        if kind == PlanEvent.SKIP and current is not None:
            closes = event.get("operator") == current[1]
        if current is not None and closes:
            spans.append(Span(current[0], t, current[1]))
            current = None
        if kind == PlanEvent.OPERATOR:
            current = (t, str(event.get("operator", "?")))
    if current is not None:
        spans.append(Span(current[0], end_s, current[1]))
    return spans


def shade_operators(fig: Any, spans: list[Span]) -> None:
    """Bands for the operators on every axis; names on the top axis."""
    axes = [a for a in fig.axes if a.get_visible()]
    if not axes or not spans:
        return
    schemas: dict[str, str] = {}
    for span in spans:
        schema = span.operator.split("(")[0]
        color = schemas.setdefault(schema, COLORS[len(schemas) % len(COLORS)])
        if span.end_s <= span.start_s:
            continue
        for ax in axes:
            ax.axvspan(span.start_s, span.end_s, color=color, alpha=0.12, lw=0, zorder=0)
        top = axes[0]
        top.text(
            (span.start_s + span.end_s) / 2,
            1.02,
            span.operator,
            transform=top.get_xaxis_transform(),
            ha="center",
            va="bottom",
            fontsize=7,
            color=color,
        )

"""One human-readable line per run event (plan.jsonl and facts.jsonl objects), for ``ddp run``."""

from __future__ import annotations

from typing import Any

from ddp.beliefbase.records import BeliefEvent
from ddp.executive.executor import PlanEvent


def describe_event(event: dict[str, Any]) -> str:
    """``  21.07 s  operator    go-in-rm(roomb, doorb)  (preconditions hold: ...)``."""
    kind = str(event.get("event", "?"))
    time_s = float(event.get("time", 0.0)) + 1e-9  # 27.025 and 27.025000000000002 alike
    head = f"{time_s:8.2f} s  {kind:<16}"
    reason = event.get("reason")
    if kind == PlanEvent.PLAN:
        steps = " -> ".join(event.get("plan", [])) or "(no plan)"
        text = (
            f"{steps}  [{event.get('planner', '?')} {event.get('status', '')}, "
            f"{float(event.get('seconds', 0.0)):.2f} s]"
        )
    elif kind in (PlanEvent.OPERATOR, PlanEvent.SKIP, PlanEvent.DONE):
        text = str(event.get("operator", ""))
        if kind == PlanEvent.DONE and "seconds" in event:
            text += f" after {float(event['seconds']):.1f} s"
    elif kind == BeliefEvent.RECOGNIZED:
        text = f"{event.get('fact', '')}  (chronicle {event.get('chronicle', '?')})"
        reason = None
    elif "fact" in event:
        text = str(event["fact"])
        source = event.get("source")
        if (
            kind in (BeliefEvent.ASSERTED, BeliefEvent.ACCEPTED)
            and isinstance(source, dict)
            and not reason
        ):
            reason = _source(source)
    else:
        text = str(event.get("message", ""))
    return head + text + (f"  ({reason})" if reason else "")


def _source(source: dict[str, Any]) -> str | None:
    kind = source.get("kind")
    if kind == "localization":  # the domain's details, as they come
        where = ", ".join(f"{k} {v}" for k, v in source.items() if k not in ("kind", "pose"))
        return "localization" + (f": {where}" if where else "")
    if kind == "rule":
        return "from " + ", ".join(source.get("premises", []))
    if kind == "chronicle":
        return f"chronicle {source.get('chronicle', '?')}"
    if kind in ("executor", "external"):
        who = source.get("operator") or source.get("by")
        return f"{kind}{': ' + str(who) if who else ''}"
    return str(kind) if kind else None

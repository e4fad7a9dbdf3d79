"""One human-readable line per run event (plan.jsonl and facts.jsonl objects), for ``ddp run``."""

from __future__ import annotations

from typing import Any


def describe_event(event: dict[str, Any]) -> str:
    """``  21.07 s  operator    go-in-rm(roomb, doorb)  (preconditions hold: ...)``."""
    kind = str(event.get("event", "?"))
    time_s = float(event.get("time", 0.0)) + 1e-9  # 27.025 and 27.025000000000002 alike
    head = f"{time_s:8.2f} s  {kind:<16}"
    reason = event.get("reason")
    if kind == "plan":
        steps = " -> ".join(event.get("plan", [])) or "(no plan)"
        text = (
            f"{steps}  [{event.get('planner', '?')} {event.get('status', '')}, "
            f"{float(event.get('seconds', 0.0)):.2f} s]"
        )
    elif kind in ("operator", "skip", "done"):
        text = str(event.get("operator", ""))
        if kind == "done" and "seconds" in event:
            text += f" after {float(event['seconds']):.1f} s"
    elif kind == "recognized":
        text = f"{event.get('fact', '')}  (chronicle {event.get('chronicle', '?')})"
        reason = None
    elif "fact" in event:
        text = str(event["fact"])
        source = event.get("source")
        if kind in ("asserted", "accepted") and isinstance(source, dict) and not reason:
            reason = _source(source)
    else:
        text = str(event.get("message", ""))
    return head + text + (f"  ({reason})" if reason else "")


def _source(source: dict[str, Any]) -> str | None:
    kind = source.get("kind")
    if kind == "localization" and "region" in source:
        return f"localization: the pose estimate is in the {source['region']}"
    if kind == "localization":
        return f"localization, {source.get('distance_m', '?')} m from {source.get('door', '?')}"
    if kind == "rule":
        return "from " + ", ".join(source.get("premises", []))
    if kind == "chronicle":
        return f"chronicle {source.get('chronicle', '?')}"
    if kind in ("executor", "external"):
        who = source.get("operator") or source.get("by")
        return f"{kind}{': ' + str(who) if who else ''}"
    return str(kind) if kind else None

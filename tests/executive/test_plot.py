"""Operator bands for the activation plot, from plan.jsonl events."""

from ddp.executive.plot import Span, operator_spans


def test_spans_follow_the_operator_events() -> None:
    events = [
        {"time": 0.0, "event": "plan"},
        {"time": 0.0, "event": "operator", "operator": "go-to-door(roomb)"},
        {"time": 10.0, "event": "replan"},
        {"time": 10.0, "event": "plan"},
        {"time": 10.0, "event": "operator", "operator": "go-to-door(roomb)"},
        {"time": 19.5, "event": "done", "operator": "go-to-door(roomb)"},
        {"time": 19.5, "event": "operator", "operator": "go-in-rm(roomb, doorb)"},
        {"time": 27.0, "event": "skip", "operator": "go-to-door(roomb)"},
        {"time": 27.0, "event": "operator", "operator": "deliver(letter1, roomb)"},
        {"time": 27.0, "event": "done", "operator": "deliver(letter1, roomb)"},
        {"time": 27.0, "event": "operator", "operator": "go-to-door(roomc)"},
    ]
    assert operator_spans(events, end_s=40.0) == [
        Span(0.0, 10.0, "go-to-door(roomb)"),
        Span(10.0, 19.5, "go-to-door(roomb)"),
        Span(19.5, 27.0, "go-in-rm(roomb, doorb)"),
        Span(27.0, 27.0, "deliver(letter1, roomb)"),
        Span(27.0, 40.0, "go-to-door(roomc)"),
    ]

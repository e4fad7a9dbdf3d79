"""Activation plots like the paper's Fig. 3: one lane per signal, hi/lo bands, occurrences.

Each occurrence is drawn as a vertical line at its recognition time across all lanes,
with its witness points marked on the lanes of the signals their gestalts use and the
fact's time as a star. PNG or SVG by the file's suffix (matplotlib, Agg backend).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ddp.recognizer.occurrence import Occurrence

if TYPE_CHECKING:
    import polars as pl

    from ddp.recognizer.explain import Explanation
    from ddp.recognizer.language import ChronicleSet

COLORS = ("tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown", "tab:pink", "tab:cyan")


def plot_activations(
    frame: pl.DataFrame,
    occurrences: Iterable[Occurrence] = (),
    path: str | Path | None = None,
    chronicles: ChronicleSet | None = None,
    signals: list[str] | None = None,
    title: str | None = None,
):
    """Draw the log (``time`` + signals) with its occurrences; save to ``path`` if given.

    Thresholds come from ``chronicles`` (the first chronicle using a signal) or default to
    hi=0.8, lo=0.2. Returns the matplotlib Figure.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from ddp.recognizer.language import SignalParams

    occurrences = list(occurrences)
    names = signals or [c for c in frame.columns if c != "time"]
    time = frame.get_column("time").to_numpy()
    params: dict[str, SignalParams] = {}
    uses: dict[str, dict[str, set[str]]] = {}  # chronicle -> point -> signals
    if chronicles is not None:
        for c in chronicles:
            for s, p in c.params.items():
                params.setdefault(s, p)
            pts: dict[str, set[str]] = {p: set() for p in c.points}
            for g in (*c.gestalts, *c.choices):
                for it in g.items if hasattr(g, "items") else g.options:
                    pts[g.start].add(it.signal)
                    pts[g.end].add(it.signal)
            uses[c.name] = pts
    height = max(1.0, 0.9 * len(names))
    fig, axes = plt.subplots(len(names), 1, sharex=True, figsize=(11, 1.2 + height), squeeze=False)
    axes = axes[:, 0]
    colors = {
        name: COLORS[i % len(COLORS)]
        for i, name in enumerate(dict.fromkeys(o.chronicle for o in occurrences))
    }
    dt = float(time[1] - time[0]) if time.size > 1 else 1.0
    t0 = float(time[0]) if time.size else 0.0
    for ax, name in zip(axes, names, strict=False):
        x = frame.get_column(name).to_numpy()
        p = params.get(name, SignalParams())
        ax.axhspan(
            p.hi, max(1.05, float(np.max(x, initial=1.0))), color="tab:blue", alpha=0.08, lw=0
        )
        ax.axhspan(
            min(-0.05, float(np.min(x, initial=0.0))), p.lo, color="tab:gray", alpha=0.10, lw=0
        )
        ax.plot(time, x, color="black", lw=1.0)
        ax.set_ylabel(name, rotation=0, ha="right", va="center", fontsize=8)
        ax.set_ylim(-0.05, 1.1)
        ax.tick_params(labelsize=7)
        for o in occurrences:
            color = colors[o.chronicle]
            ax.axvline(t0 + o.tick * dt, color=color, lw=1.0, alpha=0.7)
            for point, tick in o.points.items():
                if name in uses.get(o.chronicle, {}).get(point, ()):
                    ax.plot(
                        [t0 + tick * dt],
                        [x[tick]] if tick < x.size else [0.5],
                        "o",
                        ms=3.5,
                        color=color,
                    )
    for o in occurrences:
        ax = axes[0]
        ax.plot(
            [t0 + o.fact_tick * dt], [1.02], "*", ms=9, color=colors[o.chronicle], clip_on=False
        )
        ax.annotate(
            o.fact_atom(),
            (t0 + o.fact_tick * dt, 1.02),
            xytext=(3, 4),
            textcoords="offset points",
            fontsize=7,
            color=colors[o.chronicle],
            annotation_clip=False,
        )
    axes[-1].set_xlabel("time (s)")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    if path is not None:
        path = Path(path)
        fig.savefig(path, format="svg" if path.suffix.lower() == ".svg" else "png", dpi=110)
        plt.close(fig)
    return fig


def plot_explanation(frame: pl.DataFrame, explanation: Explanation, path: str | Path):
    """Draw an explanation (``ddp explain --plot``): the chronicle's signals, the witness
    points as dotted lines, and per construct its ticks shaded on its signal's lane, green
    where it holds, red where it fails (the failing construct named on its lane)."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    c = explanation.chronicle
    names = c.signals
    time = frame.get_column("time").to_numpy()
    dt, t0 = explanation.dt_s, explanation.time0
    fig, axes = plt.subplots(
        len(names), 1, sharex=True, figsize=(11, 1.4 + 0.9 * len(names)), squeeze=False
    )
    axes = axes[:, 0]
    color = "tab:green" if explanation.occurred else "tab:red"
    for ax, name in zip(axes, names, strict=True):
        x = frame.get_column(name).to_numpy()
        p = c.params.get(name)
        hi, lo = (p.hi, p.lo) if p is not None else (0.8, 0.2)
        ax.axhline(hi, color="tab:blue", lw=0.6, ls="--")
        ax.axhline(lo, color="tab:gray", lw=0.6, ls="--")
        ax.plot(time, x, color="black", lw=1.0)
        ax.set_ylabel(name, rotation=0, ha="right", va="center", fontsize=8)
        ax.set_ylim(-0.05, 1.1)
        ax.tick_params(labelsize=7)
        for point, tick in explanation.witness.items():
            ax.axvline(t0 + tick * dt, color="tab:gray", lw=0.8, ls=":")
            if ax is axes[0]:
                ax.annotate(
                    point,
                    (t0 + tick * dt, 1.1),
                    xytext=(2, 2),
                    textcoords="offset points",
                    fontsize=7,
                    annotation_clip=False,
                )
        for e in explanation.evidence:
            if e.signal not in (name, None):  # a bound or holds: shaded on every lane
                continue
            a, b = e.ticks
            ax.axvspan(t0 + a * dt, t0 + max(b, a + 1) * dt, color=color, alpha=0.15, lw=0)
            if not explanation.occurred and (e.signal is not None or ax is axes[0]):
                ax.text(t0 + a * dt, 0.5, f" {e.construct}", color=color, fontsize=8, va="center")
    axes[-1].set_xlabel("time (s)")
    head = explanation.format().splitlines()[0]
    if explanation.failing is not None:
        head += f"\nfirst failing construct: {explanation.failing}"
    fig.suptitle(head, fontsize=9)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, format="svg" if path.suffix.lower() == ".svg" else "png", dpi=110)
    plt.close(fig)
    return fig

"""Pictures of arenas and runs (matplotlib, Agg backend; the simulator itself imports no GUI).

- :func:`draw_arena` — walls, doors, rooms, obstacles, start poses on an axes;
- :func:`plot_trajectory` — a run's true and dead-reckoned paths over the arena, to PNG;
- :func:`animate` — an animated GIF of the robot moving (pillow writer).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from ddp.sim.arena import Arena


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def draw_arena(ax: Any, arena: Arena) -> None:
    from matplotlib.patches import Circle, Polygon

    for room in arena.rooms:
        ax.add_patch(Polygon(room.polygon, closed=True, color="#eef4ff", zorder=0))
        xs = [p[0] for p in room.polygon]
        ys = [p[1] for p in room.polygon]
        ax.text(sum(xs) / len(xs), sum(ys) / len(ys), room.name, ha="center", color="#6080b0")
    for w in arena.walls:
        ax.plot(
            [w.start[0], w.end[0]],
            [w.start[1], w.end[1]],
            color="black",
            linewidth=max(1.0, w.thickness_m * 30),
            solid_capstyle="butt",
            zorder=2,
        )
    for d in arena.doors:
        (x1, y1), (x2, y2) = d.jambs
        style = "-" if d.closed else ":"
        ax.plot([x1, x2], [y1, y2], style, color="#c06000", linewidth=2, zorder=2)
        cx, cy = d.center_world
        ax.text(cx, cy, f" {d.name}", color="#c06000", fontsize=8)
    for o in arena.obstacles:
        ax.add_patch(Circle(o.center, o.radius_m, color="#555555", zorder=2))
    for s in arena.starts:
        ax.arrow(
            s.x,
            s.y,
            0.3 * math.cos(s.heading_rad),
            0.3 * math.sin(s.heading_rad),
            width=0.03,
            color="green",
            zorder=3,
        )
    xmin, ymin, xmax, ymax = arena.bounds()
    ax.set_xlim(xmin - 0.3, xmax + 0.3)
    ax.set_ylim(ymin - 0.3, ymax + 0.3)
    ax.set_aspect("equal")


def plot_trajectory(arena: Arena, truth: Any, path: str | Path, title: str = "") -> Path:
    """Arena with the true path (blue) and odometry (grey dashed); contacts in red."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 7))
    draw_arena(ax, arena)
    x, y = truth["x"].to_numpy(), truth["y"].to_numpy()
    ax.plot(
        truth["odom_x"].to_numpy(),
        truth["odom_y"].to_numpy(),
        "--",
        color="grey",
        linewidth=1,
        label="odometry",
    )
    ax.plot(x, y, color="tab:blue", linewidth=1.5, label="true path")
    contact = truth["contact"].to_numpy()
    if contact.any():
        ax.plot(x[contact], y[contact], ".", color="red", markersize=3, label="contact")
    if len(x):
        ax.plot(x[-1], y[-1], "o", color="tab:blue")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(title or arena.name)
    out = Path(path)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return out


def plot_team_trajectories(
    arena: Arena, truths: dict[str, Any], path: str | Path, title: str = ""
) -> Path:
    """Arena with every robot's true path (one colour each, its name at the start, a dot
    at the end); contacts in red."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 7))
    draw_arena(ax, arena)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (name, truth) in enumerate(truths.items()):
        colour = colours[k % len(colours)]
        x, y = truth["x"].to_numpy(), truth["y"].to_numpy()
        ax.plot(x, y, color=colour, linewidth=1.5, label=name)
        if len(x):
            ax.annotate(name, (x[0], y[0]), color=colour, fontsize=8, fontweight="bold")
            ax.plot(x[-1], y[-1], "o", color=colour)
        contact = truth["contact"].to_numpy()
        if contact.any():
            ax.plot(x[contact], y[contact], ".", color="red", markersize=3)
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(title or arena.name)
    out = Path(path)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return out


def animate(
    arena: Arena,
    truth: Any,
    path: str | Path,
    every: int = 8,
    length_m: float = 0.45,
    width_m: float = 0.35,
) -> Path:
    """An animated GIF of the robot's box along its true path."""
    plt = _pyplot()
    from matplotlib.animation import FuncAnimation, PillowWriter
    from matplotlib.patches import Polygon

    fig, ax = plt.subplots(figsize=(5, 6))
    draw_arena(ax, arena)
    x, y, th = (truth[c].to_numpy()[::every] for c in ("x", "y", "theta"))
    (trail,) = ax.plot([], [], color="tab:blue", linewidth=1)
    body = Polygon([[0, 0]] * 4, closed=True, color="tab:blue", alpha=0.8)
    ax.add_patch(body)

    def frame(i: int) -> Any:
        c, s = math.cos(th[i]), math.sin(th[i])
        hl, hw = length_m / 2, width_m / 2
        pts = [
            (x[i] + c * px - s * py, y[i] + s * px + c * py)
            for px, py in ((hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw))
        ]
        body.set_xy(pts)
        trail.set_data(x[: i + 1], y[: i + 1])
        return body, trail

    anim = FuncAnimation(fig, frame, frames=len(x), blit=True)
    out = Path(path)
    anim.save(out, writer=PillowWriter(fps=10))
    plt.close(fig)
    return out

"""Options several commands share, declared once so they read and behave alike."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import click


def log_and_chronicles(
    *, required: bool, help: str, run_dirs: bool = False
) -> Callable[[Any], Any]:
    """The ``LOG`` argument and a repeatable ``--chronicles/-c FILE.chr`` option;
    ``run_dirs``: LOG may also be a run directory (its activations and belief facts)."""

    def decorate(command: Any) -> Any:
        command = click.option(
            "--chronicles",
            "-c",
            "chronicle_files",
            multiple=True,
            required=required,
            type=click.Path(dir_okay=False),
            help=help,
        )(command)
        log_type = click.Path() if run_dirs else click.Path(dir_okay=False)
        return click.argument("log", type=log_type)(command)

    return decorate


def robot_option(command: Any) -> Any:
    """``--robot NAME``: one robot of a team run (see :mod:`ddp.runfiles`)."""
    return click.option(
        "--robot",
        default=None,
        metavar="NAME",
        help="Of a run with several robots ([[robots]]), this robot's files.",
    )(command)


def parallel_options(workers_help: str, ray_help: str) -> Callable[[Any], Any]:
    """``--workers N`` and ``--ray [ADDRESS]`` (a local Ray without an address), as
    ``workers`` and ``ray_address`` (None when not given, "" for a local Ray)."""

    def decorate(command: Any) -> Any:
        command = click.option(
            "--ray",
            "ray_address",
            is_flag=False,
            flag_value="",
            default=None,
            metavar="[ADDRESS]",
            help=ray_help,
        )(command)
        return click.option(
            "--workers", type=click.IntRange(1, 4096), default=None, help=workers_help
        )(command)

    return decorate


class FiniteFloat(click.ParamType):
    """A finite number (no ``nan``, ``inf`` or overflow to it), above ``low`` (or at it,
    with ``low_open=False``) and at most ``high``."""

    name = "number"

    def __init__(
        self, low: float | None = None, high: float | None = None, low_open: bool = True
    ) -> None:
        self.low, self.high, self.low_open = low, high, low_open

    def convert(
        self, value: Any, param: click.Parameter | None, ctx: click.Context | None
    ) -> float:
        try:
            number = float(value)
        except (TypeError, ValueError):
            self.fail(f"{value!r} is not a number", param, ctx)
        if not math.isfinite(number):
            self.fail(f"{value!r} is not a finite number", param, ctx)
        if self.low is not None and (number < self.low or (self.low_open and number == self.low)):
            relation = "greater than" if self.low_open else "at least"
            self.fail(f"{value!r}: must be {relation} {self.low:g}", param, ctx)
        if self.high is not None and number > self.high:
            self.fail(f"{value!r}: must be at most {self.high:g}", param, ctx)
        return number


POSITIVE = FiniteFloat(0.0)
NON_NEGATIVE = FiniteFloat(0.0, low_open=False)
SEED = click.IntRange(0, 2**32 - 1)  # numpy's and pymunk's seeds: 32-bit, not negative

"""Options several commands share, declared once so they read and behave alike."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import click


def log_and_chronicles(*, required: bool, help: str) -> Callable[[Any], Any]:
    """The ``LOG`` argument and a repeatable ``--chronicles/-c FILE.chr`` option."""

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
        return click.argument("log", type=click.Path(dir_okay=False))(command)

    return decorate

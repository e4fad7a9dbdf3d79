"""The ``ddp`` command.

Subcommands live in their own modules and are imported only when invoked, so that
``ddp --help`` stays fast (no clingo, polars, pymunk or unified-planning at start-up).
"""

from __future__ import annotations

import importlib
import os
import sys
import time
from pathlib import Path

import click

from ddp.errors import OUTPUT_ERRNOS, DDPError, InputError, OutputError

BUG_EXIT = 3  # an unexpected error: a bug in ddp, reported with a traceback file

# name -> (module, attribute, one-line help). The help text is here so that listing the
# commands imports nothing.
COMMANDS: dict[str, tuple[str, str, str]] = {
    "run": ("ddp.cli.run", "run", "Run a scenario in the simulator (closed loop)."),
    "replay": ("ddp.cli.replay", "replay", "Recognize chronicles on a logged activation history."),
    "qa": ("ddp.cli.qa", "qa", "List a log's qualitative activations (runs and edges)."),
    "explain": ("ddp.cli.explain", "explain", "Why a chronicle occurred, or did not, on a log."),
    "compile": ("ddp.cli.compile", "compile_", "Print the ASP program compiled from chronicles."),
    "check": ("ddp.cli.check", "check", "Validate chronicle, arena, PDDL and influence files."),
    "plan": ("ddp.cli.plan", "plan", "Plan with Fast Downward (or another planner), validated."),
    "shell": ("ddp.cli.shell", "shell", "Query a run's belief base interactively."),
    "plot": ("ddp.cli.plot", "plot", "Plot an activation log like the paper's Fig. 3."),
    "sweep": ("ddp.cli.sweep", "sweep", "Run a scenario over floors and seeds, judged by truth."),
}


class LazyGroup(click.Group):
    """A click group whose subcommands are imported on first use."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return list(COMMANDS)

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name not in COMMANDS:
            return None
        module_name, attr, _ = COMMANDS[name]
        return getattr(importlib.import_module(module_name), attr)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = [(name, help_) for name, (_, _, help_) in COMMANDS.items()]
        with formatter.section("Commands"):
            formatter.write_dl(rows)


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="ddp")
def cli() -> None:
    """DD&P: Dual Dynamics behaviors and deliberation as peers.

    Exit status: 0 success, 1 no result (unsolvable, not recognized, goal not reached),
    2 bad input (FILE:LINE:COL: message on stderr) or an output that cannot be written,
    3 a bug in ddp (the traceback is written to a report file), 130 interrupted.
    """


def bug_report(exc: BaseException, argv: list[str] | None) -> Path | None:
    """Write the traceback of an unexpected error to a file in the system's temporary
    directory (``ddp-bug-*.txt``); its path, or None if even that cannot be written."""
    import platform
    import tempfile
    import traceback
    from importlib.metadata import PackageNotFoundError, version

    try:
        ddp_version = version("ddp")
    except PackageNotFoundError:
        ddp_version = "?"
    args = sys.argv[1:] if argv is None else argv
    text = (
        f"ddp {ddp_version}, Python {platform.python_version()}, {platform.platform()}\n"
        f"command: ddp {' '.join(args)}\n"
        f"working directory: {os.getcwd()}\n\n" + "".join(traceback.format_exception(exc))
    )
    stamp = time.strftime("%Y%m%d-%H%M%S")
    try:
        fd, name = tempfile.mkstemp(prefix=f"ddp-bug-{stamp}-", suffix=".txt")
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
    except OSError:
        return None
    return Path(name)


def _bug(exc: BaseException, argv: list[str] | None) -> int:
    """One line on stderr that says it is a bug, and where its traceback is; exit 3."""
    report = bug_report(exc, argv)
    what = f"{type(exc).__name__}: {exc}".splitlines()[0] if str(exc) else type(exc).__name__
    where = f"; the traceback is in {report}" if report is not None else ""
    click.echo(
        f"ddp: internal error (a bug in ddp, please report it): {what[:300]}{where}", err=True
    )
    return BUG_EXIT


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the command, turning DD&P errors into exit codes without tracebacks.

    Anything unexpected (any exception, and pyo3's PanicException, which is not one) is
    a bug: a one-line message, a report file with the traceback, exit 3. An output that
    cannot be written (a full disk, a file-size limit, no permission) is exit 2.
    """
    try:
        return _main(argv)
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        return 130
    except BrokenPipeError:
        # the reader went away (``ddp qa … | head -1``): nothing failed; stdout goes to
        # /dev/null so that flushing it at exit raises nothing more
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except OSError as exc:
        if exc.errno in OUTPUT_ERRNOS:
            click.echo(f"ddp: {OutputError.from_os_error(exc)}", err=True)
            return 2
        return _bug(exc, argv)
    except (SystemExit, GeneratorExit):
        raise
    except BaseException as exc:  # the last resort: a bug, never a bare traceback
        return _bug(exc, argv)


def _main(argv: list[str] | None) -> int:
    args = sys.argv[1:] if argv is None else list(argv)
    try:
        # the context and the command directly, not click's main: its handling of a closed
        # pipe (exit 1, "no result") differs between click versions; ours is in main()
        with cli.make_context("ddp", args) as ctx:
            rc = cli.invoke(ctx)
    except DDPError as exc:
        click.echo(str(exc) if isinstance(exc, InputError) else f"ddp: {exc}", err=True)
        return exc.exit_code
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.ClickException as exc:
        exc.show()
        return exc.exit_code
    except (click.exceptions.Abort, EOFError):
        click.echo("aborted", err=True)
        return 130
    return rc if isinstance(rc, int) else 0


if __name__ == "__main__":
    sys.exit(main())

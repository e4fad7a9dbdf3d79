"""The ``ddp`` command.

Subcommands live in their own modules and are imported only when invoked, so that
``ddp --help`` stays fast (no clingo, polars, pymunk or unified-planning at start-up).
"""

from __future__ import annotations

import importlib
import sys

import click

from ddp.errors import DDPError

# name -> (module, attribute, one-line help). The help text is here so that listing the
# commands imports nothing.
COMMANDS: dict[str, tuple[str, str, str]] = {
    "run": ("ddp.cli.run", "run", "Run a scenario in the simulator (closed loop)."),
    "replay": ("ddp.cli.replay", "replay", "Recognize chronicles on a logged activation history."),
    "qa": ("ddp.cli.qa", "qa", "List a log's qualitative activations (runs and edges)."),
    "compile": ("ddp.cli.compile", "compile_", "Print the ASP program compiled from chronicles."),
    "check": ("ddp.cli.check", "check", "Validate chronicle, arena, PDDL and influence files."),
    "plan": ("ddp.cli.plan", "plan", "Plan with an off-the-shelf planner (unified-planning)."),
    "shell": ("ddp.cli.shell", "shell", "Query a run's belief base interactively."),
    "plot": ("ddp.cli.plot", "plot", "Plot an activation log like the paper's Fig. 3."),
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
    2 bad input (FILE:LINE:COL: message on stderr).
    """


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the command, turning DD&P errors into exit codes without tracebacks."""
    try:
        rc = cli.main(args=argv, prog_name="ddp", standalone_mode=False)
    except DDPError as exc:
        click.echo(f"ddp: {exc}" if exc.exit_code != 2 else str(exc), err=True)
        return exc.exit_code
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.ClickException as exc:
        exc.show()
        return exc.exit_code
    except click.exceptions.Abort:
        click.echo("aborted", err=True)
        return 130
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        return 130
    except BrokenPipeError:
        return 0
    return rc if isinstance(rc, int) else 0


if __name__ == "__main__":
    sys.exit(main())

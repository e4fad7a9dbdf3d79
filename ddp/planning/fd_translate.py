"""Fast Downward's translator (the ``fast_downward.translate`` package) called as a function.

No unified-planning here: both ``ddp plan``'s direct path (``fd_direct``) and the
``fast-downward-inprocess`` engine (``fd_inprocess``) use it.

The translator is a command-line program: it reports a task it cannot handle (object
fluents, a derived predicate in an effect, an unreadable file) by ``raise
SystemExit("Error: ...")``, and its ``__main__`` exits with 31 for a PDDL ``ParseError``
and 20 for a ``MemoryError``. ``translate`` turns those into the exit code FD's driver
would report. Any other exception of the translator (FD's code) is what would kill it as
a subprocess: a critical translator error, reported the same way.
"""

from __future__ import annotations

import ast
import contextlib
import importlib.util
import io
from functools import lru_cache
from pathlib import Path

# FD's exit codes (driver/returncodes.py) for the translator
TRANSLATE_OUT_OF_MEMORY = 20
TRANSLATE_CRITICAL_ERROR = 30
TRANSLATE_INPUT_ERROR = 31
_DOWNWARD = Path(importlib.util.find_spec("up_fast_downward").origin).parent / "downward"
SEARCH_BINARY = _DOWNWARD / "builds" / "release" / "bin" / "downward"


@lru_cache(maxsize=1)
def _aliases() -> dict[str, list[str]]:
    """FD's own search aliases, read from the bundled ``driver/aliases.py`` (literal lists
    assigned as ``ALIASES["name"] = [...]``; the module itself needs the driver package)."""
    tree = ast.parse((_DOWNWARD / "driver" / "aliases.py").read_text(encoding="utf-8"))
    aliases = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Subscript):
            target = node.targets[0]
            if getattr(target.value, "id", None) == "ALIASES":
                with contextlib.suppress(ValueError):
                    aliases[ast.literal_eval(target.slice)] = ast.literal_eval(node.value)
    return aliases


def translate(domain: str, problem: str, sas_file: str) -> tuple[int, str]:
    """FD's translator (the ``fast_downward.translate`` package) on two PDDL files.

    Returns the exit code FD's driver would report for it (0 when ``sas_file`` was
    written) and, when not 0, the translator's message.
    """
    from fast_downward.translate import main as translator
    from fast_downward.translate.options import set_options
    from fast_downward.translate.pddl_parser import ParseError

    set_options([domain, problem, "--sas-file", sas_file])
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            translator.main()
    except ParseError as exc:  # what the translator's __main__ exits 31 for
        return TRANSLATE_INPUT_ERROR, str(exc)
    except MemoryError:  # what it exits 20 for
        return TRANSLATE_OUT_OF_MEMORY, "the translator ran out of memory"
    except SystemExit as exc:  # the translator's sys.exit / raise SystemExit("Error: ...")
        return _exit_code(exc)
    except Exception as exc:  # noqa: BLE001 - the translator is FD's code, not ours:
        # as a subprocess it would die with a traceback, which FD's driver reports as a
        # critical translator error; in-process it is the same planner failure
        return TRANSLATE_CRITICAL_ERROR, f"{type(exc).__name__}: {exc}"
    return 0, ""


def _exit_code(exc: SystemExit) -> tuple[int, str]:
    """The exit code and message of ``SystemExit``, as the interpreter and FD's driver see
    it: no code is 0, a message is 1 (which the driver reports as
    ``TRANSLATE_CRITICAL_ERROR``)."""
    code = exc.code
    if code is None or code == 0:
        return 0, ""
    if isinstance(code, int):
        return (TRANSLATE_CRITICAL_ERROR if code == 1 else code), f"exit code {code}"
    return TRANSLATE_CRITICAL_ERROR, str(code)

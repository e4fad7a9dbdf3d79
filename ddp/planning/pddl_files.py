"""Reading PDDL files with unified-planning, turning its complaints into ``InputError``.

unified-planning's ``PDDLReader`` reports syntax errors as pyparsing exceptions
(``ParseBaseException``, with line and column), semantic ones (undefined predicate or
object, wrong arity or type) as the builtin ``SyntaxError`` whose message holds ``line: L,
col C``, an invalid model (a name defined twice, an unsupported feature) as
unified-planning's ``UPException`` subclasses, and an undeclared type of an object as a
bare ``KeyError`` from its own ``types_map[name]``. Those, and a file that cannot be read
or decoded, become an ``InputError`` with a position; any other exception (and a
``KeyError`` raised deeper down than the reader itself) is a bug and propagates. The
domain is parsed on its own first so that an error is attributed to the right file.
Parsed problems are cached by path and modification time; callers get a copy they may
change.
"""

from __future__ import annotations

import os
import re
import warnings
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

from ddp.errors import InputError

if TYPE_CHECKING:
    import unified_planning.model as up_model

_LINE_COL = re.compile(r"line:?\s*(\d+),\s*col:?\s*(\d+)")


def quiet_environment() -> None:
    """No credits banner on stdout (unified-planning prints one per engine by default),
    and DD&P's own engine (``fast-downward-inprocess``) registered."""
    from unified_planning.shortcuts import get_environment

    from ddp.planning.fd_inprocess import register

    get_environment().credits_stream = None
    register()


def read_domain(domain: str | Path) -> up_model.Problem:
    """The domain alone (a problem without objects, initial state or goals)."""
    path = Path(domain)
    return _read_cached(str(path), _mtime(path), None, 0.0).clone()


def read_problem(domain: str | Path, problem: str | Path) -> up_model.Problem:
    """Parse a domain and a problem file; ``InputError`` (FILE:LINE:COL) when malformed."""
    dpath, ppath = Path(domain), Path(problem)
    _read_cached(str(dpath), _mtime(dpath), None, 0.0)  # errors here name the domain file
    return _read_cached(str(dpath), _mtime(dpath), str(ppath), _mtime(ppath)).clone()


def _mtime(path: Path) -> float:
    try:
        return path.stat().st_mtime
    except OSError as exc:
        raise InputError(path, f"cannot read: {exc.strerror or exc}") from None


@lru_cache(maxsize=32)
def _read_cached(
    domain: str, _dmtime: float, problem: str | None, _pmtime: float
) -> up_model.Problem:
    from pyparsing import ParseBaseException
    from unified_planning.exceptions import UPException
    from unified_planning.io import PDDLReader

    quiet_environment()
    blamed = Path(problem if problem is not None else domain)
    try:
        with warnings.catch_warnings():  # the reader uses deprecated pyparsing names
            warnings.simplefilter("ignore", DeprecationWarning)
            return PDDLReader().parse_problem(domain, problem)
    except (ParseBaseException, SyntaxError, UPException) as exc:
        raise _input_error(exc, blamed) from None
    except KeyError as exc:
        if not _raised_by_reader(exc):
            raise
        raise _input_error(exc, blamed) from None
    except OSError as exc:  # e.g. a directory
        path = Path(exc.filename) if exc.filename else blamed
        raise InputError(path, f"cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise InputError(blamed, f"not UTF-8 text: {exc.reason} at byte {exc.start}") from None


def _raised_by_reader(exc: BaseException) -> bool:
    """Whether the exception comes from a line of unified-planning's PDDL reader itself
    (a lookup of a name read from the file), not from code the reader called."""
    tb = exc.__traceback__
    if tb is None:
        return False
    while tb.tb_next is not None:
        tb = tb.tb_next
    return tb.tb_frame.f_globals.get("__name__") == "unified_planning.io.pddl_reader"


def _input_error(exc: Exception, path: Path) -> InputError:
    """Locate the reader's complaint in the file's text."""
    lineno = getattr(exc, "lineno", None)
    col = getattr(exc, "col", None)
    message = _clean(getattr(exc, "msg", None) or str(exc))
    if isinstance(lineno, int) and isinstance(col, int):  # pyparsing
        return InputError(path, f"PDDL syntax: {message}", lineno, col)
    match = _LINE_COL.search(str(exc))
    if match:
        text = _LINE_COL.split(str(exc))[0]
        text = re.sub(r"\s*(found at|[Ff]rom|Error from)\s*$", "", text.strip())
        return InputError(path, _clean(text), int(match.group(1)), int(match.group(2)))
    if isinstance(exc, KeyError) and exc.args:
        name = str(exc.args[0])
        line, col = _find_word(path, name)
        return InputError(path, f"undefined name {name!r} (a type, object or predicate)", line, col)
    line, col = 1, 1
    for word in re.findall(r"'([A-Za-z][\w-]*)'", str(exc)):
        line, col = _find_word(path, word)
        if (line, col) != (1, 1):
            break
    return InputError(path, f"cannot read PDDL: {message}", line, col)


def _clean(text: str) -> str:
    text = re.sub(r"^UP\w*Error\('(.*)'\)$", r"\1", text.strip(), flags=re.S)
    text = re.sub(r"UP\w*Error\('(.*?)'\)", r"\1", text)
    text = re.sub(r"\s*\(at char \d+\), \(line:\d+, col:\d+\)", "", text)
    return " ".join(text.split())


def _find_word(path: Path, word: str) -> tuple[int, int]:
    """1-based line and column of ``word`` as a whole PDDL token outside comments."""
    try:
        lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError:
        return 1, 1
    token = re.compile(rf"(?<![\w?-]){re.escape(word)}(?![\w-])", re.IGNORECASE)
    for number, line in enumerate(lines, start=1):
        code = line.split(";", 1)[0]
        match = token.search(code)
        if match:
            return number, match.start() + 1
    return 1, 1


def check_pddl(path: str | Path, domain: str | Path | None = None) -> str:
    """Validate a PDDL domain or problem file; a one-line summary, ``InputError`` if bad.

    The check is DD&P's own reader (``pddl_reader``: the language Fast Downward reads,
    errors that name the construct, no unified-planning import).

    A problem is checked against ``domain``, or else the ``domain.pddl`` in its folder or
    the folder above (the layout of ``domains/pddl/NAME/``), or else the domain that a
    scenario ``*.toml`` next to it names for it (``[deliberation] problem``, ``domain``).
    """
    path = Path(path)
    try:
        head = path.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise InputError(path, f"cannot read: {exc.strerror or exc}") from None
    if re.search(r"\(\s*domain\s", _strip_comments(head), re.IGNORECASE) and not re.search(
        r"\(\s*problem\s", _strip_comments(head), re.IGNORECASE
    ):
        from ddp.planning.pddl_reader import read_domain_file

        parsed = read_domain_file(path)
        predicates = len(parsed.predicates) - 1  # not the built-in '='
        return f"ok (PDDL domain {parsed.name}: {len(parsed.actions)} actions, {predicates} predicates)"
    if domain is None:
        for candidate in (path.parent / "domain.pddl", path.parent.parent / "domain.pddl"):
            if candidate.is_file() and candidate != path:
                domain = candidate
                break
        else:
            domain = _scenario_domain(path)
        if domain is None:
            raise InputError(
                path,
                "a PDDL problem: no domain.pddl found next to it or above, "
                "and no scenario next to it names its domain",
            )
    from ddp.planning.pddl_reader import read_task

    task = read_task(domain, path)
    return (
        f"ok (PDDL problem {task.problem_name}: {len(task.object_types)} objects, domain {domain})"
    )


def _scenario_domain(problem: Path) -> Path | None:
    """The ``[deliberation] domain`` of a scenario TOML in the problem's folder whose
    ``problem`` is this file (paths relative to that folder), if one exists."""
    import tomllib

    for toml in sorted(problem.parent.glob("*.toml")):
        try:
            section = tomllib.loads(toml.read_text(encoding="utf-8")).get("deliberation", {})
        except (OSError, tomllib.TOMLDecodeError):
            continue  # not a scenario this check can use; ddp check FILE.toml reports it
        named, domain = section.get("problem"), section.get("domain")
        if not isinstance(named, str) or not isinstance(domain, str):
            continue
        if (problem.parent / named).resolve() == problem.resolve():
            candidate = Path(os.path.normpath(problem.parent / domain))
            if candidate.is_file():
                return candidate
    return None


def _strip_comments(text: str) -> str:
    return "\n".join(line.split(";", 1)[0] for line in text.splitlines())

"""TOML files with positions: parse errors and schema errors at ``FILE:LINE:COL``.

``tomllib`` keeps no positions, so :class:`Locator` finds the line of a table or key in
the text, and :class:`Table` pairs a table's data with where it stands in its file.
:func:`load_dataclass` reads a table into a dataclass by its fields' types, so every
configuration section is checked the same way: unknown keys, wrong types and missing
keys are located errors naming the key.

>>> doc = TomlDoc.parse('[robot]\\nspeed = "fast"\\n', "s.toml")
>>> from dataclasses import dataclass, field
>>> @dataclass
... class Robot:
...     speed: float = 0.3
>>> load_dataclass(Robot, doc.table("robot"))
Traceback (most recent call last):
ddp.errors.InputError: s.toml:2:1: 'speed' must be a number
"""

from __future__ import annotations

import dataclasses
import math
import re
import tomllib
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from ddp.errors import InputError

T = TypeVar("T")


def read_text(path: str | Path) -> str:
    """A text file as ddp reads every one (TOML, chronicles, facts.jsonl): UTF-8, with a
    leading byte-order mark accepted; bytes that are not UTF-8, and a file that cannot be
    read, are an InputError (at the line and column of the first bad byte).
    """
    p = Path(path)
    try:
        data = p.read_bytes()
    except IsADirectoryError:
        raise InputError(p, "is a directory, not a file") from None
    except OSError as exc:
        raise InputError(p, f"cannot read: {exc.strerror or exc}") from None
    data = data.removeprefix(b"\xef\xbb\xbf")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        before = data[: exc.start]
        line = before.count(b"\n") + 1
        col = len(before) - (before.rfind(b"\n") + 1) + 1
        raise InputError(
            p, f"not UTF-8 text: byte 0x{data[exc.start]:02x} cannot be decoded", line, col
        ) from None


def toml_error(exc: tomllib.TOMLDecodeError, text: str, path: str | Path | None) -> InputError:
    """An InputError at the line and column of a tomllib decode error."""
    line = getattr(exc, "lineno", None)
    col = getattr(exc, "colno", None)
    message = getattr(exc, "msg", None) or str(exc)
    m = re.search(r"\s*\(at line (\d+), column (\d+)\)$", message)
    if m:
        line, col = line or int(m.group(1)), col or int(m.group(2))
        message = message[: m.start()]
    elif message.endswith("(at end of document)"):
        line, col = line or max(1, len(text.splitlines())), col or 1
        message = message[: -len("(at end of document)")].rstrip()
    return InputError(path, f"malformed TOML: {message}", line or 1, col or 1)


def read_toml_text(text: str, path: str | Path | None) -> dict[str, Any]:
    """``tomllib.loads`` with a located InputError for malformed TOML."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise toml_error(exc, text, path) from None


class Locator:
    """Finds the line of a table or key in TOML text (tomllib keeps no positions)."""

    def __init__(self, text: str) -> None:
        self.lines = text.splitlines()

    def table(self, name: str, index: int | None = None) -> int:
        pattern = re.compile(rf"^\s*\[\[?\s*{re.escape(name)}\s*\]\]?")
        hits = [i + 1 for i, line in enumerate(self.lines) if pattern.match(line)]
        if not hits:
            return 1
        if index is None:
            return hits[0]
        return hits[min(index, len(hits) - 1)]

    def key(self, table: str, index: int | None, key: str) -> tuple[int, int]:
        start = self.table(table, index)
        pattern = re.compile(rf"^(\s*){re.escape(key)}\s*=")
        for i in range(start, len(self.lines)):
            line = self.lines[i]
            if i + 1 > start and re.match(r"^\s*\[", line):
                break
            m = pattern.match(line)
            if m:
                return i + 1, len(m.group(1)) + 1
        return start, 1


@dataclass(frozen=True)
class TomlDoc:
    """A parsed TOML file: its data, its text (for positions) and its path."""

    path: Path | None
    text: str
    data: dict[str, Any]

    @classmethod
    def parse(cls, text: str, path: str | Path | None = None) -> TomlDoc:
        p = Path(path) if path is not None else None
        return cls(p, text, read_toml_text(text, p))

    @classmethod
    def read(cls, path: str | Path) -> TomlDoc:
        p = Path(path)
        return cls.parse(read_text(p), p)

    def table(self, name: str) -> Table:
        """The table ``name`` (dotted for subtables, ``deliberation.timeouts``); empty if absent."""
        value: Any = self.data
        for part in name.split("."):
            value = value.get(part, {}) if isinstance(value, dict) else {}
        if not isinstance(value, dict):
            line, col = Locator(self.text).key(name.rpartition(".")[0], None, name.split(".")[-1])
            raise InputError(self.path, f"'{name}' must be a table", line, col)
        return Table(self, name, value)

    def tables(self, name: str) -> list[Table]:
        """The entries of the array of tables ``[[name]]``, each pointing at its own lines;
        a key ``name`` that is not an array of tables is an error at it."""
        value = self.data.get(name, [])
        if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
            line, col = Locator(self.text).key("", None, name)
            raise InputError(
                self.path, f"'{name}' must be an array of tables ([[{name}]])", line, col
            )
        return [Table(self, name, v, index=i) for i, v in enumerate(value)]


@dataclass(frozen=True)
class Table:
    """One table of a :class:`TomlDoc`: its data and how to point at its keys."""

    doc: TomlDoc
    name: str
    data: Mapping[str, Any]
    # keys whose value came from elsewhere than the file (e.g. ``--fault``): key -> source
    sources: Mapping[str, Any] = field(default_factory=dict)
    index: int | None = None  # the entry of an array of tables ([[name]])

    @property
    def present(self) -> bool:
        return self.name.split(".")[0] in self.doc.data

    def where(self, key: str | None = None) -> tuple[int, int]:
        loc = Locator(self.doc.text)
        if key is None:
            return loc.table(self.name, self.index), 1
        return loc.key(self.name, self.index, key)

    def error(self, key: str | None, message: str) -> InputError:
        """An InputError at ``key`` (or at the table's header when ``key`` is None); a key
        set on the command line is reported there (``--fault:1:1: ...``)."""
        if key is not None and key in self.sources:
            source = self.sources[key]
            if isinstance(source, tuple):  # (file, line, col): written elsewhere in a file
                return InputError(source[0], message, source[1], source[2])
            return InputError(source, message)
        line, col = self.where(key)
        return InputError(self.doc.path, message, line, col)

    def sub(self, name: str) -> Table:
        return self.doc.table(f"{self.name}.{name}")


def _type_name(tp: Any) -> str:
    origin = typing.get_origin(tp)
    if tp is float:
        return "a number"
    if tp is int:
        return "an integer"
    if tp is str:
        return "a string"
    if tp is bool:
        return "true or false"
    if origin in (list, tuple):
        return "a list"
    if origin in (dict, Mapping):
        return "a table"
    return getattr(tp, "__name__", str(tp))


def _convert(tp: Any, value: Any, table: Table, key: str) -> Any:
    """``value`` as type ``tp``, or a located InputError naming ``key``."""
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):  # the first option the value fits
        for option in args:
            if option is type(None):
                if value is None:
                    return None
                continue
            try:
                return _convert(option, value, table, key)
            except InputError:
                continue
        names = " or ".join(_type_name(a) for a in args if a is not type(None))
        raise table.error(key, f"'{key}' must be {names}")
    if tp is Any:
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise table.error(key, f"'{key}' must be true or false")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise table.error(key, f"'{key}' must be a number")
        if not math.isfinite(value):
            raise table.error(key, f"'{key}' must be a finite number")
        return float(value)
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise table.error(key, f"'{key}' must be an integer")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise table.error(key, f"'{key}' must be a string")
        return value
    if origin is list:
        if not isinstance(value, list):
            raise table.error(key, f"'{key}' must be a list")
        return [_convert(args[0], v, table, key) for v in value] if args else list(value)
    if origin is tuple:
        if not isinstance(value, list) or (args[-1:] != (Ellipsis,) and len(value) != len(args)):
            raise table.error(key, f"'{key}' must be a list of {len(args)} values")
        if args[-1:] == (Ellipsis,):
            return tuple(_convert(args[0], v, table, key) for v in value)
        return tuple(_convert(a, v, table, key) for a, v in zip(args, value, strict=True))
    if origin in (dict, Mapping):
        if not isinstance(value, dict):
            raise table.error(key, f"'{key}' must be a table")
        if not args:
            return dict(value)
        return {str(k): _convert(args[1], v, table, key) for k, v in value.items()}
    return value


def load_dataclass(cls: type[T], table: Table, skip: frozenset[str] = frozenset()) -> T:
    """An instance of dataclass ``cls`` from ``table``: one key per field (``-`` in keys is
    ``_`` in names), unknown keys and wrong types as located errors; ``skip`` names keys
    that another reader of the same table owns."""
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}  # type: ignore[arg-type]
    hints = typing.get_type_hints(cls)
    values: dict[str, Any] = {}
    for key, value in table.data.items():
        name = key.replace("-", "_")
        if key in skip:
            continue
        if name not in fields:
            known = ", ".join(sorted({*fields, *skip}))
            raise table.error(key, f"unknown key '{key}' in [{table.name}] (known: {known})")
        values[name] = _convert(hints[name], value, table, key)
    missing = [
        n
        for n, f in fields.items()
        if n not in values
        and f.default is dataclasses.MISSING
        and f.default_factory is dataclasses.MISSING
    ]
    if missing:
        raise table.error(None, f"[{table.name}] needs '{missing[0]}'")
    return cls(**values)

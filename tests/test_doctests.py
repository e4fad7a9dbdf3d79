"""The docstrings' examples run: the equations' stated properties (the activation
dynamics' threshold, OCT, the mixer), the TOML loader's errors, the floor tools. Each
module with examples is one test; a module that should have examples and has none fails."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import ddp

MODULES = sorted(
    m.name for m in pkgutil.walk_packages(ddp.__path__, "ddp.") if not m.name.endswith("__main__")
)
MUST_HAVE_EXAMPLES = {
    "ddp.command",
    "ddp.domains.office.errand",
    "ddp.domains.office.mcl",
    "ddp.runtime.activation",
    "ddp.runtime.mixer",
    "ddp.tomlfile",
}


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    finder = doctest.DocTestFinder()
    tests = [t for t in finder.find(module) if t.examples]
    if name in MUST_HAVE_EXAMPLES:
        assert tests, f"{name} lost its docstring examples"
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    for test in tests:
        runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"

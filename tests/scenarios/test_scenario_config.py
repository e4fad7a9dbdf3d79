"""scenario.toml as typed sections: located errors, the domain package, moved modules."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from ddp.domains.office import DOMAIN as OFFICE
from ddp.errors import InputError
from ddp.scenario import load_scenario, run_scenario

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "example1"


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    dst = tmp_path / "ex"
    shutil.copytree(EXAMPLE, dst)
    return dst


def edit(folder: Path, old: str, new: str) -> int:
    """Replace ``old`` by ``new`` in scenario.toml; the 1-based line of the edit."""
    path = folder / "scenario.toml"
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new))
    return next(
        i for i, line in enumerate(new.join(text.split(old)).splitlines(), 1) if new in line
    )


def test_the_office_is_the_default_domain(folder):
    assert load_scenario(folder).domain is OFFICE


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("seconds = 40", 'seconds = "long"', "'seconds' must be a number"),
        ("seed = 0", "seed = 1.5", "'seed' must be an integer"),
        ("seconds = 40", "seconds = -1", "'seconds' must be a positive number"),
        ('start = "default"', 'strat = "default"', "unknown key 'strat' in [arena]"),
        ('name = "example1"', 'domain = "ddp.domains.nowhere"', "cannot import domain"),
        ('name = "example1"', 'domain = "ddp.runtime"', "has no DOMAIN"),
    ],
)
def test_bad_values_are_located(folder, old, new, message):
    line = edit(folder, old, new)
    with pytest.raises(InputError) as err:
        load_scenario(folder)
    assert message in err.value.message
    assert (err.value.path, err.value.line) == (folder / "scenario.toml", line)


def test_old_module_paths_still_run_and_say_where_they_moved(folder, tmp_path):
    line = edit(folder, '"ddp.domains.office.behaviors"', '"ddp.runtime.office_behaviors"')
    scenario = load_scenario(folder)
    assert scenario.behaviors.module == "ddp.domains.office.behaviors"
    (warning,) = [w for w in scenario.warnings if "office_behaviors" in w]
    assert warning.startswith(f"{folder / 'scenario.toml'}:{line}:")
    assert "moved to 'ddp.domains.office.behaviors'" in warning
    run = run_scenario(folder, seconds=1, out=tmp_path / "run")
    assert run.summary["warnings"] == [warning]
    assert run.activations.height == 41

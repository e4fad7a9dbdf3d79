"""Errors cross process boundaries (a sweep's worker, a Ray task) intact."""

import pickle

from ddp.errors import InputError, OutputError


def test_an_input_error_survives_pickling_with_its_position():
    err = InputError("floor.toml", "'at' must be finite", 12, 7, None)
    back = pickle.loads(pickle.dumps(err))
    assert isinstance(back, InputError)
    assert (back.path, back.message, back.line, back.col) == ("floor.toml", err.message, 12, 7)
    assert str(back) == "floor.toml:12:7: 'at' must be finite"


def test_an_output_error_survives_pickling():
    err = OutputError("run/facts.jsonl", "No space left on device", "the records are kept")
    back = pickle.loads(pickle.dumps(err))
    assert isinstance(back, OutputError) and str(back) == str(err)

"""Lockstep rounds between forked processes: everyone's payloads in process order, round
after round; a failure or a process that ends is an error for the others."""

import os
import pickle

import numpy as np
import pytest

from ddp.runtime.lockstep import Lockstep, LockstepError


def _fork(step: Lockstep, index: int, body) -> int:
    pid = os.fork()
    if pid == 0:  # the child: run body, leave without the parent's clean-ups
        code = 1
        try:
            step.index = index
            body(step)
            code = 0
        finally:
            os._exit(code)
    return pid


def _payload(index: int, r: int) -> bytes:
    """A payload of a size that changes from round to round (up to 20 kB)."""
    rng = np.random.default_rng([index, r])
    return pickle.dumps((index, r, rng.bytes(int(rng.integers(0, 20_000)))))


def test_every_process_gets_everyones_payload_in_order_each_round():
    step = Lockstep(3, capacity=1 << 16)
    rounds = 300

    def child(s: Lockstep) -> None:
        for r in range(1, rounds + 1):
            got = s.exchange(_payload(s.index, r))
            if got != [_payload(i, r) for i in range(3)]:
                raise SystemExit(1)

    pids = [_fork(step, i, child) for i in (1, 2)]
    for r in range(1, rounds + 1):
        assert step.exchange(_payload(0, r)) == [_payload(i, r) for i in range(3)]
    assert [os.waitpid(pid, 0)[1] for pid in pids] == [0, 0]


def test_a_failure_is_told_to_the_others_with_its_message():
    step = Lockstep(2)

    def child(s: Lockstep) -> None:
        s.exchange(b"one")
        s.fail("r2 failed: ValueError: boom")

    pid = _fork(step, 1, child)
    assert step.exchange(b"one") == [b"one", b"one"]
    with pytest.raises(LockstepError, match="r2 failed: ValueError: boom"):
        step.exchange(b"two")
    os.waitpid(pid, 0)


def test_a_process_that_ends_without_a_word_is_an_error():
    step = Lockstep(2)
    pid = _fork(step, 1, lambda s: None)  # leaves at once
    step.alive = lambda i: os.waitpid(pid, os.WNOHANG)[0] == 0
    with pytest.raises(LockstepError, match="process 1 of the lockstep ended"):
        step.exchange(b"anyone?")


def test_a_payload_beyond_the_capacity_is_refused():
    step = Lockstep(1, capacity=8)
    assert step.exchange(b"12345678") == [b"12345678"]
    with pytest.raises(LockstepError, match="at most 8"):
        step.exchange(b"123456789")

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


def test_a_process_waiting_for_one_that_died_hears_from_the_others():
    # three processes: 2 dies without a word; 1 waits for 2 (it cannot see it die), the
    # first sees it end and says it failed: 1 hears that and leaves
    step = Lockstep(3)
    step.SPIN_S = 0.0

    def waits(s: Lockstep) -> None:
        s.exchange(b"round one")  # 2 never hands it in

    first = _fork(step, 1, waits)
    second = _fork(step, 2, lambda s: None)
    step.alive = lambda i: os.waitpid(second, os.WNOHANG)[0] == 0 if i == 2 else True
    with pytest.raises(LockstepError, match="ended"):
        step.exchange(b"round one")
    step.fail("the first process saw process 2 end")
    assert os.waitpid(first, 0)[1] != 0  # it left with an error, instead of waiting on


def test_a_failure_crosses_as_the_exception_it_was():
    step = Lockstep(2)

    def child(s: Lockstep) -> None:
        s.fail("the process of r2 failed", OSError(28, "No space left on device", "x.arrows"))

    pid = _fork(step, 1, child)
    with pytest.raises(OSError, match="No space left") as caught:
        step.exchange(b"one")
    assert caught.value.errno == 28 and "the process of r2 failed" in caught.value.__notes__
    os.waitpid(pid, 0)


def test_a_large_exchange_goes_in_pieces_and_comes_back_whole():
    step = Lockstep(2, capacity=1000)
    big = [bytes(range(256)) * 20, b"", b"x" * 999, b"y" * 1001]  # 5120, 0, 999, 1001 bytes

    def child(s: Lockstep) -> None:
        for k, mine in enumerate(big):
            if s.exchange_large(mine[::-1]) != [big[k], big[k][::-1]]:
                raise SystemExit(1)

    pid = _fork(step, 1, child)
    for payload in big:
        assert step.exchange_large(payload) == [payload, payload[::-1]]
    assert os.waitpid(pid, 0)[1] == 0

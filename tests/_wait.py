"""Waiting in tests: poll for a condition until a deadline, never a fixed sleep."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")


def wait_until(
    predicate: Callable[[], T],
    *,
    timeout: float = 10.0,
    interval: float = 0.01,
    what: str | Callable[[], str] = "the condition",
) -> T:
    """Call ``predicate`` every ``interval`` seconds until it is true; return its value.

    Fails (``AssertionError``) once ``timeout`` seconds have passed with it still false,
    saying how long it waited and for ``what`` (a function of no arguments gives the words
    when it fails, to say how things stood then). The last call comes after the deadline,
    so it is called at least once however small the timeout.
    """
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() >= deadline:
            words = what() if callable(what) else what
            raise AssertionError(f"timed out after {timeout:g} s waiting for {words}")
        time.sleep(interval)

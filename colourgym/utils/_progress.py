"""Progress of long work: a bar on a terminal, a line per stage elsewhere, through ``logging``.

Everything colourgym says while it works goes through the standard library's ``colourgym``
logger (:data:`LOGGER`): stage lines at ``INFO``, details at ``DEBUG``. Library code never
configures handlers; the ``colourgym`` command does (``--quiet`` shows warnings only,
``--verbose`` adds debug lines). In Python, ``logging.basicConfig(level=logging.INFO)`` (or a
handler on ``logging.getLogger("colourgym")``) shows them.

:class:`Progress` counts the steps of one piece of work. It shows nothing unless the logger
is enabled for ``INFO``; then a tqdm bar if standard error is a terminal, and otherwise (a log
file, a pipe, a notebook cell running the command) lines: one at each stage (every step of
work of up to :data:`EVERY_STEP` steps, else about every tenth of it or every
:data:`LINE_SECONDS`), with the count, the time taken and the time left, and one when it
ends.
"""

from __future__ import annotations

import logging
import sys
import time

#: The logger of the package; its children are ``colourgym.<module>``.
LOGGER = logging.getLogger("colourgym")

#: Work of at most this many steps gets a line per step when not on a terminal.
EVERY_STEP = 25

#: The longest gap between two lines of longer work, seconds.
LINE_SECONDS = 30.0


def _clock(seconds: float) -> str:
    seconds = int(round(seconds))
    if seconds < 60:
        return f"{seconds} s"
    m, s = divmod(seconds, 60)
    if m < 60:
        return f"{m} min {s:02d} s"
    h, m = divmod(m, 60)
    return f"{h} h {m:02d} min"


def _count(n: int, unit: str) -> str:
    return f"{n} {unit}{'' if n == 1 else 's'}"


def _is_terminal(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # closed or not a file
        return False


class Progress:
    """Count the steps of one piece of work: a bar, lines, or nothing (see the module's text).

    Parameters
    ----------
    total
        Steps in all.
    desc
        What the work is, e.g. ``'standard suite'``.
    unit
        What a step is, e.g. ``'run'``.
    initial
        Steps already done (resumed work), counted from the start.
    logger
        Where lines go (default :data:`LOGGER`).

    Attributes
    ----------
    mode
        ``'bar'``, ``'lines'`` or ``'off'``.
    n
        Steps done.
    """

    def __init__(
        self,
        total: int,
        desc: str,
        unit: str = "step",
        *,
        initial: int = 0,
        logger: logging.Logger | None = None,
    ) -> None:
        self.total, self.desc, self.unit = int(total), desc, unit
        self.n = int(initial)
        self.logger = logger or LOGGER
        self._start = time.perf_counter()
        self._initial = self.n
        self._last_line = self._start
        self._last_tenth = self._tenth(self.n)
        self._bar = None
        self._closed = False
        if not self.logger.isEnabledFor(logging.INFO):
            self.mode = "off"
        elif _is_terminal(sys.stderr):
            from tqdm import tqdm

            self.mode = "bar"
            self._bar = tqdm(
                total=self.total, initial=self.n, desc=desc, unit=unit, file=sys.stderr,
                smoothing=0.1, leave=True, dynamic_ncols=True,
            )  # fmt: skip
        else:  # lines from the first step on: work refused before it starts says nothing
            self.mode = "lines"

    def _tenth(self, n: int) -> int:
        return int(10 * n / self.total) if self.total else 10

    def update(self, n: int = 1, what: str | None = None) -> None:
        """``n`` more steps done; ``what`` names the step just done (shown beside the count)."""
        self.n += n
        if self.mode == "bar" and self._bar is not None:
            if what:
                self._bar.set_postfix_str(what, refresh=False)
            self._bar.update(n)
        elif self.mode == "lines":
            now = time.perf_counter()
            tenth = self._tenth(self.n)
            if (
                self.total <= EVERY_STEP
                or tenth > self._last_tenth
                or now - self._last_line >= LINE_SECONDS
            ) and self.n < self.total:  # fmt: skip
                self._line(now, what)
                self._last_tenth, self._last_line = tenth, now

    def _line(self, now: float, what: str | None) -> None:
        elapsed = now - self._start
        pc = f" ({100 * self.n / self.total:.0f} %)" if self.total else ""
        left = ""
        done_here = self.n - self._initial
        if 0 < done_here and self.n < self.total:
            left = f", about {_clock(elapsed / done_here * (self.total - self.n))} left"
        said = f": {what}" if what else ""
        self.logger.info("%s: %d/%s%s%s, %s%s", self.desc, self.n,
                         _count(self.total, self.unit), pc, said, _clock(elapsed),
                         left)  # fmt: skip

    def close(self, *, say: bool = True) -> None:
        """End the work: close the bar, or write the last line (unless ``say`` is false)."""
        if self._closed:
            return
        self._closed = True
        if self._bar is not None:
            self._bar.close()
        elif self.mode == "lines" and say:
            elapsed = _clock(time.perf_counter() - self._start)
            if self.n >= self.total:
                self.logger.info("%s: done, %s in %s", self.desc,
                                 _count(self.total, self.unit), elapsed)  # fmt: skip
            else:
                self.logger.info("%s: stopped at %d/%s after %s", self.desc, self.n,
                                 _count(self.total, self.unit), elapsed)  # fmt: skip

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, kind, value, tb) -> None:
        # An error says what went wrong in its own line; an interruption gets the count.
        self.close(say=kind is None or issubclass(kind, KeyboardInterrupt))


def progress(total: int, desc: str, unit: str = "step", *, initial: int = 0) -> Progress:
    """A :class:`Progress` of ``total`` steps (use it as a context manager)."""
    return Progress(total, desc, unit, initial=initial)

"""Stream strategies: as each object arrives, ask about it or let it pass."""

from __future__ import annotations

import numpy as np

from colourgym.strategies._base import QueryStrategy, candidate_proba
from colourgym.utils._deprecation import UNSET, renamed_argument
from colourgym.utils._errors import ColourGymError


class StreamStrategy(QueryStrategy):
    """Base of the stream strategies: decide per arrival, within a budget.

    ``query`` takes the arrivals as ``candidates`` (in arrival order; default every
    unlabelled sample in index order) and returns those it asks about, at most
    ``batch_size`` and possibly none. It never asks more than ``query_rate`` times the number
    of arrivals seen so far (counted over the strategy's life).

    Parameters
    ----------
    query_rate
        Largest share of the arrivals that may be asked about, in (0, 1]. (A budget in
        colourgym is always a number of answers; ``budget``, this argument's old name, works
        until the next release, with a :class:`DeprecationWarning`.)
    random_state
        Seed or Generator.
    """

    def __init__(self, *, query_rate: float = 0.1, random_state=None,
                 budget: float = UNSET) -> None:  # fmt: skip
        super().__init__(random_state=random_state)
        query_rate = renamed_argument(type(self).__name__, "budget", "query_rate", budget,
                                      query_rate, 0.1)  # fmt: skip
        if not (0.0 < query_rate <= 1.0):
            raise ColourGymError(f"query_rate must be within (0, 1], got {query_rate!r}")
        self.query_rate = query_rate
        self.n_seen_ = 0
        self.n_asked_ = 0

    def _ask(self, utility: float, first: bool) -> bool:
        raise NotImplementedError

    def _select(self, X, y, candidates, util, keys, batch_size):
        asked = []
        for j, u in enumerate(util):
            self.n_seen_ += 1
            want = self._ask(float(u), keys[j])
            if want and self.n_asked_ + 1 <= self.query_rate * self.n_seen_:
                self.n_asked_ += 1
                asked.append(j)
                if len(asked) == batch_size:
                    break
        return np.array(asked, dtype=int)


class StreamRandom(StreamStrategy):
    """Ask about each arrival with probability ``query_rate``: the stream baseline."""

    def utilities(self, X, y, learner, candidates):
        """All arrivals are equally useful."""
        return np.zeros(len(candidates))

    def _ask(self, utility, key):
        return key < self.query_rate


class StreamUncertainty(StreamStrategy):
    """Variable-threshold uncertainty sampling for streams (Zliobaite et al. 2014).

    An arrival is asked about when the model's top probability is below a threshold
    ``theta``. Each question lowers ``theta`` by a factor ``1 - step`` and each pass raises it
    by ``1 + step``, so the strategy keeps asking about the most uncertain arrivals as the
    model grows confident, within the query rate. Before any answer every arrival is
    uncertain.

    Parameters
    ----------
    query_rate
        Largest share of the arrivals asked about (``budget`` until the next release).
    threshold
        Initial ``theta``.
    step
        Relative change of ``theta`` per arrival.
    random_state
        Seed or Generator.
    """

    def __init__(self, *, query_rate: float = 0.1, threshold: float = 1.0, step: float = 0.01,
                 random_state=None, budget: float = UNSET) -> None:  # fmt: skip
        super().__init__(query_rate=query_rate, random_state=random_state, budget=budget)
        if not (0.0 < step < 1.0):
            raise ColourGymError(f"step must be within (0, 1), got {step!r}")
        self.threshold = threshold
        self.step = step
        self.theta_ = float(threshold)

    def utilities(self, X, y, learner, candidates):
        """One minus the top class probability at each arrival."""
        p = candidate_proba(learner, X, y, candidates)
        if p is None:
            return np.ones(len(candidates))
        return 1.0 - p.max(axis=1)

    def _ask(self, utility, key):
        if 1.0 - utility < self.theta_:
            self.theta_ *= 1.0 - self.step
            return True
        self.theta_ *= 1.0 + self.step
        return False

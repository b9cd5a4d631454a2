"""Pool strategies and the strategy registry."""

from __future__ import annotations

from typing import Any

import numpy as np
from sklearn.base import clone

from colourgym.strategies._base import (
    QueryStrategy,
    base_learner,
    candidate_proba,
    fitted_clone,
    is_pool_posteriors,
    margin_scores,
    select_top,
)
from colourgym.strategies._stream import StreamRandom, StreamStrategy, StreamUncertainty
from colourgym.utils._errors import ColourGymError
from colourgym.utils._registry import Registry


def least_confident_scores(proba: np.ndarray) -> np.ndarray:
    """Uncertainty as 1 minus the probability of the most probable class.

    Parameters
    ----------
    proba
        Class probabilities, shape ``(n, n_classes)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(n,)``, in ``[0, 1 - 1/n_classes]``; higher is more uncertain.
    """
    proba = np.asarray(proba, dtype=float)
    if proba.ndim != 2:
        raise ColourGymError(f"proba must be 2-D (n, n_classes), got shape {proba.shape}")
    return 1.0 - proba.max(axis=1)


def entropy_scores(proba: np.ndarray) -> np.ndarray:
    """Shannon entropy of each row of class probabilities, in nats (``0 log 0 = 0``).

    Parameters
    ----------
    proba
        Class probabilities, shape ``(n, n_classes)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(n,)``, in ``[0, log n_classes]``.
    """
    proba = np.asarray(proba, dtype=float)
    if proba.ndim != 2:
        raise ColourGymError(f"proba must be 2-D (n, n_classes), got shape {proba.shape}")
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = np.where(proba > 0, proba * np.log(proba), 0.0)
    return -terms.sum(axis=1)


def vote_entropy(votes: np.ndarray, n_classes: int) -> np.ndarray:
    """Entropy of a committee's votes (Dagan and Engelson 1995), in nats.

    Parameters
    ----------
    votes
        Class code voted by each member for each sample, ``(n_members, n)`` ints.
    n_classes
        Number of classes the codes index.

    Returns
    -------
    numpy.ndarray
        Shape ``(n,)``; 0 where the committee agrees.
    """
    votes = np.asarray(votes, dtype=int)
    if votes.ndim != 2:
        raise ColourGymError(f"votes must be 2-D (n_members, n), got shape {votes.shape}")
    shares = np.zeros((votes.shape[1], n_classes))
    for member in votes:
        shares[np.arange(votes.shape[1]), member] += 1
    return entropy_scores(shares / len(votes))


def knn_density(X: np.ndarray, n_neighbors: int = 10) -> np.ndarray:
    """Density of each pool sample: ``1 / (1 + mean distance to its nearest neighbours)``.

    Parameters
    ----------
    X
        Pool features, ``(n, d)``.
    n_neighbors
        Neighbours averaged over (fewer if the pool is smaller).

    Returns
    -------
    numpy.ndarray
        Shape ``(n,)``, in (0, 1]; higher where samples crowd.
    """
    from sklearn.neighbors import NearestNeighbors

    X = np.asarray(X, dtype=float)
    k = min(n_neighbors + 1, len(X))
    dist, _ = NearestNeighbors(n_neighbors=k).fit(X).kneighbors(X)
    mean = dist[:, 1:].mean(axis=1) if k > 1 else np.zeros(len(X))
    return 1.0 / (1.0 + mean)


def min_distances(X: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """Euclidean distance from each row of ``X`` to its nearest row of ``centres``.

    Parameters
    ----------
    X
        Points, ``(n, d)``.
    centres
        Points, ``(m, d)``; ``m = 0`` gives ``inf``.

    Returns
    -------
    numpy.ndarray
        Shape ``(n,)``.
    """
    X = np.asarray(X, dtype=float)
    out = np.full(len(X), np.inf)
    for s in range(0, len(centres), 256):
        c = np.asarray(centres[s : s + 256], dtype=float)
        d2 = ((X[:, None, :] - c[None]) ** 2).sum(-1)
        np.minimum(out, np.sqrt(d2.min(axis=1)), out=out)
    return out


UNCERTAINTY = {
    "margin": margin_scores,
    "least-confident": least_confident_scores,
    "entropy": entropy_scores,
}


class RandomSampling(QueryStrategy):
    """Ask about a uniformly random unlabelled sample: the baseline every strategy must beat."""

    def utilities(self, X, y, learner, candidates):
        """All candidates are equally useful; the random tie-break decides."""
        return np.zeros(len(candidates))


class _Uncertainty(QueryStrategy):
    score = staticmethod(margin_scores)

    def utilities(self, X, y, learner, candidates):
        """Uncertainty of the model of the answers so far at each candidate."""
        if is_pool_posteriors(learner) and learner.labelled_.any():
            # Score the cached pool posteriors in place; index the scores, not the matrix.
            return type(self).score(learner.pool_proba())[candidates]
        p = candidate_proba(learner, X, y, candidates)
        if p is None or len(candidates) == 0:
            return np.zeros(len(candidates))
        return type(self).score(p)


class MarginSampling(_Uncertainty):
    """Ask about the sample whose two most probable classes are closest (Scheffer et al. 2001).

    Before any answer there is no model, and every candidate ties (a random pick).
    """

    score = staticmethod(margin_scores)


class LeastConfidentSampling(_Uncertainty):
    """Ask about the sample whose most probable class is least probable (Lewis and Gale 1994)."""

    score = staticmethod(least_confident_scores)


class EntropySampling(_Uncertainty):
    """Ask about the sample whose class probabilities have the highest entropy."""

    score = staticmethod(entropy_scores)


class QueryByCommittee(QueryStrategy):
    """Query by committee with vote entropy (Seung et al. 1992; Dagan and Engelson 1995).

    The committee is ``n_members`` clones of the learner, each fitted on a bootstrap resample
    of the answers (bagging, Abe and Mamitsuka 1998); a sample is worth asking about where
    their votes disagree.

    Parameters
    ----------
    n_members
        Committee size.
    random_state
        Seed or Generator for the resamples and tie-breaks.
    """

    def __init__(self, *, n_members: int = 5, random_state=None) -> None:
        super().__init__(random_state=random_state)
        if not (isinstance(n_members, int) and n_members >= 2):
            raise ColourGymError(f"n_members must be an int >= 2, got {n_members!r}")
        self.n_members = n_members

    def utilities(self, X, y, learner, candidates):
        """Vote entropy of the committee at each candidate."""
        from colourgym.learners._base import draws_random, labelled_mask

        est = base_learner(learner)
        lab = np.flatnonzero(labelled_mask(y))
        X = np.asarray(X)
        labels = np.asarray(y, dtype=object)[lab].astype(str)
        classes = np.unique(labels)
        votes = []
        for _ in range(self.n_members):
            boot = self._rng.integers(len(lab), size=len(lab))
            member = clone(est)
            if draws_random(member):
                member.set_params(random_state=int(self._rng.integers(2**31 - 1)))
            member.fit(X[lab[boot]], labels[boot])
            votes.append(np.searchsorted(classes, member.predict(X[candidates])))
        return vote_entropy(np.array(votes), len(classes))


class DensityWeighted(QueryStrategy):
    """Uncertainty times density to the power ``beta`` (Settles and Craven 2008).

    Plain uncertainty sampling likes outliers; weighting by how crowded a sample's
    neighbourhood is (:func:`knn_density`, computed once per pool) prefers uncertain samples
    that represent many others.

    Parameters
    ----------
    uncertainty
        ``"margin"``, ``"least-confident"`` or ``"entropy"``.
    beta
        Weight of the density term.
    n_neighbors
        Neighbours of the density estimate.
    random_state
        Seed or Generator for tie-breaks.
    """

    def __init__(self, *, uncertainty: str = "margin", beta: float = 1.0, n_neighbors: int = 10,
                 random_state=None) -> None:  # fmt: skip
        super().__init__(random_state=random_state)
        if uncertainty not in UNCERTAINTY:
            raise ColourGymError(
                f"unknown uncertainty {uncertainty!r}; valid: {', '.join(sorted(UNCERTAINTY))}"
            )
        self.uncertainty = uncertainty
        self.beta = beta
        self.n_neighbors = n_neighbors
        self._density: tuple[object, np.ndarray] | None = None

    def density(self, X) -> np.ndarray:
        """Density of every pool sample (cached for the same pool array)."""
        if self._density is None or self._density[0] is not X:
            self._density = (X, knn_density(X, self.n_neighbors))
        return self._density[1]

    def utilities(self, X, y, learner, candidates):
        """Uncertainty times density ** beta at each candidate."""
        p = candidate_proba(learner, X, y, candidates)
        if p is None:
            return np.zeros(len(candidates))
        return UNCERTAINTY[self.uncertainty](p) * self.density(X)[candidates] ** self.beta


class DiversitySampling(QueryStrategy):
    """Batches that cover the pool: core-set (k-centre greedy) or k-means.

    ``"coreset"`` (Sener and Savarese 2018) asks, one after another, about the candidate
    farthest from every answered or already picked sample. ``"kmeans"`` clusters the
    candidates into ``batch_size`` groups, weighting each by its margin uncertainty, and asks
    about the candidate nearest each centre.

    Parameters
    ----------
    method
        ``"coreset"`` or ``"kmeans"``.
    random_state
        Seed or Generator for k-means and tie-breaks.
    """

    def __init__(self, *, method: str = "coreset", random_state=None) -> None:
        super().__init__(random_state=random_state)
        if method not in ("coreset", "kmeans"):
            raise ColourGymError(f"unknown method {method!r}; valid: coreset, kmeans")
        self.method = method

    def utilities(self, X, y, learner, candidates):
        """Core-set: distance to the nearest answer; k-means: margin uncertainty."""
        from colourgym.learners._base import labelled_mask

        X = np.asarray(X, dtype=float)
        if self.method == "coreset":
            return min_distances(X[candidates], X[labelled_mask(y)])
        p = candidate_proba(learner, X, y, candidates)
        return np.zeros(len(candidates)) if p is None else margin_scores(p)

    def _select(self, X, y, candidates, util, keys, batch_size):
        X = np.asarray(X, dtype=float)
        Xc = X[candidates]
        if self.method == "coreset":
            dist = util.copy()
            picks = []
            for _ in range(batch_size):
                i = int(select_top(dist, keys, 1)[0])
                picks.append(i)
                np.minimum(dist, np.sqrt(((Xc - Xc[i]) ** 2).sum(1)), out=dist)
                dist[picks] = -np.inf
            return np.array(picks)
        if batch_size == 1 and not np.any(util):
            return select_top(util, keys, 1)
        from sklearn.cluster import KMeans

        km = KMeans(n_clusters=batch_size, n_init=1, random_state=int(self._rng.integers(2**31)))
        labels = km.fit_predict(Xc, sample_weight=util + 1e-9)
        picks = []
        for c in range(batch_size):
            members = np.flatnonzero(labels == c)
            d = ((Xc[members] - km.cluster_centers_[c]) ** 2).sum(1)
            picks.append(members[select_top(-d, keys[members], 1)[0]])
        picks = np.array(picks)
        return picks[np.lexsort((keys[picks], -util[picks]))]


class ExpectedErrorReduction(QueryStrategy):
    """Expected error reduction (Roy and McCallum 2001), for small pools.

    For each candidate and each class it might be given, the learner is refitted with that
    answer added and its expected 0/1 error over the unanswered pool is measured; the
    utility is minus the error expected under the current posterior of the candidate. It
    costs ``n_candidates x n_classes`` refits per query.

    Parameters
    ----------
    max_candidates
        Score at most this many candidates, drawn at random (the rest get ``nan``);
        ``None`` scores all.
    n_eval
        Unanswered samples the error is measured on, drawn at random; ``None`` uses all.
    random_state
        Seed or Generator for the draws and tie-breaks.
    """

    def __init__(self, *, max_candidates: int | None = None, n_eval: int | None = 200,
                 random_state=None) -> None:  # fmt: skip
        super().__init__(random_state=random_state)
        self.max_candidates = max_candidates
        self.n_eval = n_eval

    def utilities(self, X, y, learner, candidates):
        """Minus the expected error after asking about each candidate."""
        from colourgym.learners._base import labelled_mask

        est = base_learner(learner)
        X = np.asarray(X)
        lab = labelled_mask(y)
        model = fitted_clone(est, X, y)
        classes = model.classes_
        p_now = model.predict_proba(X[candidates])
        pool = np.flatnonzero(~lab)
        if self.n_eval is not None and len(pool) > self.n_eval:
            pool = self._rng.choice(pool, self.n_eval, replace=False)
        scored = np.arange(len(candidates))
        if self.max_candidates is not None and len(scored) > self.max_candidates:
            scored = np.sort(self._rng.choice(scored, self.max_candidates, replace=False))
        X_lab = X[lab]
        y_lab = np.asarray(y, dtype=object)[lab].astype(str)
        util = np.full(len(candidates), np.nan)
        for j in scored:
            x = X[candidates[j]]
            errors = np.empty(len(classes))
            for c, label in enumerate(classes):
                m = clone(est).fit(np.vstack([X_lab, x]), np.append(y_lab, label))
                errors[c] = (1.0 - m.predict_proba(X[pool]).max(axis=1)).sum()
            util[j] = -float(p_now[j] @ errors)
        return util


def teacher_order(names, confidence) -> np.ndarray:
    """Order objects as a person teaching would show them.

    The clearest example of each name in turn, then the next clearest of each, and so on.
    This is how the seed paper's people taught: they chose an object of a colour, showed it
    and typed its name, going through the colours.

    Parameters
    ----------
    names
        The name the person gives each pool object, shape ``(n,)``.
    confidence
        How sure they are of it (e.g. the probability of that name), shape ``(n,)``.

    Returns
    -------
    numpy.ndarray
        Pool indices, first shown first. Names take turns in order of first appearance.
    """
    names = np.asarray(names)
    confidence = np.asarray(confidence, dtype=float)
    if names.shape != confidence.shape:
        raise ColourGymError("names and confidence must have the same length")
    queues: dict[str, list[int]] = {}
    for i in np.lexsort((np.arange(len(names)), -confidence)):
        queues.setdefault(names[i], []).append(int(i))
    order: list[int] = []
    depth = 0
    while len(order) < len(names):
        for q in queues.values():
            if depth < len(q):
                order.append(q[depth])
        depth += 1
    return np.array(order, dtype=int)


class TeacherSampling(QueryStrategy):
    """The seed paper's order: the person chooses what to show next, a scripted curriculum.

    Parameters
    ----------
    order
        Pool indices in the order the person shows them (see :func:`teacher_order`); the
        bench builds it from the simulated person's own names and confidence.
    random_state
        Unused beyond ties; kept for the shared interface.
    """

    def __init__(self, *, order=None, random_state=None) -> None:
        super().__init__(random_state=random_state)
        self.order = order

    def utilities(self, X, y, learner, candidates):
        """Earlier in the teacher's order is more useful."""
        if self.order is None:
            raise ColourGymError(
                "the 'teacher' strategy needs order=: the pool indices in the order the person "
                "shows them (colourgym.strategies.teacher_order builds one)"
            )
        order = np.asarray(self.order, dtype=int)
        rank = np.full(len(X), len(X), dtype=float)
        rank[order] = np.arange(len(order))
        return -rank[np.asarray(candidates, dtype=int)]


STRATEGIES: Registry[QueryStrategy] = Registry("strategy")
STRATEGIES.add("random", RandomSampling)
STRATEGIES.add("margin", MarginSampling)
STRATEGIES.add("least-confident", LeastConfidentSampling)
STRATEGIES.add("entropy", EntropySampling)
STRATEGIES.add("qbc", QueryByCommittee)
STRATEGIES.add("density", DensityWeighted)
STRATEGIES.add("diversity", DiversitySampling)
STRATEGIES.add("eer", ExpectedErrorReduction)
STRATEGIES.add("teacher", TeacherSampling)
STRATEGIES.add("stream-random", StreamRandom)
STRATEGIES.add("stream-uncertainty", StreamUncertainty)


def _is_stream(factory) -> bool:
    return isinstance(factory, type) and issubclass(factory, StreamStrategy)


def register_strategy(name: str, entry, *, doc: str | None = None, override: bool = False) -> None:
    """Make a query strategy of your own available by name, to suites, the bench and envs.

    Parameters
    ----------
    name
        Its name (letters, digits and ``-_.``).
    entry
        A :class:`QueryStrategy` subclass (a :class:`StreamStrategy` one for a stream), a
        function that builds one from keyword options, or a ``"module:attr"`` string naming
        either, imported when first built (also in the bench's worker processes).
    doc
        One line for ``colourgym list``.
    override
        Replace a strategy of the same name.

    Notes
    -----
    Every strategy is built with ``random_state`` (the run's strategy stream): accept it.
    ``query(X, y, learner, ...)`` returns the indices of the objects to ask about next, with
    ``y`` the answers so far (``nan`` or ``None`` where unanswered).
    """
    STRATEGIES.register(name, entry, doc=doc, override=override)


def make_strategy(name: str, **options: Any) -> QueryStrategy:
    """Build a registered query strategy; unknown names and options fail listing valid ones.

    Parameters
    ----------
    name
        A name from :func:`list_strategies`.
    **options
        Options of that strategy (``random_state`` for all).

    Returns
    -------
    QueryStrategy
        The strategy.
    """
    return STRATEGIES.make(name, **options)


def list_strategies(kind: str | None = None) -> list[str]:
    """Names of the registered strategies.

    Parameters
    ----------
    kind
        ``"pool"`` or ``"stream"`` for only those; ``None`` for all.

    Returns
    -------
    list of str
        Sorted names.
    """
    if kind not in (None, "pool", "stream"):
        raise ColourGymError(f"unknown kind {kind!r}; valid: pool, stream")
    names = STRATEGIES.names()
    if kind is None:
        return names
    stream = {n for n in names if _is_stream(STRATEGIES.factory(n))}
    return [n for n in names if (n in stream) == (kind == "stream")]

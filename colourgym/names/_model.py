"""The naming model: soft nearest neighbours over the XKCD survey's named centroids.

A colour's name is voted by its ``k`` nearest named samples in CIELAB, each weighted by a
Gaussian of its distance (``kernel`` CIELAB units), relative to the nearest. Near a term's
prototypes all votes agree; near a boundary the vote splits, which is where simulated people
disagree and hesitate. The model's agreement with held-out survey names is measured by
:func:`held_out_agreement`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from colourgym.names._vocabulary import BASIC_TERMS
from colourgym.names._xkcd import NamingData, xkcd_naming_data
from colourgym.utils._errors import ColourGymError


def naming_tree(sample_lab: np.ndarray):
    """A k-d tree of named samples (CIELAB), for :func:`soft_naming` 's ``tree``."""
    from scipy.spatial import cKDTree

    return cKDTree(np.asarray(sample_lab, dtype=float))


def soft_naming(
    lab: np.ndarray, sample_lab: np.ndarray, sample_labels: np.ndarray, n_terms: int, *,
    k: int = 12, kernel: float = 6.0, tree=None,
) -> np.ndarray:  # fmt: skip
    """Probability of each term for colours, by a Gaussian-weighted k nearest neighbours.

    Parameters
    ----------
    lab
        Colours to name, shape ``(n, 3)`` (CIELAB).
    sample_lab, sample_labels
        Named samples (CIELAB) and their integer term labels.
    n_terms
        Number of terms.
    k
        Neighbours that vote.
    kernel
        Standard deviation of the Gaussian weight, CIELAB units.
    tree
        :func:`naming_tree` of ``sample_lab``: the neighbours are found in it, which for
        more than a few colours is much faster than comparing with every sample.

    Returns
    -------
    numpy.ndarray
        Shape ``(n, n_terms)``, rows summing to 1.
    """
    lab = np.atleast_2d(lab)
    k = min(k, len(sample_lab))
    rows = np.arange(len(lab))[:, None]
    if tree is not None:
        dist, nearest = tree.query(lab, k=k)
        nearest = np.asarray(nearest).reshape(len(lab), k)
        dn = np.asarray(dist).reshape(len(lab), k) ** 2
    else:
        # Squared distances channel by channel: the sum over the last axis of
        # (lab - sample)^2, without the (n, samples, 3) temporary.
        d2 = (lab[:, 0:1] - sample_lab[None, :, 0]) ** 2
        d2 += (lab[:, 1:2] - sample_lab[None, :, 1]) ** 2
        d2 += (lab[:, 2:3] - sample_lab[None, :, 2]) ** 2
        nearest = np.argpartition(d2, k - 1, axis=1)[:, :k]
        dn = d2[rows, nearest]
    # Weights relative to the nearest neighbour keep far-away colours from underflowing.
    w = np.exp(-(dn - dn.min(axis=1, keepdims=True)) / (2.0 * kernel**2))
    cells = (rows * n_terms + sample_labels[nearest]).ravel()
    proba = np.bincount(cells, w.ravel(), minlength=len(lab) * n_terms).reshape(-1, n_terms)
    return proba / proba.sum(axis=1, keepdims=True)


@dataclass(frozen=True)
class Agreement:
    """How often the naming model gives a held-out survey name's basic term.

    Attributes
    ----------
    accuracy
        Fraction of held-out names whose term the model's top vote gives.
    n
        Number of held-out names (the survey names that map to a basic term).
    per_term
        Recall of each basic term: the fraction of its held-out names the model gets right.
    confusions
        The commonest errors, ``(true term, model term, count)``, most frequent first.
    k, kernel
        The model's parameters.
    """

    accuracy: float
    n: int
    per_term: dict[str, float]
    confusions: tuple[tuple[str, str, int], ...]
    k: int
    kernel: float


def held_out_agreement(
    *, k: int = 12, kernel: float = 6.0, data: NamingData | None = None
) -> Agreement:
    """Leave-one-out agreement of the naming model with the XKCD survey's names.

    Each survey centroid that maps to a basic term is held out in turn and named by the model
    built from all the others (neutral anchors included, as the simulated person uses them);
    the answer is right when the model's top term is the name's own term. Leave-one-out is
    exact and needs no seed.

    Parameters
    ----------
    k, kernel
        The naming model's neighbours and kernel width (CIELAB units).
    data
        Naming data; the XKCD data with anchors by default.

    Returns
    -------
    Agreement
        Overall accuracy, per-term recall and the commonest confusions.
    """
    if k < 1 or kernel <= 0:
        raise ColourGymError(f"k must be >= 1 and kernel > 0, got k={k}, kernel={kernel}")
    data = xkcd_naming_data() if data is None else data
    labels = np.array([BASIC_TERMS.index(t) for t in data.terms])
    held = np.flatnonzero(np.array([n != "anchor" for n in data.names]))
    lab = data.lab
    d2 = ((lab[held, None, :] - lab[None, :, :]) ** 2).sum(-1)
    d2[np.arange(len(held)), held] = np.inf  # a name may not vote for itself
    kk = min(k, len(lab) - 1)
    nearest = np.argpartition(d2, kk - 1, axis=1)[:, :kk]
    rows = np.arange(len(held))[:, None]
    dn = d2[rows, nearest]
    w = np.exp(-(dn - dn.min(axis=1, keepdims=True)) / (2.0 * kernel**2))
    votes = np.zeros((len(held), len(BASIC_TERMS)))
    np.add.at(votes, (np.repeat(rows, kk, axis=1), labels[nearest]), w)
    pred = votes.argmax(axis=1)
    truth = labels[held]
    right = pred == truth
    per_term = {
        t: float(right[truth == i].mean()) for i, t in enumerate(BASIC_TERMS) if (truth == i).any()
    }
    pairs: dict[tuple[str, str], int] = {}
    for t, p in zip(truth[~right], pred[~right], strict=True):
        key = (BASIC_TERMS[t], BASIC_TERMS[p])
        pairs[key] = pairs.get(key, 0) + 1
    confusions = tuple(
        (a, b, n) for (a, b), n in sorted(pairs.items(), key=lambda kv: (-kv[1], kv[0]))[:10]
    )
    return Agreement(
        accuracy=float(right.mean()), n=int(len(held)), per_term=per_term,
        confusions=confusions, k=int(k), kernel=float(kernel),
    )  # fmt: skip

"""A simulated person who names surfaces from the XKCD survey, with colour constancy."""

from __future__ import annotations

import numpy as np

from colourgym.names._vocabulary import Vocabulary, make_vocabulary
from colourgym.names._xkcd import xkcd_naming_data
from colourgym.optics._human import ADAPTATION_TRANSFORMS, adapted_lab
from colourgym.scene._scene import Scene, SceneObject
from colourgym.utils._errors import ColourGymError


def soft_naming(
    lab: np.ndarray, sample_lab: np.ndarray, sample_labels: np.ndarray, n_terms: int, *,
    k: int = 12, kernel: float = 6.0,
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

    Returns
    -------
    numpy.ndarray
        Shape ``(n, n_terms)``, rows summing to 1.
    """
    lab = np.atleast_2d(lab)
    d2 = ((lab[:, None, :] - sample_lab[None, :, :]) ** 2).sum(-1)
    k = min(k, len(sample_lab))
    nearest = np.argpartition(d2, k - 1, axis=1)[:, :k]
    rows = np.arange(len(lab))[:, None]
    # Weights relative to the nearest neighbour keep far-away colours from underflowing.
    dn = d2[rows, nearest]
    w = np.exp(-(dn - dn.min(axis=1, keepdims=True)) / (2.0 * kernel**2))
    proba = np.zeros((len(lab), n_terms))
    np.add.at(proba, (np.repeat(rows, k, axis=1), sample_labels[nearest]), w)
    return proba / proba.sum(axis=1, keepdims=True)


class SimulatedPerson:
    """A person who looks at an object's surface in the scene and says its colour name.

    The person sees the surface's reflectance under the scene's light, adapts to that light
    (colour constancy, a von Kries transform of a given degree), and names the percept with the
    XKCD survey's centroids through a soft nearest-neighbour vote in CIELAB. Their usual answer
    is the most likely name; with probability ``lapse`` they say a random name of the
    vocabulary instead (a slip of attention or of the keyboard).

    Parameters
    ----------
    vocabulary
        The names the person answers with (a registered name or a Vocabulary).
    lapse
        Probability of a random answer, in [0, 1).
    adaptation_degree
        Degree of chromatic adaptation, 1 for full colour constancy, 0 for none.
    transform
        Chromatic adaptation transform, one of ``ADAPTATION_TRANSFORMS``.
    k, kernel
        Neighbours and kernel width (CIELAB units) of the naming vote.
    """

    def __init__(
        self,
        vocabulary: str | Vocabulary = "paper9",
        *,
        lapse: float = 0.02,
        adaptation_degree: float = 1.0,
        transform: str = "CAT02",
        k: int = 12,
        kernel: float = 6.0,
    ) -> None:
        if not (0.0 <= lapse < 1.0):
            raise ColourGymError(f"lapse must be within [0, 1), got {lapse}")
        if not (0.0 <= adaptation_degree <= 1.0):
            raise ColourGymError(
                f"adaptation_degree must be within [0, 1], got {adaptation_degree}"
            )
        if transform not in ADAPTATION_TRANSFORMS:
            raise ColourGymError(
                f"unknown transform {transform!r}; valid: {', '.join(ADAPTATION_TRANSFORMS)}"
            )
        if k < 1 or kernel <= 0:
            raise ColourGymError(f"k must be >= 1 and kernel > 0, got k={k}, kernel={kernel}")
        self.vocabulary = make_vocabulary(vocabulary)
        self.lapse = float(lapse)
        self.adaptation_degree = float(adaptation_degree)
        self.transform = transform
        self.k = int(k)
        self.kernel = float(kernel)
        data = xkcd_naming_data()
        self._sample_lab = data.lab
        self._sample_labels = np.array([self.vocabulary.index(t) for t in data.terms])

    def percept(self, scene: Scene, objects: list[SceneObject] | None = None) -> np.ndarray:
        """CIELAB of the named surfaces as the person sees them, shape ``(n, 3)``."""
        objects = list(scene.objects) if objects is None else objects
        refl = np.stack([o.named_part.surface.reflectance for o in objects])
        return adapted_lab(
            refl, scene.illuminant(), degree=self.adaptation_degree, transform=self.transform
        )

    def name_probabilities(self, lab: np.ndarray) -> np.ndarray:
        """Probability of each vocabulary term for percepts ``lab``, shape ``(n, terms)``."""
        return soft_naming(
            lab, self._sample_lab, self._sample_labels, len(self.vocabulary),
            k=self.k, kernel=self.kernel,
        )  # fmt: skip

    def true_names(self, scene: Scene, objects: list[SceneObject] | None = None) -> list[str]:
        """The names the person gives without slips: the most likely term for each object."""
        proba = self.name_probabilities(self.percept(scene, objects))
        return [self.vocabulary.terms[i] for i in proba.argmax(axis=1)]

    def answer(
        self, scene: Scene, objects: list[SceneObject] | None, rng: np.random.Generator
    ) -> list[str]:
        """What the person answers when asked about each object (with slips, from ``rng``)."""
        names = self.true_names(scene, objects)
        slips = rng.random(len(names)) < self.lapse
        random_terms = rng.integers(len(self.vocabulary), size=len(names))
        return [
            self.vocabulary.terms[r] if s else n
            for n, s, r in zip(names, slips, random_terms, strict=True)
        ]

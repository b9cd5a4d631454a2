"""A persona fitted to one person's recorded answers, and how well a persona predicts them.

The likelihood of an answer is the simulated person's own answering (:meth:`SimulatedPerson.
respond`): the percept, plus Gaussian noise of ``noise`` CIELAB units, is named by the
survey's soft vote with the persona's shifted centres; the person says "not sure" when the top
name's probability beats the runner-up's by less than ``abstain_margin``, and otherwise gives
the top name, except that with probability ``lapse`` they give a name drawn uniformly from the
vocabulary. The noise is integrated over fixed draws: a scrambled Sobol' sequence, seeded
(randomised quasi-Monte Carlo, :func:`noise_draws`).

Fitting (:func:`fit_persona`) is smoothed simulated maximum a posteriori: the top-name choice
is a softmax of the vote at temperature :data:`SOFT_CHOICE` and the abstention a logistic of
the margin at width :data:`SOFT_ABSTAIN`, so that the likelihood is smooth in every parameter,
and L-BFGS-B maximises it with its exact gradient. The shift of each basic term is one shift
common to all terms (flat prior: a cast in how the person sees) plus the term's own (normal
prior, the population's spread :attr:`PopulationConfig.centre_shift` by default). Each of
``rounds`` descents starts from the neighbours found at the last one's end.

Scoring (:func:`score_persona`) uses the exact, unsmoothed answering, mixed with a uniform
choice among the names and "not sure" at weight :data:`LAPSE_FLOOR`, so that a persona who
never slips or never abstains is not scored minus infinity for one answer it does not expect.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from colourgym.names._vocabulary import BASIC_TERMS, Vocabulary, make_vocabulary
from colourgym.oracle._perception import perceive_colours
from colourgym.oracle._person import FATIGUE_ANSWERS, Persona, SimulatedPerson
from colourgym.oracle._population import PopulationConfig
from colourgym.utils._errors import ColourGymError

#: Share of every answer a persona is scored as leaving to chance (any name or "not sure").
LAPSE_FLOOR = 1e-3
#: Temperature of the smoothed top-name choice while fitting (probability units).
SOFT_CHOICE = 0.02
#: Width of the smoothed abstention while fitting (probability units of the margin).
SOFT_ABSTAIN = 0.02
#: Noise draws per answer while fitting and while scoring.
FIT_DRAWS = 8
SCORE_DRAWS = 32
#: Upper bounds of the fitted noise (CIELAB units) and abstention margin.
MAX_NOISE = 15.0
MAX_MARGIN = 0.9
#: Neighbour candidates kept per noisy percept while the shifts are fitted.
CANDIDATES = 24
#: Relative tolerance of the likelihood at which each descent stops.
FTOL = 1e-6
#: Spawn keys of the seed's streams: the held-out split, the fit's draws, the score's draws.
SPLIT_STREAM, FIT_STREAM, SCORE_STREAM = 0, 1, 2


@dataclass(frozen=True)
class _Naming:
    """The survey's named samples and the vote's settings, for a vocabulary."""

    base_lab: np.ndarray
    basic: np.ndarray
    class_of_basic: np.ndarray
    n_classes: int
    k: int
    kernel: float

    @classmethod
    def of(cls, vocabulary: str | Vocabulary, k: int = 12, kernel: float = 6.0) -> _Naming:
        person = SimulatedPerson(vocabulary, k=k, kernel=kernel)
        return cls(
            person._sample_lab, person._sample_basic, person._class_of_basic,
            len(person.vocabulary), person.k, person.kernel,
        )  # fmt: skip

    def samples(self, shift: np.ndarray) -> np.ndarray:
        return self.base_lab + shift[self.basic]

    def candidates(self, z: np.ndarray, shift: np.ndarray, c: int) -> np.ndarray:
        from scipy.spatial import cKDTree

        c = min(c, len(self.base_lab))
        _, idx = cKDTree(self.samples(shift)).query(z, k=c)
        return np.asarray(idx).reshape(len(z), c)

    def votes(self, z: np.ndarray, shift: np.ndarray, cand: np.ndarray) -> np.ndarray:
        """Class probabilities of percepts ``z`` ``(m, 3)`` from their candidate samples."""
        pos = self.base_lab[cand] + shift[self.basic[cand]]
        d2 = ((z[:, None, :] - pos) ** 2).sum(axis=-1)
        k = min(self.k, cand.shape[1])
        if k < cand.shape[1]:
            part = np.argpartition(d2, k - 1, axis=1)[:, :k]
            d2 = np.take_along_axis(d2, part, axis=1)
            cand = np.take_along_axis(cand, part, axis=1)
        w = np.exp(-(d2 - d2.min(axis=1, keepdims=True)) / (2.0 * self.kernel**2))
        rows = np.arange(len(z))[:, None]
        cells = (rows * self.n_classes + self.class_of_basic[self.basic[cand]]).ravel()
        pv = np.bincount(cells, w.ravel(), minlength=len(z) * self.n_classes)
        pv = pv.reshape(len(z), self.n_classes)
        return pv / pv.sum(axis=1, keepdims=True)


def read_outcomes(labels, vocabulary: str | Vocabulary = "paper9") -> np.ndarray:
    """Recorded answers as class indices of ``vocabulary``; an abstention is ``len(vocabulary)``.

    An abstention is any answer the vocabulary reads as one: ``"?"``, ``"not sure"``,
    ``"don't know"``... An answer that is neither a name nor an abstention is refused.
    """
    voc = make_vocabulary(vocabulary)
    out = np.empty(len(labels), dtype=np.int64)
    for i, text in enumerate(labels):
        reading = voc.read(str(text))
        if reading.abstained:
            out[i] = len(voc)
        elif reading.index is None:
            raise ColourGymError(
                f"answer {i + 1} {str(text)!r}: {reading.refusal}; answers are names of the "
                f"{voc.name} vocabulary ({', '.join(voc.terms)}) or '?' for not sure"
            )
        else:
            out[i] = reading.index
    return out


def split_answers(n: int, held_out: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the answers to fit on and of those held out, drawn from the seed.

    ``held_out`` is the held-out share, within (0, 1); each part keeps at least one answer.
    """
    if not (0.0 < held_out < 1.0):
        raise ColourGymError(f"the held-out share must be within (0, 1), got {held_out}")
    if n < 2:
        raise ColourGymError(f"a held-out split needs at least 2 answers, got {n}")
    rng = np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(SPLIT_STREAM,)))
    order = rng.permutation(n)
    k = min(max(1, int(round(held_out * n))), n - 1)
    return np.sort(order[k:]), np.sort(order[:k])


def _check(srgb, outcomes, questions, n_classes: int):
    srgb = np.asarray(srgb, dtype=float)
    outcomes = np.asarray(outcomes, dtype=np.int64)
    if srgb.ndim != 2 or srgb.shape[1] != 3 or len(srgb) != len(outcomes) or not len(srgb):
        raise ColourGymError(
            f"need one sRGB colour (n, 3) per answer; got {srgb.shape} for {len(outcomes)}"
        )
    if outcomes.min() < 0 or outcomes.max() > n_classes:
        raise ColourGymError(f"outcomes must be class indices 0-{n_classes} (abstention last)")
    if questions is None:
        questions = np.arange(1, len(srgb) + 1)
    questions = np.asarray(questions, dtype=float)
    if questions.shape != outcomes.shape or (questions < 1).any():
        raise ColourGymError("questions must number each answer from 1")
    return srgb, outcomes, questions


def noise_draws(n: int, draws: int, seed: int, stream: int) -> np.ndarray:
    """Standard-normal draws ``(n, draws, 3)``: a scrambled Sobol' sequence, seeded.

    Randomised quasi-Monte Carlo: each answer's ``draws`` points (a power of two) are one
    aligned block of the sequence, which spreads them evenly over the normal, so a share of
    the noise that crosses a boundary is seen with less error than with independent draws.
    """
    from scipy.special import ndtri
    from scipy.stats import qmc

    ss = np.random.SeedSequence(int(seed), spawn_key=(stream,))
    engine = qmc.Sobol(d=3, scramble=True, seed=np.random.default_rng(ss))
    total = int(n) * int(draws)
    u = engine.random_base2(max(int(np.ceil(np.log2(max(total, 2)))), 1))[:total]
    return ndtri(np.clip(u, 1e-12, 1.0 - 1e-12)).reshape(int(n), int(draws), 3)


def _shift_of(theta: np.ndarray) -> np.ndarray:
    """The 11 x 3 shifts of a parameter vector: the shift of every term plus each one's own."""
    return theta[3:6] + theta[6:].reshape(-1, 3)


def _sigma(persona: Persona, questions: np.ndarray) -> np.ndarray:
    """The noise at each question, risen with fatigue (as in :meth:`SimulatedPerson.respond`)."""
    return persona.noise * (1.0 + persona.fatigue * -np.expm1(-(questions - 1) / FATIGUE_ANSWERS))


def _margins(pv: np.ndarray) -> np.ndarray:
    """How far the top name's probability beats the runner-up's (the top's, for one class)."""
    if pv.shape[-1] == 1:
        return pv[..., 0]
    top = np.partition(pv, pv.shape[-1] - 2, axis=-1)
    return top[..., -1] - top[..., -2]


@dataclass(frozen=True)
class PersonaScore:
    """How well a persona predicts recorded answers.

    Attributes
    ----------
    log_likelihood
        Mean natural log-probability the persona gives each recorded answer (higher is better;
        a persona that guesses uniformly among ``c`` classes and abstentions scores
        ``-log(c + 1)``).
    agreement
        Share of answers that are the persona's most likely answer (an abstention included).
    n
        Number of answers scored.
    """

    log_likelihood: float
    agreement: float
    n: int


def score_persona(
    persona: Persona, srgb: np.ndarray, outcomes: np.ndarray,
    questions: np.ndarray | None = None, vocabulary: str | Vocabulary = "paper9", *,
    k: int = 12, kernel: float = 6.0, seed: int = 0, draws: int = SCORE_DRAWS,
) -> PersonaScore:  # fmt: skip
    """Log-likelihood per answer and agreement of ``persona`` with recorded answers.

    Parameters
    ----------
    persona
        The persona scored; its deficiency, if any, changes what it sees.
    srgb
        The colour each answer was about, encoded sRGB in [0, 1], ``(n, 3)``; seen as
        :func:`~colourgym.oracle.perceive_colours` sees it.
    outcomes
        :func:`read_outcomes` of the answers.
    questions
        Each answer's question number (for fatigue); 1, 2, ... by default.
    vocabulary, k, kernel
        The naming the persona answers with.
    seed
        Seed of the noise draws.
    draws
        Noise draws per answer (one suffices for a persona without noise).
    """
    naming = _Naming.of(vocabulary, k, kernel)
    srgb, outcomes, questions = _check(srgb, outcomes, questions, naming.n_classes)
    lab = perceive_colours(srgb, deficiency=persona.deficiency, severity=persona.severity)
    shift = np.asarray(persona.centre_shift or np.zeros((len(BASIC_TERMS), 3))).reshape(-1, 3)
    sigma = _sigma(persona, questions)
    kd = 1 if not (sigma > 0).any() else int(draws)
    eps = noise_draws(len(lab), kd, seed, SCORE_STREAM)
    z = (lab[:, None, :] + sigma[:, None, None] * eps).reshape(-1, 3)
    pv = naming.votes(z, shift, naming.candidates(z, shift, naming.k))
    n = naming.n_classes
    pv = pv.reshape(len(lab), kd, n)
    abstain = _margins(pv) < persona.abstain_margin
    best = pv.argmax(axis=-1)
    q = np.zeros((len(lab), n + 1))
    for c in range(n):
        q[:, c] = ((best == c) & ~abstain).mean(axis=1)
    q[:, n] = abstain.mean(axis=1)
    p = (1.0 - persona.lapse) * q
    p[:, :n] += persona.lapse / n
    p = (1.0 - LAPSE_FLOOR) * p + LAPSE_FLOOR / (n + 1)
    rows = np.arange(len(lab))
    return PersonaScore(
        log_likelihood=float(np.log(p[rows, outcomes]).mean()),
        agreement=float((p.argmax(axis=1) == outcomes).mean()),
        n=len(lab),
    )


@dataclass(frozen=True)
class PersonaFit:
    """A persona fitted to recorded answers.

    Attributes
    ----------
    persona
        The fitted persona: ``lapse``, ``noise``, ``centre_shift`` and ``abstain_margin``
        fitted, normal vision, the other traits at their defaults.
    log_likelihood
        Mean log-likelihood per answer of the fitted answers, as fitted (smoothed, with the
        shifts' prior left out).
    n
        Number of answers fitted.
    shift_prior
        Standard deviation, CIELAB units per axis, of the normal prior on each term's own shift.
    evaluations
        How many times the likelihood was computed.
    """

    persona: Persona
    log_likelihood: float
    n: int
    shift_prior: float
    evaluations: int = field(default=0, compare=False)


class _Objective:
    """The smoothed negative log-posterior of the answers and its gradient.

    The parameters are one vector: noise, abstention margin, lapse, the shift common to all
    terms, then each of the 11 terms' own shift.
    Each noisy percept's neighbours are looked for among candidates found beforehand
    (:meth:`recandidate`), which is exact while the neighbours stay among them.
    """

    cand_lab: list[np.ndarray] | None
    cand_term: np.ndarray | None
    cand_class: np.ndarray | None
    mixed: np.ndarray | None
    pure_class: np.ndarray | None

    def __init__(self, naming: _Naming, lab, outcomes, eps, tau: float):
        self.naming = naming
        self.lab = lab
        self.y = outcomes
        self.eps = eps
        self.tau = tau
        self.named = (outcomes != naming.n_classes).astype(float)
        self.evaluations = 0
        self.cand_lab = self.cand_term = self.cand_class = self.mixed = self.pure_class = None

    def z(self, sigma: float) -> np.ndarray:
        return (self.lab[:, None, :] + sigma * self.eps).reshape(-1, 3)

    def recandidate(self, theta: np.ndarray) -> None:
        """Find each noisy percept's candidate neighbours at ``theta``.

        A percept whose candidates all name one class is named that class whatever the
        parameters do to the candidates; only the others go through the vote.
        """
        shift = _shift_of(theta)
        nm = self.naming
        cand = nm.candidates(self.z(theta[0]), shift, CANDIDATES)
        cls = nm.class_of_basic[nm.basic[cand]]
        self.pure_class = cls[:, 0]
        self.mixed = np.flatnonzero((cls != cls[:, :1]).any(axis=1))
        cand = cand[self.mixed]
        self.cand_lab = [np.ascontiguousarray(nm.base_lab[cand, i]) for i in range(3)]
        self.cand_term = nm.basic[cand]
        self.cand_class = cls[self.mixed]

    def __call__(self, theta: np.ndarray) -> tuple[float, np.ndarray]:
        from scipy.special import expit

        assert self.cand_lab is not None and self.cand_term is not None, "recandidate first"
        assert self.cand_class is not None and self.mixed is not None
        assert self.pure_class is not None
        self.evaluations += 1
        nm = self.naming
        n, kd, kappa2 = nm.n_classes, self.eps.shape[1], nm.kernel**2
        sigma, m, lapse = float(theta[0]), float(theta[1]), float(theta[2])
        shift = _shift_of(theta)
        own = theta[6:].reshape(-1, 3)
        z = self.z(sigma)[self.mixed]
        # Channel by channel: arrays (draws, candidates) without a trailing axis of 3.
        diffs = [z[:, i, None] - self.cand_lab[i] - shift[:, i][self.cand_term] for i in range(3)]
        d2 = diffs[0] ** 2 + diffs[1] ** 2 + diffs[2] ** 2
        kk = min(nm.k, d2.shape[1])
        part = np.argpartition(d2, kk - 1, axis=1)[:, :kk]
        d2 = np.take_along_axis(d2, part, axis=1)
        diff = np.stack([np.take_along_axis(d, part, axis=1) for d in diffs], axis=-1)
        term = np.take_along_axis(self.cand_term, part, axis=1)
        cls = np.take_along_axis(self.cand_class, part, axis=1)
        w = np.exp(-(d2 - d2.min(axis=1, keepdims=True)) / (2.0 * kappa2))
        rows = np.arange(len(z))[:, None]
        big_w = np.bincount((rows * n + cls).ravel(), w.ravel(), minlength=len(z) * n)
        big_w = big_w.reshape(len(z), n)
        total = big_w.sum(axis=1)
        mixed = self.mixed
        pv = np.zeros((len(self.pure_class), n))
        pv[np.arange(len(pv)), self.pure_class] = 1.0
        pv[mixed] = big_w / total[:, None]
        r1 = np.arange(len(pv))
        # The smoothed choice of the answer given, and the smoothed abstention.
        order = np.argsort(-pv, axis=1, kind="stable")
        top1, top2 = order[:, 0], order[:, 1]
        margin = pv[r1, top1] - pv[r1, top2]
        logits = pv / SOFT_CHOICE
        logits -= logits.max(axis=1, keepdims=True)
        soft = np.exp(logits)
        soft /= soft.sum(axis=1, keepdims=True)
        y = np.repeat(np.minimum(self.y, n - 1), kd)
        a = soft[r1, y]
        s = expit((m - margin) / SOFT_ABSTAIN)
        named = np.repeat(self.named, kd)
        per = np.where(named > 0, (1.0 - s) * a, s)
        q = per.reshape(-1, kd).mean(axis=1)
        p = np.maximum(lapse / n * self.named + (1.0 - lapse) * q, 1e-300)
        value = -float(np.log(p).sum()) + float((own**2).sum()) / (2.0 * self.tau**2)
        # Gradient: through the per-draw answer probability to the vote, then the samples.
        d_per = np.repeat(-(1.0 - lapse) / (kd * p), kd)
        ds = s * (1.0 - s) / SOFT_ABSTAIN  # ds/dm; ds/dmargin = -ds
        g_m = float((d_per * np.where(named > 0, -ds * a, ds)).sum())
        g_lapse = -float(((self.named / n - q) / p).sum())
        onehot_y = np.zeros_like(pv)
        onehot_y[r1, y] = 1.0
        d_a = a[:, None] * (onehot_y - soft) / SOFT_CHOICE
        e12 = np.zeros_like(pv)
        e12[r1, top1] = 1.0
        e12[r1, top2] -= 1.0
        d_per_pv = np.where(named[:, None] > 0, (ds * a)[:, None] * e12 + (1.0 - s)[:, None]
                            * d_a, -ds[:, None] * e12)  # fmt: skip
        big_g = (d_per[:, None] * d_per_pv)[mixed]
        h = (big_g[rows, cls] - (big_g * pv[mixed]).sum(axis=1, keepdims=True)) / total[:, None]
        hw = (h * w)[..., None] * diff / kappa2
        terms = term.ravel()
        g_shift = np.stack(
            [np.bincount(terms, hw[..., i].ravel(), minlength=len(BASIC_TERMS))
             for i in range(3)], axis=1,
        )  # fmt: skip
        g_sigma = -float((hw.sum(axis=1) * self.eps.reshape(-1, 3)[mixed]).sum())
        grad = np.concatenate([[g_sigma, g_m, g_lapse], g_shift.sum(axis=0),
                               (g_shift + own / self.tau**2).ravel()])  # fmt: skip
        return value, grad


def fit_persona(
    srgb: np.ndarray, outcomes: np.ndarray, vocabulary: str | Vocabulary = "paper9", *,
    seed: int = 0, shift_prior: float | None = None, rounds: int = 2, draws: int = FIT_DRAWS,
    k: int = 12, kernel: float = 6.0,
) -> PersonaFit:  # fmt: skip
    """Fit a persona's lapse, noise, centres' shift and abstention margin to recorded answers.

    Maximum a posteriori under the smoothed likelihood of the module's description: each
    term's shift is a shift common to all terms (flat prior) plus its own (normal prior of
    standard deviation ``shift_prior``, CIELAB units per axis); flat priors on the other
    traits. Fatigue, modifiers, compounds and deficiencies are not fitted (the fitted persona
    has normal vision, no fatigue and the default response time).

    Parameters
    ----------
    srgb
        The colour each answer was about, encoded sRGB in [0, 1], ``(n, 3)``, seen as
        :func:`~colourgym.oracle.perceive_colours` sees it.
    outcomes
        :func:`read_outcomes` of the answers.
    vocabulary, k, kernel
        The naming of the fitted persona.
    seed
        Seed of the noise draws: the same seed and answers give the same fit.
    shift_prior
        The prior's standard deviation of each term's own shift; the population's spread
        by default.
    rounds
        Descents, each from the neighbours where the last one ended.
    draws
        Noise draws per answer, a power of two.
    """
    from scipy.optimize import minimize

    naming = _Naming.of(vocabulary, k, kernel)
    srgb, outcomes, _ = _check(srgb, outcomes, None, naming.n_classes)
    tau = PopulationConfig().centre_shift if shift_prior is None else float(shift_prior)
    if not (np.isfinite(tau) and tau > 0):
        raise ColourGymError(f"shift_prior must be > 0 CIELAB units, got {shift_prior}")
    if not (isinstance(rounds, int) and rounds >= 1):
        raise ColourGymError(f"rounds must be an int >= 1, got {rounds!r}")
    if not (isinstance(draws, int) and draws >= 1 and draws & (draws - 1) == 0):
        raise ColourGymError(f"draws must be a power of two (1, 2, 4, 8...), got {draws!r}")
    lab = perceive_colours(srgb)
    eps = noise_draws(len(lab), int(draws), seed, FIT_STREAM)
    obj = _Objective(naming, lab, outcomes, eps, tau)
    theta = np.concatenate([[2.0, 0.05, 0.02], np.zeros(3 + 3 * len(BASIC_TERMS))])
    bounds = [(0.0, MAX_NOISE), (0.0, MAX_MARGIN), (1e-4, 0.5)] + [(None, None)] * (
        3 + 3 * len(BASIC_TERMS)
    )
    for _ in range(rounds):
        obj.recandidate(theta)
        res = minimize(obj, theta, jac=True, method="L-BFGS-B", bounds=bounds,
                       options={"maxiter": 300, "ftol": FTOL})  # fmt: skip
        theta = res.x
    obj.recandidate(theta)
    final, _ = obj(theta)
    sigma, m, lapse = (float(v) for v in theta[:3])
    shift = _shift_of(theta)
    final -= float((theta[6:] ** 2).sum()) / (2.0 * tau**2)
    persona = Persona(
        lapse=lapse, noise=sigma, centre_shift=tuple(map(tuple, np.round(shift, 4))),
        abstain_margin=m,
    )  # fmt: skip
    return PersonaFit(persona, -final / len(lab), len(lab), tau, obj.evaluations)

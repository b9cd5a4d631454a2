"""What every oracle shares: the answer record, question counting and the budget."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from colourgym.names._vocabulary import Vocabulary, make_vocabulary
from colourgym.scene._scene import Scene, SceneObject
from colourgym.utils._errors import ColourGymError, ColourGymRuntimeError


@dataclass(frozen=True)
class Answer:
    """One answer to "what colour is this?".

    Attributes
    ----------
    text
        What the person said or typed ("light blue", "not sure").
    index
        Class index in the oracle's vocabulary, or ``None`` for a refusal or an abstention.
    term
        The vocabulary term of ``index``, or ``None``.
    refusal
        Why there is no class: ``"abstained"`` when the person said they cannot tell, the
        normaliser's reason otherwise; ``None`` when there is a class.
    response_time
        Seconds the person took to answer.
    question
        Which question this was, counting from 1 for each oracle.
    """

    text: str
    index: int | None
    term: str | None
    refusal: str | None
    response_time: float
    question: int

    @property
    def abstained(self) -> bool:
        """Whether the person said they could not tell."""
        return self.refusal == "abstained"


class BudgetExhausted(ColourGymRuntimeError):
    """The oracle's question budget is spent; no more answers are given."""


class Oracle:
    """Base of every oracle: one vocabulary, a question count and an optional budget.

    Subclasses implement :meth:`ask`. A question is counted when it is answered (an
    abstention is an answer); once ``budget`` questions are answered, asking again raises
    :class:`BudgetExhausted` and the count stays at the budget.

    Parameters
    ----------
    vocabulary
        The names the oracle answers in (a registered name, a Vocabulary or a mapping).
    budget
        Most questions it answers; ``None`` for no limit.
    """

    def __init__(self, vocabulary: str | Vocabulary = "paper9", *, budget: int | None = None):
        if budget is not None and not (
            isinstance(budget, int | np.integer) and not isinstance(budget, bool) and budget >= 0
        ):
            raise ColourGymError(f"budget must be an int >= 0 or None, got {budget!r}")
        self.vocabulary = make_vocabulary(vocabulary)
        self.budget = None if budget is None else int(budget)
        self.questions_asked = 0

    @property
    def remaining(self) -> int | None:
        """Questions left in the budget (``None`` without a budget)."""
        return None if self.budget is None else self.budget - self.questions_asked

    def _next_question(self, n: int = 1) -> int:
        """Count ``n`` questions, refusing any beyond the budget; returns the first's number."""
        if self.budget is not None and self.questions_asked + n > self.budget:
            raise BudgetExhausted(
                f"the budget of {self.budget} questions is spent "
                f"({self.questions_asked} asked, {n} more requested)"
            )
        first = self.questions_asked + 1
        self.questions_asked += n
        return first

    def _record(self, text: str, response_time: float, question: int) -> Answer:
        reading = self.vocabulary.read(text)
        return Answer(
            text=text, index=reading.index, term=reading.term, refusal=reading.refusal,
            response_time=float(response_time), question=int(question),
        )  # fmt: skip

    def ask(
        self,
        scene: Scene | None = None,
        obj: SceneObject | int | None = None,
        rng: np.random.Generator | None = None,
        *,
        pixels: np.ndarray | None = None,
    ) -> Answer:
        """Ask what colour one object is.

        Parameters
        ----------
        scene
            The scene the object is in (what a person standing there sees).
        obj
            The object, or its index in ``scene.objects``.
        rng
            The oracle stream; every random draw of a simulated person comes from it.
        pixels
            The object's pixels on the robot's screen (encoded sRGB), for oracles that look
            at the screen; others ignore it.

        Returns
        -------
        Answer
            The answer record.
        """
        raise NotImplementedError


def resolve_object(scene: Scene | None, obj: SceneObject | int | None) -> SceneObject:
    """The object asked about, from an object or an index into ``scene.objects``."""
    if scene is None or obj is None:
        raise ColourGymError("this oracle looks at the scene: pass the scene and the object")
    if isinstance(obj, SceneObject):
        return obj
    if isinstance(obj, int | np.integer) and 0 <= int(obj) < len(scene.objects):
        return scene.objects[int(obj)]
    raise ColourGymError(
        f"object {obj!r} is not in the scene; valid indices: 0-{len(scene.objects) - 1}"
    )

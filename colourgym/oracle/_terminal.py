"""A real person behind the oracle interface, typing names in a terminal."""

from __future__ import annotations

import base64
import io
import os
import sys
import time
from pathlib import Path
from typing import TextIO

import numpy as np

from colourgym.names._vocabulary import Vocabulary
from colourgym.oracle._answer import Answer, Oracle
from colourgym.scene._scene import Scene, SceneObject
from colourgym.utils._errors import ColourGymError


def _swatch(pixels: np.ndarray, size: int = 96) -> np.ndarray:
    """An image of the pixels to show: as given if it is an image, else a square swatch."""
    arr = np.asarray(pixels)
    if arr.dtype != np.uint8:
        arr = (np.clip(arr.astype(float), 0.0, 1.0) * 255 + 0.5).astype(np.uint8)
    if arr.ndim == 3 and arr.shape[-1] == 3:
        return arr
    flat = arr.reshape(-1, 3)
    rows = int(np.ceil(np.sqrt(len(flat))))
    cells = np.resize(flat, (rows * rows, 3)).reshape(rows, rows, 3)
    reps = max(1, size // rows)
    return np.repeat(np.repeat(cells, reps, axis=0), reps, axis=1)


class TerminalPerson(Oracle):
    """A real person who answers in a terminal: sees the object, types its name.

    For each question it shows the object (a PNG of its pixels saved to ``image_dir``, and
    inline in terminals that show images: iTerm2, WezTerm), prints the valid names and reads a
    line. An unknown word is refused with the reason and the valid names, and the question
    asked again; "not sure" is an abstention. The time to a valid answer is the response time.

    Parameters
    ----------
    vocabulary
        The names to answer in.
    stream
        Where answers are read from (standard input by default).
    out
        Where prompts go (standard output by default).
    image_dir
        Folder for the PNG of each question's object; ``None`` saves none.
    inline
        Show the image inline when the terminal supports it.
    max_tries
        Refusals after which the question is given up with an error.
    budget
        Most questions asked; ``None`` for no limit.
    """

    def __init__(
        self,
        vocabulary: str | Vocabulary = "paper9",
        *,
        stream: TextIO | None = None,
        out: TextIO | None = None,
        image_dir: str | Path | None = None,
        inline: bool = True,
        max_tries: int = 10,
        budget: int | None = None,
    ) -> None:
        super().__init__(vocabulary, budget=budget)
        if max_tries < 1:
            raise ColourGymError(f"max_tries must be >= 1, got {max_tries}")
        self.stream = stream
        self.out = out
        self.image_dir = None if image_dir is None else Path(image_dir)
        self.inline = bool(inline)
        self.max_tries = int(max_tries)

    def _show(self, question: int, pixels: np.ndarray | None, out: TextIO) -> None:
        if pixels is None:
            return
        image = _swatch(pixels)
        from matplotlib.image import imsave

        buf = io.BytesIO()
        imsave(buf, image, format="png")
        if self.image_dir is not None:
            self.image_dir.mkdir(parents=True, exist_ok=True)
            path = self.image_dir / f"question-{question:04d}.png"
            path.write_bytes(buf.getvalue())
            print(f"(the object is shown in {path})", file=out)
        if self.inline and os.environ.get("TERM_PROGRAM") in ("iTerm.app", "WezTerm"):
            data = base64.b64encode(buf.getvalue()).decode()
            out.write(f"\033]1337;File=inline=1;width=12:{data}\a\n")

    def ask(
        self,
        scene: Scene | None = None,
        obj: SceneObject | int | None = None,
        rng: np.random.Generator | None = None,
        *,
        pixels: np.ndarray | None = None,
        allow_abstain: bool = True,
    ) -> Answer:
        """Ask the person at the terminal; see :meth:`Oracle.ask` (``rng`` is not used).

        Parameters
        ----------
        allow_abstain
            Accept "not sure"; when false, an abstention is asked again as a forced choice.
        """
        stream = self.stream if self.stream is not None else sys.stdin
        out = self.out if self.out is not None else sys.stdout
        question = self._next_question()
        what = "this object"
        if isinstance(obj, SceneObject):
            what = f"object {obj.index} ({obj.kind})"
        elif isinstance(obj, int | np.integer):
            what = f"object {int(obj)}"
        self._show(question, pixels, out)
        names = ", ".join(self.vocabulary.terms)
        start = time.perf_counter()
        for _ in range(self.max_tries):
            print(f"Question {question}: what colour is {what}? [{names}, or not sure] ",
                  end="", file=out, flush=True)  # fmt: skip
            line = stream.readline()
            if not line:
                raise ColourGymError(f"no answer to question {question}: the input ended")
            text = line.strip()
            reading = self.vocabulary.read(text)
            if reading.ok or (reading.abstained and allow_abstain):
                return self._record(text, time.perf_counter() - start, question)
            reason = "please pick the closest name" if reading.abstained else reading.refusal
            print(f"{text!r} is not one of the names ({reason}); valid names: {names}",
                  file=out)  # fmt: skip
        raise ColourGymError(
            f"no valid name for question {question} after {self.max_tries} tries; "
            f"valid names: {names}"
        )

    def answer(
        self, scene: Scene, objects: list[SceneObject] | None, rng: np.random.Generator
    ) -> list[str]:
        """Ask about each object in turn, as a forced choice; returns vocabulary terms."""
        objects = list(scene.objects) if objects is None else objects
        if self.budget is not None and self.questions_asked + len(objects) > self.budget:
            self._next_question(len(objects))  # raises, asking nothing
        return [str(self.ask(scene, o, rng, allow_abstain=False).term) for o in objects]

    def true_names(self, scene: Scene, objects: list[SceneObject] | None = None) -> list[str]:
        """Refused: a real person's names are known only by asking."""
        raise ColourGymError("a real person's names are known only by asking: call ask()")

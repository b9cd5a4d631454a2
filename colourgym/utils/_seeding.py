"""One seed per run, split into independent streams per stage."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: The stages that draw random numbers, in a fixed order. Appending a new stream at the end
#: never changes the existing ones, because each is a separate child of the run's SeedSequence.
STREAMS = ("scene", "render", "oracle", "strategy", "learner", "split", "timing")


@dataclass(frozen=True)
class SeedStreams:
    """Independent generators for one run, one per stage.

    Attributes
    ----------
    seed
        The run's seed.
    scene, render, oracle, strategy, learner, split, timing
        Child generators spawned from ``np.random.SeedSequence(seed)``; ``timing`` draws how
        long a simulated person takes to answer, apart from what they answer.
    """

    seed: int
    scene: np.random.Generator
    render: np.random.Generator
    oracle: np.random.Generator
    strategy: np.random.Generator
    learner: np.random.Generator
    split: np.random.Generator
    timing: np.random.Generator

    def int_seed(self, stream: str) -> int:
        """Draw a non-negative int from ``stream`` for APIs (scikit-learn) that need an int."""
        return int(getattr(self, stream).integers(2**31 - 1))


def spawn_streams(seed: int | np.random.SeedSequence) -> SeedStreams:
    """Split ``seed`` into one generator per stage.

    Parameters
    ----------
    seed
        A non-negative int or a SeedSequence.
    """
    ss = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(int(seed))
    children = ss.spawn(len(STREAMS))
    gens = {name: np.random.default_rng(c) for name, c in zip(STREAMS, children, strict=True)}
    entropy = ss.entropy if isinstance(ss.entropy, int) else int(ss.generate_state(1)[0])
    return SeedStreams(seed=int(entropy), **gens)


def copy_generator(rng: np.random.Generator) -> np.random.Generator:
    """An independent generator in the state of ``rng``: it draws what ``rng`` would next.

    About twice as fast as ``copy.deepcopy``, which pickles the generator.
    """
    bit_generator = type(rng.bit_generator)()
    bit_generator.state = rng.bit_generator.state
    return np.random.Generator(bit_generator)

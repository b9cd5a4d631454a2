"""The oracle registry: ``make_oracle(name, **options)`` and ``list_oracles()``."""

from __future__ import annotations

from typing import Any, TextIO

from colourgym.names._vocabulary import Vocabulary
from colourgym.optics._human import ADAPTATION_DEGREE, PERSON_TRANSFORM
from colourgym.oracle._answer import Oracle
from colourgym.oracle._fitted import fitted_person
from colourgym.oracle._perception import ViewingConditions
from colourgym.oracle._person import ScreenPerson, SimulatedPerson
from colourgym.oracle._population import PopulationConfig, sample_population
from colourgym.oracle._terminal import TerminalPerson
from colourgym.utils._errors import ColourGymError
from colourgym.utils._registry import Registry

#: How a name gives the fitted oracle its persona file: ``fitted:PATH``.
FITTED_PREFIX = "fitted:"


class OracleRegistry(Registry[Oracle]):
    """The oracle registry, where ``fitted:PATH`` names the ``fitted`` oracle of a file.

    ``make("fitted:PATH", **options)`` is ``make("fitted", path="PATH", **options)``, so a
    fitted person goes wherever an oracle's name goes: suites, ``--oracle``, envs.
    """

    @staticmethod
    def split(name: str) -> tuple[str, dict[str, str]]:
        """The registered name and the options a ``fitted:PATH`` name carries."""
        if isinstance(name, str) and name.startswith(FITTED_PREFIX):
            path = name[len(FITTED_PREFIX) :].strip()
            if not path:
                raise ColourGymError("fitted: needs a persona file: fitted:PATH")
            return "fitted", {"path": path}
        return name, {}

    def check_name(self, name: str) -> str:
        """``name`` if registered or ``fitted:PATH``, else a one-line error."""
        super().check_name(self.split(name)[0])
        return name

    def __contains__(self, name: object) -> bool:
        try:
            return super().__contains__(self.split(name)[0])  # type: ignore[arg-type]
        except ColourGymError:
            return False

    def make(self, name: str, /, **kwargs: Any) -> Oracle:
        """Build ``name`` (``fitted:PATH`` included) with ``kwargs``; see :class:`Registry`."""
        base, extra = self.split(name)
        if extra and "path" in kwargs:
            raise ColourGymError(f"{name!r} names its file already; remove the option path")
        return super().make(base, **extra, **kwargs)


ORACLES: Registry[Oracle] = OracleRegistry("oracle")
ORACLES.add("person", SimulatedPerson)


def _noiseless(
    vocabulary: str | Vocabulary = "paper9", *, adaptation_degree: float | None = ADAPTATION_DEGREE,
    transform: str = PERSON_TRANSFORM, k: int = 12, kernel: float = 6.0,
    budget: int | None = None,
) -> SimulatedPerson:  # fmt: skip
    """A simulated person who never slips (``lapse = 0``): the known-answer oracle."""
    return SimulatedPerson(
        vocabulary, lapse=0.0, adaptation_degree=adaptation_degree, transform=transform,
        k=k, kernel=kernel, budget=budget,
    )  # fmt: skip


def _perfect(vocabulary: str | Vocabulary = "paper9", *, budget: int | None = None):
    """Always the survey's top name with full constancy, instantly: no slips, no doubt.

    Full constancy: adapted completely (degree 1) to the light on the surface alone
    (``surface_weight=1``), so a neutral surface looks neutral in any light.
    """
    return SimulatedPerson(
        vocabulary, lapse=0.0, response_time=0.0, adaptation_degree=1.0, surface_weight=1.0,
        budget=budget,
    )  # fmt: skip


def _population(
    vocabulary: str | Vocabulary = "paper9", *, seed: int = 0, member: int = 0,
    size: int = 100, cvd_rate: float = 0.0, adaptation_degree: float | None = ADAPTATION_DEGREE,
    viewing: ViewingConditions | None = None, budget: int | None = None,
) -> SimulatedPerson:  # fmt: skip
    """One person of a seeded population, with their own centres, noise, habits, fatigue.

    They see as the default ``person`` does (its adaptation; ``adaptation_degree=None`` takes
    the degree from ``viewing``).
    """
    if not (isinstance(member, int) and 0 <= member < size):
        raise ColourGymError(f"member must be an int within 0-{size - 1}, got {member!r}")
    persona = sample_population(size, seed, PopulationConfig(cvd_rate=cvd_rate))[member]
    return SimulatedPerson.from_persona(
        persona, vocabulary, adaptation_degree=adaptation_degree, viewing=viewing, budget=budget,
    )  # fmt: skip


def _deficient(kind: str):
    def factory(
        vocabulary: str | Vocabulary = "paper9", *, severity: float = 1.0, lapse: float = 0.0,
        noise: float = 0.0, adaptation_degree: float | None = ADAPTATION_DEGREE,
        viewing: ViewingConditions | None = None, budget: int | None = None,
    ) -> SimulatedPerson:  # fmt: skip
        return SimulatedPerson(
            vocabulary, lapse=lapse, noise=noise, deficiency=kind, severity=severity,
            adaptation_degree=adaptation_degree, viewing=viewing, budget=budget,
        )  # fmt: skip

    return factory


def _screen(
    vocabulary: str | Vocabulary = "paper9", *, lapse: float = 0.0, noise: float = 0.0,
    deficiency: str | None = None, severity: float = 1.0, budget: int | None = None,
) -> ScreenPerson:  # fmt: skip
    """A person naming the object's pixels on the robot's screen (pass ``pixels`` to ask)."""
    return ScreenPerson(
        vocabulary, lapse=lapse, noise=noise, deficiency=deficiency, severity=severity,
        budget=budget,
    )  # fmt: skip


def _terminal(
    vocabulary: str | Vocabulary = "paper9", *, stream: TextIO | None = None,
    out: TextIO | None = None, image_dir: str | None = None, budget: int | None = None,
) -> TerminalPerson:  # fmt: skip
    """A real person typing names in the terminal; unknown words are refused and re-asked."""
    return TerminalPerson(vocabulary, stream=stream, out=out, image_dir=image_dir, budget=budget)


ORACLES.add("noiseless", _noiseless)
ORACLES.add("perfect", _perfect)
ORACLES.add("population", _population)
ORACLES.add("screen", _screen)
ORACLES.add("terminal", _terminal)
ORACLES.add("fitted", fitted_person)
for _kind, _what in [
    ("protan", "red-weak (protanomaly, Machado 2009)"),
    ("deutan", "green-weak (deuteranomaly, Machado 2009)"),
    ("tritan", "blue-weak (tritanomaly, Machado 2009)"),
]:
    ORACLES.add(_kind, _deficient(_kind), doc=f"A {_what} person; severity 1 is dichromacy.")


def register_oracle(name: str, entry, *, doc: str | None = None, override: bool = False) -> None:
    """Make a person of your own (an :class:`~colourgym.oracle.Oracle`) available by name.

    Parameters
    ----------
    name
        Its name (letters, digits and ``-_.``), for suites, ``--oracles`` and the envs.
    entry
        An :class:`~colourgym.oracle.Oracle` subclass, a function that builds one from keyword
        options, or a ``"module:attr"`` string naming either, imported when first built
        (also in the bench's worker processes).
    doc
        One line for ``colourgym list``.
    override
        Replace an oracle of the same name.
    """
    ORACLES.register(name, entry, doc=doc, override=override)


def make_oracle(name: str, **options: Any) -> Oracle:
    """Build a registered oracle; unknown names and options fail listing the valid ones."""
    return ORACLES.make(name, **options)


def list_oracles() -> list[str]:
    """Names of the registered oracles."""
    return ORACLES.names()

"""Simulated people who name surfaces from the XKCD survey, with colour constancy."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import asdict, dataclass

import numpy as np

from colourgym.names._model import naming_tree, soft_naming
from colourgym.names._vocabulary import BASIC_TERMS, Vocabulary
from colourgym.names._xkcd import xkcd_naming_data
from colourgym.optics._human import (
    ADAPTATION_DEGREE,
    ADAPTATION_TRANSFORMS,
    PERSON_TRANSFORM,
    SURFACE_WEIGHT,
    adapted_lab,
    adapted_xyz,
    adapting_white,
    lab_of_adapted,
)
from colourgym.oracle._answer import Answer, Oracle, resolve_object
from colourgym.oracle._perception import (
    ViewingConditions,
    check_deficiency,
    effective_reflectance,
    emitter_reflectance,
    perceive_pixels,
    perceive_surfaces,
    simulate_deficiency,
)
from colourgym.scene._batch import SceneBatch
from colourgym.scene._scene import Scene, SceneObject
from colourgym.utils._errors import ColourGymError

#: Spoken form of an abstention.
NOT_SURE = "not sure"

#: Answers over which fatigue builds up (its time constant).
FATIGUE_ANSWERS = 100.0


@dataclass(frozen=True)
class Persona:
    """How one simulated person differs from the survey's average namer.

    Attributes
    ----------
    lapse
        Probability of a random name (a slip of attention or of the keyboard), in [0, 1).
    noise
        Standard deviation, CIELAB units, of the noise added to the percept at each answer:
        near a boundary it flips the name, near a prototype it does not.
    centre_shift
        Per basic term (in :data:`~colourgym.names.BASIC_TERMS` order), a CIELAB offset of
        all that term's samples: where this person puts the category. Empty for none.
    modifier_rate
        How often the person qualifies a name ("light blue", "dark green", "reddish").
    compound_rate
        How often the person answers with a compound ("blue-green") when a second term is
        plausible.
    abstain_margin
        The person says "not sure" when the top name's probability beats the runner-up's by
        less than this.
    fatigue
        Relative rise of ``noise`` with answers given: after ``n`` answers the noise is
        ``noise * (1 + fatigue * (1 - exp(-n / 100)))``, most of the rise in the first few
        hundred answers.
    response_time
        Median seconds per answer, near a prototype; boundary colours take up to twice as
        long.
    deficiency
        ``None``, ``"protan"``, ``"deutan"`` or ``"tritan"`` (Machado 2009).
    severity
        Severity of the deficiency in [0, 1] (1 is dichromacy).
    """

    lapse: float = 0.02
    noise: float = 0.0
    centre_shift: tuple[tuple[float, float, float], ...] = ()
    modifier_rate: float = 0.0
    compound_rate: float = 0.0
    abstain_margin: float = 0.0
    fatigue: float = 0.0
    response_time: float = 2.0
    deficiency: str | None = None
    severity: float = 1.0

    def __post_init__(self) -> None:
        if not (0.0 <= self.lapse < 1.0):
            raise ColourGymError(f"lapse must be within [0, 1), got {self.lapse}")
        for name in ("modifier_rate", "compound_rate", "abstain_margin"):
            value = getattr(self, name)
            if not (0.0 <= value <= 1.0):
                raise ColourGymError(f"{name} must be within [0, 1], got {value}")
        for name in ("noise", "fatigue", "response_time"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ColourGymError(f"{name} must be finite and >= 0, got {value}")
        shift = tuple(tuple(float(x) for x in row) for row in self.centre_shift)
        if shift and (len(shift) != len(BASIC_TERMS) or any(len(r) != 3 for r in shift)):
            raise ColourGymError(
                f"centre_shift needs one (L, a, b) offset per basic term "
                f"({len(BASIC_TERMS)}: {', '.join(BASIC_TERMS)}), or none"
            )
        object.__setattr__(self, "centre_shift", shift)
        check_deficiency(self.deficiency, self.severity)

    @property
    def plain(self) -> bool:
        """Whether only lapses set this person apart from the survey's average namer."""
        return (
            self.noise == 0 and not any(any(r) for r in self.centre_shift)
            and self.modifier_rate == 0 and self.compound_rate == 0
            and self.abstain_margin == 0 and self.deficiency is None
        )  # fmt: skip


def _seconds(median, margin, z):
    """Response time: ``median`` near a prototype, twice it at a boundary, log-normal spread."""
    if np.ndim(z) == 0:
        return median * math.exp(0.3 * z) * (2.0 - margin)
    return median * np.exp(0.3 * np.asarray(z)) * (2.0 - np.asarray(margin))


def face_ratio(face: np.ndarray, white: np.ndarray) -> np.ndarray:
    """What turns a face's reflectance under its own light into one under the adapting white.

    The face keeps its chromaticity in its own light and its lightness relative to that
    light (people judge a paint's lightness well in sun and in shade alike); only the
    chromatic adaptation is to ``white``. Rows of ``(n, 81)`` spectra.
    """
    from colourgym.scene._spectral import observer_cmfs

    ybar = observer_cmfs()[:, 1]
    level = (white @ ybar) / np.maximum(face @ ybar, 1e-12)
    return face / np.maximum(white, 1e-12) * level[:, None]


def face_light(
    cos: np.ndarray,
    sun_irradiance: np.ndarray,
    sun_spd: np.ndarray,
    sky_irradiance: np.ndarray,
    sky_spd: np.ndarray,
    water_irradiance: np.ndarray,
    water_spd: np.ndarray,
    sky_on_face: np.ndarray | None = None,
) -> np.ndarray:
    """Spectral irradiance on vertical faces turned to a person on the water, ``(n, 81)``.

    The sun by ``cos``, the cosine of its angle to the face (0 on a face turned from it),
    the sky and half the light the water sends up. Every argument has one row per face.
    ``sky_on_face`` ``(n, 81)`` is the sky's irradiance on each face (the dome's at its
    normal, :meth:`~colourgym.scene._skydome.SkyDomes.irradiance`); ``None``: half the
    sky, the uniform sky's on a vertical face.
    """
    if sky_on_face is None:
        sky_on_face = 0.5 * np.asarray(sky_irradiance)[:, None] * sky_spd
    return (
        (np.asarray(sun_irradiance) * np.asarray(cos))[:, None] * sun_spd
        + sky_on_face
        + 0.5 * np.asarray(water_irradiance)[:, None] * water_spd
    )


class SimulatedPerson(Oracle):
    """A person who looks at an object's surface in the scene and says its colour name.

    The person sees the surface's reflectance under the scene's light, adapts to that light
    (colour constancy: a chromatic adaptation transform at a degree of adaptation, fixed or
    from the viewing conditions), sees through their colour-vision deficiency if any, and
    names the percept with the XKCD survey's centroids (shifted by their own category
    centres) through a soft nearest-neighbour vote in CIELAB. :meth:`ask` adds the person's
    habits: percept noise that rises with fatigue, lapses, "not sure" near boundaries,
    modified and compound names, and a response time.

    Parameters
    ----------
    vocabulary
        The names the person answers with (a registered name, a Vocabulary or a mapping of
        classes to words); every basic term must fall in one of its classes.
    lapse
        Probability of a random answer, in [0, 1).
    adaptation_degree
        Degree of chromatic adaptation, 1 for full colour constancy, 0 for none
        (:data:`~colourgym.optics.ADAPTATION_DEGREE`, 0.9 by default: constancy indices
        within the 0.7-0.9 of natural scenes, Foster 2011); ``None`` takes it from
        ``viewing`` and the scene's light (CIECAM02's formula, about 1 by day).
    transform
        Chromatic adaptation transform, one of ``ADAPTATION_TRANSFORMS``
        (:data:`~colourgym.optics.PERSON_TRANSFORM`, Bradford, by default).
    k, kernel
        Neighbours and kernel width (CIELAB units) of the naming vote.
    noise, centre_shift, modifier_rate, compound_rate, abstain_margin, fatigue, response_time
        The persona's traits; see :class:`Persona`.
    deficiency, severity
        Colour-vision deficiency and its severity; see :class:`Persona`.
    viewing
        Viewing conditions for ``adaptation_degree=None``; outdoors by day if not given.
    surface_weight
        Outdoors, the person's adapting white is the light on the surface they look at
        (a face turned towards them: the sun by its angle, the sky dome at its normal,
        half the water)
        mixed with the scene's light (on a horizontal surface) by this weight, 0-1, each
        light by its chromaticity, not its irradiance
        (:func:`~colourgym.optics.adapting_white`; :data:`~colourgym.optics.SURFACE_WEIGHT`,
        0.95 by default: constancy follows a surface's local surround almost entirely, Kraft
        and Brainard 1999, Delahunt and Brainard 2004, so a face in shadow or turned from the
        sun is not seen blue). The surface is seen in its own light, keeping its lightness
        there. Indoors (scenes without light from the water) the person adapts to the
        room's light.
    budget
        Most questions answered; ``None`` for no limit.
    """

    def __init__(
        self,
        vocabulary: str | Vocabulary = "paper9",
        *,
        lapse: float = 0.02,
        adaptation_degree: float | None = ADAPTATION_DEGREE,
        transform: str = PERSON_TRANSFORM,
        k: int = 12,
        kernel: float = 6.0,
        noise: float = 0.0,
        centre_shift: tuple[tuple[float, float, float], ...] = (),
        modifier_rate: float = 0.0,
        compound_rate: float = 0.0,
        abstain_margin: float = 0.0,
        fatigue: float = 0.0,
        response_time: float = 2.0,
        deficiency: str | None = None,
        severity: float = 1.0,
        viewing: ViewingConditions | None = None,
        surface_weight: float = SURFACE_WEIGHT,
        budget: int | None = None,
    ) -> None:
        super().__init__(vocabulary, budget=budget)
        if not (0.0 <= surface_weight <= 1.0):
            raise ColourGymError(f"surface_weight must be within [0, 1], got {surface_weight}")
        self.surface_weight = float(surface_weight)
        self.persona = Persona(
            lapse=lapse, noise=noise, centre_shift=centre_shift, modifier_rate=modifier_rate,
            compound_rate=compound_rate, abstain_margin=abstain_margin, fatigue=fatigue,
            response_time=response_time, deficiency=deficiency, severity=severity,
        )  # fmt: skip
        if adaptation_degree is not None and not (0.0 <= adaptation_degree <= 1.0):
            raise ColourGymError(
                f"adaptation_degree must be within [0, 1] or None, got {adaptation_degree}"
            )
        if transform not in ADAPTATION_TRANSFORMS:
            raise ColourGymError(
                f"unknown transform {transform!r}; valid: {', '.join(ADAPTATION_TRANSFORMS)}"
            )
        if k < 1 or kernel <= 0:
            raise ColourGymError(f"k must be >= 1 and kernel > 0, got k={k}, kernel={kernel}")
        if viewing is not None and not isinstance(viewing, ViewingConditions):
            raise ColourGymError(
                f"viewing must be a ViewingConditions, got {type(viewing).__name__}"
            )
        classes = self.vocabulary.basic_term_classes()
        missing = [t for t in BASIC_TERMS if t not in classes]
        if missing:
            raise ColourGymError(
                f"vocabulary {self.vocabulary.name!r} has no class for the basic term(s) "
                f"{', '.join(missing)}; give each one of: {', '.join(self.vocabulary.terms)}"
            )
        self.lapse = float(lapse)
        self.adaptation_degree = None if adaptation_degree is None else float(adaptation_degree)
        self.transform = transform
        self.k = int(k)
        self.kernel = float(kernel)
        self.viewing = viewing or ViewingConditions()
        data = xkcd_naming_data()
        basic = np.array([BASIC_TERMS.index(t) for t in data.terms])
        lab = data.lab
        if self.persona.centre_shift:
            lab = lab + np.asarray(self.persona.centre_shift)[basic]
        self._sample_lab = lab
        self._tree = naming_tree(lab)
        self._sample_basic = basic
        self._sample_labels = np.array([self.vocabulary.index(t) for t in data.terms])
        self._class_of_basic = np.array([self.vocabulary.index(t) for t in BASIC_TERMS])

    @classmethod
    def from_persona(
        cls, persona: Persona, vocabulary: str | Vocabulary = "paper9", **options
    ) -> SimulatedPerson:
        """A simulated person with the traits of ``persona`` and other ``options``."""
        return cls(vocabulary, **asdict(persona), **options)

    # -- perception -------------------------------------------------------------------------

    def degree(self, spd: np.ndarray) -> float | np.ndarray:
        """The degree of adaptation the person reaches under the light ``spd``."""
        if self.adaptation_degree is not None:
            return self.adaptation_degree
        return self.viewing.degree(spd)

    def perceive(self, reflectance: np.ndarray, spd: np.ndarray) -> np.ndarray:
        """CIELAB (D65) of surfaces as the person sees them under ``spd``, shape ``(n, 3)``."""
        refl = np.atleast_2d(np.asarray(reflectance, dtype=float))
        p = self.persona
        degree = self.degree(spd)
        if p.deficiency is None:
            return adapted_lab(refl, spd, degree=degree, transform=self.transform)
        return perceive_surfaces(
            refl, spd, degree=degree, transform=self.transform,
            deficiency=p.deficiency, severity=p.severity,
        )  # fmt: skip

    def percept(self, scene: Scene, objects: list[SceneObject] | None = None) -> np.ndarray:
        """CIELAB of the named surfaces as the person sees them, shape ``(n, 3)``."""
        objects = list(scene.objects) if objects is None else objects
        if any(light.kind == "water" for light in scene.lights):
            # The objects asked about (perhaps not the scene's own) as a scene of their own.
            asked = tuple(dataclasses.replace(o, index=i) for i, o in enumerate(objects))
            batch = SceneBatch.from_scenes([dataclasses.replace(scene, objects=asked)])
            return SimulatedPerson.batch_percepts(self, batch)
        light = scene.illuminant()
        refl = np.stack([effective_reflectance(o.named_part, light) for o in objects])
        return self.perceive(refl, light)

    @staticmethod
    def face_normals(batch: SceneBatch, objects: np.ndarray) -> np.ndarray:
        """``(n, 2)`` the horizontal unit normal of each object's face the person looks at.

        The face is vertical and turned to the viewer (the camera).
        """
        scene_of = batch.scene_of_object[objects]
        pose = batch.part_pose[batch.object_part[objects]]
        towards = batch.camera[scene_of, 0:2] - pose[:, 10:12]
        return towards / np.maximum(np.linalg.norm(towards, axis=1, keepdims=True), 1e-9)

    def face_sun_cosine(self, batch: SceneBatch, objects: np.ndarray) -> np.ndarray:
        """``(n,)`` the cosine of the sun's angle to each face (0 on a face turned from it)."""
        sun = batch.sun_direction[batch.scene_of_object[objects]]
        return np.clip(-(sun[:, 0:2] * self.face_normals(batch, objects)).sum(axis=1), 0.0, None)

    def seen_light(self, batch: SceneBatch, objects: np.ndarray) -> tuple[np.ndarray, ...]:
        """The light on each object's face and the white the person adapts to, ``(n, 81)`` each.

        Outdoors the face is vertical, turned to the viewer (the camera): it gets the sun by
        the cosine of its angle, the sky dome's irradiance at its normal (half a uniform
        sky's, as the camera's faces get) and half the water (:func:`face_light`); the
        adapting white mixes its chromaticity with the scene's light on a horizontal surface
        by :attr:`surface_weight` (:func:`~colourgym.optics.adapting_white`). Indoors both
        are the room's light.
        """
        # SceneBatch.__post_init__ fills the fields given as None.
        assert batch.water_irradiance is not None and batch.water_spd is not None
        assert batch.sky_dome is not None
        scene_of = batch.scene_of_object[objects]
        ambient = batch.illuminant[scene_of]
        outdoor = batch.water_irradiance[scene_of] > 0
        if not outdoor.any():
            return ambient, ambient
        dome = batch.sky_dome.take(scene_of)
        sky_on_face = 0.5 * batch.sky_irradiance[scene_of][:, None] * batch.sky_spd[scene_of]
        if dome.domed.any():
            normals = np.zeros((len(objects), 1, 3))
            normals[:, 0, :2] = self.face_normals(batch, objects)
            # At most a few thousandths negative in the ultraviolet of a warm low sky (the
            # harmonics of the daylight basis' weights), where a light has none.
            on_dome = np.maximum(dome.irradiance(normals)[:, 0], 0.0)
            sky_on_face = np.where(dome.domed[:, None], on_dome, sky_on_face)
        face = face_light(
            self.face_sun_cosine(batch, objects), batch.sun_irradiance[scene_of],
            batch.sun_spd[scene_of], batch.sky_irradiance[scene_of], batch.sky_spd[scene_of],
            batch.water_irradiance[scene_of], batch.water_spd[scene_of], sky_on_face,
        )  # fmt: skip
        face = np.where(outdoor[:, None], face, ambient)
        white = adapting_white(face, ambient, self.surface_weight)
        return face, np.where(outdoor[:, None], white, ambient)

    def percepts(self, views: list[tuple[Scene, list[SceneObject]]]) -> list[np.ndarray]:
        """:meth:`percept` of the objects of many scenes, one ``(n, 3)`` array per scene.

        The same numbers as one :meth:`percept` per scene, computed for all scenes at once
        (:meth:`batch_percepts`).
        """
        if not views:
            return []
        batch = SceneBatch.from_scenes([scene for scene, _ in views])
        firsts = batch.offsets[:-1].tolist()
        index = np.array(
            [first + o.index for first, (_, objects) in zip(firsts, views, strict=True)
             for o in objects], dtype=np.int64,
        )  # fmt: skip
        lab = self.batch_percepts(batch, index)
        return np.split(lab, np.cumsum([len(objects) for _, objects in views])[:-1])

    def batch_percepts(
        self,
        batch: SceneBatch,
        objects: np.ndarray | None = None,
        *,
        reflectance: np.ndarray | None = None,
    ) -> np.ndarray:
        """CIELAB of objects of a :class:`~colourgym.scene.SceneBatch` as the person sees them.

        Parameters
        ----------
        batch
            The scenes.
        objects
            Indices of objects over the batch (all of them if not given).
        reflectance
            See these surfaces on the objects' faces instead of their own
            (:meth:`seen_xyz`).

        Returns
        -------
        numpy.ndarray
            Shape ``(len(objects), 3)``: :meth:`percept` of each object in its scene.
        """
        if objects is None:
            objects = np.arange(int(batch.offsets[-1]))
        objects = np.asarray(objects, dtype=np.int64)
        if type(self).percept is not SimulatedPerson.percept:  # a person who sees otherwise
            if reflectance is not None:
                raise ColourGymError(f"{type(self).__name__} does not look at surfaces")
            scenes = batch.scene_of_object[objects]
            out = np.empty((len(objects), 3))
            for s in np.unique(scenes):
                rows = np.flatnonzero(scenes == s)
                scene = batch.scene(int(s))
                local = objects[rows] - batch.offsets[s]
                out[rows] = self.percept(scene, [scene.objects[int(i)] for i in local])
            return out
        xyz = self.seen_xyz(batch, objects, reflectance)
        p = self.persona
        if p.deficiency is not None:
            xyz = simulate_deficiency(xyz, p.deficiency, p.severity)
        return lab_of_adapted(xyz).reshape(-1, 3)

    def seen_xyz(
        self,
        batch: SceneBatch,
        objects: np.ndarray | None = None,
        reflectance: np.ndarray | None = None,
    ) -> np.ndarray:
        """XYZ (D65-referred, white Y = 1) of objects' surfaces as the person, adapted, sees them.

        What :meth:`batch_percepts` names, before a colour-vision deficiency: each surface seen
        in the light on its face (:meth:`seen_light`), keeping its lightness there, adapted
        from the white the person adapts to towards D65 at the person's degree. An emitter
        (an LED panel) is judged against the scene's light.

        Parameters
        ----------
        batch
            The scenes.
        objects
            Indices of objects over the batch (all of them if not given).
        reflectance
            Put these surfaces on the objects' faces instead of their own: ``(81,)`` for one
            on every face, or one row per object. Emitters then count as surfaces.
        """
        if objects is None:
            objects = np.arange(int(batch.offsets[-1]))
        objects = np.asarray(objects, dtype=np.int64)
        scene_of = batch.scene_of_object[objects]
        face, light = self.seen_light(batch, objects)
        part = batch.object_part[objects]
        if reflectance is None:
            refl = batch.part_reflectance[part]
            emits = batch.part_emits[part]
        else:
            refl = np.broadcast_to(np.asarray(reflectance, dtype=float), face.shape)
            emits = np.zeros(len(objects), dtype=bool)
        if face is not light:
            refl = refl * face_ratio(face, light)
        if emits.any():
            # A light (an LED panel) is not lit by the sun: it is judged against the scene's
            # light.
            ambient = batch.illuminant[scene_of]
            light = light.copy()
            light[emits] = ambient[emits]
            refl = refl.copy()
            refl[emits] = emitter_reflectance(batch.part_emission[part[emits]], light[emits])
        if self.adaptation_degree is not None:
            degree = np.full(len(objects), self.adaptation_degree)
        else:
            degree = np.asarray(self.viewing.degree(batch.illuminant))[scene_of]
        return adapted_xyz(refl, light, degree=degree, transform=self.transform).reshape(-1, 3)

    # -- naming -----------------------------------------------------------------------------

    def name_probabilities(self, lab: np.ndarray) -> np.ndarray:
        """Probability of each vocabulary term for percepts ``lab``, shape ``(n, terms)``."""
        return soft_naming(
            lab, self._sample_lab, self._sample_labels, len(self.vocabulary),
            k=self.k, kernel=self.kernel, tree=self._tree,
        )  # fmt: skip

    def basic_probabilities(self, lab: np.ndarray) -> np.ndarray:
        """Probability of each basic term for percepts ``lab``, shape ``(n, 11)``."""
        return soft_naming(
            lab, self._sample_lab, self._sample_basic, len(BASIC_TERMS),
            k=self.k, kernel=self.kernel, tree=self._tree,
        )  # fmt: skip

    def names_of(self, lab: np.ndarray) -> list[str]:
        """The names the person gives percepts ``lab`` without slips or noise."""
        proba = self.name_probabilities(lab)
        return [self.vocabulary.terms[i] for i in proba.argmax(axis=1)]

    def true_names(self, scene: Scene, objects: list[SceneObject] | None = None) -> list[str]:
        """The names the person gives without slips: the most likely term for each object."""
        return self.names_of(self.percept(scene, objects))

    def _respond(self, lab: np.ndarray, rng: np.random.Generator, question: int):
        """What the person says about percept ``lab``: (text, response time, best class)."""
        p = self.persona
        n = len(self.vocabulary)
        sigma = p.noise * (1.0 + p.fatigue * -math.expm1(-(question - 1) / FATIGUE_ANSWERS))
        jitter = rng.standard_normal(3)
        u = rng.random(3)
        slip_term = int(rng.integers(n))
        rt_z = float(rng.standard_normal())
        lab = np.asarray(lab, dtype=float) + sigma * jitter
        pb = self.basic_probabilities(lab[None, :])[0]
        pv = np.zeros(n)
        np.add.at(pv, self._class_of_basic, pb)
        order = np.argsort(-pv, kind="stable")
        best = int(order[0])
        margin = float(pv[best] - (pv[order[1]] if n > 1 else 0.0))
        rt = _seconds(p.response_time, margin, rt_z)
        if u[0] < p.lapse:
            return self.vocabulary.terms[slip_term], rt, best
        if margin < p.abstain_margin:
            return NOT_SURE, rt * 1.2, best
        in_class = np.flatnonzero(self._class_of_basic == best)
        word_i = int(in_class[np.argmax(pb[in_class])])
        word = BASIC_TERMS[word_i]
        text = word
        others = np.argsort(-pb, kind="stable")
        second = next(int(i) for i in others if i != word_i)
        if u[1] < p.compound_rate and pb[second] > 0.15:
            text = f"{BASIC_TERMS[second]}-{word}"
        elif u[2] < p.modifier_rate:
            if lab[0] > 70:
                text = f"light {word}"
            elif lab[0] < 35:
                text = f"dark {word}"
            else:
                text = f"{word}ish"
        if self.vocabulary.read(text).index != best:
            text = word
        return text, rt, best

    def response_times(self, lab: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """Seconds the person takes to name percepts ``lab`` (CIELAB, shape ``(n, 3)``).

        The persona's median ``response_time`` near a prototype, up to twice that where the
        top two names are equally likely, with a log-normal spread (one standard normal draw
        per percept from ``rng``), as in :meth:`ask`. Draw them from a stream of their own
        (``timing``) so that timing answers never changes what is answered.
        """
        lab = np.atleast_2d(np.asarray(lab, dtype=float))
        pb = self.basic_probabilities(lab)
        pv = np.zeros((len(lab), len(self.vocabulary)))
        for basic, cls in enumerate(self._class_of_basic):
            pv[:, cls] += pb[:, basic]
        top = np.sort(pv, axis=1)
        margin = top[:, -1] - (top[:, -2] if pv.shape[1] > 1 else 0.0)
        z = rng.standard_normal(len(lab))
        return _seconds(self.persona.response_time, margin, z)

    def respond(self, lab: np.ndarray, rng: np.random.Generator) -> Answer:
        """Answer one question about a percept ``lab`` (CIELAB, shape ``(3,)``); counted."""
        question = self._next_question()
        text, rt, _ = self._respond(lab, rng, question)
        return self._record(text, rt, question)

    def ask(
        self,
        scene: Scene | None = None,
        obj: SceneObject | int | None = None,
        rng: np.random.Generator | None = None,
        *,
        pixels: np.ndarray | None = None,
    ) -> Answer:
        """Ask what colour one object in the scene is; see :meth:`Oracle.ask`."""
        target = resolve_object(scene, obj)
        assert scene is not None  # resolve_object refuses a missing scene
        if rng is None:
            raise ColourGymError("a simulated person needs the oracle stream: pass rng")
        return self.respond(self.percept(scene, [target])[0], rng)

    def answer(
        self, scene: Scene, objects: list[SceneObject] | None, rng: np.random.Generator
    ) -> list[str]:
        """What the person answers about each object, as vocabulary terms (counted).

        A forced choice: an abstention is replaced by the person's best guess.
        """
        objects = list(scene.objects) if objects is None else objects
        return self.answer_percepts(self.percept(scene, objects), rng)

    def answer_percepts(
        self, lab: np.ndarray, rng: np.random.Generator, *, names: list[str] | None = None
    ) -> list[str]:
        """:meth:`answer` for objects whose percepts (:meth:`percept`) are known already.

        ``names``, if given, are :meth:`names_of` ``lab``, known already as well.
        """
        lab = np.atleast_2d(lab)
        if self.persona.plain and self.persona.fatigue == 0:
            self._next_question(len(lab))
            if names is None:
                names = self.names_of(lab)
            elif len(names) != len(lab):
                raise ColourGymError(f"{len(names)} names for {len(lab)} percepts")
            slips = rng.random(len(names)) < self.lapse
            random_terms = rng.integers(len(self.vocabulary), size=len(names))
            return [
                self.vocabulary.terms[r] if s else n
                for n, s, r in zip(names, slips, random_terms, strict=True)
            ]
        first = self._next_question(len(lab))
        out = []
        for i, one in enumerate(lab):
            text, _, best = self._respond(one, rng, first + i)
            term = self.vocabulary.read(text).term
            out.append(term if term is not None else self.vocabulary.terms[best])
        return out


class ScreenPerson(SimulatedPerson):
    """A person who names what the robot's screen shows, as when labelling recorded images.

    They look at the object's pixels (encoded sRGB), adapted to the screen's white, not at
    the scene; so they see the camera's colour cast. Pass the pixels to :meth:`ask`.
    """

    def __init__(
        self,
        vocabulary: str | Vocabulary = "paper9",
        *,
        lapse: float = 0.02,
        k: int = 12,
        kernel: float = 6.0,
        noise: float = 0.0,
        modifier_rate: float = 0.0,
        compound_rate: float = 0.0,
        abstain_margin: float = 0.0,
        fatigue: float = 0.0,
        response_time: float = 2.0,
        deficiency: str | None = None,
        severity: float = 1.0,
        budget: int | None = None,
    ) -> None:
        super().__init__(
            vocabulary, lapse=lapse, k=k, kernel=kernel, noise=noise,
            modifier_rate=modifier_rate, compound_rate=compound_rate,
            abstain_margin=abstain_margin, fatigue=fatigue, response_time=response_time,
            deficiency=deficiency, severity=severity, budget=budget,
        )  # fmt: skip

    def pixel_percept(self, pixels: np.ndarray | list[np.ndarray]) -> np.ndarray:
        """CIELAB of objects shown on the screen: one pixel array per object, shape (n, 3)."""
        groups = pixels if isinstance(pixels, list | tuple) else [pixels]
        p = self.persona
        return np.stack(
            [perceive_pixels(g, deficiency=p.deficiency, severity=p.severity) for g in groups]
        )

    def names_of_pixels(self, pixels: np.ndarray | list[np.ndarray]) -> list[str]:
        """The names the person gives the displayed objects without slips or noise."""
        return self.names_of(self.pixel_percept(pixels))

    def percept(self, scene: Scene, objects: list[SceneObject] | None = None) -> np.ndarray:
        """Refused: this person sees the screen; use :meth:`pixel_percept`."""
        raise ColourGymError(
            "the 'screen' person names displayed pixels, not the scene: "
            "call ask(pixels=...) or names_of_pixels(...)"
        )

    def ask(
        self,
        scene: Scene | None = None,
        obj: SceneObject | int | None = None,
        rng: np.random.Generator | None = None,
        *,
        pixels: np.ndarray | None = None,
    ) -> Answer:
        """Ask what colour the object shown by ``pixels`` is; the scene is not looked at."""
        if pixels is None:
            raise ColourGymError("the 'screen' person needs the object's pixels: pass pixels=")
        if rng is None:
            raise ColourGymError("a simulated person needs the oracle stream: pass rng")
        return self.respond(self.pixel_percept(pixels)[0], rng)

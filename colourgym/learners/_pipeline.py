"""The feature pipeline: an object's colour, corrected by the frame's light, in a colour space.

A pipeline is named ``"<constancy>+<space>"`` (either part alone is fine), and
``+light`` after them gives the learner the estimate itself as well: ``"rgb"`` is the seed
paper's mean sRGB as the camera encodes it; ``"grey-world+lab"`` divides the frame's light,
estimated by grey world, out of each object's mean colour (von Kries on the camera's linear
channels) and gives the learner CIELAB; ``"shades-of-grey"`` is the corrected sRGB;
``"learned+lab"`` estimates the light by colourgym's learned estimator
(:func:`~colourgym.learners.learned_illuminant`, fitted on simulated frames of known light),
which needs the frame's pixels as every estimator but grey world does;
``"grey-world+lab+light"`` is the CIELAB of the corrected colour beside the CIELAB of the
light's own colour (:meth:`FeaturePipeline.light_colour`: a white under the light, its
brightest channel full), so a learner can learn what the correction leaves (a person's
names drift with the light, and an estimate is off in its own way at sunset) in the units
of the colours themselves. ``+sun`` gives it the sun's position as well
(:meth:`~colourgym.scene.Scene.sun_position`: its elevation, and its azimuth from the
camera's heading, which a boat knows from its clock, GPS and compass): ``"lab+sun"`` is the
CIELAB of the camera's colour beside the sun's position, in units of :data:`SUN_UNITS_DEG`
(:func:`sun_columns`), so a k-NN pre-trained over the day takes its neighbours from frames
lit as this one is (a low sun behind the camera or ahead of it), whose colours mean what
this frame's do.

The correction acts on an object's mean colour (0-255 sRGB), as the learners see it:
decoded to linear RGB, divided channel by channel by the light (green = 1, so a white
surface under the light becomes white and the brightness stays that of the green channel),
clipped to 0-1 and encoded again. For a pixel the same map is one table of 256 codes per
channel (:meth:`FeaturePipeline.channel_table`), so a frame is corrected at frame rate and
its pixels meet the same lookup table as the samples. The colour space is a stateless
scikit-learn transformer (:func:`~colourgym.learners.make_feature`) put before the learner
(:meth:`FeaturePipeline.estimator`), so a model's estimator takes corrected sRGB in 0-255
whatever its space.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from colourgym.learners._illuminant import CONSTANCY, LEARNED, LearnedIlluminant
from colourgym.utils._errors import ColourGymError, require

#: Colour spaces a pipeline may give its learner (registered feature transforms that take
#: sRGB in 0-255 and need no options).
SPACES = ("rgb", "rg", "hsv", "lab", "cam16-ucs")
#: The part of a pipeline's name that gives the learner the estimated light as well.
LIGHT = "light"
#: The part of a pipeline's name that gives the learner the sun's position as well.
SUN = "sun"
#: Degrees of the sun's elevation, and of its azimuth (on a circle of radius 180 / (pi *
#: 15)), that count as one unit beside the colour's (:func:`sun_columns`): k-NN over a day's
#: pre-training on CIELAB with these took its neighbours from suns within a few degrees of
#: height, the colours staying what decides (BENCHMARKS.md, "The sun's position").
SUN_UNITS_DEG = (2.0, 15.0)
#: How the estimated light is divided out.
ADAPTATION = "von-kries"
#: Estimators the patch sampler can give without drawing the frame (features mode): grey
#: world, the frame's mean, which is linear in the signal. A higher norm (shades of grey)
#: weighs the brightest pixels, which an 8-bit frame clips and the estimator leaves out; its
#: value from the sampler's levels was 2-12 degrees from the image's (median by scenario,
#: measured before the sky dome).
ANALYTIC_ESTIMATORS = ("grey-world",)
#: Estimators features mode gives: grey world, and the learned estimator of the thumbnail
#: the patch sampler draws of the scene (``learned_illuminant("sampler")``, fitted on the
#: thumbnails of the rendered training frames' scenes against those frames' light, so it
#: estimates the light the frame estimator does).
SAMPLER_ESTIMATORS = (*ANALYTIC_ESTIMATORS, LEARNED)


def _encode(linear: np.ndarray) -> np.ndarray:
    colour = require("colour", "colour-science")
    return colour.cctf_encoding(np.clip(linear, 0.0, 1.0), function="sRGB") * 255.0


def _decode(rgb: np.ndarray) -> np.ndarray:
    colour = require("colour", "colour-science")
    return colour.cctf_decoding(np.clip(rgb / 255.0, 0.0, 1.0), function="sRGB")


def check_sun(sun, n: int | None = None) -> np.ndarray:
    """Sun positions as ``(n, 2)`` float64: elevation and azimuth from the heading, degrees."""
    try:
        sun = np.asarray(sun, dtype=np.float64)
    except (TypeError, ValueError):
        raise ColourGymError(
            "the sun's position is its elevation and its azimuth from the camera's heading, "
            f"two numbers in degrees; got {sun!r}"
        ) from None
    if sun.ndim == 1:
        sun = sun[None]
    if sun.ndim != 2 or sun.shape[1] != 2:
        raise ColourGymError(
            "the sun's position is its elevation and its azimuth from the camera's heading, "
            f"two numbers in degrees; got shape {sun.shape}"
        )
    if not np.all(np.isfinite(sun)) or np.any(np.abs(sun[:, 0]) > 90.0):
        raise ColourGymError("the sun's elevation must be finite, within -90 to 90 degrees, "
                             "and its azimuth finite")  # fmt: skip
    if n is not None and len(sun) not in (1, n):
        raise ColourGymError(f"{len(sun)} sun positions for {n} colours; give one, or one each")
    return sun


def sun_columns(sun) -> np.ndarray:
    """The learner's columns of sun positions ``(n, 2)``: ``(n, 3)``, in :data:`SUN_UNITS_DEG`.

    The elevation over its unit, and the azimuth as a point on a circle whose arc is one
    unit per azimuth unit (so 0 and 360 degrees are one place).
    """
    sun = np.asarray(sun, dtype=np.float64).reshape(-1, 2)
    el_unit, az_unit = SUN_UNITS_DEG
    radius = 180.0 / (np.pi * az_unit)
    az = np.radians(sun[:, 1])
    return np.stack([sun[:, 0] / el_unit, radius * np.cos(az), radius * np.sin(az)], axis=1)


def check_light(light, n: int | None = None) -> np.ndarray:
    """Lights as ``(n, 3)`` positive finite float64 (one ``(3,)`` is broadcast to ``n``)."""
    light = np.asarray(light, dtype=np.float64)
    if light.ndim == 1:
        light = light[None]
    if light.ndim != 2 or light.shape[1] != 3:
        raise ColourGymError(f"a light's colour has three channels, got shape {light.shape}")
    if not np.all(np.isfinite(light)) or np.any(light <= 0):
        raise ColourGymError("a light's colour must be finite and positive in every channel")
    if n is not None and len(light) not in (1, n):
        raise ColourGymError(f"{len(light)} lights for {n} colours; give one, or one each")
    return light


@dataclass(frozen=True)
class FeaturePipeline:
    """What a learner sees of an object: its mean colour, corrected, in a colour space.

    Attributes
    ----------
    constancy
        ``None`` (the camera's colours as they are), or a name in
        :data:`~colourgym.learners.CONSTANCY`: the estimator of the frame's light divided
        out of each object's colour, a classical one
        (:data:`~colourgym.learners.ESTIMATORS`) or ``"learned"``
        (:class:`~colourgym.learners.LearnedIlluminant`, regressed from the frame's
        statistics), which needs the frame's pixels.
    space
        One of :data:`SPACES`.
    light_feature
        Whether the learner also sees the estimated light: its colour
        (:meth:`light_colour`) in the same space, after the object's. Needs a
        :attr:`constancy`, the estimator that gives it.
    illuminant
        With the ``"learned"`` constancy, the fitted estimator; ``None`` for the one
        colourgym ships (:func:`~colourgym.learners.learned_illuminant`). A model file
        holds its own (:class:`~colourgym.deploy.ColourModel`).
    """

    constancy: str | None = None
    space: str = "rgb"
    light_feature: bool = False
    illuminant: LearnedIlluminant | None = field(default=None, compare=False, repr=False)
    sun_feature: bool = False

    def __post_init__(self) -> None:
        if self.constancy is not None and self.constancy not in CONSTANCY:
            raise ColourGymError(
                f"unknown illuminant estimator {self.constancy!r} in a feature pipeline; "
                f"valid: {', '.join(CONSTANCY)}"
            )
        if self.illuminant is not None and self.constancy != LEARNED:
            raise ColourGymError(
                f"a fitted illuminant estimator goes with the {LEARNED!r} constancy, not "
                f"{self.constancy!r}"
            )
        if self.space not in SPACES:
            raise ColourGymError(
                f"unknown colour space {self.space!r} in a feature pipeline; valid: "
                f"{', '.join(SPACES)}"
            )
        if self.light_feature and self.constancy is None:
            raise ColourGymError(
                "the light feature is the frame's estimated light: name its estimator too, "
                f"as in 'grey-world+lab+light' (estimators: {', '.join(CONSTANCY)})"
            )

    @classmethod
    def parse(cls, text: str | FeaturePipeline | None) -> FeaturePipeline:
        """A pipeline from its name: ``"rgb"``, ``"lab"``, ``"grey-world"``, ``"grey-world+lab"``.

        ``None`` is the plain pipeline (mean sRGB as the camera encodes it).
        """
        if isinstance(text, FeaturePipeline):
            return text
        if text is None:
            return cls()
        if not isinstance(text, str) or not text.strip():
            raise ColourGymError(f"a feature pipeline is a name such as 'grey-world+lab', got "
                                 f"{text!r}")  # fmt: skip
        parts = [p.strip() for p in text.split("+")]
        constancy = [p for p in parts if p in CONSTANCY]
        space = [p for p in parts if p in SPACES]
        light = [p for p in parts if p == LIGHT]
        sun = [p for p in parts if p == SUN]
        unknown = [p for p in parts
                   if p not in CONSTANCY and p not in SPACES and p not in (LIGHT, SUN)]  # fmt: skip
        if (unknown or len(constancy) > 1 or len(space) > 1 or len(light) > 1 or len(sun) > 1
                or not parts):  # fmt: skip
            raise ColourGymError(
                f"feature pipeline {text!r}: write ESTIMATOR+SPACE (either alone), then "
                f"+{LIGHT} for the estimate itself as a feature and +{SUN} for the sun's "
                f"position; the estimator one of {', '.join(CONSTANCY)}, the space one of "
                f"{', '.join(SPACES)}"
            )
        return cls(constancy[0] if constancy else None, space[0] if space else "rgb",
                   bool(light), sun_feature=bool(sun))  # fmt: skip

    @property
    def name(self) -> str:
        """The name :meth:`parse` reads back: ``"rgb"``, ``"grey-world+lab"``..."""
        if self.constancy is None:
            name = self.space
        else:
            name = self.constancy if self.space == "rgb" else f"{self.constancy}+{self.space}"
        if self.light_feature:
            name = f"{name}+{LIGHT}"
        return f"{name}+{SUN}" if self.sun_feature else name

    @property
    def n_inputs(self) -> int:
        """Columns the model's estimator takes: the colour's 3, the light's 3, the sun's 2."""
        return 3 + 3 * self.light_feature + 2 * self.sun_feature

    @property
    def contextual(self) -> bool:
        """Whether the learner sees more of the frame than the colour: its light or its sun."""
        return self.light_feature or self.sun_feature

    def colour_columns(self, X: np.ndarray) -> np.ndarray:
        """Of :meth:`inputs` ``(n, n_inputs)``, the columns in 0-255 (all but the sun's two)."""
        return X[:, : self.n_inputs - 2 * self.sun_feature]

    @property
    def plain(self) -> bool:
        """Whether the learner sees the camera's mean sRGB as it is (the seed paper's)."""
        return self.constancy is None and self.space == "rgb" and not self.sun_feature

    def correct(self, rgb, light=None) -> np.ndarray:
        """Mean colours ``(n, 3)`` (0-255 sRGB) with the light divided out, 0-255.

        ``light`` is the frame's estimate, ``(3,)`` or one per colour ``(n, 3)``, in the
        frame's linear RGB (any scale: it is taken relative to green). Without constancy the
        colours come back as they are, and ``light`` may be ``None``.
        """
        rgb = np.asarray(rgb, dtype=np.float64)
        if self.constancy is None:
            return rgb
        if light is None:
            raise ColourGymError(
                f"the feature pipeline {self.name!r} divides the frame's light out: give the "
                f"light estimated by {self.constancy} from the frame"
            )
        flat = rgb.reshape(-1, 3)
        light = check_light(light, len(flat))
        return _encode(_decode(flat) / (light / light[:, 1:2])).reshape(rgb.shape)

    def light_colour(self, light, n: int | None = None) -> np.ndarray:
        """The colour of a white under each light, 0-255 sRGB: ``(n, 3)``.

        The light (linear RGB, any scale) over its brightest channel, encoded: a light's
        chromaticity as a colour the camera could record unclipped, whatever its strength.
        """
        light = check_light(light, n)
        if n is not None and len(light) == 1:
            light = np.repeat(light, n, axis=0)
        return _encode(light / light.max(axis=1, keepdims=True))

    def inputs(self, rgb, light=None, sun=None) -> np.ndarray:
        """What the model's estimator takes: :meth:`correct`, and :meth:`context` beside it.

        ``(n, 3)``, or ``(n, 6)`` with :attr:`light_feature` (the corrected colour, then
        :meth:`light_colour`), all 0-255 sRGB; with :attr:`sun_feature` two columns more,
        ``sun`` (:func:`check_sun`: one position, or one per colour), degrees.
        """
        corrected = self.correct(rgb, light).reshape(-1, 3)
        if not self.contextual:
            return corrected
        return np.hstack([corrected, self.context(light, sun, len(corrected))])

    def context(self, light=None, sun=None, n: int = 1) -> np.ndarray:
        """The columns after the colour's: the light's colour, then the sun's position.

        ``(n, 0)`` for a pipeline that sees only the colour; ``(n, 3)`` with
        :attr:`light_feature` (:meth:`light_colour` of ``light``), two more with
        :attr:`sun_feature` (``sun``: elevation and azimuth from the camera's heading,
        degrees, :func:`check_sun`). ``light`` and ``sun`` are one, or one per colour.
        """
        out = [np.zeros((n, 0))]
        if self.light_feature:
            out.append(self.light_colour(light, n))
        if self.sun_feature:
            if sun is None:
                raise ColourGymError(
                    f"the feature pipeline {self.name!r} sees the sun's position: give its "
                    "elevation and its azimuth from the camera's heading, degrees"
                )
            out.append(np.broadcast_to(check_sun(sun, n), (n, 2)))
        return np.hstack(out)

    def channel_table(self, light) -> np.ndarray:
        """Each 8-bit code's corrected code, per channel: ``(256, 3)`` uint8.

        :meth:`correct` of every code, rounded: what correcting a frame's pixels costs is
        one table lookup each.
        """
        codes = np.repeat(np.arange(256, dtype=np.float64)[:, None], 3, axis=1)
        return np.round(self.correct(codes, check_light(light)[0])).astype(np.uint8)

    def correct_frame(self, image: np.ndarray, light) -> np.ndarray:
        """An 8-bit sRGB frame with the light divided out of every pixel (:meth:`channel_table`)."""
        image = np.asarray(image)
        if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
            raise ColourGymError(
                f"expected an RGB image, (height, width, 3) uint8; got {image.dtype} {image.shape}"
            )
        if self.constancy is None:
            return image
        import cv2

        table = self.channel_table(light)
        return cv2.LUT(np.ascontiguousarray(image), table[:, None, :])

    @property
    def learned(self) -> LearnedIlluminant | None:
        """The fitted estimator of the ``"learned"`` constancy (:attr:`illuminant`), or ``None``."""
        if self.constancy != LEARNED:
            return None
        if self.illuminant is not None:
            return self.illuminant
        from colourgym.learners._illuminant import learned_illuminant

        return learned_illuminant()

    def estimate(self, image: np.ndarray) -> np.ndarray | None:
        """The frame's light by :attr:`constancy`, ``(3,)`` green = 1; ``None`` without one."""
        if self.constancy is None:
            return None
        from colourgym.learners._illuminant import estimate_light

        if self.constancy == LEARNED:
            learned = self.learned
            assert learned is not None  # the learned constancy has one
            return learned.predict([image])[0]
        return estimate_light(image, self.constancy)

    def transformer(self):
        """The colour space's scikit-learn transformer, or ``None`` for sRGB as it is."""
        if self.space == "rgb":
            return None
        from colourgym.learners._spaces import make_feature

        return make_feature(self.space)

    def input_transformer(self):
        """The transformer of :meth:`inputs` into the learner's features, or ``None``.

        :meth:`transformer` on the colour, and with :attr:`light_feature` a copy of it on
        the light's colour beside it (a ``ColumnTransformer`` over the six columns); with
        :attr:`sun_feature` :func:`sun_columns` on the last two.
        """
        space = self.transformer()
        if not self.sun_feature and (space is None or not self.light_feature):
            return space  # sRGB and its light are the learner's inputs as they are
        from sklearn.base import clone
        from sklearn.compose import ColumnTransformer
        from sklearn.preprocessing import FunctionTransformer

        parts = [("colour", space if space is not None else "passthrough", [0, 1, 2])]
        if self.light_feature:
            parts.append((LIGHT, clone(space) if space is not None else "passthrough",
                          [3, 4, 5]))  # fmt: skip
        if self.sun_feature:
            at = self.n_inputs - 2
            parts.append((SUN, FunctionTransformer(sun_columns), [at, at + 1]))
        return ColumnTransformer(parts)

    def estimator(self, learner):
        """``learner`` behind the colour space: a ``Pipeline`` taking :meth:`inputs`, or itself.

        The pipeline's first step puts the colour (and the light's colour, with
        :attr:`light_feature`) in :attr:`space`; its input is sRGB 0-255.
        """
        space = self.input_transformer()
        if space is None:
            return learner
        from sklearn.pipeline import Pipeline

        return Pipeline([(self.space, space), ("learner", learner)])

    def transform(self, rgb, light=None, sun=None) -> np.ndarray:
        """What the learner itself is fitted on: :meth:`inputs`, then the colour space."""
        inputs = self.inputs(rgb, light, sun)
        space = self.input_transformer()
        return inputs if space is None else space.fit_transform(inputs)

    @property
    def _by(self) -> str:
        if self.constancy == LEARNED:
            return "the learned estimator (kernel ridge on the frame's statistics)"
        return str(self.constancy)

    def describe(self) -> dict[str, Any]:
        """The fields a model file records, beside its camera; ``input`` where corrected."""
        out: dict[str, Any] = {"constancy": self.constancy, "space": self.space,
                               "adaptation": ADAPTATION if self.constancy else None}  # fmt: skip
        if self.constancy is not None:
            out["input"] = (
                "mean of the object's pixels, 8-bit sRGB (0-255), R, G, B, with the frame's "
                f"light estimated by {self._by} divided out (von Kries, linear RGB)"
            )
        if self.constancy == LEARNED:
            from colourgym.learners._illuminant import arrays_digest

            est = self.learned
            assert est is not None  # the learned constancy has one
            out["estimator"] = {
                "kind": "kernel ridge on frame statistics (LearnedIlluminant)",
                "frames": int(est.model_.X_fit_.shape[0]),
                "statistics": int(est.n_statistics_),
                "sha256": arrays_digest(est.to_arrays()),
            }
        if self.light_feature:
            out["light_feature"] = True
            out["input"] += (
                "; then the light's colour, R, G, B: a white under the estimated light, its "
                "brightest channel full, 8-bit sRGB"
            )
        if self.sun_feature:
            out["sun_feature"] = True
            out["sun"] = (
                "the last two columns: the sun's elevation and its azimuth from the camera's "
                "heading (counter-clockwise, to the camera's left; 0 with the sun ahead), "
                "degrees; the learner sees them as sun_columns gives them"
            )
        return out

    @classmethod
    def of_features(cls, features) -> FeaturePipeline:
        """The pipeline a model file's ``features`` record (none recorded: the plain one)."""
        features = dict(features or {})
        adaptation = features.get("adaptation")
        if adaptation not in (None, ADAPTATION):
            raise ColourGymError(
                f"the model's features adapt by {adaptation!r}; this version knows {ADAPTATION!r}"
            )
        light = features.get("light_feature", False)
        sun = features.get("sun_feature", False)
        for what, value in (("light_feature", light), ("sun_feature", sun)):
            if not isinstance(value, bool):
                raise ColourGymError(f"the model's {what} must be true or false, got {value!r}")
        return cls(features.get("constancy"), features.get("space", "rgb"), light,
                   sun_feature=sun)  # fmt: skip


def split_pipeline(name: str) -> tuple[str, FeaturePipeline]:
    """A suite's learner entry ``"LEARNER"`` or ``"LEARNER@PIPELINE"``: the learner and pipeline.

    ``"paper-knn"`` is the seed paper's learner on mean sRGB; ``"knn@grey-world+lab"`` is
    k-NN on CIELAB of the colours corrected by grey world.
    """
    if not isinstance(name, str):
        raise ColourGymError(f"a learner is a name, got {name!r}")
    learner, sep, pipeline = name.partition("@")
    if sep and not pipeline.strip():
        raise ColourGymError(f"learner {name!r}: after '@' comes a feature pipeline, "
                             "such as 'grey-world+lab'")  # fmt: skip
    return learner, FeaturePipeline.parse(pipeline) if sep else FeaturePipeline()

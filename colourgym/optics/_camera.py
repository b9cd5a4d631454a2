"""Light to camera signal: raw RGB through the sensor, white balance, correction, sRGB."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from colourgym.scene._spectral import (
    WAVELENGTHS,
    camera_sensitivities,
    daylight_spd,
    observer_cmfs,
)
from colourgym.utils._errors import ColourGymError, require


@dataclass(frozen=True)
class CameraModel:
    """A camera's colour pipeline.

    Attributes
    ----------
    sensor
        Name of spectral sensitivities shipped with colour-science.
    white_balance_cct
        The white-balance preset: the camera is balanced, and its colour correction fitted,
        for daylight of this colour temperature, whatever the scene's light (like a camera set
        to its "daylight" preset). A scene lit differently comes out with a colour cast.
    exposure
        Raw level (green) of a perfect white in the scene's full light; 1 would clip.
    read_noise, shot_noise
        Standard deviations of additive and signal-dependent noise on the raw signal.
    """

    sensor: str = "Nikon 5100 (NPL)"
    white_balance_cct: float = 5500.0
    exposure: float = 0.8
    read_noise: float = 0.002
    shot_noise: float = 0.006

    def __post_init__(self) -> None:
        if not (0.05 <= self.exposure <= 1.0):
            raise ColourGymError(f"exposure must be within [0.05, 1], got {self.exposure}")
        if self.read_noise < 0 or self.shot_noise < 0:
            raise ColourGymError("noise levels must be >= 0")


class CameraPipeline:
    """The numeric pipeline of a :class:`CameraModel`, with its matrices precomputed.

    Raw signals are in units where a perfect white lit by the white-balance preset's daylight at
    irradiance 1 gives a green raw value of 1.
    """

    def __init__(self, model: CameraModel = CameraModel()) -> None:
        self.model = model
        self.sensitivities = camera_sensitivities(model.sensor)
        preset = daylight_spd(model.white_balance_cct)
        white_raw = preset @ self.sensitivities
        self._norm = float(white_raw[1])
        self.white_balance = white_raw[1] / white_raw
        self.preset = preset

    def raw(self, reflectance: np.ndarray, spd: np.ndarray) -> np.ndarray:
        """Raw RGB of surfaces under a light, shape ``(..., 3)``.

        Parameters
        ----------
        reflectance
            Reflectances, shape ``(..., 81)``; pass ones for the light itself.
        spd
            Spectral irradiance of the light, shape ``(81,)``.
        """
        return (np.asarray(reflectance) * spd) @ self.sensitivities / self._norm

    @cached_property
    def correction(self) -> np.ndarray:
        """3x3 matrix from white-balanced raw to linear sRGB, fitted on the ColorChecker.

        Fitted by least squares (Cheung 2004) on the 24 ColorChecker N Ohta reflectances
        under the preset daylight; the targets are their CIE XYZ under that daylight,
        adapted to D65 (Bradford) and converted to linear sRGB.
        """
        colour = require("colour", "colour-science")
        from colourgym.scene._spectral import _on_grid  # the shared resampling helper

        patches = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"]
        refl = np.stack([_on_grid(sd) for sd in patches.values()])
        cmfs = observer_cmfs()
        xyz = (refl * self.preset) @ cmfs / float(self.preset @ cmfs[:, 1])
        white = self.preset @ cmfs / float(self.preset @ cmfs[:, 1])
        d65 = colour.xy_to_XYZ(colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D65"])
        xyz_d65 = colour.adaptation.chromatic_adaptation_VonKries(
            xyz, white, d65, transform="Bradford"
        )
        target = colour.XYZ_to_RGB(xyz_d65, "sRGB", apply_cctf_encoding=False)
        camera = self.raw(refl, self.preset) * self.white_balance
        return np.asarray(colour.characterisation.matrix_colour_correction(camera, target))

    def to_linear_srgb(self, raw: np.ndarray) -> np.ndarray:
        """White balance and colour-correct raw RGB, shape ``(..., 3)``, unclipped."""
        return (np.asarray(raw) * self.white_balance) @ self.correction.T

    def to_srgb(self, raw: np.ndarray) -> np.ndarray:
        """The full pipeline: white balance, correction, clipping, sRGB encoding, in [0, 1]."""
        colour = require("colour", "colour-science")
        linear = np.clip(self.to_linear_srgb(raw), 0.0, 1.0)
        return colour.cctf_encoding(linear, function="sRGB")

    def add_noise(self, raw: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """Add read and shot noise from the render stream ``rng``."""
        sigma = self.model.read_noise + self.model.shot_noise * np.sqrt(np.clip(raw, 0, None))
        return raw + rng.standard_normal(raw.shape) * sigma


__all__ = ["CameraModel", "CameraPipeline", "WAVELENGTHS"]

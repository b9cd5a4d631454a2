"""The wet band: paint just above the waterline, darkened by the film of water on it.

Small waves lap a part at the waterline and leave a film of water on the band they reach,
:data:`WET_BAND` metres above the mean water level. Lekner and Dorf (1988, Appl. Opt. 27:
1278-1280) explain why such a surface looks darker: light the paint scatters back into the
film meets the film's top from inside, where a share ``r_i`` of it is reflected back down
(most of it beyond the critical angle) to be absorbed by the paint in part, so that a
surface of albedo ``A`` under the film has albedo

    A_wet = (1 - r_e) (1 - r_i) A / (1 - r_i A),

``r_e`` the film's reflectance for diffuse light from outside (:data:`~colourgym.scene.
_atmosphere.WATER_SKY_REFLECTANCE`, 0.066) and ``r_i = 1 - (1 - r_e) / n^2`` for diffuse
light from inside (``n`` the water's index, 1.34: 0.48). Applied at each wavelength, a white
of 0.9 falls to 0.77, a red of 0.3 at its peak to 0.17: wet paint is darker and, where its
reflectance is low, relatively more so, hence more saturated. The film's own reflection
``r_e`` goes mostly into the mirror direction, a glint that is not modelled; the paint's
albedo under the film is taken as in air (a paint does not soak up water as sand does).
The renderer (its segmentation codes) and the patch sampler (its points) give the band the
same reflectance.
"""

from __future__ import annotations

import numpy as np

from colourgym.scene._atmosphere import WATER_INDEX, WATER_SKY_REFLECTANCE

#: Height (m) above the mean waterline that the waves keep wet: the run-up of small waves
#: in a sheltered course, a few centimetres.
WET_BAND = 0.05

_R_OUT = WATER_SKY_REFLECTANCE
_R_IN = 1.0 - (1.0 - _R_OUT) / WATER_INDEX**2


def wet_reflectance(reflectance: np.ndarray) -> np.ndarray:
    """Reflectance (any shape, 0-1) of a surface under a film of water (Lekner and Dorf 1988)."""
    a = np.clip(np.asarray(reflectance, dtype=float), 0.0, 1.0)
    return (1.0 - _R_OUT) * (1.0 - _R_IN) * a / (1.0 - _R_IN * a)


def wet(height: np.ndarray) -> np.ndarray:
    """Whether a surface at ``height`` (m above the water) lies in the wet band."""
    return (height >= 0.0) & (height < WET_BAND)

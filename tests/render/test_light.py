"""The light on every drawn surface: the truth illuminant estimators are scored against."""

import numpy as np
import pytest

from colourgym.scene import make_scenario
from colourgym.utils import spawn_streams


def _lit(renderer, regime, seed=3):
    sc = make_scenario("totems", regime=regime)
    streams = spawn_streams(seed)
    scene = sc.sample(streams.scene)
    return scene, renderer.render_with_light(scene, streams.render)


def test_the_frame_is_the_render_and_the_light_is_on_the_objects_only(renderer):
    scene, (frame, light) = _lit(renderer, "noon")
    plain = renderer.render(scene, spawn_streams(3).render)
    np.testing.assert_array_equal(frame.image, plain.image)
    drawn = frame.masks.any(axis=0)
    assert drawn.any()
    np.testing.assert_array_equal(np.isfinite(light[..., 0]), drawn)
    assert (light[drawn] > 0).all()


@pytest.mark.parametrize("regime, redder", [("sunset", True), ("blue-hour", False)])
def test_the_light_has_the_colour_of_the_hour(renderer, regime, redder):
    _, (frame, light) = _lit(renderer, regime)
    mean = np.nanmean(light.reshape(-1, 3), axis=0)
    assert (mean[0] > 1.3 * mean[2]) if redder else (mean[2] > 1.3 * mean[0])


def test_a_face_in_the_sun_gets_more_light_than_one_in_shade(renderer):
    _, (frame, light) = _lit(renderer, "noon")
    green = light[..., 1][frame.masks.any(axis=0)]
    # Sunlit faces get the sun and the sky, shaded ones the sky alone: a spread of light.
    assert np.percentile(green, 95) > 2.0 * np.percentile(green, 5)


def test_the_light_is_what_a_matte_white_there_would_show():
    # The light image, encoded, is the frame the camera takes of the scene painted white,
    # through the same exposure: an incident meter's, which painting the scene white leaves
    # as it is (a frame meter would expose the white scene less).
    import dataclasses

    from colourgym.optics import CameraModel
    from colourgym.render import PyrenderRenderer
    from colourgym.render._water import WET_BAND
    from colourgym.scene._scene import Surface

    with PyrenderRenderer(camera=CameraModel(exposure_mode="auto")) as renderer:
        scene, (frame, light) = _lit(renderer, "overcast")
        white = Surface(
            "white", (1.0, 1.0, 1.0), np.ones_like(scene.objects[0].parts[0].surface.reflectance)
        )
        objects = [
            dataclasses.replace(
                o, parts=[dataclasses.replace(p, surface=white, gloss=0.0, emission=None)
                          for p in o.parts],
            )
            for o in scene.objects
        ]  # fmt: skip
        painted = renderer.render(dataclasses.replace(scene, objects=objects, fog_density=0.0))
        # The wet band above the waterline is darker paint, not less light: left out.
        rays = renderer._camera_rays(scene.camera)
        along = rays @ renderer._forward(scene.camera)
        height = scene.camera.position[2] + rays[..., 2] * frame.depth / along
        drawn = frame.masks.any(axis=0) & (height >= WET_BAND)
        encoded = renderer.pipeline.encode8(np.nan_to_num(light)).astype(int)
    close = np.abs(encoded[drawn] - painted.image[drawn].astype(int)) <= 1
    assert close.mean() > 0.99

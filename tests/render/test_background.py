"""The sky's glow about the sun and the sun's glint on the water, against their physics."""

import dataclasses
import math

import numpy as np
import pytest

from colourgym.render._background import SeaLight, sea_background, sky_glow
from colourgym.scene._atmosphere import fresnel_water
from colourgym.scene._lighting import wave_slope_variance


def _light(elevation_deg, *, circumsolar=0.0, beam=0.0, mss=0.0286, azimuth_deg=90.0):
    e, a = math.radians(elevation_deg), math.radians(azimuth_deg)
    towards = np.array([[math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)]])
    one = np.ones((1, 3))
    return SeaLight(sky=0 * one, sun=one, circumsolar=np.array([circumsolar]),
                    beam=np.array([beam]), towards_sun=towards, diffuse=0 * one,
                    mss=np.array([mss]), indoors=np.zeros(1, dtype=bool), wall=0 * one)  # fmt: skip


def _sphere(n_theta=720, n_phi=1440, lower=False):
    """Directions on a fine grid of the sphere (or the lower hemisphere), with solid angles.

    Also the cosine of each direction's angle to the nadir.
    """
    top = math.pi / 2 if lower else math.pi
    theta = (np.arange(n_theta) + 0.5) * top / n_theta  # from the nadir up
    phi = (np.arange(n_phi) + 0.5) * 2 * math.pi / n_phi
    t, p = np.meshgrid(theta, phi, indexing="ij")
    rays = np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), -np.cos(t)], axis=-1)
    d_omega = np.sin(t) * (top / n_theta) * (2 * math.pi / n_phi)
    return rays.reshape(1, -1, 3), d_omega.reshape(-1), np.cos(t).reshape(-1)


def test_the_glow_integrates_to_its_irradiance_and_falls_away_from_the_sun():
    light = _light(40.0, circumsolar=0.1)
    rays, d_omega, _ = _sphere()
    # Raw values are radiance times pi: over the sphere the glow gives back its irradiance.
    total = (sky_glow(rays, light)[0, :, 1] / math.pi * d_omega).sum()
    assert total == pytest.approx(0.1, rel=0.02)
    towards = light.towards_sun[0]
    side = np.cross(towards, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)
    levels = []
    for deg in (2.0, 5.0, 10.0, 20.0, 40.0):
        a = math.radians(deg)
        ray = math.cos(a) * towards + math.sin(a) * side
        levels.append(sky_glow(ray[None, None, :], light)[0, 0, 1])
    assert all(np.diff(levels) < 0)
    # The aureole's fall: about tenfold from 3 to 15 degrees (exp(-12 / 5) = 0.09).
    assert levels[0] / levels[3] > 10


@pytest.mark.parametrize("elevation", [30.0, 60.0])
def test_the_glint_of_a_calm_sea_reflects_what_fresnel_says(elevation):
    # With little wind the facets are nearly flat: the glint over the sky of view directions
    # returns the beam's irradiance on the water times Fresnel's reflectance at the sun's
    # incidence (shadowing is negligible with the sun this high).
    light = _light(elevation, beam=1.0, mss=wave_slope_variance(0.5))
    rays, d_omega, cos_view = _sphere(1440, 1440, lower=True)  # rays down at the water
    glint = sea_background(rays, light)[0, :, 1] - sea_background(rays, light, glint=False)[0, :, 1]
    reflected = (glint / math.pi * cos_view * d_omega).sum()
    s = math.sin(math.radians(elevation))
    assert reflected == pytest.approx(s * float(fresnel_water(s)), rel=0.05)


def test_the_glint_lies_where_the_suns_reflection_falls_and_spreads_with_wind():
    # Rays from a camera down at the water, ahead (towards the sun) and behind.
    def ray(azimuth_deg, depression_deg):
        a, d = math.radians(azimuth_deg), math.radians(depression_deg)
        return np.array([math.cos(d) * math.cos(a), math.cos(d) * math.sin(a), -math.sin(d)])

    calm, windy = (
        _light(10.0, beam=1.0, mss=wave_slope_variance(2.0)),
        _light(10.0, beam=1.0, mss=wave_slope_variance(12.0)),
    )
    rays = np.stack([ray(90, 10), ray(90, 25), ray(270, 10), ray(90, 40)])[None]
    a = sea_background(rays, calm)[0, :, 1]
    b = sea_background(rays, windy)[0, :, 1]
    # Brightest at the mirror point, far dimmer off it, nothing with the sun behind.
    assert a[0] > 10 * a[1] and a[2] < 1e-6 * a[0]
    # More wind: a lower peak, a wider glitter path (brighter far from the mirror point).
    assert b[0] < a[0] and b[3] > 5 * a[3]


def test_the_sky_at_the_top_of_the_frame_differs_from_the_sky_at_the_horizon():
    # Noon, clean air: the dome overhead is not the dome at the horizon (darker away from
    # the sun, brighter near it); under cloud the zenith is the brighter (CIE's 3:1).
    from colourgym.optics._camera import CameraPipeline
    from colourgym.scene import make_scenario

    pipe = CameraPipeline()
    up = np.array([[[0.0, 0.3, 0.95], [0.0, 1.0, 0.01]]])
    up /= np.linalg.norm(up, axis=-1, keepdims=True)
    for regime, brighter_top in (("noon", None), ("overcast", True)):
        batch = make_scenario("totems", regime=regime).sample_batch(np.random.default_rng(5), 4)
        light = SeaLight.of_batch(batch, pipe.response)
        sky = sea_background(np.broadcast_to(up, (len(batch), 2, 3)), light, glint=False)
        top, horizon = sky[:, 0, 1], sky[:, 1, 1]
        assert (np.abs(top / horizon - 1.0) > 0.1).all(), regime
        if brighter_top is not None:
            assert ((top > horizon) == brighter_top).all(), regime


# The sun's disc, the glitter of the glint and the frame's background against the exact one.


def _sun_ahead(scene, elevation_deg, azimuth_deg, **camera):
    """``scene`` with the sun at an elevation and azimuth (its camera changed by ``camera``)."""
    import dataclasses

    e, a = math.radians(elevation_deg), math.radians(azimuth_deg)
    d = (-math.cos(e) * math.cos(a), -math.cos(e) * math.sin(a), -math.sin(e))
    lights = tuple(dataclasses.replace(light, direction=d) if light.kind == "sun" else light
                   for light in scene.lights)  # fmt: skip
    return dataclasses.replace(scene, lights=lights,
                               camera=dataclasses.replace(scene.camera, **camera))  # fmt: skip


def _golden(width=160, height=120, seed=0):
    from colourgym.scene import make_scenario

    scenario = make_scenario("totems", regime="golden-hour", width=width, height=height)
    return scenario.sample(np.random.default_rng(seed))


def _towards(scene):
    sun = next(light for light in scene.lights if light.kind == "sun")
    return -np.asarray(sun.direction, dtype=float)


def _aim(scene, elevation_deg, azimuth_deg, **camera):
    """The sun placed there and the camera turned to look straight at it."""
    scene = _sun_ahead(scene, elevation_deg, azimuth_deg)
    position = np.asarray(scene.camera.position, dtype=float)
    target = tuple(position + 10.0 * _towards(scene))
    return _sun_ahead(scene, elevation_deg, azimuth_deg, target=target, **camera)


def _pixel_solid_angles(rays):
    """Each pixel's solid angle from its neighbours' rays (the frame's inner pixels)."""
    dx = rays[1:-1, 2:] - rays[1:-1, :-2]
    dy = rays[2:, 1:-1] - rays[:-2, 1:-1]
    out = np.zeros(rays.shape[:2])
    out[1:-1, 1:-1] = np.linalg.norm(np.cross(dx, dy), axis=-1) / 4.0
    return out


@pytest.mark.parametrize("size", [(160, 120), (640, 480)])
def test_the_suns_disc_integrates_to_the_beam_where_the_sun_is(size):
    from colourgym.optics import CameraPipeline
    from colourgym.render._background import sun_disc
    from colourgym.render._geometry import camera_rays
    from colourgym.render._pyrender import _sea_light

    pipe = CameraPipeline()
    for k, (elevation, offset) in enumerate(((8.0, 0.0), (15.0, 3.3), (5.0, -6.1))):
        scene = _aim(_golden(*size, seed=k), elevation, 90.0 + offset)
        # Then the camera turned away a little: the sun is off the axis, between pixels.
        scene = _sun_ahead(scene, elevation, 90.0 + offset + 7.77, target=scene.camera.target)
        rays = camera_rays(scene.camera)
        index, value = sun_disc(scene.camera, rays, rays[..., 2] >= 0, _sea_light(scene, pipe))
        assert 0 < len(index) < 60
        omega = _pixel_solid_angles(rays).reshape(-1)[index]
        sun = next(light for light in scene.lights if light.kind == "sun")
        beam = (sun.irradiance - scene.circumsolar) * pipe.raw(np.ones(81), sun.spd)
        total = (value * omega[:, None]).sum(axis=0) / math.pi
        np.testing.assert_allclose(total, beam, rtol=0.02)
        # Centred on the sun: the disc's weighted mean ray points at it.
        centre = (value[:, 1, None] * rays.reshape(-1, 3)[index]).sum(axis=0)
        angle = math.degrees(math.acos(centre @ _towards(scene) / np.linalg.norm(centre)))
        assert angle < 0.02


def test_the_suns_limb_is_darker_than_its_centre_by_the_law():
    from colourgym.optics import CameraPipeline
    from colourgym.render._background import SUN_RADIUS_DEG, sun_disc
    from colourgym.render._geometry import camera_rays
    from colourgym.render._pyrender import _sea_light
    from colourgym.scene._spectral import WAVELENGTHS

    # A long lens (2 degrees across 120 pixels): the disc is 32 pixels wide.
    pipe = CameraPipeline()
    scene = _aim(_golden(), 20.0, 90.0, yfov=math.radians(2.0))
    rays = camera_rays(scene.camera)
    index, value = sun_disc(scene.camera, rays, rays[..., 2] >= 0, _sea_light(scene, pipe))
    angle = np.degrees(np.arccos(np.clip(rays.reshape(-1, 3)[index] @ _towards(scene), -1, 1)))
    sun = next(light for light in scene.lights if light.kind == "sun")
    # Hestroffer and Magnan's law, I(mu) / I(1) = mu^alpha with alpha = -0.023 + 0.292 / um.
    alpha = -0.023 + 0.292 / (WAVELENGTHS / 1000.0)
    centre = value[np.argmin(angle), 1]
    for fraction in (0.5, 0.8, 0.9):
        k = np.argmin(np.abs(angle - fraction * SUN_RADIUS_DEG))
        mu = math.sqrt(1.0 - (angle[k] / SUN_RADIUS_DEG) ** 2)
        law = pipe.raw(mu**alpha, sun.spd)[1] / pipe.raw(np.ones(81), sun.spd)[1]
        assert value[k, 1] / centre == pytest.approx(law, rel=0.02), fraction
    assert value[np.argmin(np.abs(angle - 0.9 * SUN_RADIUS_DEG)), 1] < 0.75 * centre


def test_the_suns_disc_shows_while_any_of_it_is_in_the_frame():
    """Turned past the frame's edge, the disc shows until its far limb leaves the frame."""
    from colourgym.optics import CameraPipeline
    from colourgym.render._background import SUN_RADIUS_DEG, sun_disc
    from colourgym.render._geometry import camera_rays
    from colourgym.render._pyrender import _sea_light

    pipe = CameraPipeline()
    elevation = 3.0
    scene = _aim(_golden(), elevation, 90.0, yfov=math.radians(2.0))  # the disc 32 px wide
    half = math.degrees(math.atan(math.tan(math.radians(1.0)) * 160 / 120))  # to the edge
    rays = camera_rays(scene.camera)
    for beyond in (-0.5, -0.2, 0.2, 0.9, 1.1, 2.0, 40.0, 85.0):  # in disc radii past the edge
        turn = (half + beyond * SUN_RADIUS_DEG) / math.cos(math.radians(elevation))
        if beyond > 10:
            turn = beyond  # far to the side, still in front of the camera
        moved = _sun_ahead(scene, elevation, 90.0 + turn, target=scene.camera.target)
        index, _ = sun_disc(moved.camera, rays, rays[..., 2] >= 0, _sea_light(moved, pipe))
        assert (len(index) > 0) == (beyond < 1.0), beyond


def test_a_frame_without_the_sun_in_view_is_the_background_and_nothing_else():
    from colourgym.render import PyrenderRenderer
    from colourgym.render._pyrender import _sea_light

    scene = _sun_ahead(_golden(), 10.0, -90.0)  # behind the camera
    # No parts, whose reflections in the water are the renderer's, not the background's.
    scene = dataclasses.replace(scene, objects=type(scene.objects)())
    with PyrenderRenderer() as r:
        raw, masks, _, _ = r.raw(scene)
        rays = r._camera_rays(scene.camera)
        empty = ~masks.any(axis=0)
        exact = sea_background(rays[empty][None], _sea_light(scene, r.pipeline))[0]
    assert not r._unmetered.any()
    np.testing.assert_allclose(raw[empty], exact, rtol=1e-12)


@pytest.mark.parametrize("elevation, size", [(4.0, (640, 480)), (12.0, (640, 480)),
                                             (25.0, (320, 240)), (8.0, (500, 370))])  # fmt: skip
def test_the_frames_background_is_the_exact_one_within_half_a_percent(elevation, size):
    from colourgym.optics import CameraPipeline
    from colourgym.render._background import _interpolated, _sea_fields
    from colourgym.render._geometry import camera_rays
    from colourgym.render._pyrender import _sea_light

    # The sun low ahead, glow and glint in view: the hardest frame to interpolate.
    scene = _sun_ahead(_golden(*size), elevation, 80.0)
    light = _sea_light(scene, CameraPipeline())
    rays = camera_rays(scene.camera)
    everywhere = np.ones(rays.shape[:2], dtype=bool)
    smooth, glint = _interpolated(lambda r: _sea_fields(r, light), scene.camera, rays,
                                  everywhere, rays[..., 2] < 0, light.sun[0])  # fmt: skip
    ours = smooth + glint[..., :1] * light.sun[0]
    exact = sea_background(rays.reshape(1, -1, 3), light)[0].reshape(ours.shape)
    assert np.abs(ours / exact - 1.0).max() < 0.005


def test_glitter_is_poisson_about_the_smooth_glint():
    from colourgym.render._background import FACET_SIZE, glitter

    scene = _sun_ahead(_golden(), 10.0, 90.0)
    light = _light(10.0, beam=1.0)
    camera = scene.camera
    forward = np.asarray(camera.target) - np.asarray(camera.position)
    forward /= np.linalg.norm(forward)
    n = 200_000
    for depression, chance in ((20.0, 1e-3), (3.0, 1e-4), (3.0, 1e-1)):
        # Rays through one pixel of the frame, looking down at the water by ``depression``.
        d = math.radians(depression)
        ray = np.array([0.0, math.cos(d), -math.sin(d)])
        omega = (2 * math.tan(camera.yfov / 2) / camera.height) ** 2 * (ray @ forward) ** 3
        facets = omega * camera.position[2] ** 2 / math.sin(d) ** 3 / FACET_SIZE**2
        lam = facets * chance
        out = glitter(camera, np.tile(ray, (n, 1)), np.full(n, 2.0), np.full(n, chance), light)
        # The smooth glint on average, with Poisson's variance: (2^2 / lam), and sparkle
        # (most pixels dark) where lam is small.
        assert out.mean() == pytest.approx(2.0, abs=4 * 2.0 / math.sqrt(lam * n)), lam
        assert out.var() == pytest.approx(4.0 / lam, rel=0.05), lam
        assert (out == 0).mean() == pytest.approx(math.exp(-lam), abs=0.01), lam
    # No glint, no glitter.
    none = glitter(camera, np.tile(ray, (10, 1)), np.zeros(10), np.zeros(10), light)
    assert (none == 0).all()


def test_glitter_is_the_scenes_whatever_the_noise_and_differs_between_scenes():
    from colourgym.render import PyrenderRenderer

    scene = _sun_ahead(_golden(), 8.0, 85.0)
    other = _sun_ahead(scene, 8.5, 85.0)
    with PyrenderRenderer() as r:
        a, b = r.raw(scene)[0], r.raw(scene)[0]
        r.render(scene, np.random.default_rng(1))
        c = r.raw(scene)[0]
        d = r.raw(other)[0]
        rays = r._camera_rays(scene.camera)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a, c)
    water = rays[..., 2] < 0
    ratio = a[water, 1] / d[water, 1]
    assert np.ptp(ratio) > 0.5  # another sun, another sparkle

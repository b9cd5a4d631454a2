"""The sources of frames: simulated scenes, image folders, video files; bad specs refused."""

from __future__ import annotations

import numpy as np
import pytest
from _wait import wait_until
from teach_helpers import PATCHES, patch_image

from colourgym.teach import CaptureSource, FolderSource, FrameHub, SceneSource, make_source
from colourgym.utils import ColourGymError


def test_scene_source_is_deterministic_and_knows_its_light():
    a = make_source("scene:buoys", regime="sunset", seed=3, width=160, height=120)
    b = make_source("scene:buoys", regime="sunset", seed=3, width=160, height=120)
    try:
        assert isinstance(a, SceneSource) and not a.live
        fa, fb = a.grab(), b.grab()
        np.testing.assert_array_equal(fa.image, fb.image)
        assert fa.image.shape == (120, 160, 3)
        assert fa.info["regime"] == "sunset" and fa.info["scene_seed"] == 3
        assert fa.info["light"]["sun_elevation_deg"] < 15  # a sunset sun is low
        assert fa.regions and all(r["mask"].sum() >= 30 for r in fa.regions)
        assert a.grab().info["scene_seed"] == 4
    finally:
        a.close()
        b.close()


def test_folder_source_cycles_and_skips_unreadable(tmp_path, patch_folder):
    (patch_folder / "broken.png").write_bytes(b"not a png")
    src = make_source(str(patch_folder))
    assert isinstance(src, FolderSource) and not src.live
    seen = [src.grab().info["source"].rsplit("/", 1)[1] for _ in range(4)]
    assert seen == ["f0.png", "f1.png", "f2.png", "f0.png"]
    one = make_source(str(patch_folder / "f1.png"))
    np.testing.assert_array_equal(one.grab().image, patch_image(1))
    (tmp_path / "empty").mkdir()
    with pytest.raises(ColourGymError, match="holds no image"):
        make_source(str(tmp_path / "empty"))


def test_video_source_plays_on_a_loop(tmp_path):
    import cv2

    path = tmp_path / "clip.avi"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 10, (160, 100))
    for i in range(3):
        writer.write(patch_image(i)[..., ::-1].copy())
    writer.release()
    src = make_source(str(path))
    assert isinstance(src, CaptureSource) and src.live
    frames = [src.grab() for _ in range(5)]  # 3 frames, then from the start again
    assert all(f is not None for f in frames)
    name, rgb, (x, y, w, h) = PATCHES[0]
    mean = frames[4].image[y + 5 : y + h - 5, x + 5 : x + w - 5].reshape(-1, 3).mean(axis=0)
    np.testing.assert_allclose(mean, rgb, atol=8)  # through JPEG
    hub = FrameHub(src)
    hub.start()
    try:
        # A live source keeps giving frames.
        wait_until(lambda: hub.frame_id >= 3, timeout=10, interval=0.05,
                   what=lambda: f"three frames from the hub (it has {hub.frame_id})")  # fmt: skip
    finally:
        hub.stop()


def test_bad_sources_are_refused(tmp_path):
    with pytest.raises(ColourGymError, match="valid: scene:SCENARIO"):
        make_source(str(tmp_path / "nothing"))
    with pytest.raises(ColourGymError, match="unknown scenario"):
        make_source("scene:moon")
    with pytest.raises(ColourGymError, match="valid regimes"):
        make_source("scene:webcam", regime="sunset")
    with pytest.raises(ColourGymError, match="camera number"):
        make_source("webcam:front")
    with pytest.raises(ColourGymError, match="needs a topic"):
        make_source("ros:")
    (tmp_path / "x.mp4").write_bytes(b"not a video")
    with pytest.raises(ColourGymError, match="cannot open video"):
        make_source(str(tmp_path / "x.mp4"))

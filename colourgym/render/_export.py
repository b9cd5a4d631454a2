"""Frames to files: images, masks, ground truth, and contact sheets across lighting regimes."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from colourgym.render._frame import Frame
from colourgym.utils._errors import require


def _cv2():
    return require("cv2", "opencv-python-headless")


def write_png(path: Path, rgb: np.ndarray) -> None:
    """Write an RGB (or single-channel) uint8 array as a PNG."""
    cv2 = _cv2()
    img = rgb[..., ::-1] if rgb.ndim == 3 else rgb
    if not cv2.imwrite(str(path), np.ascontiguousarray(img)):
        raise OSError(f"could not write {path}")


def label_image(frame: Frame) -> np.ndarray:
    """One uint8 image of all masks: 0 background, i + 1 the pixels of object i."""
    labels = np.zeros(frame.masks.shape[1:], dtype=np.uint8)
    for i, m in enumerate(frame.masks):
        labels[m] = i + 1
    return labels


#: Display colours of object ids 1, 2, ... in a label PNG (id 0, the background, is black).
LABEL_COLOURS = (
    (31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189),
    (140, 86, 75), (227, 119, 194), (188, 189, 34), (23, 190, 207), (255, 255, 255),
)  # fmt: skip


def write_label_png(path: Path, labels: np.ndarray) -> None:
    """Write a uint8 label image as a palette PNG: the ids are the pixels, shown in colour.

    The stored pixel values are the ids themselves (``numpy.asarray(PIL.Image.open(path))``
    gives them back); the palette shows 0 as black and ids 1, 2, ... in
    :data:`LABEL_COLOURS`, cycling, so any image viewer shows the objects.
    """
    from PIL import Image

    labels = np.ascontiguousarray(labels, dtype=np.uint8)
    img = Image.frombytes("P", (labels.shape[1], labels.shape[0]), labels.tobytes())
    palette = [(0, 0, 0)] + [LABEL_COLOURS[i % len(LABEL_COLOURS)] for i in range(255)]
    img.putpalette([v for rgb in palette for v in rgb])
    try:
        img.save(path, format="PNG")
    except OSError as exc:
        raise OSError(f"could not write {path}") from exc


def write_frame(out: Path, frame: Frame, truth: dict, stem: str = "frame") -> dict[str, Path]:
    """Write ``<stem>.png``, ``<stem>_masks.png``, one mask PNG per object, truth JSON.

    ``<stem>_masks.png`` is :func:`label_image` as a palette PNG (:func:`write_label_png`):
    its pixels are 0 (background) and ``i + 1`` for object ``i``, shown in colour.
    """
    out.mkdir(parents=True, exist_ok=True)
    paths = {"image": out / f"{stem}.png", "labels": out / f"{stem}_masks.png"}
    write_png(paths["image"], frame.image)
    write_label_png(paths["labels"], label_image(frame))
    for i in range(len(frame.masks)):
        p = out / f"{stem}_object{i}_named.png"
        write_png(p, frame.named_masks[i].astype(np.uint8) * 255)
        paths[f"object{i}"] = p
    visible = frame.visible_pixels().tolist()
    data = {**truth, "backend": frame.backend, "named_pixels": visible}
    paths["truth"] = out / f"{stem}.json"
    paths["truth"].write_text(json.dumps(data, indent=2) + "\n")
    return paths


def contact_sheet(
    tiles: list[list[np.ndarray]], column_labels: list[str], row_labels: list[str], scale: int = 2
) -> np.ndarray:
    """Tile images in a grid (rows x columns), enlarged ``scale`` times, with labels."""
    cv2 = _cv2()
    h, w = tiles[0][0].shape[:2]
    H, W = h * scale, w * scale
    top, left = 22, 90
    sheet = np.full((top + H * len(tiles), left + W * len(tiles[0]), 3), 255, np.uint8)
    for r, row in enumerate(tiles):
        for c, img in enumerate(row):
            big = cv2.resize(img, (W, H), interpolation=cv2.INTER_NEAREST)
            sheet[top + r * H : top + (r + 1) * H, left + c * W : left + (c + 1) * W] = big
        cv2.putText(sheet, row_labels[r], (4, top + r * H + H // 2), cv2.FONT_HERSHEY_SIMPLEX,
                    0.42, (0, 0, 0), 1, cv2.LINE_AA)  # fmt: skip
    for c, label in enumerate(column_labels):
        cv2.putText(sheet, label, (left + c * W + 4, 16), cv2.FONT_HERSHEY_SIMPLEX, 0.45,
                    (0, 0, 0), 1, cv2.LINE_AA)  # fmt: skip
    return sheet

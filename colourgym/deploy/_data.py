"""Datasets in and out: rendered frames as COCO, and real labelled samples from files.

Export (:func:`export_dataset`) writes what a detector or a colour model can train on: images,
an instance-mask PNG per frame and ``annotations.json`` in COCO format, with each object's
colour name (the simulated person's slip-free name), the person's answer and the light it
was drawn under.

Import (:func:`read_samples`) reads real labelled samples, one mean sRGB colour and a name
each, from

- a CSV of ``R,G,B,label`` (the seed paper's form; a header line is optional);
- a COCO folder (``annotations.json`` beside its images): each annotation's region (RLE,
  polygons or its box) with its ``colour_name`` attribute, or its category's name;
- a folder of images with a ``labels.csv`` of ``image,label`` and either ``mask`` (a PNG of
  the region, non-zero inside) or ``x,y,width,height`` (a box);
- a ROS 1 bag (read with ``rosbags``, no ROS needed): ``sensor_msgs/Image`` frames on one
  topic, ``sensor_msgs/RegionOfInterest`` regions and ``std_msgs/String`` names on two
  others; the n-th region and the n-th name go together, with the last frame before them.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from colourgym.utils._errors import ColourGymError, require

#: Most samples one import reads.
MAX_IMPORT = 2_000_000


@dataclass(frozen=True, eq=False)
class Samples:
    """Real labelled samples.

    Attributes
    ----------
    X
        Mean sRGB (0-255), ``(n, 3)``.
    labels
        What the person called each, as written.
    group
        Where each came from (an index into ``groups``).
    groups
        Dicts with ``source`` and, where known, ``regime`` and ``scenario``.
    """

    X: np.ndarray
    labels: np.ndarray
    group: np.ndarray
    groups: tuple[dict, ...]

    def __len__(self) -> int:
        return len(self.X)

    def to_model(self, model):
        """``model`` (a :class:`~colourgym.deploy.ColourModel`) with these samples added."""
        out = model
        for gi, g in enumerate(self.groups):
            sel = self.group == gi
            if sel.any():
                out = out.with_samples(self.X[sel], list(self.labels[sel]), group=g)
        return out


def _cv2():
    return require("cv2", "opencv-python-headless")


def _imread(path: Path, what: str, flag: str) -> np.ndarray:
    cv2 = _cv2()
    if not path.is_file():
        raise ColourGymError(f"{what} {path} does not exist")
    img = cv2.imread(str(path), getattr(cv2, flag))
    if img is None:
        raise ColourGymError(f"{path} is not an image OpenCV can read")
    return img


def _read_image(path: Path) -> np.ndarray:
    return _imread(path, "image", "IMREAD_COLOR")[..., ::-1].copy()


def _read_mask(path: Path, shape) -> np.ndarray:
    m = _imread(path, "mask", "IMREAD_GRAYSCALE")
    if m.shape != tuple(shape):
        raise ColourGymError(f"mask {path} is {m.shape[::-1]} pixels; its image is "
                             f"{tuple(shape)[::-1]}")  # fmt: skip
    return m > 0


def _mean(image: np.ndarray, mask: np.ndarray, what: str) -> np.ndarray:
    if not mask.any():
        raise ColourGymError(f"{what}: the region holds no pixel")
    return image[mask].mean(axis=0, dtype=np.float64)


def _box_mask(shape, x, y, w, h, *, what: str) -> np.ndarray:
    H, W = shape
    try:
        x, y, w, h = (int(round(float(v))) for v in (x, y, w, h))
    except (TypeError, ValueError):
        raise ColourGymError(f"{what}: a box needs numbers x, y, width, height") from None
    if w <= 0 or h <= 0 or x < 0 or y < 0 or x + w > W or y + h > H:
        raise ColourGymError(
            f"{what}: box x={x}, y={y}, width={w}, height={h} is not inside the {W}x{H} image"
        )
    m = np.zeros(shape, bool)
    m[y : y + h, x : x + w] = True
    return m


def _samples(X, labels, group, groups) -> Samples:
    if not len(X):
        raise ColourGymError("no labelled sample found")
    return Samples(np.asarray(X, np.float64).reshape(-1, 3), np.asarray(labels, dtype=str),
                   np.asarray(group, np.int16), tuple(groups))  # fmt: skip


def read_csv_samples(path: Path) -> Samples:
    """``R,G,B,label`` rows (0-255); a first line that is not numbers is a header."""
    X: list[list[float]] = []
    labels: list[str] = []
    try:
        with open(path, newline="", encoding="utf-8") as f:
            for lineno, row in enumerate(csv.reader(f), 1):
                if not row or all(not c.strip() for c in row):
                    continue
                if len(row) != 4:
                    raise ColourGymError(
                        f"{path} line {lineno}: expected 4 fields R,G,B,label, got {len(row)}"
                    )
                try:
                    rgb = [float(c) for c in row[:3]]
                except ValueError:
                    if lineno == 1 and not X:
                        continue  # a header
                    raise ColourGymError(
                        f"{path} line {lineno}: R, G, B must be numbers, got {row[:3]}"
                    ) from None
                if not all(np.isfinite(rgb)) or min(rgb) < 0 or max(rgb) > 255:
                    raise ColourGymError(f"{path} line {lineno}: R, G, B must be 0-255, got {rgb}")
                if not row[3].strip():
                    raise ColourGymError(f"{path} line {lineno}: the label is empty")
                X.append(rgb)
                labels.append(row[3].strip())
                if len(X) > MAX_IMPORT:
                    raise ColourGymError(f"{path} holds over {MAX_IMPORT} samples")
    except UnicodeDecodeError:
        raise ColourGymError(f"{path} is not a UTF-8 text file") from None
    return _samples(X, labels, np.zeros(len(X)), [{"source": str(path)}])


def read_coco_samples(folder: Path) -> Samples:
    """Annotations of a COCO folder (``annotations.json`` and its images)."""
    mask_utils = require("pycocotools.mask", "pycocotools")
    ann_path = folder / "annotations.json"
    try:
        data = json.loads(ann_path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ColourGymError(f"{ann_path} is not valid JSON ({exc.__class__.__name__})") from None
    if not isinstance(data, dict) or not all(
        isinstance(data.get(k), list) for k in ("images", "annotations", "categories")
    ):  # fmt: skip
        raise ColourGymError(f"{ann_path} is not COCO: it needs images, annotations, categories")
    images = {im["id"]: im for im in data["images"]}
    cats = {c["id"]: c["name"] for c in data["categories"]}
    X, labels, group, groups = [], [], [], []
    by_image: dict[Any, list] = {}
    for ann in data["annotations"]:
        by_image.setdefault(ann.get("image_id"), []).append(ann)
    for image_id, anns in by_image.items():
        if image_id not in images:
            raise ColourGymError(f"{ann_path}: an annotation names image {image_id!r}, not listed")
        im = images[image_id]
        image = _read_image(folder / im["file_name"])
        H, W = image.shape[:2]
        g = {"source": str(folder)}
        for key in ("regime", "scenario"):
            if key in im.get("scene", {}):
                g[key] = im["scene"][key]
        if g not in groups:
            groups.append(g)
        for ann in anns:
            what = f"{ann_path} annotation {ann.get('id')}"
            seg = ann.get("segmentation")
            if isinstance(seg, dict):
                rle = dict(seg)
                if isinstance(rle.get("counts"), list):
                    rle = mask_utils.frPyObjects(rle, H, W)
                mask = mask_utils.decode(rle).astype(bool)
            elif isinstance(seg, list) and seg:
                mask = mask_utils.decode(mask_utils.merge(mask_utils.frPyObjects(seg, H, W)))
                mask = mask.astype(bool)
            elif "bbox" in ann:
                mask = _box_mask((H, W), *ann["bbox"], what=what)
            else:
                raise ColourGymError(f"{what} has neither a segmentation nor a box")
            label = ann.get("attributes", {}).get("colour_name") or cats.get(ann.get("category_id"))
            if not label:
                raise ColourGymError(f"{what} has no colour name and no known category")
            X.append(_mean(image, mask, what))
            labels.append(label)
            group.append(groups.index(g))
    return _samples(X, labels, group, groups)


def read_folder_samples(folder: Path) -> Samples:
    """Images with ``labels.csv``: ``image,label`` and ``mask`` or ``x,y,width,height``."""
    path = folder / "labels.csv"
    X, labels = [], []
    cache: dict[str, np.ndarray] = {}
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            cols = set(reader.fieldnames or ())
            if not {"image", "label"} <= cols or not (
                "mask" in cols or {"x", "y", "width", "height"} <= cols
            ):  # fmt: skip
                raise ColourGymError(
                    f"{path} needs columns image, label and mask or x, y, width, height; "
                    f"has {', '.join(sorted(cols)) or 'none'}"
                )
            for lineno, row in enumerate(reader, 2):
                what = f"{path} line {lineno}"
                name = row["image"]
                if name not in cache:
                    cache = {name: _read_image(folder / name)}
                image = cache[name]
                if row.get("mask"):
                    mask = _read_mask(folder / row["mask"], image.shape[:2])
                else:
                    mask = _box_mask(image.shape[:2], row["x"], row["y"], row["width"],
                                     row["height"], what=what)  # fmt: skip
                if not (row.get("label") or "").strip():
                    raise ColourGymError(f"{what}: the label is empty")
                X.append(_mean(image, mask, what))
                labels.append(row["label"].strip())
    except UnicodeDecodeError:
        raise ColourGymError(f"{path} is not a UTF-8 text file") from None
    return _samples(X, labels, np.zeros(len(X)), [{"source": str(folder)}])


def _image_from_msg(msg, what: str) -> np.ndarray:
    enc = msg.encoding.lower()
    data = np.frombuffer(bytes(msg.data), np.uint8)
    if enc not in ("rgb8", "bgr8"):
        raise ColourGymError(f"{what}: image encoding {msg.encoding!r}; valid: rgb8, bgr8")
    if msg.step < msg.width * 3 or len(data) < msg.step * msg.height:
        raise ColourGymError(f"{what}: the image holds fewer bytes than its size says")
    rows = data[: msg.step * msg.height].reshape(msg.height, msg.step)[:, : msg.width * 3]
    img = rows.reshape(msg.height, msg.width, 3)
    return img[..., ::-1].copy() if enc == "bgr8" else img.copy()


def read_bag_samples(
    path: Path, *, image_topic: str | None = None, roi_topic: str | None = None,
    label_topic: str | None = None,
) -> Samples:  # fmt: skip
    """Regions and names from a ROS 1 bag (see the module's description).

    Topics left ``None`` are found by type when the bag has exactly one of that type.
    """
    rosbags_highlevel = require("rosbags.highlevel", "rosbags")
    from rosbags.typesys import Stores, get_typestore

    want = {"image": ("sensor_msgs/msg/Image", image_topic),
            "roi": ("sensor_msgs/msg/RegionOfInterest", roi_topic),
            "label": ("std_msgs/msg/String", label_topic)}  # fmt: skip
    store = get_typestore(Stores.ROS1_NOETIC)
    try:
        reader = rosbags_highlevel.AnyReader([path], default_typestore=store)
        reader.open()
    except Exception as exc:  # rosbags raises its own error classes for damaged bags
        raise ColourGymError(f"{path} is not a readable ROS bag ({exc})") from None
    try:
        topics = {}
        for key, (msgtype, topic) in want.items():
            found = [c.topic for c in reader.connections if c.msgtype == msgtype]
            if topic is None:
                if len(found) != 1:
                    raise ColourGymError(
                        f"{path}: need one {msgtype} topic for the {key}s, found "
                        f"{len(found)} ({', '.join(found) or 'none'}); name it"
                    )
                topic = found[0]
            elif topic not in found:
                raise ColourGymError(
                    f"{path} has no {msgtype} topic {topic!r}; it has {', '.join(found) or 'none'}"
                )
            topics[key] = topic
        conns = [c for c in reader.connections if c.topic in topics.values()]
        image: np.ndarray | None = None
        rois: list[tuple[Any, np.ndarray | None]] = []
        names: list[tuple[Any, np.ndarray | None]] = []
        X: list[np.ndarray] = []
        labels: list[str] = []
        for conn, _, raw in reader.messages(connections=conns):
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.topic == topics["image"]:
                image = _image_from_msg(msg, f"{path} {conn.topic}")
                continue
            (rois if conn.topic == topics["roi"] else names).append((msg, image))
            while rois and names:
                (roi, img), (name, _) = rois.pop(0), names.pop(0)
                what = f"{path} region {len(X) + 1}"
                if img is None:
                    raise ColourGymError(f"{what} comes before any image")
                mask = _box_mask(img.shape[:2], roi.x_offset, roi.y_offset, roi.width,
                                 roi.height, what=what)  # fmt: skip
                X.append(_mean(img, mask, what))
                labels.append(name.data.strip())
    finally:
        reader.close()
    return _samples(X, labels, np.zeros(len(X)), [{"source": str(path)}])


def read_samples(path: str | Path, **bag_topics) -> Samples:
    """Real labelled samples from a CSV, a COCO folder, an image folder or a ROS 1 bag."""
    path = Path(path)
    if not path.exists():
        raise ColourGymError(f"no data at {path}")
    if path.is_dir():
        if (path / "annotations.json").is_file():
            return read_coco_samples(path)
        if (path / "labels.csv").is_file():
            return read_folder_samples(path)
        raise ColourGymError(
            f"{path} is a folder with neither annotations.json (COCO) nor labels.csv "
            "(images with masks or boxes)"
        )
    suffix = path.suffix.lower()
    if suffix == ".csv":
        return read_csv_samples(path)
    if suffix == ".bag":
        return read_bag_samples(path, **bag_topics)
    raise ColourGymError(
        f"{path}: unknown data file type {suffix or '(none)'!r}; valid: a .csv of R,G,B,label, "
        "a .bag, or a folder (COCO annotations.json, or labels.csv with images)"
    )


def export_dataset(
    out: str | Path,
    scenario: str,
    regimes: Sequence[str] | None = None,
    *,
    n: int = 20,
    seed: int = 0,
    oracle: str = "person",
    oracle_options: Mapping[str, Any] | None = None,
    scenario_options: Mapping[str, Any] | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> dict[str, Any]:
    """Render ``n`` frames per regime and write them as a COCO dataset in ``out``.

    Writes ``images/<id>.png``, ``masks/<id>.png`` (16-bit: 0 background, annotation id of
    each object's named surface) and ``annotations.json``: COCO with one category per
    vocabulary term, each annotation's ``segmentation`` as RLE, ``bbox``, ``area``, and
    ``attributes`` with ``colour_name`` (the person's slip-free name), ``answer`` (what the
    person answered), ``object`` (its kind) and ``paint``; each image's ``scene`` holds the
    scenario, regime, seed and the lights it was drawn under.

    Returns
    -------
    dict
        Counts and the paths written.
    """
    cv2 = _cv2()
    mask_utils = require("pycocotools.mask", "pycocotools")
    from colourgym.deploy._pretrain import _cell_options, check_cells, make_crowd
    from colourgym.render._export import write_png
    from colourgym.render._pyrender import PyrenderRenderer
    from colourgym.scene._describe import scene_to_dict
    from colourgym.scene._scenarios import make_scenario
    from colourgym.utils._seeding import spawn_streams

    if not isinstance(n, int) or isinstance(n, bool) or not 1 <= n <= 100_000:
        raise ColourGymError(f"n must be an integer within 1-100000, got {n!r}")
    cells = check_cells([scenario], regimes)
    from colourgym.names._vocabulary import make_vocabulary

    voc = make_vocabulary(dict(oracle_options or {}).pop("vocabulary", "paper9"))
    options = {k: v for k, v in dict(oracle_options or {}).items() if k != "vocabulary"}
    person = make_crowd(oracle, options, 1, voc)[0]
    out = _writable_folder(out)
    (out / "images").mkdir(exist_ok=True)
    (out / "masks").mkdir(exist_ok=True)
    voc = person.vocabulary
    categories = [{"id": i + 1, "name": t, "supercategory": "colour"}
                  for i, t in enumerate(voc.terms)]  # fmt: skip
    images: list[dict[str, Any]] = []
    annotations: list[dict[str, Any]] = []
    total = len(cells) * n
    for ci, (s, r) in enumerate(cells):
        scen = make_scenario(s, **_cell_options(s, r, dict(scenario_options or {})))
        with PyrenderRenderer(scen.width, scen.height) as renderer:
            for k in range(n):
                streams = spawn_streams(np.random.SeedSequence(seed, spawn_key=(ci, k)))
                scene = scen.sample(streams.scene)
                frame = renderer.render(scene, streams.render)
                image_id = len(images) + 1
                stem = f"{image_id:06d}"
                write_png(out / "images" / f"{stem}.png", frame.image)
                visible = np.flatnonzero(frame.visible_pixels() > 0)
                objects = [scene.objects[i] for i in visible]
                lab = person.percept(scene, objects) if objects else np.zeros((0, 3))
                names = person.names_of(lab) if objects else []
                answers = person.answer_percepts(lab, streams.oracle) if objects else []
                ids = np.zeros(frame.image.shape[:2], np.uint16)
                truth = scene_to_dict(scene)
                for j, i in enumerate(visible):
                    m = frame.named_masks[i]
                    ann_id = len(annotations) + 1
                    ids[m] = ann_id
                    rle = mask_utils.encode(np.asfortranarray(m.astype(np.uint8)))
                    rle["counts"] = rle["counts"].decode("ascii")
                    obj = scene.objects[i]
                    annotations.append({
                        "id": ann_id, "image_id": image_id,
                        "category_id": voc.terms.index(names[j]) + 1,
                        "segmentation": rle, "area": int(m.sum()),
                        "bbox": [float(v) for v in mask_utils.toBbox(rle)], "iscrowd": 0,
                        "attributes": {
                            "colour_name": names[j], "answer": answers[j], "object": obj.kind,
                            "paint": obj.attributes.get("paint"), "object_index": int(i),
                        },
                    })  # fmt: skip
                if not cv2.imwrite(str(out / "masks" / f"{stem}.png"), ids):
                    raise ColourGymError(f"cannot write {out / 'masks' / f'{stem}.png'}")
                images.append({
                    "id": image_id, "file_name": f"images/{stem}.png",
                    "width": int(frame.image.shape[1]), "height": int(frame.image.shape[0]),
                    "mask_file": f"masks/{stem}.png",
                    "scene": {"scenario": s, "regime": r, "seed": seed, "index": k,
                              "conditions": truth.get("conditions"),
                              "lights": truth.get("lights")},
                })  # fmt: skip
                if progress is not None:
                    progress(len(images), total)
    from colourgym.deploy._model import provenance

    coco = {
        "info": {"description": f"colourgym {scenario} frames",
                 **provenance(made_by="colourgym dataset export", scenario=scenario,
                              regimes=[r for _, r in cells], oracle=oracle, seed=seed, n=n)},
        "licenses": [], "images": images, "annotations": annotations, "categories": categories,
    }  # fmt: skip
    (out / "annotations.json").write_text(json.dumps(coco, indent=1) + "\n")
    return {"images": len(images), "annotations": len(annotations),
            "path": str(out / "annotations.json")}  # fmt: skip


def _writable_folder(out: str | Path) -> Path:
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ColourGymError(f"--out {out} is a file; give a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".colourgym-write-test"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise ColourGymError(f"cannot write in {out}: {exc.strerror or exc}") from None
    return out

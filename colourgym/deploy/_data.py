"""Datasets in and out: rendered frames as COCO, and real labelled samples from files.

Export (:func:`export_dataset`) writes what a detector or a colour model can train on: images,
an instance-mask PNG per frame and ``annotations.json`` in COCO format, with each object's
colour name (the simulated person's slip-free name), the person's answer and the light it
was drawn under.

Import (:func:`read_samples`) reads real labelled samples, one mean sRGB colour and a name
each, and where the file says it the sun's position each was named under, from

- a CSV of ``R,G,B,label`` (the seed paper's form; a header line is optional), or of
  ``R,G,B,label,sun_elevation,sun_azimuth``;
- a COCO folder (``annotations.json`` beside its images): each annotation's region (RLE,
  polygons or its box) with its ``colour_name`` attribute, or its category's name;
- a folder of images with a ``labels.csv`` of ``image,label`` and either ``mask`` (a PNG of
  the region, non-zero inside) or ``x,y,width,height`` (a box), and optionally
  ``sun_elevation,sun_azimuth`` (a teaching session's ``answers/`` is such a folder);
- a ROS 1 bag (read with ``rosbags``, no ROS needed): ``sensor_msgs/Image`` frames on one
  topic, ``sensor_msgs/RegionOfInterest`` regions and ``std_msgs/String`` names on two
  others; the n-th region and the n-th name go together, with the last frame before them.

The sun's position (:attr:`Samples.sun`) is the elevation and the azimuth from the camera's
heading, degrees, as a teaching session keeps it: both given or both empty on a row
(unknown), the elevation within -90 to 90 and the azimuth finite. A model that sees the sun
(``+sun``) is topped up (:meth:`Samples.to_model`) only with samples that all have one.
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
    sun
        The sun's position each was named under, ``(n, 2)``: elevation and azimuth from the
        camera's heading, degrees, a row of NaN where it is not known; ``None`` where the
        files gave no sun at all.
    """

    X: np.ndarray
    labels: np.ndarray
    group: np.ndarray
    groups: tuple[dict, ...]
    sun: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.sun is not None:
            sun = np.asarray(self.sun, dtype=np.float64)
            if sun.shape != (len(self.X), 2):
                raise ColourGymError(
                    f"the samples' sun positions are (n, 2) for {len(self.X)} samples, got "
                    f"shape {sun.shape}"
                )
            object.__setattr__(self, "sun", sun)

    def __len__(self) -> int:
        return len(self.X)

    def without_sun(self) -> np.ndarray:
        """Which samples have no sun position, ``(n,)`` bool (all of them without :attr:`sun`)."""
        if self.sun is None:
            return np.ones(len(self.X), bool)
        return np.isnan(self.sun).any(axis=1)

    def sources(self, which: np.ndarray | None = None) -> list[str]:
        """The ``source`` of the groups of the samples ``which`` (bool; all if ``None``)."""
        gs = np.unique(self.group if which is None else self.group[which])
        return list(dict.fromkeys(str(self.groups[int(g)].get("source", "?")) for g in gs))

    def model_inputs(self, pipeline) -> np.ndarray:
        """The samples as a model of ``pipeline`` takes them: each sun after its colour (``+sun``).

        Refused (:func:`~colourgym.deploy._pretrain.check_data_pipeline`) for a pipeline that
        sees the sun where a sample has none, and for one that divides out the frame's light.
        """
        from colourgym.deploy._pretrain import check_data_pipeline
        from colourgym.learners._pipeline import check_sun

        check_data_pipeline(pipeline, self)
        if pipeline.sun_feature:
            assert self.sun is not None  # every sample has its sun, checked above
            return np.hstack([self.X, check_sun(self.sun, len(self.X))])
        return self.X

    def to_model(self, model):
        """``model`` (a :class:`~colourgym.deploy.ColourModel`) with these samples added.

        For a model that sees the sun's position (``+sun``) each sample's :attr:`sun` goes
        after its colour, and samples without one are refused; other models take the colours
        alone.
        """
        X = self.model_inputs(model.pipeline)
        out = model
        for gi, g in enumerate(self.groups):
            sel = self.group == gi
            if sel.any():
                out = out.with_samples(X[sel], list(self.labels[sel]), group=g)
        return out


def join_samples(parts: Sequence[Samples]) -> Samples:
    """The samples of ``parts``, one after another; suns NaN where a part had none."""
    if not parts:
        raise ColourGymError("no labelled sample found")
    if len(parts) == 1:
        return parts[0]
    sun = None
    if any(p.sun is not None for p in parts):
        sun = np.vstack([np.full((len(p), 2), np.nan) if p.sun is None else p.sun
                         for p in parts])  # fmt: skip
    offsets = np.cumsum([0] + [len(p.groups) for p in parts[:-1]])
    return Samples(
        np.vstack([p.X for p in parts]), np.concatenate([p.labels for p in parts]),
        np.concatenate([p.group + k for p, k in zip(parts, offsets, strict=True)]).astype(np.int16),
        tuple(g for p in parts for g in p.groups), sun,
    )  # fmt: skip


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


def _samples(X, labels, group, groups, sun=None) -> Samples:
    if not len(X):
        raise ColourGymError("no labelled sample found")
    return Samples(np.asarray(X, np.float64).reshape(-1, 3), np.asarray(labels, dtype=str),
                   np.asarray(group, np.int16), tuple(groups),
                   None if sun is None else np.asarray(sun, np.float64).reshape(-1, 2))  # fmt: skip


#: The columns of a sample's sun position (degrees), as a teaching session writes them.
SUN_COLUMNS = ("sun_elevation", "sun_azimuth")


def read_sun(elevation: str | None, azimuth: str | None, what: str) -> tuple[float, float]:
    """A row's sun position from its two columns' texts, ``(nan, nan)`` where both are empty.

    The one check of ``sun_elevation``, ``sun_azimuth`` columns (CSV samples, image folders,
    a session's answers and their archives): both or neither, the elevation within -90 to
    90 degrees, the azimuth finite; otherwise one line starting with ``what``.
    """
    el, az = (elevation or "").strip(), (azimuth or "").strip()
    if not el and not az:
        return (np.nan, np.nan)
    if not el or not az:
        raise ColourGymError(f"{what}: give both sun_elevation and sun_azimuth, or neither")
    from colourgym.learners._pipeline import check_sun  # the one rule for a sun's position

    try:
        sun = check_sun([float(el), float(az)])[0]
    except (ValueError, ColourGymError):
        raise ColourGymError(
            f"{what}: sun_elevation must be -90 to 90 degrees and sun_azimuth finite degrees, "
            f"got {el!r}, {az!r}"
        ) from None
    return float(sun[0]), float(sun[1])


def read_csv_samples(path: Path) -> Samples:
    """``R,G,B,label`` rows (0-255); a first line that is not numbers is a header.

    Rows of ``R,G,B,label,sun_elevation,sun_azimuth`` give each sample's sun position too
    (degrees; both empty where it is not known). The first line says which form the file is.
    """
    X: list[list[float]] = []
    labels: list[str] = []
    suns: list[tuple[float, float]] = []
    width = None
    try:
        with open(path, newline="", encoding="utf-8") as f:
            for lineno, row in enumerate(csv.reader(f), 1):
                if not row or all(not c.strip() for c in row):
                    continue
                if width is None:
                    if len(row) not in (4, 6):
                        raise ColourGymError(
                            f"{path} line {lineno}: expected 4 fields R,G,B,label (or 6: "
                            f"R,G,B,label,sun_elevation,sun_azimuth), got {len(row)}"
                        )
                    width = len(row)
                if len(row) != width:
                    form = "R,G,B,label" if width == 4 else "R,G,B,label,sun_elevation,sun_azimuth"
                    raise ColourGymError(
                        f"{path} line {lineno}: expected {width} fields {form}, got {len(row)}"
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
                if width == 6:
                    suns.append(read_sun(row[4], row[5], f"{path} line {lineno}"))
                X.append(rgb)
                labels.append(row[3].strip())
                if len(X) > MAX_IMPORT:
                    raise ColourGymError(f"{path} holds over {MAX_IMPORT} samples")
    except UnicodeDecodeError:
        raise ColourGymError(f"{path} is not a UTF-8 text file") from None
    return _samples(X, labels, np.zeros(len(X)), [{"source": str(path)}],
                    suns if width == 6 else None)  # fmt: skip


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
    """Images with ``labels.csv``: ``image,label`` and ``mask`` or ``x,y,width,height``.

    With the columns ``sun_elevation`` and ``sun_azimuth`` (both or neither), each row's sun
    position, degrees (both empty where it is not known), as a teaching session writes it.
    """
    path = folder / "labels.csv"
    X, labels = [], []
    suns: list[tuple[float, float]] = []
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
            with_sun = cols & set(SUN_COLUMNS)
            if len(with_sun) == 1:
                raise ColourGymError(
                    f"{path} has a {next(iter(with_sun))} column without its pair; give "
                    "sun_elevation and sun_azimuth, or neither"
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
                if with_sun:
                    suns.append(read_sun(row["sun_elevation"], row["sun_azimuth"], what))
                X.append(_mean(image, mask, what))
                labels.append(row["label"].strip())
    except UnicodeDecodeError:
        raise ColourGymError(f"{path} is not a UTF-8 text file") from None
    return _samples(X, labels, np.zeros(len(X)), [{"source": str(folder)}],
                    suns if with_sun else None)  # fmt: skip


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

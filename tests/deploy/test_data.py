import json

import numpy as np
import pytest

from colourgym.deploy import ColourNamer, export_dataset, read_samples
from colourgym.deploy._evaluate import evaluate
from colourgym.utils import ColourGymError


@pytest.fixture(scope="module")
def coco(tmp_path_factory):
    out = tmp_path_factory.mktemp("coco")
    export_dataset(out, "totems", ["noon", "dusk"], n=3, seed=0)
    return out


def test_coco_export_is_valid_for_pycocotools(coco):
    from pycocotools.coco import COCO

    c = COCO(str(coco / "annotations.json"))
    assert len(c.getImgIds()) == 6
    anns = c.loadAnns(c.getAnnIds())
    assert anns
    import cv2

    for ann in anns:
        img = c.loadImgs(ann["image_id"])[0]
        mask = c.annToMask(ann).astype(bool)
        assert mask.sum() == ann["area"] > 0
        ids = cv2.imread(str(coco / img["mask_file"]), cv2.IMREAD_UNCHANGED)
        assert ids.dtype == np.uint16 and np.array_equal(ids == ann["id"], mask)
        a = ann["attributes"]
        assert a["colour_name"] == c.loadCats(ann["category_id"])[0]["name"]
        assert a["object"] == "totem" and isinstance(a["answer"], str)
        assert img["scene"]["regime"] in ("noon", "dusk") and img["scene"]["lights"]


def test_coco_export_is_reproducible(coco, tmp_path):
    export_dataset(tmp_path, "totems", ["noon", "dusk"], n=3, seed=0)
    a = json.loads((coco / "annotations.json").read_text())
    b = json.loads((tmp_path / "annotations.json").read_text())
    a["info"].pop("date"), b["info"].pop("date")
    assert a == b
    assert (coco / "images" / "000001.png").read_bytes() == (
        tmp_path / "images" / "000001.png"
    ).read_bytes()


def test_coco_import_gives_the_mean_colours_of_the_masks(coco):
    import cv2

    s = read_samples(coco)
    data = json.loads((coco / "annotations.json").read_text())
    assert len(s) == len(data["annotations"])
    first = data["annotations"][0]
    img = cv2.imread(str(coco / "images" / "000001.png"))[..., ::-1]
    ids = cv2.imread(str(coco / "masks" / "000001.png"), cv2.IMREAD_UNCHANGED)
    assert np.allclose(s.X[0], img[ids == first["id"]].mean(axis=0))
    assert s.labels[0] == first["attributes"]["colour_name"]
    assert {g["regime"] for g in s.groups} == {"noon", "dusk"}


def test_csv_import(tmp_path):
    p = tmp_path / "paper.csv"
    p.write_text("R,G,B,label\n200,20,20,red\n\n10,10,200,Blue\n")
    s = read_samples(p)
    assert s.X.tolist() == [[200, 20, 20], [10, 10, 200]] and list(s.labels) == ["red", "Blue"]


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("1,2,3\n", "expected 4 fields"),
        ("1,2,3,red\n1,x,3,red\n", "must be numbers"),
        ("1,2,300,red\n", "must be 0-255"),
        ("1,2,3,\n", "label is empty"),
        ("R,G,B,label\n", "no labelled sample"),
    ],
)
def test_csv_import_refuses_bad_rows(tmp_path, text, match):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(ColourGymError, match=match):
        read_samples(p)


def test_csv_import_with_suns(tmp_path):
    p = tmp_path / "sun.csv"
    p.write_text("R,G,B,label,sun_elevation,sun_azimuth\n200,20,20,red,12.5,-30\n"
                 "10,10,200,Blue,,\n20,200,20,green, -3 , 400\n")  # fmt: skip
    s = read_samples(p)
    assert s.X.tolist() == [[200, 20, 20], [10, 10, 200], [20, 200, 20]]
    assert list(s.labels) == ["red", "Blue", "green"]
    assert s.sun is not None and s.sun.shape == (3, 2)
    assert s.sun[0].tolist() == [12.5, -30] and s.sun[2].tolist() == [-3, 400]
    assert np.isnan(s.sun[1]).all() and s.without_sun().tolist() == [False, True, False]
    p.write_text("200,20,20,red,12.5,-30\n")  # no header
    assert read_samples(p).sun.tolist() == [[12.5, -30]]
    p.write_text("200,20,20,red\n")  # the seed paper's form: no sun at all
    plain = read_samples(p)
    assert plain.sun is None and plain.without_sun().tolist() == [True]


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("1,2,3,red,91,0\n", r"line 1: sun_elevation must be -90 to 90 degrees .*'91'"),
        ("1,2,3,red,nan,0\n", r"line 1: sun_elevation must be -90 to 90"),
        ("h,h,h,h,h,h\n1,2,3,red,10,inf\n", r"line 2: .*sun_azimuth finite degrees"),
        ("1,2,3,red,10,east\n", r"line 1: .*sun_azimuth finite degrees, got '10', 'east'"),
        ("1,2,3,red,10,\n", r"line 1: give both sun_elevation and sun_azimuth, or neither"),
        ("1,2,3,red,1,2\n1,2,3,red\n", r"line 2: expected 6 fields R,G,B,label,sun_elevation,"),
        ("1,2,3,red\n1,2,3,red,1,2\n", r"line 2: expected 4 fields R,G,B,label, got 6"),
        ("1,2,3,red,4\n", r"line 1: expected 4 fields R,G,B,label \(or 6: .*got 5"),
    ],
)
def test_csv_import_refuses_bad_suns(tmp_path, text, match):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(ColourGymError, match=match):
        read_samples(p)


def test_image_folder_with_suns(tmp_path):
    import cv2

    img = np.zeros((20, 30, 3), np.uint8)
    img[2:8, 3:9] = (250, 10, 10)
    cv2.imwrite(str(tmp_path / "a.png"), img[..., ::-1])
    labels = tmp_path / "labels.csv"
    head = "image,label,x,y,width,height,sun_elevation,sun_azimuth\n"
    labels.write_text(head + "a.png,red,3,2,6,6,45.1234,-120.5\na.png,red,3,2,6,6,,\n")
    s = read_samples(tmp_path)
    assert s.sun[0].tolist() == [45.1234, -120.5] and np.isnan(s.sun[1]).all()
    labels.write_text("image,label,x,y,width,height\na.png,red,3,2,6,6\n")
    assert read_samples(tmp_path).sun is None
    labels.write_text(head + "a.png,red,3,2,6,6,1,2\na.png,red,3,2,6,6,-90.5,0\n")
    with pytest.raises(ColourGymError, match=r"labels\.csv line 3: sun_elevation must be -90"):
        read_samples(tmp_path)
    labels.write_text(head + "a.png,red,3,2,6,6,,7\n")
    with pytest.raises(ColourGymError, match=r"labels\.csv line 2: give both sun_elevation"):
        read_samples(tmp_path)
    labels.write_text("image,label,x,y,width,height,sun_azimuth\na.png,red,3,2,6,6,7\n")
    with pytest.raises(ColourGymError, match=r"a sun_azimuth column without its pair"):
        read_samples(tmp_path)


def test_joined_samples_keep_their_suns(tmp_path):
    from colourgym.deploy._data import Samples, join_samples

    a, b, c = tmp_path / "a.csv", tmp_path / "b.csv", tmp_path / "c.csv"
    a.write_text("1,2,3,red\n")
    b.write_text("4,5,6,green,10,20\n7,8,9,blue,-5,90\n")
    c.write_text("9,9,9,white\n")
    both = join_samples([read_samples(p) for p in (a, b, c)])
    assert both.X.tolist() == [[1, 2, 3], [4, 5, 6], [7, 8, 9], [9, 9, 9]]
    assert both.group.tolist() == [0, 1, 1, 2] and both.sources() == [str(a), str(b), str(c)]
    assert both.without_sun().tolist() == [True, False, False, True]
    assert both.sun[1:3].tolist() == [[10, 20], [-5, 90]]
    assert both.sources(both.without_sun()) == [str(a), str(c)]
    assert join_samples([read_samples(a), read_samples(c)]).sun is None
    with pytest.raises(ColourGymError, match=r"\(n, 2\) for 1 samples, got shape \(1, 3\)"):
        Samples(np.zeros((1, 3)), np.array(["red"]), np.zeros(1, int), ({},), np.zeros((1, 3)))


def test_image_folder_with_masks_and_boxes(tmp_path):
    import cv2

    img = np.zeros((20, 30, 3), np.uint8)
    img[2:8, 3:9] = (250, 10, 10)
    img[10:18, 20:28] = (10, 10, 250)
    cv2.imwrite(str(tmp_path / "a.png"), img[..., ::-1])
    m = np.zeros((20, 30), np.uint8)
    m[10:18, 20:28] = 255
    cv2.imwrite(str(tmp_path / "a_mask.png"), m)
    (tmp_path / "labels.csv").write_text(
        "image,label,mask,x,y,width,height\na.png,red,,3,2,6,6\na.png,blue,a_mask.png,,,,\n"
    )
    s = read_samples(tmp_path)
    assert s.X.tolist() == [[250, 10, 10], [10, 10, 250]]
    (tmp_path / "labels.csv").write_text("image,label,x,y,width,height\na.png,red,25,2,9,6\n")
    with pytest.raises(ColourGymError, match="not inside the 30x20 image"):
        read_samples(tmp_path)


def test_ros_bag_import(tmp_path):
    pytest.importorskip("rosbags")
    from rosbags.rosbag1 import Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC)
    Image = store.types["sensor_msgs/msg/Image"]
    Roi = store.types["sensor_msgs/msg/RegionOfInterest"]
    String = store.types["std_msgs/msg/String"]
    Header = store.types["std_msgs/msg/Header"]
    Time = store.types["builtin_interfaces/msg/Time"]
    img = np.zeros((10, 12, 3), np.uint8)
    img[:, :6] = (200, 30, 30)
    img[:, 6:] = (30, 200, 30)
    path = tmp_path / "answers.bag"
    with Writer(path) as w:
        ci = w.add_connection("/camera/image", Image.__msgtype__, typestore=store)
        cr = w.add_connection("/teach/roi", Roi.__msgtype__, typestore=store)
        cl = w.add_connection("/teach/label", String.__msgtype__, typestore=store)
        msg = Image(
            Header(0, Time(1, 0), "cam"),
            10,
            12,
            "bgr8",
            0,
            36,
            np.ascontiguousarray(img[..., ::-1]).reshape(-1),
        )
        w.write(ci, 1, store.serialize_ros1(msg, Image.__msgtype__))
        for t, (x, name) in enumerate([(0, "red"), (6, "green")]):
            w.write(cr, 2 + 2 * t, store.serialize_ros1(Roi(x, 0, 10, 6, False), Roi.__msgtype__))
            w.write(cl, 3 + 2 * t, store.serialize_ros1(String(name), String.__msgtype__))
    s = read_samples(path)
    assert s.X.tolist() == [[200, 30, 30], [30, 200, 30]] and list(s.labels) == ["red", "green"]


def test_evaluate_on_data_and_on_simulation(model_file, tmp_path):
    namer = ColourNamer.load(model_file, lut_cells=64)
    p = tmp_path / "d.csv"
    p.write_text("250,250,250,white\n200,15,15,red\n15,15,200,purple\n")
    r = evaluate(namer, data=read_samples(p))
    assert r["n"] == 3 and len(r["confusion"]) == len(namer.names)
    assert sum(map(sum, r["confusion"])) == 3
    sim = evaluate(namer, scenarios=["totems"], regimes=["noon", "fog"], n=60, seed=0)
    assert [g["regime"] for g in sim["groups"]] == ["noon", "fog"]
    assert sim["groups"][0]["accuracy"] > sim["groups"][1]["accuracy"]
    again = evaluate(namer, scenarios=["totems"], regimes=["noon", "fog"], n=60, seed=0)
    assert again == sim


@pytest.mark.parametrize(
    ("path", "match"),
    [("nope.csv", "no data at"), ("x.txt", "unknown data file type")],
)
def test_unknown_data(tmp_path, path, match):
    if path == "x.txt":
        (tmp_path / path).write_text("hi")
    with pytest.raises(ColourGymError, match=match):
        read_samples(tmp_path / path)

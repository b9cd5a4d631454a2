"""The illuminant report: every estimator scored on held-out frames whose light is known."""

import json

import numpy as np
import pytest

from colourgym.bench._illuminants import (
    TRAIN_SEED_BASE,
    format_illuminant_report,
    illuminant_report,
    lit_frames,
    pooled_median,
)
from colourgym.learners import ESTIMATORS, estimate_light


@pytest.fixture(scope="module")
def report():
    return illuminant_report(
        n_train=4, n_test=3, scenarios=("buoys",), regimes=("noon", "sunset"),
        width=160, height=120,
    )  # fmt: skip


def test_lit_frames_hold_each_frames_light_and_what_the_estimators_make_of_it(renderer):
    data = lit_frames("buoys", "sunset", range(3), width=160, height=120, renderer=renderer,
                      keep_images=1)  # fmt: skip
    assert data["truth"].shape == (3, 3) and (data["truth"][:, 1] == 1).all()
    assert (data["truth"][:, 0] > data["truth"][:, 2]).all()  # a sunset's light is red
    assert len(data["object_truth"]) == len(data["object_statistics"]) > 0
    for method in ESTIMATORS:
        assert data["estimates"][method].shape == (3, 3)
        assert data["object_estimates"][method].shape == data["object_truth"].shape
    # The first frame, kept, gives the estimate recorded for it.
    np.testing.assert_allclose(
        estimate_light(data["images"][0], "white-patch"), data["estimates"]["white-patch"][0]
    )
    again = lit_frames("buoys", "sunset", range(3), width=160, height=120, renderer=renderer)
    np.testing.assert_array_equal(again["truth"], data["truth"])  # seeded


def test_the_report_scores_every_estimator_on_held_out_frames(report):
    assert set(report["cells"]) == {"buoys/noon", "buoys/sunset"}
    for cell in report["cells"].values():
        assert set(cell) == {*ESTIMATORS, "learned"}
        for scores in cell.values():
            assert scores["frame"]["reproduction"]["n"] == 3
            assert np.isfinite(scores["frame"]["reproduction"]["median"])
    assert set(report["ms_per_frame"]) == {*ESTIMATORS, "learned"}
    assert TRAIN_SEED_BASE > 3  # training seeds are not the held-out ones (0, 1, 2)
    json.dumps(report, allow_nan=False)  # strict JSON: p = inf is written as "inf"


def test_the_pooled_median_is_the_median_of_every_frame(report):
    values = report["cells"]["buoys/noon"]["grey-world"]["frame"]["reproduction"]["values"]
    assert pooled_median(report, "noon", "grey-world", "frame", "reproduction") == (
        pytest.approx(np.median(values))
    )
    text = format_illuminant_report(report)
    assert "Gehler-Shi" in text and "learned" in text
    # frames, objects, and the learned estimator of the sampler's thumbnails
    assert text.count("\nnoon ") == 3 and text.count("\nsunset ") == 3
    sampler = report["cells"]["buoys/noon"]["learned"]["sampler"]["reproduction"]
    assert sampler["n"] == report["cells"]["buoys/noon"]["learned"]["frame"]["reproduction"]["n"]
    assert set(report["estimators"]) == {"frames", "sampler"}
    # and a row per scenario and regime, its learned column the cell's own median
    row = next(line for line in text.splitlines() if line.startswith("buoys    noon"))
    learned = report["cells"]["buoys/noon"]["learned"]["frame"]["reproduction"]["median"]
    assert row.split()[-1] == f"{learned:.2f}"


def test_the_guides_example_runs_and_grey_edge_is_off_at_sunset(docs):
    code = docs.block("experiments/illuminant.md", "python", "render_with_light")
    printed, namespace = [], {}
    namespace["print"] = lambda *a: printed.append(a)
    exec(compile(code, "illuminant.md", "exec"), namespace)
    (error,) = printed[0]
    # A sunset frame is mostly sky and water: a classical estimate is degrees off, not exact.
    assert 1.0 < float(error) < 60.0
    assert namespace["per_object"].shape == (len(namespace["frame"].masks), 3)

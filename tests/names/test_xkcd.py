import numpy as np

from colourgym.names import BASIC_TERMS, head_term, xkcd_naming_data


def test_head_word_mapping():
    assert head_term("xkcd:light blue") == "blue"
    assert head_term("xkcd:navy") == "blue"
    assert head_term("xkcd:maroon") == "red"
    assert head_term("xkcd:teal") is None  # ambiguous heads are left out


def test_naming_data_covers_every_basic_term_and_has_anchors():
    data = xkcd_naming_data()
    assert set(data.terms) == set(BASIC_TERMS)
    assert len(data.lab) == len(data.terms) == len(data.names) > 700
    anchors = np.array([n == "anchor" for n in data.names])
    white = anchors & (data.terms == "white")
    black = anchors & (data.terms == "black")
    assert (data.lab[white, 0] >= 92).all() and (data.lab[black, 0] <= 25).all()


def test_xkcd_red_centroid_is_reddish_in_lab():
    data = xkcd_naming_data()
    red = data.lab[[n == "red" for n in data.names]][0]
    assert red[1] > 50 and red[0] > 30


def test_grey_anchors_run_along_the_neutral_axis_between_black_and_white():
    data = xkcd_naming_data()
    grey = np.array([n == "anchor" for n in data.names]) & (data.terms == "grey")
    assert grey.sum() == 36
    assert (data.lab[grey, 0] > 25).all() and (data.lab[grey, 0] < 92).all()
    assert (np.abs(data.lab[grey, 1:]) <= 3).all()

"""Figures drawn outside pyplot: a user's backend, open figures and notebook are left alone.

A :class:`matplotlib.figure.Figure` made directly belongs to no pyplot manager, so drawing one
neither switches the backend (no ``matplotlib.use``) nor leaves a figure open; ``savefig``
renders it with the Agg canvas for raster formats.
"""

from __future__ import annotations

from typing import Any


def figure(**kwargs: Any):
    """A new :class:`matplotlib.figure.Figure` (``figsize``, ``dpi``, ``layout``, ...)."""
    from matplotlib.figure import Figure

    return Figure(**kwargs)


def subplots(nrows: int = 1, ncols: int = 1, *, figsize=None, dpi=None, layout=None, **kwargs):
    """``(figure, axes)`` as ``pyplot.subplots`` gives them, without pyplot."""
    fig = figure(figsize=figsize, dpi=dpi, layout=layout)
    return fig, fig.subplots(nrows, ncols, **kwargs)

"""The names ``colourgym teach`` starts the server with: the station, its app, the loopback rule.

The station is :mod:`colourgym.teach._station`, the routes :mod:`colourgym.teach._routes`
and what guards them :mod:`colourgym.teach._guard`.
"""

from __future__ import annotations

from colourgym.teach._guard import is_loopback
from colourgym.teach._routes import create_app
from colourgym.teach._station import Station

__all__ = ["Station", "create_app", "is_loopback"]

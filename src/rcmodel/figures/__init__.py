"""Plotly figure builders (no model logic): each takes model results and returns a ``go.Figure``.

One module per figure family: ``workspace`` (paper Fig. 2), ``energy`` (Fig. 4), ``maps``
(Fig. 3), ``sprint`` (Fig. 5), ``sensitivity`` (tornado chart, Monte-Carlo band),
``reproduction`` (cuts through the maps).
``setup_notebook()`` selects the renderer that makes figures show in the static book with no
network (see ``renderer``); ``glue`` is ``myst_nb.glue`` where myst-nb is installed and a
plain display elsewhere (the lean Binder environment).
"""

from .energy import energy_vs_alpha, energy_vs_speed
from .maps import energy_map, speed_map
from .renderer import glue, setup_notebook
from .sensitivity import speed_band, tornado
from .workspace import workspace

__all__ = ["energy_map", "energy_vs_alpha", "energy_vs_speed", "glue", "setup_notebook", "speed_band",
           "speed_map", "tornado", "workspace"]

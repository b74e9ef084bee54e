"""The report's screens (Chapter 5) in the browser: ``crane-sim ui``.

:func:`create_app` builds the Flask application over a runs folder; the pages use the
public API (:mod:`crane_model.ui.engine`), the configuration files of
:mod:`crane_model.vehicles` and the run directories of :mod:`crane_model.results`, so
the screens and the command line see the same configurations and runs.
"""

from .app import create_app

__all__ = ["create_app"]

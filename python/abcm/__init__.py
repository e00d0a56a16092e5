# SPDX-License-Identifier: BSD-3-Clause
"""abcm: Active Boundary Component Models for garment openings (robotic dressing).

The C++ library through pybind11. Point sets are numpy arrays of shape (n, 3) (a point
per row) or (3, n), float32 or float64, read in place; results are (n, 3) arrays.

- core (this module): writhe, relative_opening_size, resample_closed, ...; Garment,
  GarmentGeometry, GarmentParameters, make_garment, default_garment_geometry
- abcm.perception: Tracker, TrackerSettings, OrganizedCloud, boundary_error, ...
- abcm.init: initialise_rgbd (colour and depth arrays to a garment model)
- abcm.sim: Scenario (simulated scenes, frames, ground truth), templates

See docs/integration.md ("Python") and docs/python_lift.py.
"""
import os as _os

from ._abcm import *  # noqa: F401,F403
from ._abcm import init, perception, sim  # noqa: F401
from ._abcm import __doc__ as _ext_doc  # noqa: F401


def _installed_templates():
    """The shipped templates of an installed package: <prefix>/share/abcm/templates next to
    <prefix>/lib/python3/dist-packages/abcm; None in a build tree (the library knows its own)."""
    here = _os.path.dirname(_os.path.abspath(__file__))
    prefix = here
    for _ in range(4):
        prefix = _os.path.dirname(prefix)
    candidate = _os.path.join(prefix, "share", "abcm", "templates")
    return candidate if _os.path.isdir(candidate) else None


_dir = _os.environ.get("ABCM_TEMPLATE_DIR") or _installed_templates()
if _dir:
    sim._set_template_directory(_dir)
del _dir

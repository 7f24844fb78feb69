"""Kinema for Python: BVH motion capture as NumPy arrays.

>>> import kinema
>>> motion = kinema.load("walk.bvh")
>>> positions = motion.positions()          # (frames, points, 3) float32
>>> motion.point_names[:3]
['Hips', 'LeftUpLeg', 'LeftLeg']

The reference is ``docs/python.md`` and the type stubs beside this file.
"""

from ._errors import ParseError, ParseWarning
from ._kinema import Motion, __version__, compare, load, load_dir

__all__ = [
    "Motion",
    "ParseError",
    "ParseWarning",
    "__version__",
    "compare",
    "load",
    "load_dir",
]


def _unpickle(text, translation, path):
    """Rebuilds a pickled Motion (its BVH text, translation mode and path)."""
    return Motion._from_pickle(text, translation, path)

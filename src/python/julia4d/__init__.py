"""julia4d: ray-traced four-dimensional quaternion Julia sets, from Python.

Scenes and timelines load from YAML files or dicts; keys are set by name (the registry and the
errors of ``julia4d render --set``); ``render`` returns a Frame whose NumPy arrays are views of
the rendered buffers; ``animate`` writes frames or a video through the pipeline of
``julia4d animate``. See docs/python.md.
"""

from ._julia4d import (Error, Frame, InputError, Scene, Timeline, __version__, animate, keys,
                       load_scene, load_timeline, render)

__all__ = ["Error", "Frame", "InputError", "Scene", "Timeline", "animate", "keys", "load_scene",
           "load_timeline", "render", "__version__"]

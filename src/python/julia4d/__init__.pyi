# Type stubs for the julia4d Python module (src/python/module.cpp; docs/python.md).
import os
from typing import Any, Callable, Dict, List, Literal, Mapping, Optional, Sequence, TypedDict, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, "os.PathLike[str]"]
KeyValue = Union[float, int, str, None, Sequence[float], npt.ArrayLike]

class InputError(ValueError):
    """Bad input: 'file:line:column: error: key: message', as the command line prints it."""

    file: str
    line: int  # 1-based; 0 when unknown
    column: int
    key: str
    message: str

class Error(RuntimeError):
    """A failure outside the input (I/O, codec, a missing module)."""

class KeyRange(TypedDict):
    min: float
    max: float
    min_exclusive: bool
    max_exclusive: bool

class KeyInfo(TypedDict):
    name: str
    type: Literal["number", "integer", "vector2", "vector3", "vector4", "enum", "number_or_auto"]
    default: Any
    doc: str
    choices: Optional[List[str]]
    components: Optional[List[str]]
    range: Optional[KeyRange]

class Scene:
    """A scene: every key of `julia4d keys`, with where each value came from."""

    def __init__(self) -> None: ...
    def set(self, key: str, value: KeyValue) -> None:
        """Sets a key by name as `--set key=value` does, then checks the whole scene."""
    def __setitem__(self, key: str, value: KeyValue) -> None: ...
    def get(self, key: str) -> Any:
        """A float or int, a list for a vector, a str for an enum, None for auto."""
    def __getitem__(self, key: str) -> Any: ...
    def copy(self) -> Scene: ...
    def validate(self) -> None: ...
    def render(self, passes: Union[bool, Sequence[str]] = False, threads: int = 0) -> Frame: ...
    @property
    def yaml(self) -> str: ...
    @property
    def file(self) -> str: ...

class Timeline:
    """A timeline: a base scene, a frame rate and tracks."""

    @property
    def frame_count(self) -> int: ...
    @property
    def fps(self) -> float: ...
    @property
    def file(self) -> str: ...
    @property
    def hash(self) -> str: ...
    def __len__(self) -> int: ...
    def sample(self, frame: int, preview: bool = False) -> Scene:
        """Frame `frame`'s fully interpolated scene, as `julia4d sample` prints it."""
    def set(self, key: str, value: KeyValue) -> None:
        """Sets a key of the base scene as `julia4d animate --set` does."""

class Frame:
    """A rendered image; its arrays are views of the frame's own buffers (no copies)."""

    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def rgba(self) -> npt.NDArray[np.float32]:
        """(height, width, 4): linear RGB and coverage, the EXR's R G B A."""
    @property
    def depth(self) -> npt.NDArray[np.float32]:
        """(height, width): ray parameter t of the nearest hit, +inf where every ray missed."""
    @property
    def passes(self) -> Dict[str, npt.NDArray[np.float32]]:
        """'N', 'P' (x y z w), 'diffuse', 'specular', ... (R G B): (height, width, channels)."""
    @property
    def channels(self) -> List[str]: ...
    @property
    def stats(self) -> Dict[str, Any]: ...
    def _repr_png_(self) -> bytes: ...
    def png(self) -> bytes: ...
    def save(self, path: PathLike) -> None: ...

def load_scene(source: Union[PathLike, Mapping[str, Any]]) -> Scene: ...
def load_timeline(source: Union[PathLike, Mapping[str, Any]]) -> Timeline: ...
def render(scene: Scene, passes: Union[bool, Sequence[str]] = False, threads: int = 0) -> Frame: ...
def keys() -> List[KeyInfo]: ...
def animate(
    timeline: Union[Timeline, PathLike, Mapping[str, Any]],
    path: PathLike,
    *,
    frames: Union[str, int, range, None] = None,
    shard: Optional[str] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
    preview: bool = False,
    threads: int = 0,
    resume: bool = False,
    passes: bool = True,
    codec: Optional[str] = None,
    crf: Optional[int] = None,
    preset: Union[str, int, None] = None,
    bitrate: Optional[int] = None,
    pix_fmt: Optional[str] = None,
    keep_frames: Optional[PathLike] = None,
) -> Dict[str, Any]: ...

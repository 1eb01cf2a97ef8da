"""Type stubs of the compiled core (see proctex/__init__.py for the public API)."""

from typing import List, Optional, Tuple

import numpy as np
import numpy.typing as npt

class ProctexError(ValueError):
    line: Optional[int]
    column: Optional[int]
    node: Optional[str]
    key: Optional[str]
    message: str

class Graph:
    @staticmethod
    def preset(name: str) -> "Graph": ...
    @staticmethod
    def from_toml(text: str, file: Optional[str] = None) -> "Graph": ...
    @staticmethod
    def load(path: str) -> "Graph": ...
    @property
    def outputs(self) -> List[str]: ...
    @property
    def toml(self) -> str: ...
    @property
    def seed(self) -> int: ...
    def channels(self, output: Optional[str] = None) -> int: ...
    def _render(
        self,
        width: int,
        height: int,
        output: Optional[str] = None,
        region: Tuple[float, float, float, float] = (0.0, 0.0, 1.0, 1.0),
        t: float = 0.0,
        z: float = 0.0,
        seed: Optional[int] = None,
        tileable: bool = False,
        threads: Optional[int] = None,
        rect: Optional[Tuple[int, int, int, int]] = None,
        footprint: bool = False,
    ) -> Tuple[npt.NDArray[np.float32], int]: ...
    def _eval_point(self, x: float, y: float, z: Optional[float] = None, t: Optional[float] = None) -> float: ...
    def _eval(
        self,
        x: npt.NDArray[np.float32],
        y: npt.NDArray[np.float32],
        z: Optional[npt.NDArray[np.float32]],
        t: Optional[npt.NDArray[np.float32]],
        out: npt.NDArray[np.float32],
        output: Optional[str] = None,
        threads: Optional[int] = None,
    ) -> None: ...

def bake(
    graph: Graph,
    folder: str,
    size: int = 512,
    tileable: bool = True,
    threads: Optional[int] = None,
    footprint: bool = False,
) -> List[str]: ...

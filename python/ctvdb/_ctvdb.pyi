"""Stubs of ctvdb's compiled module (python/*.cpp). Use the ctvdb package, which wraps it."""
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

__version__: str

Progress = Optional[Callable[[str, int], Any]]


class InputError(ValueError):
    file: str
    problem: str


class OutputError(OSError):
    file: str


class GlUnavailable(RuntimeError): ...


class Cancelled(RuntimeError): ...


def set_threads(threads: int) -> None: ...
def pore_columns() -> List[str]: ...
def progress_enabled() -> bool: ...
def tf_presets() -> List[str]: ...


class NativeScan:
    path: str
    dims: Tuple[int, int, int]
    spacing: Tuple[float, float, float]
    units: str
    dtype: np.dtype
    in_memory: bool
    chunks: int
    note: str
    content_hash: str
    def info(self, progress: Progress = None) -> Dict[str, Any]: ...
    def window(self, i0: int, j0: int, k0: int, i1: int, j1: int, k1: int) -> np.ndarray: ...
    def histograms(self, progress: Progress = None) -> Dict[str, Any]: ...
    def materials(self, progress: Progress = None) -> Dict[str, Any]: ...


def open_scan(path: str, dims: List[int], type: str, spacing: List[float], endian: str, endian_overrides: bool,
              origin: List[float], crop: List[int], crop_world: List[float], downsample: int, series: str,
              header_bytes: int, air: Optional[float], no_cache: bool, no_lod: bool, quantize: bool, nonfinite: str,
              memory_budget_mb: int, progress: Progress) -> NativeScan: ...


class NativePores:
    settings: Dict[str, Any]
    summary: Dict[str, Any]
    region_pores: Dict[str, List[int]]
    description: str
    def __len__(self) -> int: ...
    def columns(self) -> Dict[str, np.ndarray]: ...
    def labels(self, i0: int, j0: int, k0: int, i1: int, j1: int, k1: int) -> np.ndarray: ...
    def to_vdb(self, path: str, progress: Progress = None) -> None: ...
    def to_csv(self, path: str) -> None: ...
    def to_json(self, path: str) -> None: ...


def find_pores(scan: NativeScan, threshold: Optional[float], min_pore_voxels: Optional[int],
               max_pore_voxels: Optional[int], min_significance: Optional[float], connectivity: int, regions: str,
               progress: Progress) -> NativePores: ...


def render(scan: NativeScan, mode: str, tf: str, preset: str, tf2d: str, clip: List[float], clip_layer: float,
           camera: List[float], size: List[int], step: float, iso: Optional[float], shaded: bool, gradient: str,
           preintegrated: bool, jitter: bool, atlas_budget_mb: Optional[float], background: List[float],
           pores: Optional[NativePores], progress: Progress) -> np.ndarray: ...

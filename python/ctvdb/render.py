"""ctvdb.render: one frame of the GL raycaster, headless (EGL), as an RGBA numpy array."""
from __future__ import annotations

import os
from typing import Any, Callable, List, Optional, Sequence, Union

import numpy as np

from . import _ctvdb
from .pores import Pores
from .scan import Scan

#: A 2D transfer function for mode "fs": every pore red, opaque, over the whole density range.
PORES_TF2D = os.path.join(os.path.dirname(__file__), "data", "pores_red.tf2d")


def transfer_function_presets() -> List[str]:
    """The names ``tf`` takes besides a .tf1d file: "part", "part-translucent", "dense", "pores"."""
    return list(_ctvdb.tf_presets())


def render(scan: Scan, mode: str = "dvr-shaded", tf: Union[None, str, os.PathLike] = None,
           tf2d: Union[None, str, os.PathLike] = None, clip: Optional[Sequence[float]] = None,
           camera: Optional[Sequence[float]] = None, size: Sequence[int] = (512, 512), *, step: float = 1.0,
           iso: Optional[float] = None, shaded: bool = False, clip_layer: float = 0.0, gradient: str = "central",
           preintegrated: bool = False, jitter: bool = False, atlas_budget_mb: Optional[float] = None,
           background: Optional[Sequence[float]] = None, pores: Optional[Pores] = None,
           progress: Optional[Callable[[str, int], Any]] = None) -> np.ndarray:
    """Renders one frame as ``ctvdb render`` does and returns it as (height, width, 4) uint8 RGBA,
    top row first.

    mode: iso, dvr, dvr-shaded, gm-modulated, gm2d, gm2d-shaded, lh, lh-shaded, fs, fs-shaded.
    tf: a preset name (transfer_function_presets(); default "part") or a .tf1d file. tf2d: a
    .tf2d (or .tf1d) file, required for lh and fs. clip: (x0, y0, z0, x1, y1, z1) in voxels,
    inclusive. camera: (azimuth, elevation, distance) in degrees, degrees, box diagonals. size:
    (width, height). pores: for mode fs, the pores of find_pores on this scan: only they are
    coloured (without it, the feature size with the derived settings, as the CLI). background:
    RGBA in [0, 1]. gradient: central (default), precomputed (the same differences stored per
    voxel: one fetch a sample, 8 bytes a voxel more GPU memory) or sobel. Raises
    ctvdb.GlUnavailable where no GL 4.5 context can be made.
    """
    tf_path, preset = "", "part"
    if tf is not None:
        if os.fspath(tf) in transfer_function_presets():
            preset = os.fspath(tf)
        else:
            tf_path = os.fspath(tf)
    return _ctvdb.render(scan._native, mode, tf_path, preset, os.fspath(tf2d) if tf2d is not None else "",
                         list(clip or []), float(clip_layer), list(camera or []), [int(v) for v in size],
                         float(step), iso, bool(shaded), gradient, bool(preintegrated), bool(jitter), atlas_budget_mb,
                         [float(v) for v in background] if background is not None else [],
                         pores._native if pores is not None else None, progress)

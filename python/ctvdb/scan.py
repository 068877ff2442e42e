"""ctvdb.open and ctvdb.Scan: a scan opened within a memory budget, as numpy arrays."""
from __future__ import annotations

import base64
import html
import io
from typing import Any, Callable, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from . import _ctvdb

Progress = Optional[Callable[[str, int], Any]]
_AXES = {"x": 0, "i": 0, "y": 1, "j": 1, "z": 2, "k": 2}


def open(path: str, *, dims: Optional[Sequence[int]] = None, type: Optional[str] = None,
         spacing: Optional[Sequence[float]] = None, endian: Optional[str] = None, header_bytes: int = 0,
         origin: Optional[Sequence[float]] = None, crop: Optional[Sequence[int]] = None,
         crop_world: Optional[Sequence[float]] = None, downsample: int = 1, series: str = "",
         air: Optional[float] = None, memory_budget_mb: int = 0, no_cache: bool = False, no_lod: bool = False,
         quantize: bool = False, nonfinite: str = "refuse", progress: Progress = None) -> "Scan":
    """Opens a scan as ``ctvdb`` does: any format it reads, with the CLI's options.

    dims, type, header_bytes: for headerless raw files (``--dims`` ...). spacing, origin, endian:
    ``--spacing``, ``--origin``, ``--endian`` (they replace what the file says; endian "little" or
    "big", default little for raw voxels without a byte order of their own). crop (I0 J0 K0 I1 J1
    K1, inclusive), crop_world (X0 Y0 Z0 X1 Y1 Z1) and downsample (the mean of N^3 blocks):
    ``--crop``, ``--crop-world``, ``--downsample``, applied while reading. series: DICOM's
    ``--series`` (a SeriesInstanceUID; default the series with the most slices).
    air: ``--air`` (values below it clamped to the background; lossy). memory_budget_mb:
    ``--memory-budget-mb`` (0: 3/4 of the machine's RAM); a scan larger than the budget is worked
    on out of core, in chunks. no_cache, no_lod, quantize, nonfinite: as on the CLI.
    Raises ctvdb.InputError ("FILE: PROBLEM") for bad input.
    """
    native = _ctvdb.open_scan(str(path), list(dims or []), type or "", list(spacing or []), endian or "little",
                              endian is not None, list(origin or []), list(crop or []), list(crop_world or []),
                              int(downsample), str(series), int(header_bytes), air, bool(no_cache), bool(no_lod),
                              bool(quantize), nonfinite, int(memory_budget_mb), progress)
    return Scan(native)


def _axis(axis: Union[int, str]) -> int:
    if isinstance(axis, str):
        if axis.lower() not in _AXES:
            raise ValueError(f"axis: x, y or z (or 0, 1, 2), not {axis!r}")
        return _AXES[axis.lower()]
    if axis not in (0, 1, 2):
        raise ValueError(f"axis: x, y or z (or 0, 1, 2), not {axis!r}")
    return int(axis)


class Scan:
    """A scan opened by :func:`ctvdb.open`.

    Index space is the CLI's: voxel (i, j, k) along x, y, z, i fastest in the file. Arrays come
    in C order (z, y, x): ``window(...)[k, j, i]``. Values are as read, in the scan's own type
    (uint8, int16, uint16 or float32).
    """

    def __init__(self, native: "_ctvdb.NativeScan"):
        self._native = native
        self._info: Optional[Dict[str, Any]] = None

    @property
    def path(self) -> str:
        return self._native.path

    @property
    def dims(self) -> Tuple[int, int, int]:
        """(X, Y, Z) in voxels."""
        return tuple(self._native.dims)

    @property
    def shape(self) -> Tuple[int, int, int]:
        """(Z, Y, X): the shape of the whole scan as an array."""
        x, y, z = self.dims
        return (z, y, x)

    @property
    def spacing(self) -> Tuple[float, float, float]:
        """World units per voxel along x, y, z."""
        return tuple(self._native.spacing)

    @property
    def units(self) -> str:
        return self._native.units

    @property
    def dtype(self) -> np.dtype:
        return self._native.dtype

    @property
    def in_memory(self) -> bool:
        """False where the scan is worked on out of core, in chunks (see ``note``)."""
        return self._native.in_memory

    @property
    def note(self) -> str:
        """How the scan is worked on out of core; empty when it is in memory."""
        return self._native.note

    @property
    def content_hash(self) -> str:
        """The scan's content hash (XXH3 of the voxels, geometry and options), 16 hex digits."""
        return self._native.content_hash

    @property
    def info(self) -> Dict[str, Any]:
        """What ``ctvdb info --json`` prints, with the same keys (out of core the tree's counts,
        leaves, tile_blocks, active_leaves and memory_bytes, are None)."""
        if self._info is None:
            self._info = self._native.info()
        return dict(self._info)

    def window(self, i0: int, j0: int, k0: int, i1: int, j1: int, k1: int) -> np.ndarray:
        """The voxels i0 <= i < i1, j0 <= j < j1, k0 <= k < k1 as an array of shape
        (k1 - k0, j1 - j0, i1 - i0), i.e. (z, y, x). Raises IndexError outside the scan."""
        return self._native.window(int(i0), int(j0), int(k0), int(i1), int(j1), int(k1))

    def slice(self, axis: Union[int, str], index: int) -> np.ndarray:
        """The slice at ``index`` across ``axis`` ("x", "y", "z" or 0, 1, 2): z gives (y, x),
        y gives (z, x), x gives (z, y)."""
        a = _axis(axis)
        if not 0 <= index < self.dims[a]:
            raise IndexError(f"slice {index} is outside the scan's 0..{self.dims[a] - 1} along {'xyz'[a]}")
        lo, hi = [0, 0, 0], list(self.dims)
        lo[a], hi[a] = index, index + 1
        w = self.window(*lo, *hi)
        return w[:, :, 0] if a == 0 else w[:, 0, :] if a == 1 else w[0]

    def histograms(self, progress: Progress = None) -> Dict[str, Any]:
        """The histograms of ``ctvdb histogram`` (README "Histograms"), as numpy arrays:
        ``density`` (256 uint64 counts), ``density_gradient`` (256 x 256 uint64, [gradient bin,
        density bin]), ``density_edges`` (257 bin edges, values as read), ``value_min``,
        ``value_max``, ``gradient_max``. Read from the analysis cache when it is there."""
        return self._native.histograms(progress)

    def materials(self, progress: Progress = None) -> Dict[str, Any]:
        """The material levels ``ctvdb pores`` derives its defaults from: ``peaks`` (air first),
        ``thresholds`` between them (ISO-50), ``noise_sigma``, ``main_material`` (index into peaks)."""
        return self._native.materials(progress)

    def thumbnail_png(self, axis: Union[int, str] = "z", index: Optional[int] = None) -> bytes:
        """A PNG of one slice (default: the middle z slice), grey from the scan's min to max."""
        from matplotlib.image import imsave

        a = _axis(axis)
        image = self.slice(a, self.dims[a] // 2 if index is None else index).astype(np.float64)
        info = self.info
        buffer = io.BytesIO()
        imsave(buffer, image, cmap="gray", vmin=info["min"], vmax=max(info["max"], info["min"] + 1e-12),
               origin="lower", format="png")
        return buffer.getvalue()

    def _repr_html_(self) -> str:
        info = self.info
        rows = [("path", info["path"]), ("format", info["format"]), ("dims", " × ".join(map(str, info["dims"]))),
                ("type", f'{info["type"]} (stored as {info["stored_as"]})'),
                ("spacing", " × ".join(f"{s:g}" for s in info["spacing"]) + f' {info["units"]}'),
                ("values", f'{info["min"]:g} .. {info["max"]:g}'), ("leaves", info["leaves"]),
                ("tree memory", "out of core" if info["memory_bytes"] is None else f'{info["memory_bytes"] / 1e6:.1f} MB'),
                ("lossy", info["lossy"])]
        table = "".join(f"<tr><th style='text-align:left'>{html.escape(str(k))}</th><td>{html.escape(str(v))}</td></tr>"
                        for k, v in rows)
        png = base64.b64encode(self.thumbnail_png()).decode("ascii")
        return (f"<div style='display:flex;gap:1em;align-items:flex-start'><table>{table}</table>"
                f"<img alt='middle z slice' src='data:image/png;base64,{png}' style='max-width:256px'/></div>")

    def __repr__(self) -> str:
        x, y, z = self.dims
        return f"<ctvdb.Scan {self.path!r} {x}x{y}x{z} {np.dtype(self.dtype).name}{'' if self.in_memory else ' out of core'}>"

"""The CLI's scan and pore options for the Python commands (ctvdb report, ctvdb batch), with the
same names and help as ``ctvdb pores``, and their keyword arguments for ctvdb.open and
ctvdb.find_pores."""
from __future__ import annotations

import argparse
from typing import Any, Dict, List

SCAN_DEFAULTS = {"dims": None, "type": None, "spacing": None, "endian": None, "header_bytes": 0, "origin": None,
                 "crop": None, "crop_world": None, "downsample": 1, "series": "", "air": None,
                 "no_cache": False, "no_lod": False, "quantize": False, "nonfinite": "refuse", "memory_budget_mb": 0}
PORE_DEFAULTS = {"threshold": None, "min_pore_voxels": None, "max_pore_voxels": None, "min_significance": None,
                 "connectivity": 6}
SCAN_KEYS = tuple(SCAN_DEFAULTS)
PORE_KEYS = tuple(PORE_DEFAULTS)
# Options that never change a result (the cache, the levels of detail, out of core or not).
RESULT_NEUTRAL = ("no_cache", "no_lod", "memory_budget_mb")


def result_options(scan_options: Dict[str, Any], pore_options: Dict[str, Any]) -> Dict[str, Any]:
    """The options a result depends on, every one spelled out (defaults filled in), so that
    equal settings compare equal however they were given."""
    out = {**SCAN_DEFAULTS, **PORE_DEFAULTS, **scan_options, **pore_options}
    for key in RESULT_NEUTRAL:
        out.pop(key, None)
    return {k: list(v) if isinstance(v, tuple) else v for k, v in out.items()}


def positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text}: must be positive")
    return value


def add_scan_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("scan options (as for every ctvdb command that reads a scan)")
    g.add_argument("--dims", type=int, nargs=3, metavar=("X", "Y", "Z"), help="Dimensions of a headerless raw file")
    g.add_argument("--type", help="Voxel type of a headerless raw file: uint8|int16|uint16|float32")
    g.add_argument("--spacing", type=float, nargs=3, metavar=("SX", "SY", "SZ"),
                   help="Voxel size in world units (mm): replaces the file's")
    g.add_argument("--origin", type=float, nargs=3, metavar=("OX", "OY", "OZ"),
                   help="The world position of voxel (0,0,0)'s centre: replaces the file's")
    g.add_argument("--endian", choices=("little", "big"), default=None,
                   help="Byte order of raw voxels (default little; replaces a header's)")
    g.add_argument("--header-bytes", type=int, default=0, metavar="N", help="Bytes to skip at the start of a raw file")
    g.add_argument("--crop", type=int, nargs=6, metavar=("I0", "J0", "K0", "I1", "J1", "K1"),
                   help="Keep voxels I0..I1, J0..J1, K0..K1 (inclusive), while reading")
    g.add_argument("--crop-world", type=float, nargs=6, metavar=("X0", "Y0", "Z0", "X1", "Y1", "Z1"),
                   help="Keep the voxels whose centres are in this world box, while reading")
    g.add_argument("--downsample", type=positive_int, default=1, metavar="N",
                   help="Each voxel the mean of an N^3 block, while reading; spacing times N")
    g.add_argument("--series", default="", metavar="UID",
                   help="DICOM: the SeriesInstanceUID to read (default: the series with the most slices)")
    g.add_argument("--air", type=float, metavar="BELOW", help="Clamp values below BELOW to the background (lossy)")
    g.add_argument("--no-cache", action="store_true", help="Neither read nor write the analysis cache")
    g.add_argument("--no-lod", action="store_true", help="Do not build the levels of detail on a cache miss")
    g.add_argument("--quantize", action="store_true", help="Float scans: store as uint16 (lossy)")
    g.add_argument("--nonfinite", choices=("refuse", "zero", "clamp"), default="refuse",
                   help="Float scans with NaN or Inf: refuse (default), store 0, or clamp")
    g.add_argument("--memory-budget-mb", type=int, default=0, metavar="N",
                   help="Preprocessing memory budget (default: 3/4 of the machine's RAM); larger scans work out of core")


def add_pore_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("pore options (as for ctvdb pores)")
    g.add_argument("--threshold", type=float, help="The pores' surface, a value as read: measured at the same fraction of the local gas-material gap (default: midway, ISO 50 %%); candidates are found at the derived threshold")
    g.add_argument("--min-pore-voxels", type=positive_int, metavar="N",
                   help="Smaller regions stay untagged (default: from the noise level)")
    g.add_argument("--max-pore-voxels", type=positive_int, metavar="N",
                   help="Larger regions are too big (default: 10240 or 0.1%% of the scan)")
    g.add_argument("--min-significance", type=float, metavar="SIGMA",
                   help="Keep pores at least this significant (default: derived so that 0.5 false pores are expected)")
    g.add_argument("--connectivity", type=int, choices=(6, 26), default=6, help="6 or 26")


def scan_kwargs(args: argparse.Namespace) -> Dict[str, Any]:
    return {k: getattr(args, k) for k in SCAN_KEYS}


def pore_kwargs(args: argparse.Namespace) -> Dict[str, Any]:
    return {k: getattr(args, k) for k in PORE_KEYS}


def option_args(options: Dict[str, Any]) -> List[str]:
    """The command-line arguments that give these scan and pore options (defaults left out)."""
    defaults = {"header_bytes": 0, "downsample": 1, "series": "", "nonfinite": "refuse", "memory_budget_mb": 0,
                "connectivity": 6}
    out: List[str] = []
    for key, value in options.items():
        if value is None or value is False or defaults.get(key) == value:
            continue
        flag = "--" + key.replace("_", "-")
        if value is True:
            out.append(flag)
        elif isinstance(value, (list, tuple)):
            out += [flag] + [str(v) for v in value]
        else:
            out += [flag, str(value)]
    return out

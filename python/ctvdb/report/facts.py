"""What the report says about the scan: dims, spacing, type, size on disk, value range,
material levels, content hash, and what the scanner's software recorded (``info["source"]``:
voltage, current, voxel size, date, the DICOM component fields; personal fields are only counted,
as ``ctvdb info`` shows them only with ``--show-personal``)."""
from __future__ import annotations

import os
import re
from typing import Dict, List, Tuple


def _data_file(header: str) -> str:
    """The data file a MetaImage or detached NRRD header names, when it names a single file."""
    try:
        with open(header, "rb") as f:
            text = f.read(65536).decode("latin-1")
    except OSError:
        return ""
    m = re.search(r"^\s*ElementDataFile\s*=\s*(.+?)\s*$", text, re.M) or \
        re.search(r"^\s*data ?file\s*:\s*(.+?)\s*$", text, re.M | re.I)
    if not m or m.group(1).upper() in ("LOCAL", "LIST") or "%" in m.group(1) or " " in m.group(1):
        return ""
    return os.path.join(os.path.dirname(header), m.group(1))


def size_on_disk(path: str) -> int:
    """Bytes of the scan's files: a folder's files (a TIFF stack), or the file and the data file
    its header names (.mhd, .nhdr)."""
    if os.path.isdir(path):
        return sum(e.stat().st_size for e in os.scandir(path) if e.is_file())
    size = os.path.getsize(path)
    if path.lower().endswith((".mhd", ".nhdr")):
        data = _data_file(path)
        if data and os.path.isfile(data) and os.path.abspath(data) != os.path.abspath(path):
            size += os.path.getsize(data)
    return size


def megabytes(n: float) -> str:
    return f"{n / 1e6:.1f} MB"


def scan_facts(scan, materials: Dict) -> List[Tuple[str, str]]:
    info = scan.info
    units = info["units"]
    peaks = ", ".join(f"{p:.6g}" for p in materials["peaks"])
    thresholds = ", ".join(f"{t:.6g}" for t in materials["thresholds"]) or "none"
    return [
        ("file", info["path"]),
        ("format", info["format"]),
        ("dims", " × ".join(str(d) for d in info["dims"]) + f" voxels ({info['dims'][0] * info['dims'][1] * info['dims'][2]:,})"),
        ("spacing", " × ".join(f"{s:g}" for s in info["spacing"]) + f" {units}"),
        ("type", f"{info['type']} (stored as {info['stored_as']}{', lossy' if info['lossy'] else ', lossless'})"),
        ("size on disk", megabytes(size_on_disk(scan.path))),
        ("dense size", megabytes(info["dense_bytes"])),
        ("values", f"{info['min']:.6g} .. {info['max']:.6g}"),
        ("material levels", f"peaks {peaks} (air first); thresholds {thresholds}; noise σ {materials['noise_sigma']:.4g}"),
        ("content hash", scan.content_hash + " (XXH3 of the voxels, geometry and options)"),
    ] + source_facts(info.get("source") or {})


def source_facts(source: Dict) -> List[Tuple[str, str]]:
    """One row per field the scanner's software recorded, then the count of personal ones hidden."""
    hidden = source.get("hidden_personal_fields") or []
    rows = [(f"scanner: {key}", str(value)) for key, value in sorted(source.items()) if key != "hidden_personal_fields"]
    if hidden:
        rows.append(("scanner: personal fields", f"{len(hidden)} hidden ({', '.join(hidden)}; "
                                                  "ctvdb info --show-personal shows them)"))
    return rows

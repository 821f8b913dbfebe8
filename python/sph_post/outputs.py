"""Reading what ``sph-ale run SCENE --out DIR`` writes into DIR.

DIR/summary.json  run summary: dimension, dx, particles, steps, simulated_time_s, wall_s,
                  particle_steps_per_s, scene, metrics{...}
DIR/fluid.csv     t,step,dt,kinetic_energy,mass,momentum_x,momentum_y,momentum_z,front_x,
                  max_speed (one row per output interval)
DIR/walls.csv     t,<wall>_fx,<wall>_fy,<wall>_fz,...,<wall>_fx_mean,... (mean since the last row)
DIR/probes.csv    t,<probe>,... (Pa)
DIR/fluid.pvd     -> fluid_NNNNN.vtu (particles);  DIR/walls.pvd -> walls_NNNNN.vtp
"""
from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from .reference import read_commented_csv


def read_csv(path: str | Path) -> dict[str, np.ndarray]:
    """Any of the driver's CSV time series as a dict of numpy arrays, one per column."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no such output file: {path}")
    return read_commented_csv(path)


def read_fluid_csv(out_dir: str | Path) -> dict[str, np.ndarray]:
    """``out_dir/fluid.csv`` as a dict of float arrays (t, step, dt, kinetic_energy, mass,
    momentum_x/y/z, front_x, max_speed)."""
    return read_csv(Path(out_dir) / "fluid.csv")


def read_walls_csv(out_dir: str | Path) -> dict[str, np.ndarray]:
    """``out_dir/walls.csv``: t and <wall>_fx/_fy/_fz per wall (N, or N/m in 2D) at each
    frame, and <wall>_fx_mean/... the mean force since the previous frame."""
    return read_csv(Path(out_dir) / "walls.csv")


def read_probes_csv(out_dir: str | Path) -> dict[str, np.ndarray]:
    """``out_dir/probes.csv``: t and one pressure column (Pa) per probe."""
    return read_csv(Path(out_dir) / "probes.csv")


def read_summary(out_dir: str | Path) -> dict:
    """``out_dir/summary.json`` as a dict."""
    path = Path(out_dir) / "summary.json"
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def read_pvd(path: str | Path) -> list[tuple[float, Path]]:
    """The (time, file) entries of a ParaView ``.pvd`` collection, files made absolute.
    ``path`` may be the .pvd file or an output folder (then ``fluid.pvd`` in it)."""
    path = Path(path)
    if path.is_dir():
        path = path / "fluid.pvd"
    root = ET.parse(path).getroot()
    out = []
    for ds in root.iter("DataSet"):
        out.append((float(ds.get("timestep", "nan")), (path.parent / ds.get("file")).resolve()))
    return out


_VTK_TYPES = {"Int8": "i1", "UInt8": "u1", "Int16": "i2", "UInt16": "u2", "Int32": "i4",
              "UInt32": "u4", "Int64": "i8", "UInt64": "u8", "Float32": "f4", "Float64": "f8"}


def _b64_chars(nbytes: int) -> int:
    return -(-nbytes // 3) * 4


class _Decoder:
    """Decodes DataArray payloads of one VTK XML file (ascii, inline binary, appended raw
    or base64; uncompressed or vtkZLibDataCompressor)."""

    def __init__(self, root, appended: bytes | None, appended_encoding: str | None):
        bo = "<" if root.get("byte_order", "LittleEndian") == "LittleEndian" else ">"
        self.bo = bo
        self.hdr = np.dtype(bo + ("u8" if root.get("header_type", "UInt32") == "UInt64" else "u4"))
        comp = root.get("compressor")
        if comp not in (None, "", "vtkZLibDataCompressor"):
            raise NotImplementedError(f"VTK compressor {comp} is not supported (use zlib)")
        self.zlib = bool(comp)
        self.appended = appended
        self.app_enc = appended_encoding

    def _from_bytes(self, read) -> bytes:
        """read(n, header) -> bytes; header True while reading header items."""
        h = self.hdr.itemsize
        if not self.zlib:
            n = int(np.frombuffer(read(h, True), self.hdr)[0])
            return read(n, False)
        import zlib

        nblocks = int(np.frombuffer(read(h, True), self.hdr)[0])
        rest = np.frombuffer(read(h * (2 + nblocks), True), self.hdr)
        sizes = [int(s) for s in rest[2:]]
        data = read(sum(sizes), False)
        out, pos = [], 0
        for s in sizes:
            out.append(zlib.decompress(data[pos:pos + s]))
            pos += s
        return b"".join(out)

    def _inline_binary(self, text: str) -> bytes:
        """Base64 payload: uncompressed = header and data encoded together; zlib = header
        encoded, then the compressed blocks encoded (as VTK writes them)."""
        import base64
        import zlib

        text = "".join(text.split())
        h = self.hdr.itemsize
        if not self.zlib:
            n = int(np.frombuffer(base64.b64decode(text[:_b64_chars(h)])[:h], self.hdr)[0])
            raw = base64.b64decode(text[:_b64_chars(h + n)])
            return raw[h:h + n]
        nblocks = int(np.frombuffer(base64.b64decode(text[:_b64_chars(h)])[:h], self.hdr)[0])
        nh = _b64_chars(h * (3 + nblocks))
        header = np.frombuffer(base64.b64decode(text[:nh])[:h * (3 + nblocks)], self.hdr)
        sizes = [int(x) for x in header[3:]]
        data = base64.b64decode(text[nh:nh + _b64_chars(sum(sizes))])
        out, pos = [], 0
        for s in sizes:
            out.append(zlib.decompress(data[pos:pos + s]))
            pos += s
        return b"".join(out)

    def array(self, da) -> np.ndarray:
        dtype = np.dtype(self.bo + _VTK_TYPES[da.get("type")])
        ncomp = int(da.get("NumberOfComponents", "1"))
        fmt = da.get("format", "ascii")
        if fmt == "ascii":
            a = np.array((da.text or "").split(), dtype=dtype.newbyteorder("="))
        elif fmt == "binary":
            a = np.frombuffer(self._inline_binary(da.text or ""), dtype)
        elif fmt == "appended":
            off = int(da.get("offset", "0"))
            if self.app_enc == "raw":
                pos = [off]

                def read(n, _header):
                    b = self.appended[pos[0]:pos[0] + n]
                    pos[0] += n
                    return b

                a = np.frombuffer(self._from_bytes(read), dtype)
            else:  # base64: the array starts at `off` characters into the block
                text = self.appended[off:].decode("ascii")
                a = np.frombuffer(self._inline_binary(text), dtype)
        else:
            raise NotImplementedError(f"DataArray format {fmt!r}")
        a = a.astype(dtype.newbyteorder("="), copy=False)
        return a.reshape(-1, ncomp) if ncomp > 1 else a


def read_vtk(path: str | Path) -> dict:
    """Read one VTK XML file written by the driver (``.vtu`` particles or ``.vtp`` surface
    elements). Returns {"points": (N,3) array, "point_data": {name: array},
    "cell_data": {name: array}, "type": "UnstructuredGrid" | "PolyData"}; vectors are
    (N, ncomp) arrays. Handles ascii, inline binary and appended (raw or base64) data,
    uncompressed or zlib-compressed; one Piece. (meshio.read does the same for .vtu.)"""
    raw = Path(path).read_bytes()
    appended, enc = None, None
    i = raw.find(b"<AppendedData")
    if i >= 0:
        j = raw.index(b">", i)
        head_tag = raw[i:j + 1].decode("ascii")
        m = re.search(r'encoding="(\w+)"', head_tag)
        enc = m.group(1) if m else "raw"
        k = raw.index(b"_", j) + 1
        end = raw.rindex(b"</AppendedData>")
        appended = raw[k:end]
        if enc == "base64":
            appended = b"".join(appended.split())
        raw = raw[:i] + b"</VTKFile>"
    root = ET.fromstring(raw)
    dec = _Decoder(root, appended, enc)
    grid = root[0]
    pieces = grid.findall("Piece")
    if len(pieces) != 1:
        raise NotImplementedError(f"{path}: {len(pieces)} pieces (expected 1)")
    piece = pieces[0]
    out = {"type": root.get("type"), "point_data": {}, "cell_data": {}}
    pts = piece.find("Points/DataArray")
    out["points"] = dec.array(pts) if pts is not None else np.zeros((0, 3))
    for tag, key in (("PointData", "point_data"), ("CellData", "cell_data")):
        node = piece.find(tag)
        if node is not None:
            for da in node.findall("DataArray"):
                out[key][da.get("Name")] = dec.array(da)
    return out

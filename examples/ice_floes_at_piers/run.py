"""Ice floes drifting onto a row of bridge piers (3D, LIGGGHTS + fix sph/ale): writes the
geometry of one run and runs in.piers in OUT.

The channel is as wide as the piers and their gaps, W = n b + (n + 1) g (n piers of width b,
gaps g, the outer gaps against the banks); the piers' upstream faces stand at x = pier_x.
The flow spins up past the piers alone (--spin-up), then the floes (spheres of diameter d)
appear on a square lattice of spacing s d across the full
width, `rows` rows ending 0.3 m upstream of the piers, floating at their Archimedes draft
and drifting at the inflow speed U. Floes that pass the sink plane, 0.5 m downstream of the
piers, are counted and removed.

    .venv/bin/python examples/ice_floes_at_piers/run.py --out out/piers        # defaults, ~15 min
    .venv/bin/python examples/ice_floes_at_piers/run.py --floe-diameter 0.24 --out out/piers_big
    .venv/bin/python examples/ice_floes_at_piers/plot.py out/piers [out/piers_big ...]

Every option is listed by --help with its default. The executable is build/bin/liggghts-sph
(LIGGGHTS_EXE overrides it).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "python"))

from sph_post import piers as pier_post  # noqa: E402


def box_triangles(lo, hi, bottom=True):
    """The 12 triangles of an axis-aligned box (10 without its bottom face), outward normals
    by the right-hand rule."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = np.array([[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0],
                  [x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]])
    quads = ([(0, 3, 2, 1)] if bottom else []) + [(4, 5, 6, 7),   # -z, +z
                                                  (0, 1, 5, 4), (2, 3, 7, 6),   # -y, +y
                                                  (0, 4, 7, 3), (1, 2, 6, 5)]   # -x, +x
    tris = []
    for a, b, c, e in quads:
        tris += [(v[a], v[b], v[c]), (v[a], v[c], v[e])]
    return tris


def write_stl(path: Path, name: str, triangles) -> None:
    lines = [f"solid {name}"]
    for a, b, c in triangles:
        n = np.cross(b - a, c - a)
        n = n / np.linalg.norm(n)
        lines += [f"  facet normal {n[0]:.9g} {n[1]:.9g} {n[2]:.9g}", "    outer loop"]
        lines += [f"      vertex {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}" for p in (a, b, c)]
        lines += ["    endloop", "  endfacet"]
    lines.append(f"endsolid {name}")
    path.write_text("\n".join(lines) + "\n")


def floating_centre_height(depth: float, diameter: float, density_ratio: float) -> float:
    """Height of the centre of a sphere floating in still water of this depth: the cap below
    the surface, of height h, holds the fraction s of the volume, h^2 (3R - h) / (4 R^3) = s."""
    R = 0.5 * diameter
    roots = np.roots([-1.0, 3 * R, 0.0, -4 * R ** 3 * density_ratio])  # the cubic in h
    h = next(r.real for r in roots if abs(r.imag) < 1e-12 and 0.0 < r.real < 2 * R)
    return depth - h + R


def geometry(a) -> dict:
    W = a.piers * a.pier_width + (a.piers + 1) * a.gap
    top = a.depth + 0.25
    pier_boxes = []
    for k in range(a.piers):
        y0 = a.gap + k * (a.pier_width + a.gap)
        pier_boxes.append(((a.pier_x, y0, 0.0), (a.pier_x + a.pier_width, y0 + a.pier_width, top)))
    s = a.spacing * a.floe_diameter
    ny = int(np.floor((W - s) / s + 1e-9)) + 1           # columns that fit between the banks
    y = 0.5 * W + (np.arange(ny) - 0.5 * (ny - 1)) * s
    x_last = a.pier_x - 0.3 - 0.5 * a.floe_diameter
    x = x_last - np.arange(a.rows)[::-1] * s
    if x[0] - 0.5 * a.floe_diameter < 0.1:
        raise SystemExit(f"error: {a.rows} rows of floes at spacing {s:.3f} m do not fit between "
                         f"the inflow and the piers (first row at x = {x[0]:.3f} m)")
    z = floating_centre_height(a.depth, a.floe_diameter, a.floe_density / 1000.0)
    floes = [(xi, yi, z) for xi in x for yi in y]
    return {"width": W, "top": top, "piers": pier_boxes, "floes": floes,
            "sink_x": a.pier_x + a.pier_width + 0.5, "floe_z": z}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--out", type=Path, default=Path("out/ice_floes_at_piers"), help="output directory")
    p.add_argument("--dx", type=float, default=0.04, help="fluid particle spacing [m]")
    p.add_argument("--depth", type=float, default=0.24, help="water depth H [m]")
    p.add_argument("--speed", type=float, default=0.4, help="inflow speed U [m/s]")
    p.add_argument("--length", type=float, default=2.4, help="channel length, inflow to outflow [m]")
    p.add_argument("--piers", type=int, default=3, help="number of piers")
    p.add_argument("--pier-width", type=float, default=0.12, help="side b of the square piers [m]")
    p.add_argument("--gap", type=float, default=0.4, help="clear gap g between piers and next to the banks [m]")
    p.add_argument("--pier-x", type=float, default=1.5, help="x of the piers' upstream faces [m]")
    p.add_argument("--floe-diameter", type=float, default=0.16, help="floe diameter d [m]")
    p.add_argument("--floe-density", type=float, default=920.0, help="floe density [kg/m^3]")
    p.add_argument("--rows", type=int, default=6, help="rows of floes across the channel at release")
    p.add_argument("--spacing", type=float, default=1.1, help="lattice spacing of the floes, in diameters")
    p.add_argument("--t-end", type=float, default=8.0, help="simulated time [s]")
    p.add_argument("--spin-up", type=float, default=3.0,
                   help="the flow runs past the piers alone for this long, then the floes appear [s]")
    p.add_argument("--every", type=int, default=16, help="DEM steps (1e-4 s) per fluid coupling")
    p.add_argument("--frame", type=float, default=0.25, help="fluid frame interval [s]")
    p.add_argument("--dtout", type=float, default=0.05, help="floes.dump and loads.csv interval [s]")
    p.add_argument("--threads", type=int, default=0, help="OpenMP threads of the fluid (0: all cores)")
    a = p.parse_args(argv)
    for name in ("dx", "depth", "speed", "length", "pier_width", "gap", "floe_diameter",
                 "floe_density", "spacing", "t_end", "frame", "dtout"):
        if getattr(a, name) <= 0:
            p.error(f"--{name.replace('_', '-')} must be > 0, got {getattr(a, name)}")
    if not 0.0 <= a.spin_up < a.t_end:
        p.error(f"--spin-up {a.spin_up} must be >= 0 and below --t-end {a.t_end}")
    if a.piers < 1 or a.rows < 1:
        p.error(f"--piers and --rows must be >= 1, got {a.piers} and {a.rows}")
    if a.floe_density >= 1000.0:
        p.error(f"--floe-density {a.floe_density} does not float (>= 1000 kg/m^3)")
    if a.pier_x + a.pier_width + 0.5 >= a.length - 0.2:
        p.error(f"--pier-x {a.pier_x}: the sink 0.5 m behind the piers must stay 0.2 m upstream of the outflow at {a.length} m")

    g = geometry(a)
    out = a.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    # open at the foot: a bottom face on the bed would face into it
    tris = [t for lo, hi in g["piers"] for t in box_triangles(lo, hi, bottom=False)]
    write_stl(out / "piers.stl", "piers", tris)
    xs, W, top = g["sink_x"], g["width"], g["top"]
    sink = [np.array(v, float) for v in ((xs, 0, 0), (xs, W, 0), (xs, W, top), (xs, 0, top))]
    write_stl(out / "sink.stl", "sink", [(sink[0], sink[1], sink[2]), (sink[0], sink[2], sink[3])])
    (out / "floes.in").write_text("".join(f"create_atoms 1 single {x:.9g} {y:.9g} {z:.9g} units box\n"
                                          for x, y, z in g["floes"]))
    params = dict(vars(a), out=str(out), width=W, sink_x=xs, floes=len(g["floes"]),
                  floe_z=g["floe_z"], pier_boxes=g["piers"],
                  floe_gap_ratio=a.floe_diameter / a.gap)
    (out / "params.json").write_text(json.dumps(params, indent=1))

    exe = Path(os.environ.get("LIGGGHTS_EXE", ROOT / "build/bin/liggghts-sph")).resolve()
    vars_ = {"out": out, "dx": a.dx, "H": a.depth, "U": a.speed, "L": a.length, "W": W,
             "d": a.floe_diameter, "rho": a.floe_density, "tend": a.t_end, "tspin": a.spin_up, "every": a.every,
             "frame": a.frame, "dtout": a.dtout, "threads": a.threads, "scene": HERE / "water.toml",
             "piers": out / "piers.stl", "sink": out / "sink.stl", "floes": out / "floes.in"}
    cmd = [str(exe), "-in", str(HERE / "in.piers"), "-log", str(out / "log.liggghts"),
           "-screen", str(out / "screen.txt")]
    for k, v in vars_.items():
        cmd += ["-var", k, str(v)]
    print(f"{len(g['floes'])} floes d = {a.floe_diameter} m, {a.piers} piers b = {a.pier_width} m, "
          f"gaps {a.gap} m (d/g = {a.floe_diameter / a.gap:.2f}), channel {a.length} x {W:.3f} m, "
          f"H {a.depth} m, U {a.speed} m/s, dx {a.dx} m -> {out}", flush=True)
    start = time.time()
    rc = subprocess.run(cmd, cwd=out).returncode
    if rc != 0:
        print((out / "log.liggghts").read_text()[-3000:] if (out / "log.liggghts").exists() else "",
              file=sys.stderr)
        print(f"error: LIGGGHTS exited with {rc}", file=sys.stderr)
        return rc
    r = pier_post.analyse(out)
    print(json.dumps(pier_post.headline(r), indent=1))
    print(f"wall {time.time() - start:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())

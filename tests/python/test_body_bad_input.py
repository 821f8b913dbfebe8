"""Bad rigid-body input: the driver stops before the run on a bad ``[[body]]`` entry.

Every case must exit with code 2, print exactly one non-empty line on stderr that names the
body (by its name or as ``body[i]``) and the problem (key or reason), and leave no
``summary.json`` (nor CSV/VTK results) in ``--out``. The one scene-level case (no fluid and
no ``numerics.max_dt``) names the key only. Scenes are tiny (dx = 0.05 m, a few steps) so
each case runs in milliseconds. Valid 2D and 3D scenes with a body are run too, to show that
the base scenes the bad cases are derived from are themselves accepted.
"""
import subprocess
from pathlib import Path

import pytest

TIMEOUT = 60
BAD_INPUT_EXIT_CODE = 2

# --------------------------------------------------------------------------- scenes


def body(**keys):
    """A ``[[body]]`` table; values are TOML literals (strings must carry their quotes), a
    value of None leaves the key out."""
    return "\n[[body]]\n" + "".join(f"{k} = {v}\n" for k, v in keys.items() if v is not None)


BALL_2D = dict(type='"circle"', name='"ball"', radius="0.1", position="[0.5, 0.6]",
               density="500.0")
BALL_3D = dict(type='"sphere"', name='"ball"', radius="0.1", position="[0.25, 0.25, 0.3]",
               density="500.0")


def ball_2d(**over):
    return body(**{**BALL_2D, **over})


def ball_3d(**over):
    return body(**{**BALL_3D, **over})


def scene_2d(bodies=None, fluid=True, max_dt=True):
    """A 1 m x 1 m 2D tank ("tank") with a little water in the left corner and bodies."""
    bodies = ball_2d() if bodies is None else bodies
    fluid_block = "\n[[fluid_block]]\nmin = [0.0, 0.0]\nmax = [0.2, 0.2]\n" if fluid else ""
    return f"""\
dimension = 2

[domain]
min = [-0.1, -0.1]
max = [1.1, 1.1]

[numerics]
dx = 0.05
t_end = 0.005
{"max_dt = 1e-3" if max_dt else ""}

[output]
interval = 0.005
progress = false
vtk = false
{fluid_block}
[[wall]]
name = "tank"
type = "box"
min = [0.0, 0.0]
max = [1.0, 1.0]
{bodies}"""


def scene_3d(bodies=None):
    """A 0.5 m cube tank ("tank") without fluid (so numerics.max_dt is set) and bodies."""
    bodies = ball_3d() if bodies is None else bodies
    return f"""\
dimension = 3

[domain]
min = [-0.05, -0.05, -0.05]
max = [0.55, 0.55, 0.55]

[numerics]
dx = 0.05
t_end = 0.005
max_dt = 1e-3

[output]
interval = 0.005
progress = false
vtk = false

[[wall]]
name = "tank"
type = "box"
min = [0.0, 0.0, 0.0]
max = [0.5, 0.5, 0.5]
{bodies}"""


# --------------------------------------------------------------------------- STL meshes


def ascii_stl(tris, name="mesh"):
    """ASCII STL of triangles given as vertex triples (the facet normals are left zero)."""
    lines = [f"solid {name}"]
    for tri in tris:
        lines += ["  facet normal 0 0 0", "    outer loop"]
        lines += [f"      vertex {x} {y} {z}" for x, y, z in tri]
        lines += ["    endloop", "  endfacet"]
    lines.append(f"endsolid {name}")
    return "\n".join(lines) + "\n"


def cube_tris(lo=(0.15, 0.15, 0.15), hi=(0.35, 0.35, 0.35)):
    """12 triangles of a box, counter-clockwise seen from outside (outward oriented)."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    quads = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (3, 7, 6, 2), (0, 4, 7, 3),
             (1, 2, 6, 5)]
    tris = []
    for a, b, c, d in quads:
        tris += [(v[a], v[b], v[c]), (v[a], v[c], v[d])]
    return tris


def tetra_tris(origin=(0.15, 0.15, 0.15), edge=0.2):
    """4 triangles of a right tetrahedron, counter-clockwise seen from outside."""
    ox, oy, oz = origin
    o, a, b, c = (ox, oy, oz), (ox + edge, oy, oz), (ox, oy + edge, oz), (ox, oy, oz + edge)
    return [(o, b, a), (o, a, c), (o, c, b), (a, b, c)]


def reversed_tris(tris):
    return [(p, r, q) for p, q, r in tris]


def stl_body(file, name="hull"):
    return body(type='"stl"', name=f'"{name}"', file=f'"{file}"', density="500.0")


# --------------------------------------------------------------------------- helpers


def write(path: Path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def run_exe(exe, args, timeout=TIMEOUT):
    return subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


def assert_rejected(cp, out_dir: Path, needles):
    """Exit code 2, exactly one non-empty stderr line containing every one of ``needles``
    (case-insensitive; a tuple entry is satisfied by any of its members), no summary.json
    and no other result file (CSV, VTK) in ``out_dir``."""
    where = f"\nargs: {cp.args}\nrc: {cp.returncode}\nstdout:\n{cp.stdout}\nstderr:\n{cp.stderr}"
    assert cp.returncode >= 0, f"killed by signal {-cp.returncode} (crash?)" + where
    assert cp.returncode == BAD_INPUT_EXIT_CODE, \
        f"expected exit code {BAD_INPUT_EXIT_CODE}" + where
    lines = [ln for ln in cp.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, f"expected exactly one stderr line, got {len(lines)}" + where
    msg = lines[0].lower()
    for n in needles:
        alts = n if isinstance(n, tuple) else (n,)
        assert any(a.lower() in msg for a in alts), \
            f"error line does not name {' or '.join(alts)!r}: {lines[0]!r}" + where
    assert not (out_dir / "summary.json").exists(), "summary.json written by a failed run" + where
    left = sorted(str(p.relative_to(out_dir)) for p in out_dir.rglob("*")
                  if p.suffix in (".csv", ".pvd", ".vtu", ".vtp")) if out_dir.exists() else []
    assert not left, f"results written by a failed run: {left}" + where
    return lines[0]


def body_ref(name, index):
    """A body is named either by its name or as body[i]."""
    return (name, f"body[{index}]")


# --------------------------------------------------------------------------- bad bodies


BALL = body_ref("ball", 0)
HULL = body_ref("hull", 0)
TWO_BALLS = ball_2d() + ball_2d(name='"rock"', position="[0.55, 0.6]")

# (id, scene text, extra files {name: text}, needles that must all be in the error line)
BAD_BODY = [
    # 1. overlapping a wall at t = 0 (centre 0.01 m above the tank bottom, radius 0.1 m)
    ("overlaps_wall_2d", scene_2d(ball_2d(position="[0.5, 0.01]")), {},
     [BALL, "overlaps", "tank"]),
    ("overlaps_wall_3d", scene_3d(ball_3d(position="[0.25, 0.25, 0.06]")), {},
     [BALL, "overlaps", "tank"]),
    # 2. two bodies overlapping each other at t = 0
    ("overlaps_body", scene_2d(TWO_BALLS), {}, ["ball", "rock", "overlaps"]),
    # 3. an STL mesh with a facet missing
    ("stl_not_closed", scene_3d(stl_body("open.stl")),
     {"open.stl": ascii_stl(cube_tris()[:-1])}, [HULL, "not closed"]),
    # 4. a closed STL mesh with every facet reversed (normals into the body)
    ("stl_inside_out", scene_3d(stl_body("inverted.stl")),
     {"inverted.stl": ascii_stl(reversed_tris(tetra_tris()))}, [HULL, "inside out"]),
    # 5. non-positive mass or density
    ("mass_zero", scene_2d(ball_2d(density=None, mass="0.0")), {}, [BALL, "mass"]),
    ("mass_negative", scene_2d(ball_2d(density=None, mass="-1.0")), {}, [BALL, "mass"]),
    ("density_zero", scene_2d(ball_2d(density="0.0")), {}, [BALL, "density"]),
    ("density_negative", scene_2d(ball_2d(density="-500.0")), {}, [BALL, "density"]),
    ("mass_zero_3d", scene_3d(ball_3d(density=None, mass="0.0")), {}, [BALL, "mass"]),
    # 6. exactly one of density and mass
    ("density_and_mass", scene_2d(ball_2d(mass="10.0")), {},
     [BALL, "exactly one of density and mass"]),
    ("neither_density_nor_mass", scene_2d(ball_2d(density=None)), {},
     [BALL, "exactly one of density and mass"]),
    # 7. a body smaller than two dx (diameter 0.08 m < 2 x 0.05 m)
    ("smaller_than_two_dx", scene_2d(ball_2d(radius="0.04")), {},
     [BALL, "smaller than two dx"]),
    ("smaller_than_two_dx_3d", scene_3d(ball_3d(radius="0.04")), {},
     [BALL, "smaller than two dx"]),
    # 8. locks: an unknown name, and a 3D-only degree of freedom in 2D
    ("lock_unknown", scene_2d(ball_2d(locks='["x", "q"]')), {}, [BALL, "locks", '"q"']),
    ("lock_rx_in_2d", scene_2d(ball_2d(locks='["rx"]')), {},
     [BALL, "rx", "does not exist in 2D"]),
    # 9. a shape of the other dimension
    ("circle_in_3d", scene_3d(ball_3d(type='"circle"')), {}, [BALL, "circle", "2D only"]),
    ("sphere_in_2d", scene_2d(ball_2d(type='"sphere"')), {}, [BALL, "sphere", "3D only"]),
    # 10. duplicate names, among bodies and between a body and a wall
    ("duplicate_body_name", scene_2d(ball_2d() + ball_2d(position="[0.5, 0.3]")), {},
     ["ball", "duplicate"]),
    ("body_name_equals_wall_name", scene_2d(ball_2d(name='"tank"')), {},
     ["tank", "duplicate"]),
    # 11. a body outside the domain
    ("outside_domain", scene_2d(ball_2d(position="[2.0, 0.6]")), {},
     [BALL, "outside the domain"]),
    ("outside_domain_3d", scene_3d(ball_3d(position="[0.25, 0.25, 1.0]")), {},
     [BALL, "outside the domain"]),
    # 12. no fluid, so the time step is not bounded by the fluid: numerics.max_dt is required
    ("no_fluid_no_max_dt", scene_2d(fluid=False, max_dt=False), {}, ["max_dt"]),
    # 13. an unknown key in [[body]]
    ("unknown_key", scene_2d(ball_2d(radus="0.1")), {}, [BALL, "radus", "unknown key"]),
    # 14. restitution outside [0, 1]
    ("restitution_above_one", scene_2d(ball_2d(restitution="1.5")), {},
     [BALL, "restitution"]),
]

# cases whose driver behaviour does not (yet) match; id -> what actually happens
XFAIL = {}


def _params():
    for case_id, text, files, needles in BAD_BODY:
        marks = ([pytest.mark.xfail(strict=True, raises=AssertionError, reason=XFAIL[case_id])]
                 if case_id in XFAIL else [])
        yield pytest.param(text, files, needles, id=case_id, marks=marks)


@pytest.mark.parametrize("text,files,needles", list(_params()))
def test_bad_body(tmp_path, sph_ale_exe, text, files, needles):
    for name, content in files.items():
        write(tmp_path / name, content)
    scene = write(tmp_path / "scene.toml", text)
    out = tmp_path / "out"
    assert_rejected(run_exe(sph_ale_exe, ["run", scene, "--out", out]), out, needles)


def test_bad_body_ids_unique():
    ids = [c[0] for c in BAD_BODY]
    assert len(ids) == len(set(ids))
    assert set(XFAIL) <= set(ids)


# --------------------------------------------------------------------------- valid bodies


@pytest.mark.parametrize("text,files", [
    pytest.param(scene_2d(), {}, id="circle_2d"),
    pytest.param(scene_2d(ball_2d(density=None, mass="10.0", locks='["x", "rz"]')), {},
                 id="circle_2d_mass_locks"),
    pytest.param(scene_3d(), {}, id="sphere_3d"),
    pytest.param(scene_3d(stl_body("cube.stl")), {"cube.stl": ascii_stl(cube_tris())},
                 id="stl_cube_3d"),
    pytest.param(scene_3d(stl_body("tetra.stl")), {"tetra.stl": ascii_stl(tetra_tris())},
                 id="stl_tetra_3d"),
])
def test_valid_body_scene_runs(tmp_path, sph_ale_exe, text, files):
    """The base scenes of the bad cases are valid: they run and write summary.json."""
    for name, content in files.items():
        write(tmp_path / name, content)
    scene = write(tmp_path / "scene.toml", text)
    out = tmp_path / "out"
    cp = run_exe(sph_ale_exe, ["run", scene, "--out", out])
    assert cp.returncode == 0, f"stdout:\n{cp.stdout}\nstderr:\n{cp.stderr}"
    assert (out / "summary.json").is_file()

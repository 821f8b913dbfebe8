"""Issue 2, "Bad input": the driver stops before the run on a bad scene.

Every bad case must exit non-zero, print exactly one ``error:`` line (the last non-empty
line of stderr) naming the offending key, value or file, and leave nothing in ``--out``
that looks like a result (no summary.json, fluid.csv or .pvd). Valid tiny 2D and 3D
scenes (the 3D one with an STL obstacle) must run and write their results.
"""
import json
import re
import struct
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

TIMEOUT = 60

# --------------------------------------------------------------------------- scenes


def scene_2d(dx="0.05", t_end="0.01", extra_numerics="", extra=""):
    """The 2D dam break (examples/dambreak_2d) made tiny."""
    return f"""\
dimension = 2

[domain]
min = [-0.1, -0.1]
max = [5.1, 3.1]

[fluid]
rho0 = 1000.0
c0 = 0.0
gravity = [0.0, -9.81]

[numerics]
dx = {dx}
t_end = {t_end}
{extra_numerics}

[output]
interval = 0.005
progress = false

[[fluid_block]]
min = [0.0, 0.0]
max = [1.0, 2.0]

[[wall]]
name = "tank"
type = "box"
min = [0.0, 0.0]
max = [5.0, 3.0]
fluid_inside = true
{extra}
"""


def scene_3d(stl_file="obstacle.stl", t_end="0.005", fluid_max="[0.5, 0.5, 0.2]"):
    """A small 3D tank with an STL obstacle above the water."""
    return f"""\
dimension = 3

[domain]
min = [-0.05, -0.05, -0.05]
max = [0.55, 0.55, 0.55]

[numerics]
dx = 0.05
t_end = {t_end}

[output]
interval = 0.005
progress = false

[[fluid_block]]
min = [0.0, 0.0, 0.0]
max = {fluid_max}

[[wall]]
name = "tank"
type = "box"
min = [0.0, 0.0, 0.0]
max = [0.5, 0.5, 0.5]

[[wall]]
name = "obstacle"
type = "stl"
file = "{stl_file}"
"""


CUBE_LO = (0.15, 0.15, 0.3)
CUBE_HI = (0.35, 0.35, 0.45)


def cube_triangles(lo=CUBE_LO, hi=CUBE_HI):
    """12 triangles of an axis-aligned box, counter-clockwise seen from outside."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    quads = [  # (corner indices CCW from outside, outward normal)
        ((0, 3, 2, 1), (0, 0, -1)),  # -z
        ((4, 5, 6, 7), (0, 0, 1)),   # +z
        ((0, 1, 5, 4), (0, -1, 0)),  # -y
        ((3, 7, 6, 2), (0, 1, 0)),   # +y
        ((0, 4, 7, 3), (-1, 0, 0)),  # -x
        ((1, 2, 6, 5), (1, 0, 0)),   # +x
    ]
    tris = []
    for (a, b, c, d), n in quads:
        tris.append((n, v[a], v[b], v[c]))
        tris.append((n, v[a], v[c], v[d]))
    return tris


def ascii_stl(tris, name="cube"):
    lines = [f"solid {name}"]
    for n, *verts in tris:
        lines.append(f"  facet normal {n[0]} {n[1]} {n[2]}")
        lines.append("    outer loop")
        for p in verts:
            lines.append(f"      vertex {p[0]} {p[1]} {p[2]}")
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append(f"endsolid {name}")
    return "\n".join(lines) + "\n"


def binary_stl(tris, declared=None):
    out = bytearray(b"binary cube".ljust(80, b" "))
    out += struct.pack("<I", len(tris) if declared is None else declared)
    for n, *verts in tris:
        out += struct.pack("<3f", *n)
        for p in verts:
            out += struct.pack("<3f", *p)
        out += struct.pack("<H", 0)
    return bytes(out)


# --------------------------------------------------------------------------- helpers


def run_exe(exe, args, timeout=TIMEOUT):
    return subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


def result_files(out_dir: Path):
    if not out_dir.exists():
        return []
    return sorted(str(p.relative_to(out_dir)) for p in out_dir.rglob("*")
                  if p.name in ("summary.json", "fluid.csv") or p.suffix == ".pvd")


def assert_bad(cp, out_dir: Path, needles):
    """Non-zero exit, one 'error:' line naming one of ``needles``, no result in out_dir."""
    where = f"\nargs: {cp.args}\nrc: {cp.returncode}\nstdout:\n{cp.stdout}\nstderr:\n{cp.stderr}"
    assert cp.returncode != 0, "expected a non-zero exit" + where
    assert cp.returncode > 0, "killed by a signal (crash?)" + where
    lines = [ln for ln in cp.stderr.splitlines() if ln.strip()]
    assert lines, "no error message on stderr" + where
    errors = [ln for ln in lines if ln.startswith("error:")]
    assert len(errors) == 1, f"expected exactly one 'error:' line, got {len(errors)}" + where
    assert lines[-1].startswith("error:"), "last stderr line is not the error" + where
    msg = errors[0]
    if isinstance(needles, str):
        needles = [needles]
    assert any(n.lower() in msg.lower() for n in needles), \
        f"error line does not name any of {needles}: {msg!r}" + where
    left = result_files(out_dir)
    assert not left, f"half-written results left in {out_dir}: {left}" + where
    return msg


def write(path: Path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text)
    return path


# --------------------------------------------------------------------------- bad 2D scenes

# (id, scene text, --set overrides, strings one of which the error line must contain)
BAD_2D = [
    ("unknown_key_top", "bogus_key = 3\n" + scene_2d(), [], ["'bogus_key'"]),
    ("unknown_key_in_wall", scene_2d() + "\ncolour = 3\n", [], ["wall[0].colour"]),
    ("unknown_key_section", scene_2d(extra_numerics="dxx = 0.05"), [], ["numerics.dxx"]),
    ("unknown_section", scene_2d() + "\n[nonsense]\na = 1\n", [], ["nonsense"]),
    ("wrong_type_dx_string", scene_2d(dx='"small"'), [], ["numerics.dx"]),
    ("wrong_type_t_end_bool", scene_2d(t_end="true"), [], ["numerics.t_end"]),
    ("wrong_type_vtk", scene_2d().replace("progress = false", 'progress = false\nvtk = "yes"'),
     [], ["output.vtk"]),
    ("dx_zero", scene_2d(dx="0.0"), [], ["numerics.dx"]),
    ("dx_negative", scene_2d(dx="-0.05"), [], ["numerics.dx"]),
    ("fluid_outside_domain",
     scene_2d().replace("max = [1.0, 2.0]", "max = [1.0, 3.5]"), [], ["fluid_block[0]"]),
    ("fluid_fully_outside_domain",
     scene_2d().replace("min = [0.0, 0.0]\nmax = [1.0, 2.0]",
                        "min = [6.0, 0.0]\nmax = [7.0, 2.0]"), [], ["fluid_block[0]"]),
    ("malformed_toml", scene_2d() + "\n[numerics\ncfl = = 0.5\n", [], ["TOML syntax"]),
    ("unknown_limiter", scene_2d(extra_numerics='limiter = "superbee_xyz"'), [],
     ["superbee_xyz"]),
    ("vector_wrong_length_gravity",
     scene_2d().replace("gravity = [0.0, -9.81]", "gravity = [0.0, -9.81, 0.0]"), [],
     ["fluid.gravity"]),
    ("vector_wrong_length_domain",
     scene_2d().replace("max = [5.1, 3.1]", "max = [5.1]"), [], ["domain.max"]),
    ("set_dx_zero", scene_2d(), ["numerics.dx=0"], ["numerics.dx"]),
    ("set_dx_negative", scene_2d(), ["numerics.dx=-1e-3"], ["numerics.dx"]),
    ("set_unknown_key", scene_2d(), ["numerics.foo=1"], ["numerics.foo"]),
    ("set_unknown_section", scene_2d(), ["nosuch.dx=1"], ["nosuch.dx"]),
    ("set_no_equals", scene_2d(), ["numerics.dx"], ["numerics.dx"]),
    ("set_empty_key", scene_2d(), ["=0.05"], ["=0.05"]),
    ("set_bad_value_syntax", scene_2d(), ["fluid.gravity=[0,-9.81"], ["[0,-9.81"]),
    ("set_wrong_type", scene_2d(), ["numerics.order=fast"], ["numerics.order=fast"]),
    ("set_wrong_type_number", scene_2d(), ["numerics.order=1.5"], ["numerics.order"]),
    ("set_unknown_limiter", scene_2d(), ["numerics.limiter=nolimiter"],
     ["nolimiter"]),
    ("set_vector_wrong_length", scene_2d(), ["fluid.gravity=[0,-9.81,0]"], ["fluid.gravity"]),
    ("constant_mass_with_gap_closure", scene_2d(),
     ["numerics.constant_mass=true", "numerics.wall_gap_closure=0.03"], ["numerics.constant_mass"]),
]


@pytest.mark.parametrize("text,sets,needles", [c[1:] for c in BAD_2D],
                         ids=[c[0] for c in BAD_2D])
def test_bad_2d_scene(tmp_path, sph_ale_exe, text, sets, needles):
    scene = write(tmp_path / "scene.toml", text)
    out = tmp_path / "out"
    args = ["run", scene, "--out", out]
    for s in sets:
        args += ["--set", s]
    assert_bad(run_exe(sph_ale_exe, args), out, needles)


def test_missing_scene_file(tmp_path, sph_ale_exe):
    out = tmp_path / "out"
    cp = run_exe(sph_ale_exe, ["run", tmp_path / "no_such_scene.toml", "--out", out])
    assert_bad(cp, out, ["no_such_scene.toml"])


def test_bad_scene_default_out_dir_not_created(tmp_path, sph_ale_exe):
    """Without --out the run would write out/<scene name> in the working directory; a bad
    scene must not create it."""
    scene = write(tmp_path / "scene.toml", scene_2d(dx="0"))
    cp = subprocess.run([str(sph_ale_exe), "run", str(scene)], capture_output=True, text=True,
                        timeout=TIMEOUT, cwd=tmp_path)
    assert_bad(cp, tmp_path / "out" / "scene", ["numerics.dx"])
    assert not (tmp_path / "out").exists(), list((tmp_path / "out").rglob("*"))


def test_bad_input_does_not_clobber_previous_results(tmp_path, sph_ale_exe):
    """A failing run into a directory that holds an earlier result leaves no result that
    looks like its own: the old files are either kept untouched or removed."""
    out = tmp_path / "out"
    good = write(tmp_path / "good.toml", scene_2d(t_end="0.002"))
    cp = run_exe(sph_ale_exe, ["run", good, "--out", out, "--set", "output.vtk=false"])
    assert cp.returncode == 0, cp.stderr
    before = (out / "summary.json").read_bytes()
    bad = write(tmp_path / "bad.toml", scene_2d(dx="-1"))
    cp = run_exe(sph_ale_exe, ["run", bad, "--out", out])
    assert cp.returncode > 0
    errors = [ln for ln in cp.stderr.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1 and "dx" in errors[0], cp.stderr
    if (out / "summary.json").exists():
        assert (out / "summary.json").read_bytes() == before, "summary.json rewritten by a failed run"


# --------------------------------------------------------------------------- bad 3D / STL


def _stl_cases():
    tris = cube_triangles()
    two_vertex = ascii_stl(tris).replace(
        # drop the last vertex of the first facet
        "      vertex {} {} {}\n    endloop".format(*tris[0][3]), "    endloop", 1)
    assert two_vertex.count("vertex") == 35
    return [
        ("missing_file", None, "missing.stl", ["missing.stl"]),
        ("truncated_binary", binary_stl(tris)[:84 + 50 * 3 + 20], "trunc.stl", ["trunc.stl"]),
        ("binary_count_too_large", binary_stl(tris, declared=1000), "count.stl", ["count.stl"]),
        ("header_only_binary", b"\0" * 40, "short.stl", ["short.stl"]),
        ("ascii_facet_two_vertices", two_vertex, "twovert.stl", ["twovert.stl"]),
        ("ascii_garbage", "solid x\n  facet normal 0 0 1\n    outer loop\n"
         "      vertex 0 0 zero\n", "garbage.stl", ["garbage.stl"]),
        ("empty_file", "", "empty.stl", ["empty.stl"]),
    ]


STL_CASES = _stl_cases()


@pytest.mark.parametrize("content,name,needles", [c[1:] for c in STL_CASES],
                         ids=[c[0] for c in STL_CASES])
def test_bad_stl(tmp_path, sph_ale_exe, content, name, needles):
    if content is not None:
        write(tmp_path / name, content)
    scene = write(tmp_path / "box3d.toml", scene_3d(stl_file=name))
    out = tmp_path / "out"
    assert_bad(run_exe(sph_ale_exe, ["run", scene, "--out", out]), out, needles)


BAD_3D = [
    ("vector_2_in_3d", ["fluid.gravity=[0,-9.81]"], ["fluid.gravity"]),
    ("fluid_outside_domain_3d", ["fluid_block.0.max=[0.5,0.5,0.9]"], ["fluid_block[0]"]),
    ("stl_scale_negative", ["wall.1.scale=-1"], ["wall[1].scale"]),
    ("wall_index_out_of_range", ["wall.7.name=x"], ["wall.7"]),
]


@pytest.mark.parametrize("sets,needles", [c[1:] for c in BAD_3D], ids=[c[0] for c in BAD_3D])
def test_bad_3d_scene(tmp_path, sph_ale_exe, sets, needles):
    write(tmp_path / "obstacle.stl", ascii_stl(cube_triangles()))
    scene = write(tmp_path / "box3d.toml", scene_3d())
    out = tmp_path / "out"
    args = ["run", scene, "--out", out]
    for s in sets:
        args += ["--set", s]
    assert_bad(run_exe(sph_ale_exe, args), out, needles)


# --------------------------------------------------------------------------- valid scenes

SUMMARY_KEYS = {"dimension", "dx", "particles", "steps", "simulated_time_s", "wall_s",
                "particle_steps_per_s", "metrics"}


def check_pvd(pvd: Path, ext):
    assert pvd.is_file(), f"{pvd} missing"
    files = [ds.get("file") for ds in ET.parse(pvd).getroot().iter("DataSet")]
    assert files, f"{pvd} lists no data sets"
    for f in files:
        assert f.endswith(ext), f
        assert (pvd.parent / f).is_file(), f"{pvd.name} references missing {f}"
        assert (pvd.parent / f).stat().st_size > 0
    return files


def test_valid_tiny_2d_scene(tmp_path, sph_ale_exe):
    scene = write(tmp_path / "dambreak.toml", scene_2d(dx="0.05", t_end="0.01"))
    out = tmp_path / "out"
    cp = run_exe(sph_ale_exe, ["run", scene, "--out", out, "--set", "output.vtk=true"])
    assert cp.returncode == 0, cp.stderr
    assert not [ln for ln in cp.stderr.splitlines() if ln.startswith("error:")]
    summary = json.loads((out / "summary.json").read_text())
    assert SUMMARY_KEYS <= summary.keys(), SUMMARY_KEYS - summary.keys()
    assert summary["dimension"] == 2
    assert summary["dx"] == pytest.approx(0.05)
    assert summary["particles"] == 20 * 40
    assert summary["steps"] > 0
    assert summary["simulated_time_s"] == pytest.approx(0.01, rel=1e-6)
    assert summary["wall_s"] > 0 and summary["particle_steps_per_s"] > 0
    assert isinstance(summary["metrics"], dict)
    assert (out / "fluid.csv").is_file()
    check_pvd(out / "fluid.pvd", ".vtu")
    check_pvd(out / "walls.pvd", ".vtp")


@pytest.mark.parametrize("fmt", ["ascii", "binary"])
def test_valid_3d_box_with_stl_cube(tmp_path, sph_ale_exe, fmt):
    tris = cube_triangles()
    assert len(tris) == 12
    content = ascii_stl(tris) if fmt == "ascii" else binary_stl(tris)
    write(tmp_path / "meshes" / "cube.stl", content)
    scene = write(tmp_path / "box3d.toml", scene_3d(stl_file="meshes/cube.stl"))
    out = tmp_path / "out"
    cp = run_exe(sph_ale_exe, ["run", scene, "--out", out])
    assert cp.returncode == 0, f"stdout:\n{cp.stdout}\nstderr:\n{cp.stderr}"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["dimension"] == 3
    assert summary["steps"] >= 3
    assert summary["particles"] == 10 * 10 * 4
    assert summary["simulated_time_s"] == pytest.approx(0.005, rel=1e-6)
    walls = summary["metrics"].get("walls", {})
    assert "obstacle" in walls and "tank" in walls, walls
    check_pvd(out / "walls.pvd", ".vtp")


# --------------------------------------------------------------------------- help / keys


def test_help_mentions_dx_with_unit(sph_ale_exe):
    cp = run_exe(sph_ale_exe, ["--help"])
    assert cp.returncode == 0, cp.stderr
    text = cp.stdout + cp.stderr
    assert "numerics" in text
    # the [numerics] table lists "dx ... m ..." (unit metres) and --set numerics.dx is shown
    assert "numerics.dx" in text
    assert re.search(r"^\s*dx\s+number\s+\S+\s+m\s", text, re.M), text


def test_keys_lists_dx(sph_ale_exe):
    cp = run_exe(sph_ale_exe, ["keys"])
    assert cp.returncode == 0, cp.stderr
    assert "[numerics]" in cp.stdout
    section = cp.stdout.split("[numerics]", 1)[1].split("\n[", 1)[0]
    assert re.search(r"^\s*dx\s+number\s+required\s+m\s", section, re.M), section

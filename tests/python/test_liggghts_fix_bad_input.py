"""Bad input to the LIGGGHTS fix ``fix ID group sph/ale keyword value ...``: LIGGGHTS stops
with an ``ERROR:`` line that names the bad keyword or value, and nothing is run.

Every case is the 2D falling-disk input (examples/liggghts_falling_disk: a disk above still
water in a 1 m tank, water.toml) with one mistake, written into tmp_path and run through the
launcher (``liggghts-sph -in in.case -var tend 0.001 -var out OUT -log LOG -screen SCREEN``).
A case passes when

* the exit status is non-zero and not a signal (LIGGGHTS' error->all exits with 1),
* there is no "Segmentation" / "signal" (a crash) nor a NaN in any output,
* the first ``ERROR`` line (screen file or log) contains every needle of the case
  (case-insensitive; a tuple needle is satisfied by any of its members),
* OUT holds no summary.json and no fluid frame (VTU/VTP/PVD).

The screen goes to a file, not ``-screen none``: stock LIGGGHTS 3.8 dereferences the null
screen in ``fix mesh/surface`` (InputMeshTri::meshtrifile) and segfaults with ``-screen
none`` whatever the fix does; and DESIGN.md notes that with stdout redirected error->one may
abort before its message is flushed, so stdout, stderr, the screen file and the log are all
read. Positive controls show that the inputs the bad cases are derived from do run.
"""
import re
import shutil
import subprocess
from pathlib import Path

import pytest

TIMEOUT = 60
EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "liggghts_falling_disk"

# --------------------------------------------------------------------------- inputs

FIX_LINE = "fix water all sph/ale {args}"
OUT = "out ${out}"
SCENE = "scene water.toml"

# The falling-disk input without its `fix print` (which would write into OUT): 2D, atom
# style granular, one disk of diameter @DIAMETER@ m at (0.5, 0.7), gravity as `fix gravi`.
# @PRE_FIX@ lines go just before the fix (e.g. a fix mesh/surface), @FIX@ is the fix line
# (placeholders replaced by text, since LIGGGHTS' ${var} rules out str.format).
GRANULAR_2D = """\
variable out   index out
variable dt    index 2.5e-4
variable tend  index 0.001

dimension     2
atom_style    granular
atom_modify   map array
boundary      f f p
newton        off
communicate   single vel yes
units         si

region        box block 0 1 0 1 -0.5 0.5 units box
create_box    1 box
neighbor      0.01 bin
neigh_modify  delay 0

fix m1 all property/global youngsModulus peratomtype 1e7
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.0
fix m5 all property/global characteristicVelocity scalar 1.0
pair_style    gran model hooke tangential history
pair_coeff    * *

timestep      ${dt}
fix gravi all gravity 9.81 vector 0 -1 0
create_atoms  1 single 0.5 0.7 0 units box
set           atom 1 diameter @DIAMETER@ density 1500
fix integr all nve/sphere
fix twod all enforce2d
@PRE_FIX@
@FIX@

thermo        400
thermo_style  custom step time ke
variable nsteps equal round(${tend}/${dt})
run           ${nsteps}
"""

# atom_style atomic: no radius, rmass, omega, torque (no granular pair style possible)
ATOMIC_2D = """\
variable out   index out
variable dt    index 2.5e-4
variable tend  index 0.001

dimension     2
atom_style    atomic
atom_modify   map array
boundary      f f p
units         si

region        box block 0 1 0 1 -0.5 0.5 units box
create_box    1 box
mass          1 1.0
timestep      ${dt}
fix gravi all gravity 9.81 vector 0 -1 0
create_atoms  1 single 0.5 0.7 0 units box
fix integr all nve
fix twod all enforce2d
@FIX@

variable nsteps equal round(${tend}/${dt})
run           ${nsteps}
"""

# A plate y = 0 across the tank (two triangles), for `fix mesh/surface`.
PLATE_STL = """\
solid plate
  facet normal 0 1 0
    outer loop
      vertex 0 0 -0.5
      vertex 1 0 0.5
      vertex 1 0 -0.5
    endloop
  endfacet
  facet normal 0 1 0
    outer loop
      vertex 0 0 -0.5
      vertex 0 0 0.5
      vertex 1 0 0.5
    endloop
  endfacet
endsolid plate
"""
PLATE_MESH = "fix plate all mesh/surface file plate.stl type 1"

BODY_TOML = """
[[body]]
type = "circle"
name = "ball"
radius = 0.1
position = [0.5, 0.8]
density = 500.0
"""


def water_toml():
    return (EXAMPLE / "water.toml").read_text()


def water_toml_without_fluid_block():
    """water.toml with its [[fluid_block]] table (min, max) taken out."""
    text, n = re.subn(r"\[\[fluid_block\]\]\nmin = [^\n]*\nmax = [^\n]*\n", "", water_toml())
    assert n == 1, "water.toml changed: its [[fluid_block]] is no longer min/max"
    return text


def granular(args, diameter="0.1", pre_fix=""):
    return (GRANULAR_2D.replace("@FIX@", FIX_LINE.format(args=args))
            .replace("@DIAMETER@", diameter).replace("@PRE_FIX@", pre_fix))


# --------------------------------------------------------------------------- helpers


def write(path: Path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def run_liggghts(exe, case_dir: Path, input_name="in.case", tend="0.001", screen="screen.txt"):
    """Runs the launcher in case_dir; returns (completed process, screen text, log text).
    screen=None runs with ``-screen none``."""
    cmd = [str(exe), "-in", input_name, "-var", "tend", tend, "-var", "out", "out",
           "-log", "log.liggghts", "-screen", screen or "none"]
    cp = subprocess.run(cmd, cwd=case_dir, capture_output=True, text=True, timeout=TIMEOUT)
    read = lambda name: (case_dir / name).read_text(errors="replace") \
        if (case_dir / name).is_file() else ""
    return cp, read("screen.txt"), read("log.liggghts")


def assert_rejected(cp, screen, log, out_dir: Path, needles):
    where = (f"\nargs: {cp.args}\nrc: {cp.returncode}\nstdout:\n{cp.stdout}\nstderr:\n"
             f"{cp.stderr}\nscreen (tail):\n{screen[-3000:]}\nlog (tail):\n{log[-3000:]}")
    everything = "\n".join([cp.stdout, cp.stderr, screen, log])
    assert cp.returncode >= 0, f"killed by signal {-cp.returncode} (crash?)" + where
    for crash in ("segmentation", "signal"):
        assert crash not in everything.lower(), f"{crash!r} in the output (crash?)" + where
    assert not re.search(r"\bnan\b", everything, re.IGNORECASE), "NaN in the output" + where
    assert cp.returncode != 0, "a bad input ran to the end with exit status 0" + where
    errors = [ln.strip() for ln in (screen + "\n" + log + "\n" + cp.stdout + "\n" +
                                    cp.stderr).splitlines() if ln.strip().startswith("ERROR")]
    assert errors, "no LIGGGHTS ERROR line in screen, log, stdout or stderr" + where
    msg = errors[0].lower()
    for n in needles:
        alts = n if isinstance(n, tuple) else (n,)
        assert any(a.lower() in msg for a in alts), \
            f"error line does not name {' or '.join(map(repr, alts))}: {errors[0]!r}" + where
    assert not (out_dir / "summary.json").exists(), "summary.json written by a failed run" + where
    left = sorted(str(p.relative_to(out_dir)) for p in out_dir.rglob("*")
                  if p.suffix in (".vtu", ".vtp", ".pvd")) if out_dir.exists() else []
    assert not left, f"fluid frames written by a failed run: {left}" + where
    return errors[0]


# --------------------------------------------------------------------------- bad cases

# (id, input text, extra files {name: text}, needles that must all be in the ERROR line)
BAD = [
    # a keyword without its value
    ("dx_missing_value_at_end", granular(f"{SCENE} {OUT} dx"), {}, ["'dx'", "needs a value"]),
    ("dx_value_is_next_keyword", granular(f"{SCENE} dx {OUT}"), {}, ["'dx'", "'out'"]),
    ("block_missing_values", granular(f"{SCENE} {OUT} block 0 1 0 0.5"), {},
     ["'block'", "needs a value", "zlo"]),
    ("set_missing_value", granular(f"{SCENE} {OUT} set"), {}, ["'set'", "needs a value"]),
    ("wall_missing_value", granular(f"{SCENE} {OUT} wall"), {}, ["'wall'", "needs a value"]),
    # an unknown keyword
    ("unknown_keyword", granular(f"{SCENE} {OUT} dxx 0.02"), {}, ["dxx", "unknown keyword"]),
    # a value of the wrong type
    ("dx_not_a_number", granular(f"{SCENE} {OUT} dx abc"), {}, ["'dx'", "abc"]),
    ("every_not_an_integer", granular(f"{SCENE} {OUT} every 1.5"), {}, ["'every'", "1.5"]),
    ("order_not_an_integer", granular(f"{SCENE} {OUT} order x"), {}, ["'order'", "'x'"]),
    ("c0_not_a_number", granular(f"{SCENE} {OUT} c0 fast"), {}, ["'c0'", "fast"]),
    ("block_not_a_number", granular(f"{SCENE} {OUT} block 0 1 0 high -0.5 0.5"), {},
     ["'block'", "high"]),
    # a value of the wrong sign / range
    ("dx_negative", granular(f"{SCENE} {OUT} dx -0.01"), {}, ["dx", "-0.01"]),
    ("dx_zero", granular(f"{SCENE} {OUT} dx 0"), {}, ["dx", "> 0"]),
    ("every_zero", granular(f"{SCENE} {OUT} every 0"), {}, ["'every'", ">= 1"]),
    ("every_negative", granular(f"{SCENE} {OUT} every -2"), {}, ["'every'", "-2"]),
    ("c0_negative", granular(f"{SCENE} {OUT} c0 -1"), {}, ["c0", "-1"]),
    ("rho0_zero", granular(f"{SCENE} {OUT} rho0 0"), {}, ["rho0", "> 0"]),
    ("cfl_negative", granular(f"{SCENE} {OUT} cfl -0.2"), {}, ["cfl", "-0.2"]),
    ("order_three", granular(f"{SCENE} {OUT} order 3"), {}, ["order", "3"]),
    ("block_reversed", granular(f"dx 0.02 {OUT} block 0 1 0.5 0 -0.5 0.5"), {},
     ["'block'", "yhi", "ylo"]),
    # an atom style without radius (nor rmass, omega, torque)
    ("atom_style_atomic", ATOMIC_2D.replace("@FIX@", FIX_LINE.format(args=f"{SCENE} {OUT}")), {},
     ["atom style", "radius"]),
    # a wall ID that is not a mesh
    ("wall_names_fix_gravity", granular(f"{SCENE} {OUT} wall gravi"), {},
     ["'gravi'", "gravity", "mesh/surface"]),
    ("wall_no_such_fix", granular(f"{SCENE} {OUT} wall nosuch"), {}, ["'nosuch'", "no fix"]),
    ("wall_flip_no_such_fix", granular(f"{SCENE} {OUT} wall_flip nosuch"), {},
     ["'nosuch'", "no fix"]),
    # a mesh wall in 2D
    ("wall_mesh_in_2d", granular(f"{SCENE} {OUT} wall plate", pre_fix=PLATE_MESH),
     {"plate.stl": PLATE_STL}, ["'plate'", "dimension 3"]),
    # a fluid block outside the simulation box (0..1 x 0..1)
    ("block_outside_box", granular(f"dx 0.02 {OUT} block 2 3 0 0.5 -0.5 0.5"), {},
     ["block", "outside the domain"]),
    ("block_partly_outside_box", granular(f"dx 0.02 {OUT} block 0.2 1.5 0 0.5 -0.5 0.5"), {},
     ["block", "outside the domain", "1.5"]),
    ("block_outside_box_with_scene", granular(f"{SCENE} {OUT} block 0 1 -1 -0.5 -0.5 0.5"),
     {}, ["block", "outside the domain"]),
    # a disk smaller than two dx (diameter 0.03 m < 2 x 0.02 m)
    ("disk_smaller_than_two_dx", granular(f"{SCENE} {OUT} dx 0.02", diameter="0.03"), {},
     ["atom 1", "diameter", "2 dx"]),
    # the scene file
    ("scene_missing", granular(f"scene nosuch.toml {OUT}"), {}, ["nosuch.toml", "not found"]),
    ("scene_twice", granular(f"{SCENE} {OUT} scene water.toml"), {}, ["'scene'", "twice"]),
    ("scene_with_body", granular(f"scene body.toml {OUT}"), {"body.toml": None},
     ["[[body]]"]),
    # no fluid at all
    ("no_fluid_no_block_no_scene", granular(f"dx 0.02 {OUT}"), {}, ["no fluid"]),
    ("no_fluid_scene_without_block", granular(f"scene dry.toml {OUT}"), {"dry.toml": None},
     [("no fluid", "fluid_block")]),
    # a bad `set`
    ("set_unknown_key", granular(f"{SCENE} {OUT} set numerics.dxx=0.02"), {},
     ["numerics.dxx", "unknown key"]),
    ("set_unknown_section", granular(f"{SCENE} {OUT} set numerix.dx=0.02"), {},
     ["numerix"]),
    ("set_no_equals", granular(f"{SCENE} {OUT} set numerics.dx"), {},
     ["'set'", "numerics.dx", "KEY=VALUE"]),
    ("set_no_key", granular(f"{SCENE} {OUT} set =0.02"), {}, ["'set'", "=0.02", "KEY=VALUE"]),
    ("set_bad_value", granular(f"{SCENE} {OUT} set numerics.dx=abc"), {},
     ["numerics.dx", "abc"]),
    ("set_out_of_range", granular(f"{SCENE} {OUT} set output.interval=0"), {},
     ["output.interval", "> 0"]),
]

# files given as None are made here (they derive from the example's water.toml)
DERIVED_FILES = {
    "body.toml": lambda: water_toml() + BODY_TOML,
    "dry.toml": water_toml_without_fluid_block,
}

# cases whose behaviour does not (yet) match; id -> what actually happens
XFAIL = {}


def _params():
    for case_id, text, files, needles in BAD:
        marks = ([pytest.mark.xfail(strict=True, raises=AssertionError, reason=XFAIL[case_id])]
                 if case_id in XFAIL else [])
        yield pytest.param(text, files, needles, id=case_id, marks=marks)


@pytest.mark.parametrize("text,files,needles", list(_params()))
def test_bad_fix_input(tmp_path, liggghts_exe, text, files, needles):
    write(tmp_path / "water.toml", water_toml())
    for name, content in files.items():
        write(tmp_path / name, DERIVED_FILES[name]() if content is None else content)
    write(tmp_path / "in.case", text)
    cp, screen, log = run_liggghts(liggghts_exe, tmp_path)
    assert_rejected(cp, screen, log, tmp_path / "out", needles)


@pytest.mark.parametrize("case_id", ["unknown_keyword", "wall_no_such_fix", "dx_negative",
                                     "disk_smaller_than_two_dx"])
def test_bad_fix_input_screen_none(tmp_path, liggghts_exe, case_id):
    """A few cases (an error in the fix's constructor, in init, in the scene set-up at the
    first run, among the atoms) with ``-screen none``, as the launcher is used by scripts:
    the ERROR line still reaches the log."""
    _, text, files, needles = next(c for c in BAD if c[0] == case_id)
    assert not files
    write(tmp_path / "water.toml", water_toml())
    write(tmp_path / "in.case", text)
    cp, screen, log = run_liggghts(liggghts_exe, tmp_path, screen=None)
    assert screen == ""
    assert_rejected(cp, screen, log, tmp_path / "out", needles)


def test_bad_fix_input_ids_unique():
    ids = [c[0] for c in BAD]
    assert len(ids) == len(set(ids))
    assert set(XFAIL) <= set(ids)


# --------------------------------------------------------------------------- controls


def assert_ran(cp, screen, log, out_dir: Path):
    where = (f"\nargs: {cp.args}\nrc: {cp.returncode}\nstdout:\n{cp.stdout}\nstderr:\n"
             f"{cp.stderr}\nscreen (tail):\n{screen[-3000:]}\nlog (tail):\n{log[-3000:]}")
    assert cp.returncode == 0, "the control input failed" + where
    assert "ERROR" not in screen + log, "ERROR in a run that passed" + where
    assert (out_dir / "summary.json").is_file(), "no summary.json" + where


def test_unmodified_example_runs(tmp_path, liggghts_exe):
    """The example input itself, as shipped (with its fix print), for 0.01 s."""
    for name in ("in.falling_disk", "water.toml"):
        shutil.copy(EXAMPLE / name, tmp_path / name)
    cp, screen, log = run_liggghts(liggghts_exe, tmp_path, "in.falling_disk", tend="0.01")
    assert_ran(cp, screen, log, tmp_path / "out")
    assert (tmp_path / "out" / "disk.csv").is_file()


@pytest.mark.parametrize("text,files", [
    pytest.param(granular(f"{SCENE} {OUT}"), {}, id="scene"),
    pytest.param(granular(f"dx 0.02 {OUT} block 0 1 0 0.5 -0.5 0.5"), {}, id="block_no_scene"),
    pytest.param(granular(f"{SCENE} {OUT} dx 0.02 every 2 order 1 c0 30 rho0 1000 cfl 0.3 "
                          "set output.interval=0.01 block 0 0.2 0.6 0.7 -0.5 0.5"), {},
                 id="scene_and_keywords"),
    pytest.param(granular(f"{SCENE} {OUT} dx 0.02", diameter="0.04"), {},
                 id="disk_exactly_two_dx"),
])
def test_base_inputs_run(tmp_path, liggghts_exe, text, files):
    """The inputs the bad cases are derived from are accepted and run."""
    write(tmp_path / "water.toml", water_toml())
    write(tmp_path / "in.case", text)
    cp, screen, log = run_liggghts(liggghts_exe, tmp_path)
    assert_ran(cp, screen, log, tmp_path / "out")

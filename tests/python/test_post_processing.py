"""The post-processing package on data made here (no simulation run)."""
import json
import math
import subprocess
import sys
import base64
import zlib

import numpy as np
import pytest

from sph_post import dambreak, floating, outputs, reference, runner, wedge

REF_FILES = [
    "dambreak_koshizuka_oka1996.csv",
    "dambreak_martin_moyce1952_fig3_pysph.csv",
    "dambreak_martin_moyce1952_tables_ocellaris.csv",
    "dambreak_pressure_buchner2002_P1_P2.csv",
    "dambreak_pressure_decourcy2024_2d.csv",
    "floating_square_equilibrium.csv",
    "granular_collapse_scaling_laws.csv",
    "wedge_wagner_vonkarman_zhao_case.csv",
    "wedge_zhao1997_force_byeye.csv",
    "wedge_zhao1997_velocity_byeye.csv",
]


@pytest.mark.parametrize("name", REF_FILES)
def test_reference_files_load(name, repo_root):
    d = reference.load_csv(name)
    assert d, name
    lens = {len(v) for v in d.values()}
    assert len(lens) == 1 and lens.pop() > 0
    text = (repo_root / "data" / "reference" / name).read_text()
    assert text.startswith("#"), "provenance header kept"


def test_wedge_references_are_the_measurement_and_the_2d_computation():
    """Zhao's measured section force and their own 2-D computation, per metre (section
    0.2 m): peaks 5150 N and 6650 N on the section (reference README)."""
    tf, ff = wedge.zhao_force()
    tb, fb = wedge.zhao_bem_force()
    assert np.array_equal(tf, tb)
    assert ff.max() == pytest.approx(5150 / 0.2) and fb.max() == pytest.approx(6650 / 0.2)
    assert wedge.errors(tb, fb, np.full_like(tb, 6.15))["L2_force_2d_computation"] == 0.0


def test_load_csv_types():
    d = reference.load_csv("dambreak_martin_moyce1952_tables_ocellaris.csv")
    assert d["quantity"].dtype.kind == "U"
    assert d["x_nondim_time"].dtype == float
    m = d["quantity"] == "surge_front"
    assert d["x_nondim_time"][m][0] == pytest.approx(0.41)
    assert d["y_nondim"][m][0] == pytest.approx(1.11)
    ko = reference.load_csv("dambreak_koshizuka_oka1996.csv")
    assert np.isnan(ko["t_s"][ko["source"] == "PySPH_nondim"]).all()  # empty -> NaN
    g = reference.load_csv("granular_collapse_scaling_laws.csv")
    assert g["coefficient"].dtype == float and g["a_range"].dtype.kind == "U"


def test_load_csv_missing():
    with pytest.raises(FileNotFoundError):
        reference.load_csv("no_such_file.csv")


@pytest.mark.parametrize("ref", dambreak.REFERENCES)
def test_reference_front_monotone(ref):
    T, Z = dambreak.reference_front(ref)
    assert T.size >= 5 and np.all(np.diff(T) > 0) and np.all(Z >= 1.0)


def _reference_curve(ref, delay, T):
    """The reference front as a curve, the simulation reaching it `delay` earlier."""
    Tr, Zr = dambreak.reference_front(ref)
    Tr, Zr = np.r_[0.0, Tr], np.r_[1.0, Zr]
    return np.interp(T + delay, Tr, Zr)


@pytest.mark.parametrize("ref", ["martin_moyce", "koshizuka_oka"])
def test_front_errors_exact_match(ref):
    T = np.linspace(0, 3.0, 3001)
    e = dambreak.front_errors(T, _reference_curve(ref, 0.0, T), reference=ref)
    assert set(e) == {"raw_max_rel", "raw_mean_abs", "shift", "shifted_mean_abs",
                      "shifted_max_rel", "n_points"}
    assert e["raw_max_rel"] < 1e-3 and e["raw_mean_abs"] < 1e-3
    assert abs(e["shift"]) < 2e-3 and e["shifted_mean_abs"] < 1e-3
    Tr, _ = dambreak.reference_front(ref)
    assert e["n_points"] == int(np.sum(Tr <= 2.5))


@pytest.mark.parametrize("delay", [0.22, -0.15])
def test_front_errors_recovers_shift(delay):
    """A simulation leading the experiment by `delay` in T gives shift = +delay."""
    T = np.linspace(0, 3.5, 3501)
    Z = _reference_curve("martin_moyce", delay, T)
    e = dambreak.front_errors(T, Z)
    assert e["shift"] == pytest.approx(delay, abs=2e-3)
    assert e["shifted_mean_abs"] < 2e-3 and e["shifted_max_rel"] < 5e-3
    assert e["raw_mean_abs"] > 0.1
    # raw errors by hand
    Tr, Zr = dambreak.reference_front("martin_moyce")
    m = Tr <= 2.5
    dz = np.interp(Tr[m], T, Z) - Zr[m]
    assert e["raw_mean_abs"] == pytest.approx(np.mean(np.abs(dz)))
    assert e["raw_max_rel"] == pytest.approx(np.max(np.abs(dz) / Zr[m]))


def test_front_errors_short_run_uses_covered_points():
    T = np.linspace(0, 1.5, 100)
    e = dambreak.front_errors(T, _reference_curve("martin_moyce", 0.0, T))
    Tr, _ = dambreak.reference_front("martin_moyce")
    assert e["n_points"] == int(np.sum(Tr <= 1.5))
    with pytest.raises(ValueError):
        dambreak.front_errors([0.0, 0.1], [1.0, 1.0])


def test_nondimensional_front():
    T, Z = dambreak.nondimensional_front([0.0, 0.5], [1.0, 2.0], a=1.0, g=9.81)
    assert T[1] == pytest.approx(0.5 * math.sqrt(2 * 9.81)) and Z[1] == 2.0


def test_scene_column(repo_root):
    col = dambreak.scene_column(repo_root / "examples" / "dambreak_2d" / "dambreak.toml")
    assert col["a"] == pytest.approx(1.0) and col["H"] == pytest.approx(2.0)
    assert col["x0"] == 0.0 and col["g"] == pytest.approx(9.81)


HEADER = "t,step,dt,kinetic_energy,mass,momentum_x,momentum_y,momentum_z,front_x,max_speed"


def _write_synthetic_run(out, delay=0.2, dt_out=0.01):
    out.mkdir(parents=True, exist_ok=True)
    t = np.arange(0, 1.0 + 1e-9, dt_out)
    T = t * math.sqrt(2 * 9.81)
    Z = _reference_curve("martin_moyce", delay, T)
    rows = [HEADER] + [f"{ti},{k},1e-4,{ti},2000,0,0,0,{zi},{ti}" for k, (ti, zi) in
                       enumerate(zip(t, Z))]
    (out / "fluid.csv").write_text("\n".join(rows) + "\n")
    (out / "summary.json").write_text(json.dumps({
        "dimension": 2, "dx": 0.02, "particles": 5000, "steps": 100, "simulated_time_s": 1.0,
        "wall_s": 1.0, "particle_steps_per_s": 5e5, "scene": "dambreak.toml", "metrics": {}}))
    return t, Z


def test_read_fluid_csv_and_summary(tmp_path):
    t, Z = _write_synthetic_run(tmp_path)
    d = outputs.read_fluid_csv(tmp_path)
    assert list(d) == HEADER.split(",")
    assert np.allclose(d["t"], t) and np.allclose(d["front_x"], Z)
    assert outputs.read_summary(tmp_path)["dimension"] == 2


def test_plot_script(tmp_path, repo_root):
    _write_synthetic_run(tmp_path, delay=0.2)
    cp = subprocess.run([sys.executable, str(repo_root / "examples/dambreak_2d/plot.py"),
                         str(tmp_path)], capture_output=True, text=True, timeout=120)
    assert cp.returncode == 0, cp.stderr
    report = json.loads(cp.stdout)
    mm = report["errors"]["martin_moyce"]
    assert mm["shift"] == pytest.approx(0.2, abs=5e-3)
    assert mm["shifted_mean_abs"] < 0.01
    png = tmp_path / "front.png"
    assert png.stat().st_size > 10_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _vtk_array_b64_zlib(a, header="UInt32"):
    hd = np.uint32 if header == "UInt32" else np.uint64
    raw = a.tobytes()
    comp = zlib.compress(raw)
    hdr = np.array([1, len(raw), len(raw), len(comp)], hd).tobytes()
    return base64.b64encode(hdr).decode() + base64.b64encode(comp).decode()


def test_read_vtk_inline_and_appended(tmp_path):
    p = np.arange(12, dtype=np.float64).reshape(4, 3)
    pr = np.array([1.0, 2.0, 3.0, 4.0])
    # inline: one ascii array, one zlib-compressed base64 array
    (tmp_path / "a.vtp").write_text(f"""<?xml version="1.0"?>
<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian" header_type="UInt32"
 compressor="vtkZLibDataCompressor"><PolyData><Piece NumberOfPoints="4">
<PointData><DataArray type="Float64" Name="pressure" format="ascii">1 2 3 4</DataArray>
</PointData><Points><DataArray type="Float64" NumberOfComponents="3" format="binary">
{_vtk_array_b64_zlib(p)}</DataArray></Points></Piece></PolyData></VTKFile>
""")
    d = outputs.read_vtk(tmp_path / "a.vtp")
    assert np.array_equal(d["points"], p) and np.array_equal(d["point_data"]["pressure"], pr)
    # appended raw, uncompressed, UInt64 header
    blob_p = np.uint64(p.nbytes).tobytes() + p.tobytes()
    blob_r = np.uint64(pr.nbytes).tobytes() + pr.tobytes()
    head = f"""<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">
<UnstructuredGrid><Piece NumberOfPoints="4" NumberOfCells="0"><PointData>
<DataArray type="Float64" Name="pressure" format="appended" offset="{len(blob_p)}"/>
</PointData><Points><DataArray type="Float64" NumberOfComponents="3" format="appended"
 offset="0"/></Points></Piece></UnstructuredGrid>
<AppendedData encoding="raw">
_""".encode()
    (tmp_path / "b.vtu").write_bytes(head + blob_p + blob_r + b"\n</AppendedData>\n</VTKFile>\n")
    d = outputs.read_vtk(tmp_path / "b.vtu")
    assert np.array_equal(d["points"], p) and np.array_equal(d["point_data"]["pressure"], pr)


def test_read_pvd(tmp_path):
    (tmp_path / "fluid.pvd").write_text("""<?xml version="1.0"?>
<VTKFile type="Collection" version="0.1"><Collection>
<DataSet timestep="0" file="fluid_00000.vtu"/><DataSet timestep="0.05" file="fluid_00001.vtu"/>
</Collection></VTKFile>""")
    entries = outputs.read_pvd(tmp_path)
    assert [e[0] for e in entries] == [0.0, 0.05]
    assert entries[1][1] == (tmp_path / "fluid_00001.vtu").resolve()


def test_runner_builds_command(tmp_path):
    """run_scene passes --out and --set k=v; a fake driver echoes its arguments."""
    fake = tmp_path / "fake-sph-ale"
    fake.write_text("#!/bin/sh\n"
                    "out=''; while [ $# -gt 0 ]; do [ \"$1\" = --out ] && out=$2; shift; done\n"
                    "mkdir -p \"$out\"; echo '{\"dimension\": 2}' > \"$out/summary.json\"\n")
    fake.chmod(0o755)
    cp, summary = runner.run_scene("scene.toml", tmp_path / "o", sets=["numerics.dx=0.05"],
                                   exe=fake)
    assert cp.returncode == 0 and summary == {"dimension": 2}
    assert cp.args[1:] == ["run", "scene.toml", "--out", str(tmp_path / "o"),
                           "--set", "numerics.dx=0.05"]
    bad = tmp_path / "bad"
    bad.write_text("#!/bin/sh\necho 'unknown key: foo' >&2\nexit 2\n")
    bad.chmod(0o755)
    with pytest.raises(AssertionError, match="unknown key"):
        runner.run_scene("s.toml", tmp_path / "p", exe=bad)
    cp, summary = runner.run_scene("s.toml", tmp_path / "p", exe=bad, check=False)
    assert cp.returncode == 2 and summary is None


def test_meshio_available():
    import meshio  # the VTK XML reader named in requirements.txt

    assert hasattr(meshio, "read")


def test_pressure_bands_hydrostatic_sphere():
    """Elements of a sphere loaded by exactly hydrostatic pressure: no band has an excess,
    every ratio is 1, and the bands' forces add up to the buoyancy rho g V (to the
    discretisation of the sphere); a pressure 10 % high in the lower half shows up there."""
    from sph_post import floating
    r, c, level = 0.1, np.array([0.25, 0.25, 0.15]), 0.4
    k = np.arange(4000) + 0.5  # Fibonacci sphere, equal areas
    nz = 1.0 - 2.0 * k / 4000.0
    phi = np.pi * (1.0 + 5.0 ** 0.5) * k
    n = np.c_[np.sqrt(1.0 - nz ** 2) * np.cos(phi), np.sqrt(1.0 - nz ** 2) * np.sin(phi), nz]
    x = c + r * n
    area = np.full(len(x), 4.0 * np.pi * r * r / len(x))
    p = 1000.0 * 9.81 * (level - x[:, 2])
    force = -(area * p)[:, None] * n
    bands = floating.pressure_bands(x, force, area, c, level)
    assert len(bands) == 10
    for b in bands:
        assert b["p_over_hydrostatic"] == pytest.approx(1.0, rel=1e-12)
        assert abs(b["excess"]) < 1e-9
    buoyancy = 1000.0 * 9.81 * 4.0 / 3.0 * np.pi * r ** 3
    assert sum(b["fz"] for b in bands) == pytest.approx(buoyancy, rel=1e-3)
    high = np.where(n[:, 2] < 0, 1.1, 1.0)
    bands = floating.pressure_bands(x, force * high[:, None], area, c, level)
    assert all(b["excess"] > 0 for b in bands[:5]) and all(abs(b["excess"]) < 1e-9 for b in bands[5:])
    assert bands[0]["p_over_hydrostatic"] == pytest.approx(1.1, rel=1e-12)


def test_wall_pressure_bins_and_comparison():
    from sph_post.wall_pressure import binned_means, compare_binned, decourcy_sensors
    t = np.linspace(0.0, 1.0, 1001)
    assert binned_means(t, t, np.array([0.0, 0.5, 1.0001])) == pytest.approx([0.2495, 0.75], abs=1e-9)
    assert np.isnan(binned_means(t, t, np.array([2.0, 3.0]))[0])  # empty bin
    # a ringing signal about a slow mean reads as that mean; a constant offset is the bias
    ref = 1.0 + 0.0 * t
    sim = 1.2 + 0.5 * np.sin(2 * np.pi * 100 * t)
    c = compare_binned(t, sim, t, ref, 0.0, 1.0, width=0.2)
    assert c["bins"] == 5 and c["bias"] == pytest.approx(0.2, abs=1e-3) and c["mean_abs"] == pytest.approx(0.2, abs=1e-3)
    with pytest.raises(ValueError):
        compare_binned(t, sim, t, ref, 5.0, 6.0)
    refs = decourcy_sensors()
    assert sorted(refs) == ["P1", "P2", "P3", "P4"]
    assert [refs[k]["y_over_H"] for k in sorted(refs)] == pytest.approx([0.01, 0.05, 0.10, 0.2667])
    assert all(np.all(np.diff(r["t_nd"]) >= 0) for r in refs.values())


def test_pressure_level_extrapolates_the_hydrostatic_field():
    """floating.pressure_level: on a lattice with p = rho g (0.31 - z) below a surface read
    at 0.30 m (the surface rows carry extra pressure, 150 Pa here, and a body near the axis
    another field), the fit outside the body and below the surface rows returns 0.31 m."""
    dx = 0.05
    g = np.arange(dx / 2, 0.5, dx)
    x, y, z = (a.ravel() for a in np.meshgrid(g, g, np.arange(dx / 2, 0.3, dx), indexing="ij"))
    pts = np.c_[x, y, z]
    p = 1000.0 * 9.81 * (0.31 - z)
    p[z > 0.3 - 2 * dx] += 150.0
    near = np.hypot(x - 0.25, y - 0.25) < 0.15
    p[near] *= 1.3
    res = floating.pressure_level(pts, p, (0.25, 0.25), 0.2, 0.30, 2 * dx)
    assert res["level"] == pytest.approx(0.31, abs=1e-9)
    assert res["gradient"] == pytest.approx(1.0, rel=1e-9)
    with pytest.raises(ValueError, match="fewer than 3"):
        floating.pressure_level(pts, p, (0.25, 0.25), 1.0, 0.30, 2 * dx)

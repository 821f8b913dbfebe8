"""2D granular column collapse (paper case 5.2), run by LIGGGHTS alone
(``examples/granular_collapse/in.collapse``): reading its output and measuring the deposit.

Files in a run directory (all written by the input script)

``series.txt``        ``fix print`` rows after the release: ``t ke kerot fy_bed fx_bed weight
                      xmin xmax ytop`` (``#`` title line); ``fy_bed`` is the vertical load of the
                      disks on the bed (N per metre depth, > 0 downwards), ``weight`` the summed
                      disk weight m g.
``settle.txt``        the same for the settling phase behind the gates: ``t ke kerot fy_bed
                      weight ytop``.
``dump/collapse_<step>.txt``  ``dump custom`` snapshots: ``id type x y radius mass vx vy omegaz``.
``log.liggghts``      holds one ``COLLAPSE key=value ...`` line with the set-up (dt, t_c, ...).

Definitions used for the deposit (all lengths in m, the column is centred on x = xc = 0)

contact       two disks i, j touch when |x_i - x_j| < (r_i + r_j) (1 + tol), tol = 1e-3
              by default (at rest every load-bearing contact overlaps, so the tolerance
              only keeps contacts that carry almost no load).
pile          the largest connected set of disks under that contact relation (disk-disk
              contacts only: two disks that each touch the bed but not each other are not
              connected through it). Disks outside it -- isolated disks and small clusters
              that rolled away on the bed -- are left out of the run-out.
run-out       r_inf = distance from the centre line to the outer edge of the farthest pile
              disk, on each side: right = max(x_i + r_i - xc), left = max(xc - x_i + r_i);
              ``r_inf`` is the mean of the two sides.
height        h_inf = max(y_i + r_i) over the pile disks that the centre line crosses
              (|x_i - xc| <= r_i): the deposit height on the centre line.
rest          the pile is at rest when the kinetic energy (translation + rotation) of its
              disks per disk is below a threshold (see ``pile_kinetic_energy``).

numpy only.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from .reference import load_csv

DUMP_COLUMNS = ("id", "type", "x", "y", "radius", "mass", "vx", "vy", "omegaz")


# ---------------------------------------------------------------- reading

def read_table(path: str | Path) -> dict[str, np.ndarray]:
    """A whitespace table whose first line is ``# name name ...`` (``fix print`` with a
    ``title``); returns one float array per column."""
    path = Path(path)
    with path.open() as fh:
        title = fh.readline()
    if not title.startswith("#"):
        raise ValueError(f"{path}: first line should be '# <column names>'")
    names = title[1:].split()
    data = np.loadtxt(path, comments="#", ndmin=2)
    if data.size == 0:
        data = np.zeros((0, len(names)))
    if data.shape[1] != len(names):
        raise ValueError(f"{path}: {data.shape[1]} columns, title names {len(names)}")
    return {n: data[:, k] for k, n in enumerate(names)}


def read_series(run_dir: str | Path) -> dict[str, np.ndarray]:
    """``series.txt`` of a run (after the release, t = 0 at the release)."""
    return read_table(Path(run_dir) / "series.txt")


def read_settle(run_dir: str | Path) -> dict[str, np.ndarray]:
    """``settle.txt`` of a run (settling phase behind the gates)."""
    return read_table(Path(run_dir) / "settle.txt")


def read_dump(path: str | Path) -> dict[str, np.ndarray | int]:
    """One LIGGGHTS/LAMMPS ``dump custom`` text snapshot (a single frame). Returns the
    columns named in its ``ITEM: ATOMS`` line as float arrays (sorted by ``id``), plus
    ``step`` (int) and ``box`` (3 x 2 array)."""
    path = Path(path)
    lines = path.read_text().splitlines()
    out: dict = {}
    k = 0
    natoms = None
    while k < len(lines):
        ln = lines[k]
        if ln.startswith("ITEM: TIMESTEP"):
            out["step"] = int(lines[k + 1].split()[0])
            k += 2
        elif ln.startswith("ITEM: NUMBER OF ATOMS"):
            natoms = int(lines[k + 1].split()[0])
            k += 2
        elif ln.startswith("ITEM: BOX BOUNDS"):
            out["box"] = np.array([[float(v) for v in lines[k + 1 + i].split()[:2]]
                                   for i in range(3)])
            k += 4
        elif ln.startswith("ITEM: ATOMS"):
            names = ln.split()[2:]
            if natoms is None:
                raise ValueError(f"{path}: ATOMS before NUMBER OF ATOMS")
            rows = lines[k + 1:k + 1 + natoms]
            if len(rows) != natoms:
                raise ValueError(f"{path}: {len(rows)} atom rows, header says {natoms}")
            data = np.array([r.split() for r in rows], dtype=float).reshape(natoms, len(names))
            if "id" in names:
                data = data[np.argsort(data[:, names.index("id")])]
            for i, n in enumerate(names):
                out[n] = data[:, i]
            break
        else:
            k += 1
    if "x" not in out:
        raise ValueError(f"{path}: no ITEM: ATOMS section")
    return out


def dump_files(run_dir: str | Path) -> list[Path]:
    """The snapshot files ``dump/collapse_<step>.txt`` of a run, in step order."""
    files = list((Path(run_dir) / "dump").glob("collapse_*.txt"))

    def step(p: Path) -> int:
        m = re.search(r"collapse_(\d+)\.txt$", p.name)
        return int(m.group(1)) if m else -1

    return sorted((p for p in files if step(p) >= 0), key=step)


def read_setup(run_dir: str | Path) -> dict[str, float | str]:
    """The ``COLLAPSE key=value ...`` line that the input script prints into
    ``log.liggghts`` (numbers as float), plus ``COLLAPSE_DONE`` keys if present and the
    ``loop_time_s`` of every ``Loop time of ... on N procs for M steps`` line (list)."""
    text = (Path(run_dir) / "log.liggghts").read_text()
    out: dict = {}
    for tag in ("COLLAPSE", "COLLAPSE_DONE"):
        m = None
        for m in re.finditer(rf"^{tag} (.*)$", text, flags=re.M):
            pass
        if m is None:
            continue
        for item in m.group(1).split():
            if "=" in item:
                key, val = item.split("=", 1)
                try:
                    out[key] = float(val)
                except ValueError:
                    out[key] = val
    loops = re.findall(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", text,
                       flags=re.M)
    out["loop_time_s"] = [float(a) for a, _, _ in loops]
    out["loop_steps"] = [int(c) for _, _, c in loops]
    out["procs"] = int(loops[-1][1]) if loops else 0
    return out


# ---------------------------------------------------------------- contacts and the pile

def contact_pairs(x: np.ndarray, y: np.ndarray, r: np.ndarray, tol: float = 1e-3
                  ) -> np.ndarray:
    """Index pairs (i < j) of disks whose centre distance is below (r_i + r_j)(1 + tol).
    Cell list of width 2 max(r)(1 + tol), so it stays O(N) for spread-out deposits."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    r = np.asarray(r, float)
    n = len(x)
    if n < 2:
        return np.zeros((0, 2), dtype=int)
    h = 2.0 * r.max() * (1.0 + tol)
    cx = np.floor((x - x.min()) / h).astype(np.int64)
    cy = np.floor((y - y.min()) / h).astype(np.int64)
    ncy = cy.max() + 1
    key = cx * ncy + cy
    order = np.argsort(key, kind="stable")
    skey = key[order]
    uniq, start = np.unique(skey, return_index=True)
    end = np.append(start[1:], n)
    cell_of = {int(k): (int(s), int(e)) for k, s, e in zip(uniq, start, end)}
    pairs = []
    for k, s, e in zip(uniq, start, end):
        members = order[s:e]
        kx, ky = divmod(int(k), int(ncy))
        neigh = [members]
        for dx, dy in ((1, -1), (1, 0), (1, 1), (0, 1)):
            kk = (kx + dx) * ncy + (ky + dy)
            if 0 <= ky + dy < ncy and kk in cell_of:
                a, b = cell_of[kk]
                neigh.append(order[a:b])
        other = np.concatenate(neigh)
        i = np.repeat(members, len(other))
        j = np.tile(other, len(members))
        keep = i != j
        # inside the own cell each pair appears twice: keep i < j there
        own = np.isin(j, members)
        keep &= ~own | (i < j)
        i, j = i[keep], j[keep]
        d2 = (x[i] - x[j]) ** 2 + (y[i] - y[j]) ** 2
        touch = d2 < ((r[i] + r[j]) * (1.0 + tol)) ** 2
        pairs.append(np.c_[np.minimum(i, j)[touch], np.maximum(i, j)[touch]])
    p = np.concatenate(pairs) if pairs else np.zeros((0, 2), dtype=int)
    return np.unique(p, axis=0) if len(p) else p.astype(int)


def components(n: int, pairs: np.ndarray) -> np.ndarray:
    """Connected-component label (0 .. k-1, largest first) of each of n nodes."""
    parent = np.arange(n)

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for i, j in np.asarray(pairs, dtype=int):
        ri, rj = find(i), find(j)
        if ri != rj:
            parent[max(ri, rj)] = min(ri, rj)
    roots = np.array([find(i) for i in range(n)])
    uniq, inv, counts = np.unique(roots, return_inverse=True, return_counts=True)
    rank = np.empty(len(uniq), dtype=int)
    rank[np.argsort(-counts, kind="stable")] = np.arange(len(uniq))
    return rank[inv]


def pile_mask(snap: dict, tol: float = 1e-3) -> np.ndarray:
    """Boolean mask of the disks in the pile (largest contact-connected set)."""
    x, y, r = snap["x"], snap["y"], snap["radius"]
    lab = components(len(x), contact_pairs(x, y, r, tol))
    return lab == 0


# ---------------------------------------------------------------- deposit measures

def deposit(snap: dict, xc: float = 0.0, tol: float = 1e-3) -> dict[str, float]:
    """Run-out and height of the pile in one snapshot (definitions in the module doc).

    Returns ``r_right``, ``r_left``, ``r_inf`` (mean of the sides), ``h_inf``,
    ``n_pile`` (disks in the pile), ``n_out`` (disks outside it), ``x_far`` (largest
    |x - xc| + r of any disk, pile or not)."""
    x, y, r = snap["x"], snap["y"], snap["radius"]
    pm = pile_mask(snap, tol)
    xp, yp, rp = x[pm], y[pm], r[pm]
    right = float(np.max(xp + rp - xc))
    left = float(np.max(xc - xp + rp))
    on_axis = np.abs(xp - xc) <= rp
    h = float(np.max(yp[on_axis] + rp[on_axis])) if on_axis.any() else 0.0
    return {
        "r_right": right,
        "r_left": left,
        "r_inf": 0.5 * (right + left),
        "h_inf": h,
        "n_pile": int(pm.sum()),
        "n_out": int((~pm).sum()),
        "x_far": float(np.max(np.abs(x - xc) + r)),
    }


def kinetic_energy(snap: dict, mask: np.ndarray | None = None) -> float:
    """Translational + rotational kinetic energy (J per metre depth) of the disks in
    ``mask`` (all when None); disks: I = m r^2 / 2."""
    m, vx, vy = snap["mass"], snap["vx"], snap["vy"]
    w, r = snap["omegaz"], snap["radius"]
    e = 0.5 * m * (vx ** 2 + vy ** 2) + 0.25 * m * r ** 2 * w ** 2
    return float(e.sum() if mask is None else e[mask].sum())


def pile_kinetic_energy(snap: dict, tol: float = 1e-3) -> float:
    """Kinetic energy of the pile disks only (isolated disks rolling on the bed, which
    nothing in the contact model stops, are left out)."""
    return kinetic_energy(snap, pile_mask(snap, tol))


def plate_force_at_rest(series: dict, t_from: float) -> dict[str, float]:
    """Mean, min and max of the vertical bed load ``fy_bed`` over rows with t >= t_from,
    and the weight; ``rel_err`` = mean / weight - 1, ``rel_dev`` = the largest
    |fy_bed / weight - 1| over those rows."""
    t = series["t"]
    sel = t >= t_from
    if not sel.any():
        raise ValueError(f"no series rows after t = {t_from}")
    f = series["fy_bed"][sel]
    wgt = float(np.mean(series["weight"][sel]))
    return {
        "t_from": float(t_from),
        "fy_mean": float(f.mean()),
        "fy_min": float(f.min()),
        "fy_max": float(f.max()),
        "weight": wgt,
        "rel_err": float(f.mean() / wgt - 1.0),
        "rel_dev": float(np.max(np.abs(f / wgt - 1.0))),
    }


def time_to_rest(times: np.ndarray, energies: np.ndarray, threshold: float) -> float:
    """First time after which the energy stays below ``threshold`` (NaN if never)."""
    times = np.asarray(times, float)
    e = np.asarray(energies, float)
    above = np.nonzero(e >= threshold)[0]
    if len(above) == 0:
        return float(times[0])
    k = above[-1] + 1
    return float(times[k]) if k < len(times) else float("nan")


# ---------------------------------------------------------------- scaling laws

def _in_range(a_range: str, a: float) -> tuple[bool, float]:
    """(True, 0) when a lies in the range text ('a<~1.8', 'a>~2.8', 'all a', 'a>a0',
    'a<~1.15 (threshold from memory)'); else (False, distance to the threshold)."""
    txt = a_range.strip()
    if txt.startswith("all"):
        return True, 0.0
    m = re.match(r"a\s*([<>])~?\s*([0-9.]+)", txt)
    if not m:
        return False, float("inf")
    op, thr = m.group(1), float(m.group(2))
    ok = a <= thr if op == "<" else a >= thr
    return ok, 0.0 if ok else abs(a - thr)


def scaling_law_band(a: float, geometry: str = "quasi-2D channel",
                     name: str = "granular_collapse_scaling_laws.csv") -> dict:
    """Evaluate the deposit laws of ``data/reference/<name>`` for aspect ratio ``a``.

    For each primary reference of ``geometry`` and each quantity ((L_inf-L0)/L0 and
    H_inf/L0) the branch whose a-range holds a is used; where a falls in a gap between
    the branches of one reference (Lube et al. 2005: a < ~1.8 and a > ~2.8), the branch
    whose threshold is nearest is used. The band of a quantity is [min, max] over the
    references. Returns ``{quantity: {"band": (lo, hi), "laws": [(reference, a_range,
    value), ...]}}``."""
    tab = load_csv(name)
    out: dict = {}
    n = len(tab["quantity"])
    by_key: dict = {}
    for k in range(n):
        if tab["geometry"][k] != geometry or np.isnan(tab["coefficient"][k]):
            continue
        # "Lube, Huppert, Sparks & Freundt 2005 PRE ..." and "Lube et al. 2005" are one
        # reference: key = first author's name + first year
        full = tab["primary_reference"][k]
        year = re.search(r"(19|20)\d\d", full)
        ref = re.split(r"[\s,]", full.strip(), maxsplit=1)[0] + (" " + year.group(0) if year else "")
        ok, dist = _in_range(tab["a_range"][k], a)
        coef = tab["coefficient"][k]
        expo = tab["exponent"][k]
        val = coef * a ** (1.0 if np.isnan(expo) else expo)
        by_key.setdefault((str(tab["quantity"][k]), ref), []).append(
            (ok, dist, str(tab["a_range"][k]), float(val)))
    for (q, ref), rows in by_key.items():
        inside = [r for r in rows if r[0]]
        best = inside[0] if inside else min(rows, key=lambda r: r[1])
        out.setdefault(q, {"laws": []})["laws"].append((ref, best[2], best[3]))
    for q, d in out.items():
        vals = [v for _, _, v in d["laws"]]
        d["band"] = (min(vals), max(vals))
    return out


def normalised(r_inf: float, h_inf: float, r0: float) -> dict[str, float]:
    """(r_inf - r0)/r0 and h_inf/r0 (L0 = r0, the half-width of the column)."""
    return {"runout": (r_inf - r0) / r0, "height": h_inf / r0}


# ---------------------------------------------------------------- running and summary

V_REST = 1.0e-3
"""Rest criterion: the pile is at rest when its kinetic energy (translation + rotation)
is below 0.5 M V_REST^2 (M the total disk mass), i.e. an rms disk speed of 1 mm/s."""


def rest_threshold(total_mass: float, v_rest: float = V_REST) -> float:
    """Kinetic-energy threshold (J per metre depth) of the rest criterion."""
    return 0.5 * total_mass * v_rest ** 2


def run_liggghts(exe, input_file, out_dir, variables: dict | None = None,
                 timeout: float | None = None, extra_args=()):
    """Run ``exe -in input_file -var out OUT -var k v ... -log OUT/log.liggghts
    -screen OUT/screen.txt`` with cwd = OUT (created). Returns the CompletedProcess;
    raises RuntimeError with the tail of the log when the return code is not 0."""
    import subprocess

    out = Path(out_dir).resolve()
    out.mkdir(parents=True, exist_ok=True)
    cmd = [str(exe), "-in", str(Path(input_file).resolve()), "-var", "out", str(out)]
    for k, v in (variables or {}).items():
        cmd += ["-var", str(k), str(v)]
    cmd += ["-log", str(out / "log.liggghts"), "-screen", str(out / "screen.txt")]
    cmd += list(extra_args)
    proc = subprocess.run(cmd, cwd=out, capture_output=True, text=True, timeout=timeout)
    if proc.returncode != 0:
        tail = ""
        for name in ("screen.txt", "log.liggghts"):
            f = out / name
            if f.is_file():
                tail += f"--- {name}\n" + "\n".join(f.read_text(errors="replace").splitlines()[-15:])
        raise RuntimeError(f"{' '.join(cmd)} failed (rc {proc.returncode})\n{tail}\n"
                           f"{proc.stdout[-2000:]}{proc.stderr[-2000:]}")
    return proc


def summary(run_dir: str | Path, t_avg: float = 1.0) -> dict:
    """All measured numbers of a finished run: set-up, time to rest, the bed load over
    the last ``t_avg`` seconds against the weight, the deposit of the last snapshot
    (run-out, height, pile size), its normalised values and the scaling-law bands."""
    run_dir = Path(run_dir)
    setup = read_setup(run_dir)
    ser = read_series(run_dir)
    files = dump_files(run_dir)
    if not files:
        raise FileNotFoundError(f"{run_dir}/dump: no snapshots")
    last = read_dump(files[-1])
    mass = float(np.sum(last["mass"]))
    thr = rest_threshold(mass)
    ke_tot = ser["ke"] + ser["kerot"]
    t_end = float(ser["t"][-1])
    dep = deposit(last)
    r0 = float(setup.get("r0", 1.25))
    h0 = float(setup.get("h0", 2.5))
    a = h0 / r0
    norm = normalised(dep["r_inf"], dep["h_inf"], r0)
    laws = scaling_law_band(a)
    loops = setup.get("loop_time_s", [])
    steps = setup.get("loop_steps", [])
    return {
        "setup": {k: v for k, v in setup.items() if k not in ("loop_time_s", "loop_steps")},
        "aspect_ratio": a,
        "t_end": t_end,
        "steps": int(sum(steps)),
        "loop_time_s": float(sum(loops)),
        "ke_threshold": thr,
        "ke_final": float(ke_tot[-1]),
        "ke_pile_final": pile_kinetic_energy(last),
        "time_to_rest": time_to_rest(ser["t"], ke_tot, thr),
        "plate": plate_force_at_rest(ser, t_end - t_avg),
        "deposit": dep,
        "snapshot_step": int(last["step"]),
        "normalised": norm,
        "band_runout": laws["(L_inf-L0)/L0"]["band"],
        "band_height": laws["H_inf/L0"]["band"],
        "laws": laws,
        "paper": PAPER,
    }


PAPER = {"r_inf": 4.3, "h_inf": 0.93, "r_inf_reference": 4.8, "h_inf_reference": 0.93}
"""Paper case 5.2: its run-out and height, and the reference values it compares with (m)."""

#!/usr/bin/env python3
"""Plot the 2D dam-break surge front of a run against the experiments.

    plot.py OUT_DIR [--scene SCENE.toml]

Reads OUT_DIR/fluid.csv (front_x = largest x of the fluid particles, m), makes
T = t sqrt(2 g / a) and Z = (front_x - x0) / a with the column's width a, back wall x0 and
g taken from the scene (--scene, else the summary's scene file, else
examples/dambreak_2d/dambreak.toml: a = 1 m, x0 = 0),
compares with Martin & Moyce (1952) and Koshizuka & Oka (1996) for T <= 2.5, writes
OUT_DIR/front.png and OUT_DIR/front_errors.json and prints the errors as JSON.

``shift`` is the delay added to the simulation, Z_sim(T - shift), that fits the
experiment best; positive = the simulation leads (see python/sph_post/dambreak.py).
"""
import argparse
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(REPO / "python"))

from sph_post import dambreak, outputs  # noqa: E402
from sph_post import plotting  # noqa: E402  (selects the Agg backend)
import matplotlib.pyplot as plt  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out_dir", type=Path, help="output folder of sph-ale run")
    ap.add_argument("--scene", type=Path, default=None,
                    help="scene file for the column geometry (default: the summary's "
                         "scene if it is a file, else examples/dambreak_2d/dambreak.toml)")
    args = ap.parse_args(argv)

    scene = args.scene
    if scene is None:
        scene = HERE / "dambreak.toml"
        try:
            s = outputs.read_summary(args.out_dir).get("scene")
            if isinstance(s, str) and s.endswith(".toml") and Path(s).is_file():
                scene = Path(s)
        except (OSError, ValueError):
            pass
    col = dambreak.scene_column(scene)
    fluid = outputs.read_fluid_csv(args.out_dir)
    T, Z = dambreak.nondimensional_front(fluid["t"], fluid["front_x"], a=col["a"], g=col["g"],
                                         x0=col["x0"])
    errors = {name: dambreak.front_errors(T, Z, reference=name)
              for name in ("martin_moyce", "koshizuka_oka")}

    fig, ax = plt.subplots(figsize=(8, 6))
    plotting.plot_dambreak_front(T, Z, errors=errors["martin_moyce"], ax=ax)
    ax.set_title(f"2D dam break, front errors for T <= {dambreak.T_MAX} "
                 "(shift = fitted delay of the simulation)\n"
                 + plotting.errors_line(errors["martin_moyce"], "Martin & Moyce table") + "\n"
                 + plotting.errors_line(errors["koshizuka_oka"], "Koshizuka & Oka"),
                 fontsize=8.5)
    fig.tight_layout()
    png = args.out_dir / "front.png"
    fig.savefig(png, dpi=120)
    plt.close(fig)

    report = {"scene": str(scene), "a_m": col["a"], "g": col["g"], "x0_m": col["x0"],
              "shift_convention": "simulation compared as Z_sim(T - shift); "
                                  "positive shift = simulation leads the experiment",
              "errors": errors, "png": str(png)}
    (args.out_dir / "front_errors.json").write_text(json.dumps(report, indent=2) + "\n")
    print(json.dumps(report, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())

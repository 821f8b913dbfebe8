"""Post-processing for the SPH-ALE / SPH-DEM project.

Import with ``sys.path.insert(0, "<repo>/python")``; no installation needed.

Modules
-------
reference  published data in ``data/reference/`` (``load_csv``)
outputs    reading a run's output folder (``read_fluid_csv``, ``read_summary``, ...)
dambreak   dam-break surge-front errors against the experiments (``front_errors``)
runner     running ``build/bin/sph-ale`` on a scene (``run_scene``)
plotting   matplotlib helpers (Agg backend)
"""
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]
REFERENCE_DIR = REPO_ROOT / "data" / "reference"
SPH_ALE_EXE = REPO_ROOT / "build" / "bin" / "sph-ale"

__all__ = ["REPO_ROOT", "REFERENCE_DIR", "SPH_ALE_EXE"]

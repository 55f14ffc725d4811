"""Time the whole `exu-vbi paper` (every table and figure of the paper) on this machine.

Runs the command as a fresh process into a temporary folder (the full mode and --quick) and,
in this process, one 70 km/h 2-DOF crossing as the unit of cost, and prints the ratios and
the per-part timings that report.md records.

Run:  python benchmarks/bench_paper.py [--skip-full]
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import exu_vbi as vbi


def main() -> int:
    """Print the timings."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--skip-full", action="store_true")
    args = ap.parse_args()
    vbi.simulate(speed_kmh=70)
    t0 = time.perf_counter()
    for _ in range(5):
        vbi.simulate(speed_kmh=70)
    unit = (time.perf_counter() - t0) / 5
    print(f"unit: one 70 km/h 2-DOF crossing in-process {unit:.4f} s")
    for mode in (["--quick"], [] if not args.skip_full else None):
        if mode is None:
            continue
        with tempfile.TemporaryDirectory() as tmp:
            cmd = [sys.executable, "-m", "exu_vbi.cli", "paper", "--out", tmp, "--no-progress",
                   *mode]
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True)
            wall = time.perf_counter() - t0
            report = (Path(tmp) / "report.md").read_text()
        parts = re.findall(r"^- (.+): ([0-9.]+) s$", report, flags=re.M)
        label = "exu-vbi paper " + (" ".join(mode) or "(full)")
        print(f"\n{label}: {wall:.1f} s wall as a process = {wall / unit:.0f} single crossings")
        for name, sec in parts:
            print(f"  {name}: {float(sec):.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Figs. 4-7 of Valaskova, Kucharova, Melcer (2020), §7.1: the influence of the speed.

The Tatra 815 (§3-4.2, with the §5 initial vibration) crosses the two-span bridge (2 x 30 m,
§4.1) at 5-130 km/h: every 1 km/h on the classical 2-DOF bridge model, every 5 km/h on the
FEM model (Bernoulli-Euler, 20 Hermite elements a span). For each speed:

- Fig. 4: w_max,1,1, the largest downward mid-span-1 deflection while the centre of gravity
  is on span 1, for both models;
- Fig. 5: x_GC/l1, where the centre of gravity is at that moment;
- Fig. 6: the difference 2-DOF minus FEM, with the paper's signs (deflections down
  negative): negative where the FEM deflection is the smaller one;
- Fig. 7: the dynamic coefficient delta = w_max,1,1 / w_s (Eq. 14) of the FEM model, with the
  envelope delta_env = 1 / (1 - 0.65 alpha) (Eq. 15), alpha = T(1) / (2 Tp), Tp = l1 / e
  (Eq. 16); w_s is the largest static mid-span-1 deflection of the creeping vehicle.

Expected (§7.1 and VERIFICATION.md): delta -> 1 as V -> 0 (5 km/h within 1 %); w_s =
1.0933 mm (2-DOF), 1.0895 mm (FEM); T(1) = 1/3.7544 s, 1/3.7818 s; at 70 km/h w_max,1,1
close to Table 1's min mid-span 1 (-1.1446 mm classical, -1.1235 mm ADINA). The paper's
Fig. 6 statements (FEM smaller at 1-80 km/h, larger at 80-130; -0.0305 mm at 75 km/h,
+0.0124 mm at 110 km/h, zero at 50 km/h) are printed beside ours; README.md explains why
ours differ (the paper's two columns come from two codes, MATLAB and ADINA; ours from one).

Run:  python models/fig04_07_speed_sweeps.py [--out DIR] [--quick] [--workers N]
Writes DIR/fig04.png ... fig07.png, DIR/fig04_07.csv (all quantities by speed),
DIR/section7_1.csv (the statements, paper beside ours) and the two sweep folders
DIR/sweep_2dof/, DIR/sweep_fem/ (rerunning resumes them).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

import exu_vbi as vbi
from exu_vbi import paper
from exu_vbi.plots import plot_series, save
from exu_vbi.sweep import SweepResult, sweep

QUICK_SPEEDS = "5,50,70,75,110"  # km/h: the low-speed limit and the speeds §7.1 names


def fig6_difference(classical: SweepResult, fem: SweepResult) -> tuple[np.ndarray, np.ndarray]:
    """Speeds both sweeps have, and 2-DOF minus FEM w_max,1,1 with the paper's signs (mm)."""
    a = {r["speed_kmh"]: r["w_max_mm"] for r in classical.rows}
    speeds = np.array([r["speed_kmh"] for r in fem.rows if r["speed_kmh"] in a])
    # the paper's deflections are down negative: (-w_2dof) - (-w_fem)
    diff = np.array([fem.row(s)["w_max_mm"] - a[s] for s in speeds])
    return speeds, diff


def sign_ranges(speeds: np.ndarray, values: np.ndarray, sign: float) -> str:
    """The speed ranges where values have ``sign``, e.g. '5-30, 40 km/h'."""
    parts, start = [], None
    for i, (s, v) in enumerate(zip(speeds, values, strict=True)):
        if np.sign(v) == sign and start is None:
            start = s
        if start is not None and (i == len(speeds) - 1 or np.sign(values[i + 1]) != sign):
            parts.append(f"{start:g}" if start == s else f"{start:g}-{s:g}")
            start = None
    return (", ".join(parts) + " km/h") if parts else "none"


def zero_crossings(speeds: np.ndarray, values: np.ndarray) -> list[float]:
    """Speeds where values change sign (linear interpolation between neighbours)."""
    out = []
    for i in range(len(speeds) - 1):
        v0, v1 = values[i], values[i + 1]
        if v0 == 0.0:
            out.append(float(speeds[i]))
        elif v0 * v1 < 0.0:
            out.append(float(speeds[i] + (speeds[i + 1] - speeds[i]) * v0 / (v0 - v1)))
    return out


def statements(classical: SweepResult, fem: SweepResult) -> list[tuple[str, str, str]]:
    """§7.1's statements about Fig. 6 and Fig. 7: (statement, paper, exu_vbi)."""
    s, d = fig6_difference(classical, fem)
    i_min, i_max = int(np.argmin(d)), int(np.argmax(d))
    zeros = zero_crossings(s, d)
    at50 = f"; at 50 km/h {d[s == 50.0][0]:+.4f} mm" if 50.0 in s else ""
    lo, hi = paper.FIG6_FEM_SMALLER, paper.FIG6_FEM_LARGER
    out = [
        ("max negative difference", f"{paper.FIG6_MAX_NEGATIVE[0]:+.4f} mm at "
         f"{paper.FIG6_MAX_NEGATIVE[1]:g} km/h", f"{d[i_min]:+.4f} mm at {s[i_min]:g} km/h"),
        ("max positive difference", f"{paper.FIG6_MAX_POSITIVE[0]:+.4f} mm at "
         f"{paper.FIG6_MAX_POSITIVE[1]:g} km/h", f"{d[i_max]:+.4f} mm at {s[i_max]:g} km/h"),
        ("difference zero", f"at {paper.FIG6_ZERO_AT:g} km/h",
         ("sign changes at " + ", ".join(f"{z:.1f}" for z in zeros) + " km/h" if zeros
          else "no sign change") + at50),
        ("FEM smaller (difference < 0)", f"{lo[0]:g}-{lo[1]:g} km/h", sign_ranges(s, d, -1.0)),
        ("FEM larger (difference > 0)", f"{hi[0]:g}-{hi[1]:g} km/h", sign_ranges(s, d, +1.0)),
    ]
    for name, res in (("2-DOF", classical), ("FEM", fem)):
        r = res.rows[0]
        out.append((f"delta at {r['speed_kmh']:g} km/h, {name}", "-> 1", f"{r['delta']:.5f}"))
    dl, env = fem.column("delta"), fem.column("delta_env")
    k = int(np.argmax(dl / env))
    out.append(("FEM delta under delta_env (Fig. 7)", "envelope",
                f"{int(np.sum(dl <= env))} of {len(dl)} speeds; largest delta/delta_env "
                f"{dl[k] / env[k]:.4f} at {fem.rows[k]['speed_kmh']:g} km/h"))
    return out


def main(argv: list[str] | None = None) -> int:
    """Reproduce Figs. 4-7 and check §7.1's statements."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/fig04_07")
    ap.add_argument("--quick", action="store_true",
                    help=f"only {QUICK_SPEEDS} km/h for both models (CI)")
    ap.add_argument("--workers", type=int, default=None)
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    # parameters -> sweeps (build + solve per speed) -> rows
    sweeps = {}
    for name in ("2dof", "fem"):
        speeds = QUICK_SPEEDS if args.quick else paper.SWEEP_SPEEDS[name]
        folder = out / (f"quick_{name}" if args.quick else f"sweep_{name}")
        sweeps[name] = sweep(vbi.RunSpec(model=name), speeds, out=folder, resume=True,
                             workers=args.workers)
        r = sweeps[name]
        if r.errors:
            for s, msg in r.errors.items():
                print(f"{name} {s:g} km/h failed: {msg}", file=sys.stderr)
            return 1
        print(f"{name}: {len(r.rows)} speeds, {len(r.computed)} computed in {r.seconds:.1f} s; "
              f"w_s = {1e3 * r.w_static:.4f} mm, T(1) = {r.first_period:.5f} s "
              f"({1 / r.first_period:.4f} Hz)")
    cl, fem = sweeps["2dof"], sweeps["fem"]

    # post-process: one table by speed, and §7.1's statements beside ours
    s6, d6 = fig6_difference(cl, fem)
    fem_by = {r["speed_kmh"]: r for r in fem.rows}
    lines = ["speed_kmh,w_max_2dof_mm,w_max_fem_mm,diff_2dof_minus_fem_mm,x_gc_over_l1_2dof,"
             "x_gc_over_l1_fem,delta_2dof,delta_fem,alpha_fem,delta_env_fem"]
    for r in cl.rows:
        f = fem_by.get(r["speed_kmh"])
        fem_part = (f"{f['w_max_mm']:.6f},{f['w_max_mm'] - r['w_max_mm']:+.6f},"
                    f"{r['x_gc_over_l1']:.5f},{f['x_gc_over_l1']:.5f},{r['delta']:.6f},"
                    f"{f['delta']:.6f},{f['alpha']:.6f},{f['delta_env']:.6f}") if f else (
            f",,{r['x_gc_over_l1']:.5f},,{r['delta']:.6f},,,")
        lines.append(f"{r['speed_kmh']:g},{r['w_max_mm']:.6f},{fem_part}")
    (out / "fig04_07.csv").write_text("\n".join(lines) + "\n")
    table = statements(cl, fem)
    (out / "section7_1.csv").write_text("statement,paper,exu_vbi\n" + "".join(
        f'"{a}","{b}","{c}"\n' for a, b, c in table))
    print("\n§7.1, Figs. 6-7: the paper beside exu_vbi (difference = 2-DOF minus FEM, "
          "deflections down negative)")
    for a, b, c in table:
        print(f"  {a:<36}{b:<26}{c}")
    for name, res, t1 in (("2-DOF", cl, paper.TABLE1["mid1_min"].classical),
                          ("FEM", fem, paper.TABLE1["mid1_min"].fem)):
        if 70.0 in res.speeds:
            w = res.row(70.0)["w_max_mm"]
            print(f"  {'w_max,1,1 at 70 km/h, ' + name:<36}{-t1[0]:<26.6f}{w:.6f} "
                  f"({100 * (w / -t1[0] - 1):+.2f} %, Table 1)")

    # plot: Figs. 4-7
    V = "vehicle speed V [km/h]"
    ax = plot_series([("2-DOF (classical) model", cl.column("speed_kmh"),
                       cl.column("w_max_mm"), ".-"),
                      ("FEM model", fem.column("speed_kmh"), fem.column("w_max_mm"), "o-")],
                     xlabel=V, ylabel="w_max,1,1, downward [mm]",
                     title="Fig. 4. Maximum mid-span-1 deflection, vehicle on span 1")
    save(ax, str(out / "fig04.png"))
    ax = plot_series([("2-DOF model", cl.column("speed_kmh"), cl.column("x_gc_over_l1"), ".-"),
                      ("FEM model", fem.column("speed_kmh"), fem.column("x_gc_over_l1"), "o")],
                     xlabel=V, ylabel="x_GC / l1 [-]",
                     title="Fig. 5. Position of the centre of gravity at w_max,1,1")
    save(ax, str(out / "fig05.png"))
    ax = plot_series([("2-DOF minus FEM (deflections down negative)", s6, d6, "o-")],
                     xlabel=V, ylabel="difference [mm]", zero_line=True,
                     title="Fig. 6. Differences of the dynamic displacements")
    ax.plot([paper.FIG6_MAX_NEGATIVE[1], paper.FIG6_MAX_POSITIVE[1], paper.FIG6_ZERO_AT],
            [paper.FIG6_MAX_NEGATIVE[0], paper.FIG6_MAX_POSITIVE[0], 0.0], "x", ms=8,
            mew=2, label="paper, §7.1")
    ax.legend(fontsize=8, loc="best")
    save(ax, str(out / "fig06.png"))
    ax = plot_series([("delta, FEM model", fem.column("speed_kmh"), fem.column("delta"), "o"),
                      ("delta, 2-DOF model", cl.column("speed_kmh"), cl.column("delta"), "-"),
                      ("delta_env = 1/(1 - 0.65 alpha)", fem.column("speed_kmh"),
                       fem.column("delta_env"), "--")],
                     xlabel=V, ylabel="dynamic coefficient [-]",
                     title="Fig. 7. Dynamic coefficient and its envelope")
    save(ax, str(out / "fig07.png"))
    print(f"\nwrote {out}/fig04.png ... fig07.png, {out}/fig04_07.csv, {out}/section7_1.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())

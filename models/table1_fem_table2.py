"""Table 1 (FEM column), Table 2 and Figs. 8-12 with both bridge models (§2.2, §7.2).

The Tatra 815 crosses the two-span bridge at 70 km/h on the FEM bridge (Bernoulli-Euler
beam, 20 Hermite elements per span, Eq. 8) and on the classical 2-DOF bridge. Table 1's FEM
column came from ADINA; Table 2 is FEM minus classical in mm and % of FEM, taken on
magnitudes as the paper does (|FEM| - |classical|). Expected: the
FEM bridge rows within 2 % of ADINA's (times within 0.02 s); the vehicle rows, which ADINA
puts 21-54 % away from the classical model, stay within about 5 % of the classical column
here (VERIFICATION.md explains why they are only reported).

Run:  python models/table1_fem_table2.py [--out DIR] [--elements-per-span N] [--ancf]
Writes DIR/table1_fem.csv, DIR/table2.csv, DIR/fig08_both.png ... fig12_both.png.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import exu_vbi as vbi
from exu_vbi.paper import TABLE1, TABLE2, compare_table1, comparison_csv, format_comparison
from exu_vbi.plots import FIGURE_POINTS, plot_history, save


def main(argv: list[str] | None = None) -> int:
    """Reproduce Table 1's FEM column, Table 2 and Figs. 8-12 (both models)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/table1_fem_table2")
    ap.add_argument("--elements-per-span", type=int, default=20)
    ap.add_argument("--ancf", action="store_true", help="use Exudyn's ANCF cable elements")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    fem_model = vbi.FemModel(elements_per_span=args.elements_per_span,
                             formulation="ancf" if args.ancf else "hermite")
    fem = vbi.simulate(speed_kmh=70.0, model=fem_model)
    classical = vbi.simulate(speed_kmh=70.0, model="2dof")
    fem.save(out / "run_fem")
    classical.save(out / "run_classical")

    rows = compare_table1(fem.extremes(), "fem")
    print(format_comparison(rows, "Table 1, FEM column (paper: ADINA), 70 km/h"))
    print("  vehicle rows beside the classical column (paper's classical model):")
    for r in compare_table1(fem.extremes(), "classical")[4:]:
        print(f"  {r.quantity:<16}{r.value:>11.6f} mm; classical column {r.paper_value:.6f} "
              f"({r.diff_percent:+.2f} %); ADINA {TABLE1[r.quantity].fem[0]:.6f}")
    (out / "table1_fem.csv").write_text(comparison_csv(rows))

    print("\nTable 2, FEM minus classical, |FEM| - |classical| as in the paper (ours from our "
          "two models; the paper's from ADINA and MATLAB)")
    print(f"{'quantity':<16}{'ours [mm]':>11}{'[% FEM]':>9}{'dt [s]':>9}{'paper [mm]':>12}"
          f"{'[% FEM]':>9}{'dt [s]':>9}")
    lines = ["quantity,diff_mm,diff_percent_fem,dt_s,dt_percent_fem,paper_diff_mm,"
             "paper_diff_percent_fem,paper_dt_s,paper_dt_percent_fem"]
    c_ext = {e.quantity: e for e in classical.extremes()}
    for e in fem.extremes():
        c = c_ext[e.quantity]
        # the paper's Table 2 differences are of magnitudes: its "-v1" row is
        # |w1| - |v1| = 1.123450 - 1.144642 = -0.021192 mm
        d, dt = abs(e.value) - abs(c.value), e.time - c.time
        dp, dtp = 100 * d / abs(e.value), 100 * dt / e.time
        p = TABLE2[e.quantity]
        print(f"{e.quantity:<16}{d:>+11.6f}{dp:>+9.3f}{dt:>+9.4f}{p[0]:>+12.6f}{p[1]:>+9.3f}"
              f"{p[2]:>+9.4f}")
        lines.append(f"{e.quantity},{d:.6f},{dp:.4f},{dt:.6f},{dtp:.4f},{p[0]},{p[1]},{p[2]},"
                     f"{p[3]}")
    (out / "table2.csv").write_text("\n".join(lines) + "\n")

    for fig, (name, title) in FIGURE_POINTS.items():
        marks = [(TABLE1[q].fem[1], TABLE1[q].fem[0], f"ADINA {q}")
                 for q in TABLE1 if q.startswith(name.replace("_mm", ""))]
        ax = plot_history([("FEM (exu_vbi)", fem), ("classical (exu_vbi)", classical)], name,
                          marks=marks, title=f"Fig. {fig}. {title}, 70 km/h")
        save(ax, str(out / f"fig{fig:02d}_both.png"))
    print(f"\nwrote {out}/table1_fem.csv, {out}/table2.csv, {out}/fig08_both.png ... fig12")
    return 0


if __name__ == "__main__":
    sys.exit(main())

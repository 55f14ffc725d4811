"""Table 1 (classical column) and Figs. 8-12 of Valaskova, Kucharova, Melcer (2020).

The Tatra 815 (8-DOF, §3-4.2) crosses the two-span bridge (2 x 30 m, §4.1) at 70 km/h on the
classical 2-DOF bridge model (Eq. 1-7), starting with the §5 vibration when its front axle
reaches the bridge. Expected: the bridge extremes within 1.5 % of the paper's classical column
(0.25-1.1 % with the sine load distribution), the vehicle extremes within 0.02 %.

Run:  python models/table1_classical.py [--out DIR] [--load-distribution sine|linear]
Writes DIR/table1_classical.csv, DIR/fig08.png ... DIR/fig12.png and the run in DIR/run/.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import exu_vbi as vbi
from exu_vbi.paper import TABLE1, compare_table1, comparison_csv, format_comparison
from exu_vbi.plots import FIGURE_POINTS, plot_history, save


def main(argv: list[str] | None = None) -> int:
    """Reproduce Table 1's classical column and Figs. 8-12."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/table1_classical")
    ap.add_argument("--load-distribution", default="sine", choices=("sine", "linear"))
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    # parameters -> build + solve -> result
    model = vbi.ClassicalModel(load_distribution=args.load_distribution)
    res = vbi.simulate(vbi.paper_bridge(), vbi.tatra_815(), 70.0, model=model)
    res.save(out / "run")

    # post-process: the table beside the paper's values
    rows = compare_table1(res.extremes(), "classical")
    print(format_comparison(rows, f"Table 1, classical model, 70 km/h "
                                  f"({args.load_distribution} load distribution)"))
    (out / "table1_classical.csv").write_text(comparison_csv(rows))

    # plot: Figs. 8-12 with the paper's extremes marked
    for fig, (name, title) in FIGURE_POINTS.items():
        marks = [(TABLE1[q].classical[1], TABLE1[q].classical[0], f"paper {q}")
                 for q in TABLE1 if q.startswith(name.replace("_mm", ""))]
        ax = plot_history([("classical (exu_vbi)", res)], name, marks=marks,
                          title=f"Fig. {fig}. {title}, 70 km/h")
        save(ax, str(out / f"fig{fig:02d}.png"))
    print(f"wrote {out}/table1_classical.csv, {out}/fig08.png ... fig12.png, {out}/run/")
    return 0


if __name__ == "__main__":
    sys.exit(main())

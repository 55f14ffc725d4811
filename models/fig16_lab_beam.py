"""Fig. 16 (§8): the laboratory two-span steel beam under a 220 g moving mass, 0.70731 m/s.

Steel beam 1.45 + 1.45 m, section 12 x 18 mm, a 220 g mass towed at 0.70731 m/s from a rigid
speeding-up path over the beam onto a rigid braking path; mid-span deflections of both spans
over time, with the FEM and the classical 2-DOF bridge models. The paper gives no material,
damping or orientation of the section: the assumptions are those of
``exu_vbi.params.LabBeam`` (E = 210 GPa, 7850 kg/m^3, 18 mm high, 0.5 % damping). Expected: a
near-static record, the dynamic coefficient within 2 % of 1 (alpha ~ 0.017), static mid-span
deflection 23 P l^3 / 1536 EI = 0.0805 mm under the parked mass.

Run:  python models/fig16_lab_beam.py [--out DIR] [--measured CSV [--measured-sign -1]]
With a measured record (time_s, deflection_mm at mid-span 1) it is aligned in time and
overlaid, and the RMS and peak differences are printed: the form of Fig. 16.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

import exu_vbi as vbi
from exu_vbi.analysis import largest_static_deflection, natural_frequencies
from exu_vbi.measured import compare, load_record
from exu_vbi.params import lab_beam
from exu_vbi.plots import plot_history, save


def main(argv: list[str] | None = None) -> int:
    """Simulate the lab test with both bridge models; overlay a measured record if given."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/fig16_lab_beam")
    ap.add_argument("--measured", help="CSV time_s, deflection_mm (mid-span 1)")
    ap.add_argument("--measured-sign", type=float, default=1.0)
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    lab = lab_beam()
    bridge, load = lab.bridge(), lab.load()
    runs, summary = {}, {}
    for name, model in (("fem", vbi.FemModel()), ("2dof", "2dof")):
        res = vbi.simulate(bridge, load, lab.speed_kmh, model=model)
        res.save(out / f"run_{name}")
        spec = vbi.RunSpec(bridge=bridge, vehicle=load, model=model, speed_kmh=lab.speed_kmh)
        ws, _ = largest_static_deflection(spec)
        f1 = natural_frequencies(bridge, model, 1)[0]
        w = -res.extreme("mid1_min").value
        summary[name] = {"f1_Hz": f1, "w_static_mm": 1e3 * ws, "w_max_mm": w,
                         "delta": w / (1e3 * ws),
                         "alpha": (1 / f1) / (2 * bridge.spans[0] / lab.speed)}
        runs[name] = res
    P = load.m * load.g
    closed = 23 * P * bridge.spans[0] ** 3 / (1536 * bridge.EI)
    print(f"lab beam: EI = {bridge.EI:.1f} N m^2, mu = {bridge.mu:.4f} kg/m, "
          f"23Pl^3/1536EI = {1e3 * closed:.5f} mm")
    for name, s in summary.items():
        print(f"  {name:>4}: f1 {s['f1_Hz']:.3f} Hz, alpha {s['alpha']:.4f}, w_static "
              f"{s['w_static_mm']:.5f} mm, w_max {s['w_max_mm']:.5f} mm, delta {s['delta']:.4f}")

    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(7.5, 6.0), sharex=True, layout="constrained")
    labelled = [("FEM", runs["fem"]), ("classical 2-DOF", runs["2dof"])]
    plot_history(labelled, "mid1_mm", ax=axes[0],
                 title="Fig. 16. Lab beam, 220 g at 0.70731 m/s: mid-span 1")
    plot_history(labelled, "mid2_mm", ax=axes[1], title="mid-span 2")
    if args.measured:
        rec = load_record(args.measured, sign=args.measured_sign)
        c = compare(rec, runs["fem"].time, runs["fem"]["mid1_mm"])
        axes[0].plot(rec.time + c.shift_s, rec.value, "k.", ms=2, label="measured (aligned)")
        axes[0].legend(fontsize=8)
        summary["measured"] = c.to_dict()
        print(f"  measured vs FEM mid-span 1: shift {c.shift_s:+.4f} s, RMS {c.rms_mm:.4g} mm, "
              f"peak {c.peak_measured_mm:.4g} vs {c.peak_simulated_mm:.4g} mm")
    save(axes[0], str(out / "fig16.png"))
    (out / "fig16_summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    t = runs["fem"].time
    rows = np.column_stack([t, runs["fem"]["mid1_mm"], runs["fem"]["mid2_mm"],
                            np.interp(t, runs["2dof"].time, runs["2dof"]["mid1_mm"]),
                            np.interp(t, runs["2dof"].time, runs["2dof"]["mid2_mm"])])
    np.savetxt(out / "fig16.csv", rows, delimiter=",", fmt="%.8g",
               header="time_s,fem_mid1_mm,fem_mid2_mm,2dof_mid1_mm,2dof_mid2_mm", comments="")
    print(f"wrote {out}/fig16.png, fig16.csv, fig16_summary.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())

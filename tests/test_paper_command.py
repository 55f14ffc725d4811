"""`exu-vbi paper --quick`: every table and figure, and a report whose verdicts are computed."""

import csv

from exu_vbi.cli import main

VERDICTS = ("pass", "FAIL", "same sign", "different sign", "reported")


def test_paper_quick(tmp_path, capsys):
    out = tmp_path / "paper"
    assert main(["paper", "--quick", "--out", str(out), "--no-progress"]) == 0
    printed = capsys.readouterr().out
    assert "[4/4] done" in printed and "report:" in printed  # progress while it works
    with open(out / "report.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) >= 30
    for r in rows:
        assert r["verdict"].startswith(VERDICTS), r
    # the headline results of the paper are in tolerance
    passed = {r["quantity"] for r in rows if r["part"].startswith("Table 1")
              and r["verdict"].startswith("pass")}
    assert {"mid1_min", "mid2_min", "gc_max"} <= passed
    text = (out / "report.md").read_text()
    assert "What differs and why" in text
    for f in ("table1_classical/fig08.png", "table1_classical/table1_classical.csv",
              "table1_fem_table2/table2.csv", "table1_fem_table2/fig12_both.png",
              "fig04_07/fig04.png", "fig04_07/fig07.png", "fig04_07/section7_1.csv",
              "fig16/fig16.png", "fig16/fig16.csv"):
        assert (out / f).stat().st_size > 100, f

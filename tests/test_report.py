"""The workflow's closing report: a one-screen summary first (vehicle, hover trim, stability,
model vs CFD per load, flights), then real tables with units and the figures, as Markdown
and as one self-contained HTML file; every figure is read from the files it is given."""
from __future__ import annotations

import base64
import json
import re
from html.parser import HTMLParser

import pandas as pd
import pytest

from monocopter.cli import main
from monocopter.workflow_report import write_report

PNG = base64.b64decode("iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8DwHwAFBQIAX8jx0gAAAABJRU5ErkJggg==")


def _row(**kw):
    base = dict(sweep="rpm", case="rpm-00", vehicle="samarai", rpm=600, feather_deg=5.0, status="ok", mesh="medium",
                drift=0.004, Fx_N=0.06, Fy_N=-0.002, Fz_N=0.27, Mx_Nm=0.038, My_Nm=-3e-4, Mz_Nm=-0.014)
    for ld in ("Fx", "Fy", "Fz", "Mx", "My", "Mz"):
        base[f"uniform_momentum_{ld}"] = 0.0
        base[f"uniform_momentum_{ld}_relerr"] = 0.05
    base.update(kw)
    return base


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """The inputs of one workflow run: the hover of the shipped samarai from 'monocopter stability',
    a 2-D polar with a failed case, a section table, a validation, a good and a failed flight."""
    tmp = tmp_path_factory.mktemp("run")
    hover = tmp / "hover"
    hover.mkdir()
    import contextlib
    import io
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(["stability", "--json", "--plot", str(hover / "modes.png"),
                     "--balance-plot", str(hover / "balance.png")]) == 0
    (hover / "stability.json").write_text(buf.getvalue())
    polar = tmp / "cfd2d" / "polar_naca4406.csv"
    polar.parent.mkdir()
    pd.DataFrame({"section": ["naca4406"] * 3, "status": ["converged", "unsteady", "failed"],
                  "case": ["naca4406_a0", "naca4406_a30", "naca4406_a90"],
                  "cl": [0.5, 1.1, float("nan")]}).to_csv(polar, index=False)
    polar.with_suffix(".json").write_text(json.dumps(
        {"failed": [{"case": "naca4406_a90", "reason": "floating-point exception in pimpleFoam"}]}))
    (polar.parent / "plots_naca4406").mkdir()
    (polar.parent / "plots_naca4406" / "polar_flap0.png").write_bytes(PNG)
    table = tmp / "naca4406.json"
    table.write_text(json.dumps({"section": "naca4406", "accuracy": {
        "method": "leave-one-out refits per CFD point",
        "leave_one_out": {"cl": {"attached": {"n": 19, "rms": 0.111, "max": 0.186, "target": "|err| <= 0.03",
                                              "target_met": False}, "stall": {"n": 0}}},
        "fit_residual": {"cl": {"attached": {"n": 19, "rms": 0.060, "max": 0.12}}},
        "leave_one_flap_out": None}}))                 # one flap angle (the quick level)
    val = tmp / "validation" / "validation.json"
    (val.parent / "plots").mkdir(parents=True)
    (val.parent / "plots" / "validate_rpm.png").write_bytes(PNG)
    rows = [_row(), _row(case="rpm-01", rpm=1000, uniform_momentum_Fz_relerr=0.55, drift=0.009),
            _row(case="rpm-02", rpm=1500, status="unconverged", uniform_momentum_Fz_relerr=3.0, drift=0.2)]
    val.write_text(json.dumps({"cfd_table": "cfd3d_quick.csv", "fidelity": "quick", "models": ["uniform_momentum"],
                               "frame": "wind frame", "cfd_settings": {"mesh": "tiny", "solver": "pimpleFoam-MRF"},
                               "summary": {"cases": 3, "cases_ok": 2, "cases_unconverged": 1, "cases_failed": 0,
                                           "sweeps": {"rpm": {"lift_exponent_200_1000_cfd": 2.01,
                                                              "lift_exponent_200_1000_be": 1.96}}},
                               "rows": rows}))
    gust = tmp / "flights" / "gust"
    gust.mkdir(parents=True)
    (gust / "status.txt").write_text("ok\n")
    pd.DataFrame({"t": [0.0, 1.0, 2.0], "x": [0.0, 0.2, 0.3], "y": [0.0, 0.0, 0.4], "z": [1.0, 0.99, 1.05],
                  "tilt_deg": [10.0, 4.0, 1.5], "rpm": [489.0, 490.0, 488.0]}).to_csv(gust / "history.csv", index=False)
    (gust / "summary.json").write_text(json.dumps({"realtime_factor": 12.5, "inflow": "uniform_momentum"}))
    (gust / "trajectory.png").write_bytes(PNG)
    bad = tmp / "flights" / "cyclic"
    bad.mkdir()
    (bad / "status.txt").write_text("failed: no hover trim\n")
    bench = tmp / "bench"
    bench.mkdir()
    (bench / "cfd2d_case.tsv").write_text("s\th:m:s\tmax_rss\n12.5\t0:00:12\t100.0\n")
    out = write_report(tmp / "report_quick.md", "quick", [polar], [table], [val], [gust, bad], bench,
                       vehicle="samarai", hover=hover / "stability.json")
    return tmp, out


def test_summary_answers_hover_stability_model_and_flights_first(run):
    tmp, out = run
    text = out.read_text()
    summary = text.split("## Summary", 1)[1].split("\n## ", 1)[0]
    assert "| **Fidelity** | quick: coarse meshes and few points; it proves the chain works" in summary
    assert "| **Vehicle** | samarai: Samarai-class monocopter" in summary and "27.0 g" in summary
    assert "| **Hover trim** | 466.3 RPM, feather +4.22 deg, coning +1.16 deg" in summary
    assert "85 % of its limit; shaft power 0.78 W" in summary
    assert "| **Stability** | stable: least-damped mode is the precession (-0.0408/s, decays e-fold in 24.5 s) |" in summary
    # rms over the two periodic states only: Fz sqrt((0.05^2 + 0.55^2)/2) = 39 %
    assert "lift Fz 39 % (poor), in-plane force Fx 5 % (good), torque Mz 5 % (good)" in summary
    assert "2 of 3 states periodic; their window-to-window drift is at most 1 % of the force" in summary
    assert "gust ok: 2.0 s flown, drifted 0.50 m, altitude +0.05 m, tilt 1.5 deg at the end (largest 10.0 deg)" in summary
    assert "cyclic failed: no hover trim" in summary
    assert text.index("## Summary") < text.index("## Hover trim and stability") < text.index("## Reduced-order")


def test_details_are_tables_with_units_not_key_dumps(run):
    tmp, out = run
    text = out.read_text()
    assert "| precession | -0.0408 +46.1533i | 2.674 | 0.015 | 24.5 |" in text
    assert "| blade elements, uniform momentum inflow (flown) | lift Fz | 39 % | 55 % | 2 | poor |" in text
    assert "| rpm | lift ~ RPM^n, n over 200-1000 RPM | cfd | 2.010 |" in text
    assert "| 1500 | unconverged | 0.27 | - | 0 | +300 % |" in text     # u CFD unknown: "-"
    assert "| naca4406_a90 | floating-point exception in pimpleFoam |" in text
    assert "| cl | attached | 19 | 0.111 | 0.186 | 0.060 | - | \\|err\\| <= 0.03 | not met |" in text
    assert "| cl | stall |" not in text                               # no points, no row
    assert "| gust | ok | 2.00 | 0.500 | +0.050 | 1.50 | 10.00 | 489 -> 488 | 12.5 |" in text
    assert "| cfd2d_case.tsv | 12.5 | 100 |" in text
    assert "(hover/balance.png)" in text and "(cfd2d/plots_naca4406/polar_flap0.png)" in text
    assert not re.search(r"\| [a-z_]+\.[a-z_.]+ \| ", text)         # no 'a.b.c | value' dumps
    assert not list(tmp.glob("*.tmp")) and not list(tmp.glob(".*.tmp"))


def test_html_is_one_self_contained_file(run):
    tmp, out = run
    html = out.with_suffix(".html").read_text()

    class Check(HTMLParser):
        imgs, links, tables = [], [], 0

        def handle_starttag(self, tag, attrs):
            a = dict(attrs)
            if tag == "img":
                self.imgs.append(a["src"])
            if tag in ("link", "script") or (tag == "a" and a.get("href", "").startswith("http")):
                self.links.append(tag)
            self.tables += tag == "table"

    c = Check()
    c.feed(html)
    assert len(c.imgs) == 5 and all(s.startswith("data:image/png;base64,") for s in c.imgs)
    assert not c.links and c.tables >= 8
    first = html.index('<table class="summary">')
    assert first < html.index("<h2>Hover trim and stability</h2>")
    assert 'class="good">stable: least-damped mode is the precession' in html
    assert 'class="bad">' in html                                      # the failed flight colours the flights row

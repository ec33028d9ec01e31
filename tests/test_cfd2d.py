"""2-D section CFD: O-grid, averaging, GCI, polar format, and OpenFOAM end to end."""
import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from monocopter.foam.forces import ForceHistory, read_coefficient_history
from monocopter.foam.gci import gci3
from monocopter.cfd2d.mesh2d import MeshSpec, build_ogrid, write_polymesh
from monocopter.cfd2d.polar import COLUMNS, read_polar, rows_from_results, write_polar
from monocopter.cfd2d.run2d import RunControl, analyse_unsteady, dominant_frequency, log_summary
from monocopter.errors import TableError
from monocopter.sections.geometry import flapped_contour


# ------------------------------------------------------------------ mesh

def test_ogrid_levels_refine_by_sqrt2():
    c = flapped_contour("naca4406", 0.0)
    cells = []
    for lvl in (0, 1, 2):
        g = build_ogrid(c, MeshSpec(level=lvl))
        cells.append(g.n_cells)
        r = np.linalg.norm(g.nodes[:, -1] - np.array([0.5, 0.0]), axis=1)
        assert np.allclose(r, 25.0)                    # far field 25 chords from mid-chord
        first = np.linalg.norm(g.nodes[:, 1] - g.nodes[:, 0], axis=1)
        assert np.median(first) == pytest.approx(1.5e-3 / math.sqrt(2) ** lvl, rel=0.05)
    assert cells[1] / cells[0] == pytest.approx(2.0, rel=0.03)
    assert cells[2] / cells[1] == pytest.approx(2.0, rel=0.03)


def test_ogrid_cells_not_inverted_with_flap():
    for flap in (-30, 30):
        g = build_ogrid(flapped_contour("naca4406", flap), MeshSpec(), hinge_x=0.75)
        n = g.nodes
        a, b = n[:, :-1], np.roll(n, -1, 0)[:, :-1]
        c, d = np.roll(n, -1, 0)[:, 1:], n[:, 1:]
        area = 0.5 * ((c - a)[..., 0] * (d - b)[..., 1] - (c - a)[..., 1] * (d - b)[..., 0])
        assert np.all(area < 0) or np.all(area > 0)    # one orientation everywhere


@pytest.mark.openfoam
@pytest.mark.parametrize("section,flap,level", [("naca4406", 0, 0), ("naca4406", 10, 0),
                                                ("naca4406", -10, 1), ("plate-t3", 0, 0)])
def test_checkmesh_passes(tmp_path, section, flap, level):
    from monocopter.cfd2d.case2d import check_mesh
    from monocopter.paths import openfoam_cases_dir
    import shutil
    case = tmp_path / "m"
    shutil.copytree(openfoam_cases_dir() / "airfoil2d", case)
    write_polymesh(build_ogrid(flapped_contour(section, flap), MeshSpec(level=level), 0.75), case)
    ok, log = check_mesh(case)
    assert ok, log[-2000:]


# ------------------------------------------------------------------ averaging and classification

def test_unsteady_analysis_recovers_sinusoid():
    t = np.linspace(0.0, 30.0, 6001)
    f0 = 0.2573
    cl = 1.2 + 0.3 * np.sin(2 * np.pi * f0 * t) + 2.0 * np.exp(-t)   # decaying start-up
    h = ForceHistory(t, cl, 0.5 + 0.1 * np.cos(2 * np.pi * f0 * t), -0.2 + 0 * t)
    s = analyse_unsteady(h, RunControl(min_periods=3))
    assert s["kind"] == "periodic" and s["done"]
    assert s["frequency"] == pytest.approx(f0, rel=0.01)
    n = s["n_periods"]
    assert n >= 3
    assert s["window"][1] - s["window"][0] == pytest.approx(n / f0, rel=0.01)
    assert s["cl"] == pytest.approx(1.2, abs=0.01)
    assert s["cl_rms"] == pytest.approx(0.3 / math.sqrt(2), rel=0.02)


def test_unsteady_analysis_steady_and_short():
    t = np.linspace(0.0, 20.0, 2001)
    h = ForceHistory(t, 0.8 + 1e-5 * np.sin(t), 0.03 + 0 * t, -0.1 + 0 * t)
    assert analyse_unsteady(h, RunControl())["kind"] == "steady"
    short = ForceHistory(t[:300], h.cl[:300], h.cd[:300], h.cm[:300])
    assert analyse_unsteady(short, RunControl())["done"] is False


def test_dominant_frequency():
    t = np.linspace(0, 50, 5001)
    f, share = dominant_frequency(t, np.sin(2 * np.pi * 0.7 * t) + 0.1 * np.sin(2 * np.pi * 2.3 * t))
    assert f == pytest.approx(0.7, rel=0.005) and share > 0.5


def test_log_summary_reads_crash_and_residuals():
    text = ("sigFpe : Enabling floating point exception trapping (FOAM_SIGFPE).\nTime = 1\n\n"
            "smoothSolver:  Solving for Ux, Initial residual = 0.5, Final residual = 0.01, No Iterations 2\n"
            "GAMG:  Solving for p, Initial residual = 0.25, Final residual = 0.001, No Iterations 4\n"
            "deltaT = 0.01\nTime = 2\n#0  Foam::error::printStack(Foam::Ostream&)\n"
            "#1  Foam::sigFpe::sigHandler(int)\n")
    s = log_summary(text)
    assert s["steps"] == 2 and s["fpe"] and s["residuals"] == {"Ux": 0.5, "p": 0.25}
    assert not log_summary("sigFpe : Enabling floating point exception trapping\nEnd\n")["fpe"]


# ------------------------------------------------------------------ GCI

def test_gci_recovers_second_order():
    # phi(h) = 1 + 0.5 h^2 on three grids with r = sqrt 2 (cells double)
    n = [40000, 20000, 10000]
    phi = [1 + 0.5 * (1 / k) for k in n]          # h^2 = A / N
    g = gci3(*phi, *n)
    assert g.p == pytest.approx(2.0, abs=1e-6)
    assert g.phi_ext == pytest.approx(1.0, abs=1e-9)
    assert not g.oscillatory
    assert g.gci_fine == pytest.approx(1.25 * abs(phi[0] - phi[1]) / phi[0] / (2.0 - 1.0), rel=1e-6)
    assert not g.diverging and "diverging" not in g.note
    # the same values read fine-to-coarse the other way round: the error grows as the grid
    # refines; |ln|e32/e21|| still gives p = 2, so only the flag tells
    d = gci3(phi[2], phi[1], phi[0], *n)
    assert d.p == pytest.approx(2.0, abs=1e-6) and d.diverging and "diverging" in d.note


# ------------------------------------------------------------------ polar format

def _row(case, status="converged", cl=0.5):
    return {"section": "naca4406", "re": 40000.0, "flap_deg": 0.0, "alpha_deg": float(len(case)),
            "mesh_level": 0, "status": status, "cl": cl, "cd": 0.03, "cm": -0.08, "cl_rms": 0.0,
            "cd_rms": 0.0, "cm_rms": 0.0, "avg_window_s": 0.0, "shedding_hz": None, "solver": "simpleFoam",
            "iterations": 500, "case": case}


def _meta(failed):
    return {"section": "naca4406", "created": "now", "openfoam_version": "v1912", "mesh": {},
            "settings": {}, "failed": failed}


def test_polar_round_trip_and_validation(tmp_path):
    df = rows_from_results([_row("a"), _row("bb", "failed", cl=0.7)])
    assert list(df.columns) == COLUMNS
    assert math.isnan(df.loc[1, "cl"])                 # failed rows lose their numbers
    csv, side = write_polar(df, tmp_path / "p.csv", _meta([{"case": "bb", "reason": "diverged"}]))
    back, meta = read_polar(csv)
    assert meta["format"] == "monocopter-polar/1" and meta["cases"] == 2
    assert back["status"].tolist() == ["converged", "failed"]
    with pytest.raises(TableError):                    # failed list must match the rows
        write_polar(df, tmp_path / "q.csv", _meta([]))
    bad = df.copy()
    bad.loc[1, "cl"] = 0.3
    with pytest.raises(TableError):                    # a failed row may not carry coefficients
        write_polar(bad, tmp_path / "r.csv", _meta([{"case": "bb", "reason": "x"}]))
    neg = df.copy()
    neg.loc[0, "cl_u95"] = -0.01
    with pytest.raises(TableError):                    # a half-width cannot be negative
        write_polar(neg, tmp_path / "n.csv", _meta([{"case": "bb", "reason": "x"}]))
    # tables written before the uncertainty columns existed still read
    legacy = tmp_path / "legacy.csv"
    pd.read_csv(csv).drop(columns=["cl_u95", "cd_u95", "cm_u95"]).to_csv(legacy, index=False)
    legacy.with_suffix(".json").write_text(side.read_text())
    assert len(read_polar(legacy)[0]) == 2
    side.write_text(json.dumps({**json.loads(side.read_text()), "format": "other/9"}))
    with pytest.raises(TableError):
        read_polar(csv)


# ------------------------------------------------------------------ OpenFOAM end to end

def _test_config(tmp_path: Path) -> Path:
    """A small config: a 64 x 32 O-grid (2k cells), short runs; 'diverge' has a huge fixed time step."""
    cfg = {
        "common": {"hinge_x": 0.75,
                   "solver": {"u_inf": 1.0, "chord": 1.0, "residual_p": 1e-5, "residual_u": 1e-6,
                              "max_co": 6.0, "pimple_delta_t": 0.001},
                   "mesh": {"n_around": 64, "n_radial": 32, "first_cell": 3e-3, "farfield": 20.0}},
        "gci": {"section": "naca4406", "re": 40000, "points": [{"flap_deg": 0, "alpha_deg": 2}], "levels": [0, 1, 2]},
        "fidelity": {
            "test": {"sections": ["naca4406"], "re": [40000], "flaps_deg": [0], "alphas_deg": [2],
                     "mesh_level": 0, "solver": {"simple_iterations": 400},
                     "run": {"pimple_t_min": 2.0, "pimple_chunk": 1.0, "pimple_t_max": 3.0,
                             "verify_steady_t": 1.5}},
            "transient": {"sections": ["naca4406"], "re": [40000], "flaps_deg": [0], "alphas_deg": [40],
                          "mesh_level": 0, "solver": {"simple_iterations": 100},
                          "run": {"pimple_t_min": 2.0, "pimple_chunk": 1.0, "pimple_t_max": 3.0,
                                  "transient_min": 0.5}},
            "diverge": {"sections": ["naca4406"], "re": [40000], "flaps_deg": [0], "alphas_deg": [40],
                        "mesh_level": 0,
                        "solver": {"simple_iterations": 50, "pimple_delta_t": 5.0, "pimple_max_delta_t": 5.0,
                                   "max_co": 1.0e6},
                        "run": {"force_pimple": True, "pimple_t_min": 200.0, "pimple_t_max": 200.0,
                                "wall_limit_s": 60.0}},
        },
    }
    p = tmp_path / "cfd2d.yaml"
    p.write_text(yaml.safe_dump(cfg))
    return p


def _run_case(tmp_path, fidelity: str, alpha: int) -> tuple[dict, Path]:
    """One naca4406 case at Re 4e4 through the sweep2d command: (its result, its case folder)."""
    from monocopter.cfd2d.sweep2d import main
    out = tmp_path / "res"
    assert main(["--config", str(_test_config(tmp_path)), "case", "--fidelity", fidelity, "--out", str(out),
                 "--section", "naca4406", "--re", "40000", "--alpha", str(alpha)]) == 0
    r = json.loads((out / "results" / f"naca4406_re40000_flap0_a{alpha}_L0.json").read_text())
    return r, out / "cases" / r["case"]


@pytest.mark.openfoam
@pytest.mark.timeout(240)
def test_coarse_case_end_to_end_and_diverging_case_recorded(tmp_path):
    from monocopter.cfd2d.sweep2d import main
    # a deliberately diverging case (time step 5 c/U at Co ~ 1e3): recorded as failed, no exception
    bad, _ = _run_case(tmp_path, "diverge", 40)
    assert bad["status"] == "failed", bad
    assert bad["cl"] is None and bad["reason"]
    # the next case runs normally: mesh, checkMesh, SIMPLE, forces, classification
    good, case = _run_case(tmp_path, "test", 2)
    assert "Mesh OK." in (case / "log.checkMesh").read_text()
    assert good["status"] in ("converged", "unsteady"), good
    assert good["solver"] == "simpleFoam" or (case / "log.pimpleFoam").exists()
    # the converged SIMPLE state was checked by a short PIMPLE run started from it
    assert any(n.startswith("steady check") for n in good["notes"]), good["notes"]
    # physically sensible at 2 deg for a 4 % cambered section at Re 4e4: positive lift,
    # small drag, nose-down moment (camber)
    assert 0.1 < good["cl"] < 1.0 and 0.005 < good["cd"] < 0.1 and -0.2 < good["cm"] < 0.0
    assert (case / "Allrun").exists() and (case / "0.orig" / "U").exists()
    # collect: both rows, the failed one listed in the sidecar with NaN coefficients
    assert main(["--config", str(tmp_path / "cfd2d.yaml"), "collect", "--fidelity", "test", "--out",
                 str(tmp_path / "res"), "--table", str(tmp_path / "polar.csv")]) == 0
    df, meta = read_polar(tmp_path / "polar.csv")
    assert len(df) == 2 and meta["failed"][0]["case"] == bad["case"]
    assert df.set_index("case").loc[bad["case"], "status"] == "failed"
    assert np.isnan(df.set_index("case").loc[bad["case"], "cl"])
    assert meta["openfoam_version"].startswith("v1912"), meta["openfoam_version"]
    assert meta["mesh"]["level 0"]["cells"] == 64 * 32


@pytest.mark.openfoam
@pytest.mark.timeout(240)
def test_transient_path_restarts_and_averages(tmp_path):
    """alpha 40: SIMPLE cannot settle, PIMPLE runs in two chunks (a restart) and is averaged."""
    r, case = _run_case(tmp_path, "transient", 40)
    assert r["solver"] == "pimpleFoam" and r["status"] == "unsteady", r
    assert (case / "stages" / "simple" / "log.simpleFoam").exists()
    hist = read_coefficient_history(case / "postProcessing" / "forceCoeffs")
    assert len(list((case / "postProcessing" / "forceCoeffs").iterdir())) == 2    # start + restart
    assert hist.time[-1] == pytest.approx(3.0, abs=1e-6) and np.all(np.diff(hist.time) > 0)
    assert 0 < r["avg_window_s"] <= 3.0 and r["window"][1] == pytest.approx(3.0, abs=1e-6)
    # a stalled flat-ish section at 40 deg: large lift and drag of the same order, nose-down
    assert r["cl"] > 0.5 and r["cd"] > 0.4 and r["cm"] < 0 and r["cl_rms"] >= 0
    # every time mean carries its batch-means uncertainty and the tolerance verdict
    assert r["n_batches"] >= 1 and isinstance(r["within_tolerance"], bool)
    assert r["cl_u95"] is None or r["cl_u95"] > 0
    # a case over tolerance is continued from its last time (here: a later, longer t_max)
    from monocopter.cfd2d.run2d import RunControl, extend_case
    r["within_tolerance"] = False
    cpu_before = r["cpu_s"]["pimpleFoam"]
    ext = extend_case(r, case, RunControl(pimple_t_min=2.0, pimple_chunk=1.0, pimple_t_max=4.0, transient_min=0.5))
    hist = read_coefficient_history(case / "postProcessing" / "forceCoeffs")
    assert hist.time[-1] == pytest.approx(4.0, abs=1e-6) and np.all(np.diff(hist.time) > 0)
    assert ext["status"] == "unsteady" and ext["window"][1] == pytest.approx(4.0, abs=1e-6)
    assert any("continued" in n for n in ext["notes"]) and ext["cpu_s"]["pimpleFoam"] > cpu_before


# ------------------------------------------------------------------ references (NeuralFoil, XFOIL)

XFOIL_OUT = """
.OPERv   c>
   1   rms: 0.1E+01   max: 0.5E+00   C at   80  2
       a =  2.000      CL =  0.3000
      Cm = -0.0700     CD =  0.03000   =>   CDf =  0.01238    CDp =  0.01574
   2   rms: 0.1E-04   max: 0.5E-04   C at   80  2
       a =  2.000      CL =  0.3926
      Cm = -0.0747     CD =  0.02812   =>   CDf =  0.01238    CDp =  0.01574
.OPERv   c>
       a = 14.000      CL =  0.9000
      Cm = -0.0900     CD =  0.20000   =>   CDf =  0.01238    CDp =  0.01574
 VISCAL:  Convergence failed
.OPERv   c>
"""


def test_xfoil_stdout_parsing_keeps_last_iterate_of_converged_points():
    from monocopter.cfd2d.compare import _parse_xfoil_stdout
    df = _parse_xfoil_stdout(XFOIL_OUT)
    assert df["alpha_deg"].tolist() == [2.0]
    assert df.iloc[0][["cl", "cd", "cm"]].tolist() == pytest.approx([0.3926, 0.02812, -0.0747])


def test_references_run_on_the_meshed_contour():
    from monocopter.cfd2d.compare import have_xfoil, neuralfoil_polar, xfoil_polar
    c = flapped_contour("naca4406", 0.0, n_side=161)
    nf = neuralfoil_polar(c, [0.0, 4.0], 40000)
    assert np.all(np.diff(nf["cl"]) > 0) and np.all(nf["cd"] > 0) and np.all(nf["cm"] < 0)
    if have_xfoil():
        xf = xfoil_polar(c, [0.0, 4.0], 40000)
        assert len(xf) >= 1 and np.all(xf["cd"] > 0)
    # the flap adds lift and a nose-down moment (thin-airfoil theory: both linear in the deflection)
    nf10 = neuralfoil_polar(flapped_contour("naca4406", 10.0, n_side=161), [0.0], 40000)
    assert nf10["cl"][0] > nf["cl"][0] + 0.1 and nf10["cm"][0] < nf["cm"][0]


def test_unresolved_oscillation_is_irregular_and_averaged_over_whole_record():
    t = np.linspace(0.0, 20.0, 4001)
    cl = 1.0 + 0.2 * np.sin(2 * np.pi * 0.08 * t) + 0.05 * np.sin(2 * np.pi * 1.3 * t)   # 1 slow period
    s = analyse_unsteady(ForceHistory(t, cl, 0.1 + 0 * t, 0 * t), RunControl(min_periods=2, pimple_chunk=5.0))
    assert s["kind"] == "irregular" and math.isnan(s["frequency"])
    assert s["window"] == pytest.approx([5.0, 20.0])       # all of the post-transient record

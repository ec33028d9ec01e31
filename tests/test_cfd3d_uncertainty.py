"""The 3-D CFD's stated uncertainty: the mesh-family GCI at the anchors (known orders recovered
from synthetic results), the window's batch-means half-width, and the force table's u_* columns
written by collect."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.stats import t as student

from monocopter.cfd3d import case3d, force_table, forces3d, gci_family, mesh3d, sweep3d, uncertainty
from monocopter.cfd3d.mesh_levels import wing_cell_size
from monocopter.vehicle import vehicle_fingerprint

F_EXT = np.array([0.06, -0.002, 0.27])      # the "exact" loads the synthetic levels converge to
M_EXT = np.array([0.038, -0.0004, -0.014])


def _result(cid, sweep, spec, f_w, m_w, drift=0.01, stat=None, status="ok"):
    c, f = math.radians(spec.coning_deg), math.radians(spec.feather_deg)
    return {"case": cid, "sweep": sweep, "fidelity": "default", "status": status, "reason": "test",
            "spec": case3d.asdict(spec), "force_w_N": list(f_w), "moment_w_Nm": list(m_w),
            "force_b_N": list(forces3d.wind_to_body(f_w, c, f)), "moment_b_Nm": list(forces3d.wind_to_body(m_w, c, f)),
            "drift": drift, "drift_components": [drift] * 6, "window_stat_95": stat or [math.nan] * 7,
            "t_end_s": 1.0, "cells": 10, "wall_time_s": 1.0, "vehicle_sha256": vehicle_fingerprint(spec.vehicle)}


def _write(folder, cid, r):
    (folder / cid).mkdir(parents=True, exist_ok=True)
    (folder / cid / "result.json").write_text(json.dumps(r))


def _level_results(tmp_path, cfg, p_true, levels=("fam1", "fam2", "fam3"), err_fam1=0.1):
    """Results of every default case on each level: loads (1 + c h^p) x the exact ones, c h_fam1^p = err_fam1
    (feather 20 deg: twice that)."""
    folders = {}
    h1 = wing_cell_size("fam1")
    for lv in levels:
        folders[lv] = tmp_path / lv
        for cid, (sweep, _) in sweep3d.expand_cases(cfg, "default").items():
            _, spec = sweep3d.case_spec(cfg, "default", cid, mesh=lv)
            e = err_fam1 * (2.0 if spec.feather_deg == 20 else 1.0) * (wing_cell_size(lv) / h1) ** p_true
            _write(folders[lv], cid, _result(cid, sweep, spec, F_EXT * (1 + e), M_EXT * (1 + e)))
    return folders


def test_gci_over_the_family_recovers_a_known_order_and_each_levels_error(tmp_path):
    cfg = sweep3d.load_config()
    anchors, _, _ = gci_family.config_block(cfg)
    assert [a["feather_deg"] for a in anchors] == [5.0, 20.0] and {a["rpm"] for a in anchors} == {600.0}
    rec = gci_family.family_record(anchors, _level_results(tmp_path, cfg, p_true=1.3))
    h1 = wing_cell_size("fam1")
    for a, err1 in zip(rec["anchors"], (0.1, 0.2)):
        assert a["missing_levels"] == []
        for load in ("F", "Fz_N", "Mz_Nm", "M"):
            g = a["loads"][load]
            assert g["p"] == pytest.approx(1.3, rel=1e-6) and g["asymptotic"] and g["safety"] == 1.25
            exact = {"F": np.linalg.norm(F_EXT), "M": np.linalg.norm(M_EXT), "Fz_N": F_EXT[2], "Mz_Nm": M_EXT[2]}[load]
            assert g["phi_ext"] == pytest.approx(exact, rel=1e-6)
            for lv in rec["levels"]:
                e = err1 * (wing_cell_size(lv) / h1) ** 1.3        # the level's relative error
                scale = np.linalg.norm(M_EXT if load.startswith("M") else F_EXT) * (1 + e)
                assert g["gci_level"][lv] == pytest.approx(1.25 * e * abs(exact) / scale, rel=1e-5)
    # Roache's GCI_fine for the finest level, 1.25 |e21| / (r^p - 1), here relative to |F|
    a = rec["anchors"][0]["loads"]
    phi1, phi2, f1 = a["Fz_N"]["values"]["fam3"], a["Fz_N"]["values"]["fam2"], a["F"]["values"]["fam3"]
    assert a["Fz_N"]["gci_level"]["fam3"] == pytest.approx(1.25 * abs(phi1 - phi2) / f1 / (1.5 ** 1.3 - 1), rel=1e-6)

    # the same levels kept as the committed copies (tables/cfd3d_runs/<level>/<case>.json)
    flat = {}
    for lv, folder in _level_results(tmp_path / "src", cfg, p_true=1.3).items():
        flat[lv] = tmp_path / "flat" / lv
        flat[lv].mkdir(parents=True)
        for r in folder.glob("*/result.json"):
            (flat[lv] / f"{r.parent.name}.json").write_text(r.read_text())
    again = gci_family.family_record(anchors, flat)
    assert again["anchors"][0]["loads"]["Fz_N"]["gci_level"] == rec["anchors"][0]["loads"]["Fz_N"]["gci_level"]

    paths = gci_family.write_record(rec, tmp_path / "out")
    assert [p.name for p in paths] == ["gci_family.json", "gci_family.csv", "gci_family.md"]
    assert "| 600 | 20 | F |" in paths[2].read_text()


def test_gci_outside_the_asymptotic_range_or_with_a_level_missing_says_so(tmp_path):
    cfg = sweep3d.load_config()
    anchors, _, _ = gci_family.config_block(cfg)
    rec = gci_family.family_record(anchors, _level_results(tmp_path / "a", cfg, p_true=3.5))
    g = rec["anchors"][0]["loads"]["F"]
    assert g["p"] == pytest.approx(3.5, rel=1e-6) and g["asymptotic"] is False
    assert g["safety"] == 3.0 and g["p_used"] == gci_family.P_FORMAL
    # diverging: the error grows as h shrinks (order -1).  Celik's |ln|e32/e21|| gives p = +1, the
    # formal order itself, so only the explicit check keeps it out of the asymptotic range
    rec = gci_family.family_record(anchors, _level_results(tmp_path / "d", cfg, p_true=-1.0))
    g = rec["anchors"][0]["loads"]["F"]
    assert g["p"] == pytest.approx(1.0, rel=1e-6) and g["diverging"] is True and g["asymptotic"] is False
    assert g["safety"] == 3.0 and "diverging" in gci_family.to_markdown(rec)
    assert rec["anchors"][0]["unconverged_levels"] == []
    # an unconverged finest level (a SIMPLE solve that cycles, recorded by hand) counts and is named
    folders = _level_results(tmp_path / "u", cfg, p_true=1.0)
    for f in (folders["fam3"]).glob("*/result.json"):
        r = json.loads(f.read_text())
        f.write_text(json.dumps({**r, "status": "unconverged", "reason": "|F| swings by 3.3 %"}))
    rec = gci_family.family_record(anchors, folders)
    a = rec["anchors"][0]
    assert a["unconverged_levels"] == ["fam3"] and "fam3" not in a["missing_levels"]
    assert math.isfinite(a["loads"]["F"]["gci_level"]["fam3"])
    assert "fam3 unconverged (|F| swings by 3.3 %): its value enters the GCI, flagged" in gci_family.to_markdown(rec)
    two = _level_results(tmp_path / "b", cfg, p_true=1.0, levels=("fam1", "fam2"))
    rec = gci_family.family_record(anchors, {**two, "fam3": tmp_path / "empty"})
    a = rec["anchors"][1]
    assert a["missing_levels"] == ["fam3"] and a["loads"]["F"]["method"].startswith("two levels")
    assert set(a["loads"]["F"]["gci_level"]) == {"fam1", "fam2"}
    assert "missing fam3" in gci_family.to_markdown(rec)
    one = gci_family.family_record(anchors, {"fam1": two["fam1"], "fam2": tmp_path / "empty"})
    assert one["anchors"][0]["loads"]["F"]["gci_level"] == {} and "no GCI" in one["anchors"][0]["loads"]["F"]["note"]


def test_batch_means_half_width_of_the_window():
    period, offsets = 0.1, np.array([0.3, -0.2, 0.5, 0.1])      # per-revolution means about 2.0
    t = np.linspace(0, 4 * period, 4 * 200 + 1)
    rev = np.minimum((t / period).astype(int), 3)
    y = np.zeros((len(t), 6))
    y[:, 2] = 2.0 + offsets[rev] + 0.5 * np.sin(2 * np.pi * t / period)   # the periodic part averages out
    y[:, 0] = 1.0
    hw = forces3d.batch_mean_halfwidth(t, y, t[-1] - 3 * period, t[-1], period)
    means = np.array([forces3d.window_mean(t, y, k * period, (k + 1) * period)[2] for k in (1, 2, 3)])
    assert hw[3] == pytest.approx(student.ppf(0.975, 2) * np.std(means, ddof=1) / math.sqrt(3), rel=1e-9)
    assert hw[1] == pytest.approx(0.0, abs=1e-12)
    assert np.isnan(forces3d.batch_mean_halfwidth(t, y, t[-1] - 1.5 * period, t[-1], period)).all()


def test_collect_writes_each_states_uncertainty_and_old_tables_read_as_unknown(tmp_path):
    cfg = sweep3d.load_config()
    anchors, _, _ = gci_family.config_block(cfg)
    folders = _level_results(tmp_path, cfg, p_true=1.3)
    rec = gci_family.family_record(anchors, folders)
    gci_path = gci_family.write_record(rec, tmp_path / "gci")[0]
    # one state with a two-revolution window: its batch-means half-width enters too
    r = json.loads((folders["fam1"] / "feather-04" / "result.json").read_text())
    r["window_stat_95"] = [0.02] * 7
    (folders["fam1"] / "feather-04" / "result.json").write_text(json.dumps(r))

    csv_path, _ = sweep3d.collect(cfg, "default", folders["fam1"], tmp_path / "tables", gci=gci_path)
    df, prov = force_table.read_table(csv_path)
    assert prov["uncertainty"]["gci_record"] == str(gci_path)
    g5 = rec["anchors"][0]["loads"]["F"]["gci_level"]["fam1"]
    g20 = rec["anchors"][1]["loads"]["F"]["gci_level"]["fam1"]
    # the table states its own level's GCI at each anchor, and which record it came from
    from monocopter.filehash import sha256_file
    assert prov["uncertainty"]["gci_record_sha256"] == sha256_file(gci_path)
    stated = prov["uncertainty"]["level_gci"]
    assert [x["gci_F_rel"] for x in stated] == pytest.approx([g5, g20], rel=1e-12)
    assert stated[1]["anchor"].startswith("samarai 600 rpm feather 20") and stated[0]["levels_found"] == ["fam1", "fam2", "fam3"]
    row = df.set_index("case")
    assert row.loc["rpm-03", "u_F_rel"] == pytest.approx(math.hypot(g5, 0.01), rel=1e-8)     # 600 RPM, 5 deg
    assert row.loc["rpm-00", "u_anchor"].startswith("samarai 600 rpm feather 5")            # 100 RPM: nearest is 5 deg
    assert row.loc["feather-06", "u_F_rel"] == pytest.approx(math.hypot(g20, 0.01), rel=1e-8)  # 20 deg
    assert row.loc["feather-04", "u_F_rel"] == pytest.approx(math.sqrt(g5 ** 2 + 0.01 ** 2 + 0.02 ** 2), rel=1e-8)
    gz = rec["anchors"][0]["loads"]["Mz_Nm"]["gci_level"]["fam1"]
    assert row.loc["rpm-03", "u_Mz_rel"] == pytest.approx(math.hypot(gz, 0.01), rel=1e-8)

    # no record for the level: unknown
    csv2, _ = sweep3d.collect(cfg, "default", folders["fam1"], tmp_path / "t2", gci=tmp_path / "none.json")
    df2, _ = force_table.read_table(csv2)
    assert df2["u_F_rel"].isna().all() and (df2["u_anchor"] == "").all()
    # a table written before the columns existed: read, all unknown
    old = tmp_path / "old" / "cfd3d_default.csv"
    old.parent.mkdir()
    df.drop(columns=list(force_table.UNCERTAINTY_COLUMNS)).to_csv(old, index=False)
    old.with_suffix(".json").write_text(json.dumps({**prov, "table": old.name}))
    df3, _ = force_table.read_table(old)
    assert np.isnan(uncertainty.table_uncertainty(df3)).all()
    # a negative uncertainty is refused, naming the column
    bad = df.copy()
    bad.loc[0, "u_F_rel"] = -0.1
    bad.to_csv(old, index=False)
    with pytest.raises(Exception, match="u_F_rel"):
        force_table.read_table(old)


def test_a_banded_levels_change_at_the_anchors_is_counted_as_the_section_mesh_part(tmp_path):
    """The banded fam1 (its wing's cells finer) at the two anchors, loads (1 + b) x fam1's with
    b = -0.2 and -0.1: the record gives b per load, and collect adds |b| to every fam1 state's u
    at the nearest anchor (u_band_F_rel); states far from both still take the nearest one's."""
    cfg = sweep3d.load_config()
    anchors, _, band_cfg = gci_family.config_block(cfg)
    folders = _level_results(tmp_path, cfg, p_true=1.3)
    banded = tmp_path / "fam1-band"
    for cid, (sweep, _) in sweep3d.expand_cases(cfg, "default").items():
        _, spec = sweep3d.case_spec(cfg, "default", cid, mesh="fam1")
        if spec.rpm == 600 and spec.feather_deg in (5, 20):
            b = -0.2 if spec.feather_deg == 5 else -0.1
            base = json.loads((folders["fam1"] / cid / "result.json").read_text())
            bspec = case3d.CaseSpec(**{**case3d.asdict(spec), "mesh": "fam1-band"})
            _write(banded, cid, _result(cid, sweep, bspec, np.array(base["force_w_N"]) * (1 + b),
                                        np.array(base["moment_w_Nm"]) * (1 + b)))
    rec = gci_family.family_record(anchors, folders, {"fam1-band": banded})
    for a, b in zip(rec["anchors"], (-0.2, -0.1)):
        ch = a["band"]["fam1"]
        assert ch["mesh"] == "fam1-band" and ch["status"] == "ok"
        assert ch["change"]["F"] == pytest.approx(b, rel=1e-9) and ch["change"]["M"] == pytest.approx(b, rel=1e-9)
        # components are fractions of |F| (|M|) of the plain level, as the GCI's are
        f1 = a["loads"]["F"]["values"]["fam1"]
        assert ch["change"]["Fz_N"] == pytest.approx(b * a["loads"]["Fz_N"]["values"]["fam1"] / f1, rel=1e-9)
    assert "| 600 | 5 | fam1 | fam1-band | ok | -20.0 %" in gci_family.to_markdown(rec)
    gci_path = gci_family.write_record(rec, tmp_path / "gci")[0]
    csv_path, _ = sweep3d.collect(cfg, "default", folders["fam1"], tmp_path / "tables", gci=gci_path)
    df, prov = force_table.read_table(csv_path)
    row = df.set_index("case")
    stated = prov["uncertainty"]["level_gci"]
    assert [x["band_F_rel"] for x in stated] == pytest.approx([-0.2, -0.1]) and stated[0]["band_level"] == "fam1-band"
    g5 = rec["anchors"][0]["loads"]["F"]["gci_level"]["fam1"]
    g20 = rec["anchors"][1]["loads"]["F"]["gci_level"]["fam1"]
    assert row.loc["rpm-03", "u_band_F_rel"] == pytest.approx(0.2, rel=1e-9)
    assert row.loc["rpm-03", "u_F_rel"] == pytest.approx(math.sqrt(g5 ** 2 + 0.2 ** 2 + 0.01 ** 2), rel=1e-8)
    assert row.loc["rpm-00", "u_band_F_rel"] == pytest.approx(0.2, rel=1e-9)           # 100 RPM: nearest is 5 deg
    assert row.loc["feather-06", "u_F_rel"] == pytest.approx(math.sqrt(g20 ** 2 + 0.1 ** 2 + 0.01 ** 2), rel=1e-8)
    # the other levels have no banded result: their u is the GCI's alone
    assert gci_family.family_record(anchors, folders)["anchors"][0]["band"] == {}
    # a band level that is not one is refused, naming the field
    with pytest.raises(Exception, match="band_levels"):
        gci_family.family_record(anchors, folders, {"fam2": banded})
    assert set(band_cfg) <= set(mesh3d.BAND_FAMILY)


def test_steady_levels_are_judged_against_the_second_order_of_the_spatial_schemes(tmp_path):
    # p = 2.6: outside 0.5-2 x the transient's formal order 1, inside 0.5-2 x the steady results' 2
    cfg = sweep3d.load_config()
    anchors, _, _ = gci_family.config_block(cfg)
    folders = _level_results(tmp_path, cfg, p_true=2.6)
    a = gci_family.family_record(anchors, folders)["anchors"][0]
    assert a["p_formal"] == 1.0 and not a["loads"]["F"]["asymptotic"] and a["loads"]["F"]["safety"] == 3.0
    for folder in folders.values():
        for p in folder.glob("*/result.json"):
            r = json.loads(p.read_text())
            p.write_text(json.dumps({**r, "method": "steady"}))
    a = gci_family.family_record(anchors, folders)["anchors"][0]
    assert a["p_formal"] == 2.0 and a["loads"]["F"]["asymptotic"] and a["loads"]["F"]["safety"] == 1.25
    assert a["loads"]["F"]["p"] == pytest.approx(2.6, rel=1e-6)
    assert {src["method"] for src in a["levels"].values()} == {"steady"}


def test_a_record_inside_the_repository_is_named_repo_relative(tmp_path):
    from monocopter.paths import project_root, shown_path, tables_dir
    assert shown_path(tables_dir() / "cfd3d" / "gci_family.json") == "tables/cfd3d/gci_family.json"
    assert not shown_path(tables_dir() / "x.json").startswith(str(project_root()))
    assert shown_path(tmp_path / "gci.json") == str((tmp_path / "gci.json").resolve())     # outside: absolute


def _fake_simple_folder(sdir, spec, its, fz):
    """A SIMPLE case folder as `sweep3d case` leaves it when stopped: the facts, one whole written
    iteration in each processor folder, and the forces function object's history."""
    from dataclasses import asdict
    (sdir / "postProcessing" / "forces" / "0").mkdir(parents=True)
    (sdir / case3d.CASE_FACTS).write_text(json.dumps({"spec": asdict(spec), "cells": 1234}))
    end = "\n// ************************************************************************* //\n"
    for k in range(spec.nprocs):
        t = sdir / f"processor{k}" / str(int(its[-1]) // 50 * 50)
        t.mkdir(parents=True)
        (t / "p").write_text("p" + end)
        (sdir / f"processor{k}" / "constant" / "polyMesh").mkdir(parents=True)
        (sdir / f"processor{k}" / "constant" / "polyMesh" / "owner").write_text("owner" + end)
    head = "# Force\n# CofR : (0 0 0)\n#\n# Time\t(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)\t(viscous_x viscous_y viscous_z)\n"
    for name, rows in (("force.dat", [(0.1, 0.0, z) for z in fz]), ("moment.dat", [(0.0, 0.0, -0.01)] * len(fz))):
        (sdir / "postProcessing" / "forces" / "0" / name).write_text(
            head + "".join(f"{i:g}\t({x:.8e} {y:.8e} {z:.8e})\t(0 0 0)\t(0 0 0)\n" for i, (x, y, z) in zip(its, rows)))


def test_a_simple_solve_stopped_by_hand_is_recorded_as_it_stands(tmp_path):
    """record-steady judges the iterations a stopped SIMPLE solve ran with the sweep's own rule:
    one that cycles by 4 % is recorded unconverged with its swing and where it stopped, one that
    has settled is ok; it runs no solver, and refuses a folder without a solve of that state."""
    cfg = sweep3d.load_config()
    _, spec = sweep3d.case_spec(cfg, "gci", "anchors-01", 2, None, "fam3")
    its = np.arange(1, 2301, dtype=float)
    for name, fz in (("cycling", 0.40 * (1 + 0.02 * np.sin(2 * np.pi * its / 130))),
                     ("settled", 0.40 * (1 + 0.3 * np.exp(-its / 200)))):
        out = tmp_path / name
        _fake_simple_folder(out / "anchors-01" / "steady", spec, its, fz)
        r = sweep3d.record_steady(cfg, "gci", "anchors-01", out, nprocs=2, mesh="fam3")
        assert json.loads((out / "anchors-01" / "result.json").read_text())["status"] == r["status"]
        assert r["method"] == "steady" and r["stopped_by_hand"] and r["settings"]["iterations"] == 2300
        assert "stopped by hand at iteration 2300 of 6000" in r["reason"]
        assert r["force_w_N"][2] == pytest.approx(0.40, rel=0.01)
        if name == "cycling":
            mag = np.hypot(0.1, fz[-400:])                  # |F| over the averaging span (4 windows of 100)
            assert r["status"] == "unconverged" and f"swings by {100 * np.ptp(mag) / mag.mean():.1f} %" in r["reason"]
        else:
            assert r["status"] == "ok" and r["reason"].startswith("settled")
    with pytest.raises(sweep3d.InputError, match="none of this state, mesh and process count"):
        sweep3d.record_steady(cfg, "gci", "anchors-00", tmp_path / "cycling", nprocs=2, mesh="fam3")

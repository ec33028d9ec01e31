"""The Snakemake workflow: lint, the cluster profile's DAG, and resuming after a kill."""
from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def snakemake(*args, timeout=600, **kw):
    env = dict(os.environ, PYTHONPATH=str(REPO / "src"))
    return subprocess.run([*SNAKEMAKE, *args], cwd=REPO, capture_output=True, text=True, timeout=timeout,
                          env=env, **kw)


def test_lint_is_clean():
    res = snakemake("--lint", "--config", "fidelity=quick")
    assert res.returncode == 0, res.stdout + res.stderr
    assert "Lints for" not in res.stdout + res.stderr


def _dag(*extra):
    res = snakemake("-n", "--dag", "--config", "fidelity=quick", "results=results-dag-check", *extra)
    assert res.returncode == 0, res.stderr
    dot = res.stdout[res.stdout.index("digraph"):]
    return dot


def test_slurm_profile_gives_the_same_dag_as_local():
    local = _dag("--profile", "workflow/profiles/local")
    slurm = _dag("--profile", "workflow/profiles/slurm")
    assert "cfd3d_case" in local and "cfd2d_case" in local and "report" in local
    assert local == slurm


def test_every_fidelity_level_builds_a_dag():
    for level in ("quick", "default", "paper"):
        res = snakemake("-n", "-q", "rules", "--config", f"fidelity={level}", "results=results-dag-check")
        assert res.returncode == 0, (level, res.stderr[-2000:])


def test_bad_fidelity_is_rejected_by_the_schema():
    res = snakemake("-n", "--config", "fidelity=extreme")
    assert res.returncode != 0
    assert "fidelity" in res.stdout + res.stderr and "extreme" in res.stdout + res.stderr
    res = snakemake("-n", "--config", "fidelity=bad;name")
    assert res.returncode != 0 and "fidelity" in res.stdout + res.stderr


def test_a_2d_only_level_builds_and_ships_its_section_tables_only():
    """The maple seed's `samara` level is in config/cfd2d.yaml only: its DAG is its 2-D cases,
    the polar, the table and ship_tables, with no 3-D case, calibration, flight or report."""
    for target in ([], ["ship_tables"]):
        res = snakemake("-n", *target, "--config", "fidelity=samara", "results=results-dag-check")
        assert res.returncode == 0, res.stderr[-2000:]
        jobs = dict(re.findall(r"^(\w+)\s+(\d+)$", res.stdout, re.M))
        assert jobs["cfd2d_case"] == "33" and jobs["section_table"] == "1", jobs
        assert not {"cfd3d_case", "calibrate", "flight", "hover", "validate_model", "report"} & set(jobs), jobs
        assert ("ship_tables" in jobs) == bool(target)


# ------------------------------------------------------------------ resume after a kill

def _resume_config(tmp: Path) -> Path:
    """The quick 2-D level cut to three cheap attached angles (seconds each)."""
    cfg = yaml.safe_load((REPO / "config" / "cfd2d.yaml").read_text())
    q = cfg["fidelity"]["quick"]
    q["alphas_deg"] = [0, 2, 4]
    q["flaps_deg"] = [0]
    q.setdefault("solver", {})["simple_iterations"] = 400
    p = tmp / "cfd2d_resume.yaml"
    p.write_text(yaml.safe_dump(cfg))
    return p


def _polar_target(results: Path) -> str:
    return str(results / "cfd2d" / "quick" / "polar_naca4406.csv")


def _run(results: Path, cfg2d: Path, popen=None):
    # the user's command (scripts/workflow.sh: local profile, stale-lock release); targets
    # before --config, since everything after --config is read as key=value
    args = ["bash", str(REPO / "scripts" / "workflow.sh"), _polar_target(results), "-c1", "--config",
            "fidelity=quick", f"results={results}", f"cfd2d_settings={cfg2d}"]
    env = dict(os.environ, PYTHONPATH=str(REPO / "src"), MONOCOPTER_VENV=str(Path(sys.executable).parents[1]))
    if popen is not None:   # a log file: snakemake reports finished jobs on stderr
        return subprocess.Popen(args, cwd=REPO, env=env, stdout=popen, stderr=subprocess.STDOUT,
                                start_new_session=True)
    return subprocess.run(args, cwd=REPO, env=env, capture_output=True, text=True, timeout=900)


def _comparable(csv: Path) -> pd.DataFrame:
    df = pd.read_csv(csv)
    return df.drop(columns=[c for c in ("case",) if c in df]).sort_values(["flap_deg", "alpha_deg"]).reset_index(drop=True)


@pytest.mark.openfoam
@pytest.mark.slow
def test_killed_sweep_resumes_without_redoing_cases(tmp_path):
    cfg2d = _resume_config(tmp_path)
    full = tmp_path / "full"
    res = _run(full, cfg2d)
    assert res.returncode == 0, res.stderr[-3000:]

    part = tmp_path / "part"
    done_dir = part / "cfd2d" / "quick" / "results"
    log = tmp_path / "killed_run.log"
    with open(log, "w") as fh:
        proc = _run(part, cfg2d, popen=fh)
    t0 = time.monotonic()
    # kill once snakemake has registered the first finished case (one job at a time, -c1, so the
    # next case is then still running): "finished" means finished for the workflow, not just a file
    while time.monotonic() - t0 < 600:
        if re.search(r"^1 of \d+ steps", log.read_text(), re.M):
            break
        if proc.poll() is not None:
            pytest.fail("the workflow finished before it could be killed; make the cases longer")
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)     # the whole process group: snakemake and the solver
    proc.wait()
    finished = {p.name: p.stat().st_mtime_ns for p in done_dir.glob("*.json")}
    assert 1 <= len(finished) < 3
    assert not Path(_polar_target(part)).exists()

    res = _run(part, cfg2d)
    assert res.returncode == 0, res.stderr[-3000:]
    for name, mtime in finished.items():      # completed cases were not redone
        assert (done_dir / name).stat().st_mtime_ns == mtime, name
    assert len(list(done_dir.glob("*.json"))) == 3
    a, b = _comparable(Path(_polar_target(full))), _comparable(Path(_polar_target(part)))
    pd.testing.assert_frame_equal(a[["alpha_deg", "flap_deg", "status"]], b[["alpha_deg", "flap_deg", "status"]])
    for col in ("cl", "cd", "cm"):
        assert (a[col] - b[col]).abs().max() < 1e-9, col    # same tables as an uninterrupted run

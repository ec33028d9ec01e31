"""The shared OpenFOAM module: function-object files, the restart-merge rule, time folders."""
from pathlib import Path

import numpy as np
import pytest

from monocopter.foam.forces import (ForceFileError, parse_header, read_force_bins, read_coefficient_file, read_coefficient_history,
                                    read_force_moment_history)
from monocopter.foam.times import latest_time_dir, time_dirs, time_of


# ------------------------------------------------------------------ forceCoeffs headers

V1912 = """# Force coefficients
# dragDir       : (1 0 0)
# CofR          : (2.5e-01 0 0)
#
# Time          \tCd              \tCs              \tCl              \tCmRoll          \tCmPitch         \tCmYaw           \tCd(f)           \tCd(r)           \tCs(f)           \tCs(r)           \tCl(f)           \tCl(r)
1               \t2.0e-01\t0\t5.0e-01\t0\t-2.5e-01\t0\t0\t0\t0\t0\t0\t0
2               \t1.0e-01\t0\t4.0e-01\t0\t-6.0e-02\t0\t0\t0\t0\t0\t0\t0
"""
V2006 = """# Force coefficients
# Time          \tCd\tCd(f)\tCd(r)\tCl\tCl(f)\tCl(r)\tCmPitch\tCmRoll\tCmYaw\tCs\tCs(f)\tCs(r)
1\t0.2\t0\t0\t0.5\t0\t0\t-0.25\t0\t0\t0\t0\t0
2\t0.1\t0\t0\t0.4\t0\t0\t-0.06\t0\t0\t0\t0\t0
3\t0.1\t0\t0
"""
V1812 = """# Time    Cm    Cd    Cl    Cl(f)    Cl(r)
1  -0.25  0.2  0.5  0  0
2  -0.06  0.1  0.4  0  0
"""


@pytest.mark.parametrize("text", [V1912, V2006, V1812], ids=["v1912", "v2006", "v1812-org"])
def test_force_header_layouts(tmp_path, text):
    f = tmp_path / "coefficient.dat"
    f.write_text(text)
    h = read_coefficient_file(f)
    assert list(h.time) == [1.0, 2.0]                 # the truncated v2006 line is dropped
    assert np.allclose(h.cl, [0.5, 0.4])
    assert np.allclose(h.cd, [0.2, 0.1])
    assert np.allclose(h.cm, [-0.25, -0.06])


def test_force_header_missing_column(tmp_path):
    f = tmp_path / "c.dat"
    f.write_text("# Time Cd Cs\n1 0.1 0\n")
    with pytest.raises(ForceFileError):
        read_coefficient_file(f)


def _coefficients(rows) -> str:
    """A v1912 coefficient.dat with (time, cl) rows (cd 0.1, cm -0.05)."""
    head = V1912.split("\n1 ")[0].rstrip("\n") + "\n"
    return head + "".join(f"{t}\t0.1\t0\t{cl}\t0\t-0.05\t0\t0\t0\t0\t0\t0\t0\n" for t, cl in rows)


def test_force_history_merges_restarts(tmp_path):
    """A restart from t = 2 replaces what the first run wrote after 2, even at other time steps."""
    root = tmp_path / "forceCoeffs"
    (root / "0").mkdir(parents=True)
    (root / "2").mkdir()
    (root / "0" / "coefficient.dat").write_text(_coefficients([(1, 0.5), (2, 0.4), (2.5, 0.3), (3, 0.2)]))
    (root / "2" / "coefficient.dat").write_text(_coefficients([(2.7, 0.7), (3.4, 0.8)]))
    h = read_coefficient_history(root)
    assert list(h.time) == [1.0, 2.0, 2.7, 3.4]
    assert list(h.cl) == [0.5, 0.4, 0.7, 0.8]
    assert np.allclose(h.cd, 0.1) and np.allclose(h.cm, -0.05)


def test_force_history_rerun_at_the_same_start_replaces_it(tmp_path):
    """A second run from the same start time writes coefficient_<t>.dat beside the first one's file."""
    root = tmp_path / "forceCoeffs"
    (root / "0").mkdir(parents=True)
    (root / "0" / "coefficient.dat").write_text(_coefficients([(1, 0.5), (2, 0.4), (3, 0.3)]))
    (root / "0" / "coefficient_0.dat").write_text(_coefficients([(1, 0.9), (2, 0.8)]))
    h = read_coefficient_history(root)
    assert list(h.time) == [1.0, 2.0] and list(h.cl) == [0.9, 0.8]


def test_force_history_without_output_is_an_error(tmp_path):
    (tmp_path / "forceCoeffs" / "0").mkdir(parents=True)
    with pytest.raises(ForceFileError, match="no function-object output"):
        read_coefficient_history(tmp_path / "forceCoeffs")



# ------------------------------------------------------------------ forces (force.dat, moment.dat)

V1912_HEADER = ("# Force\n# CofR          : (0 0 0)\n#\n"
                "# Time          \t(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)\t(viscous_x viscous_y viscous_z)\n")


def _write_history(base: Path, start: str, t, F, M):
    d = base / "postProcessing" / "forces" / start
    d.mkdir(parents=True, exist_ok=True)
    for name, X in (("force.dat", F), ("moment.dat", M)):
        lines = [V1912_HEADER] + [f"{ti:.8e}\t({x[0]:.8e} {x[1]:.8e} {x[2]:.8e})\t(0 0 0)\t(0 0 0)\n"
                                  for ti, x in zip(t, X)]
        (d / name).write_text("".join(lines))


def test_force_moment_history_parses_v1912_and_merges_restarts(tmp_path):
    t1 = np.linspace(0.0, 1.0, 11)
    _write_history(tmp_path, "0", t1, np.outer(t1, [1, 2, 3]), np.outer(t1, [4, 5, 6]))
    t2 = np.linspace(0.8, 1.5, 8)   # restart at 0.8 overrides 0.8-1.0
    _write_history(tmp_path, "0.8", t2, np.outer(t2, [-1, 0, 0]), np.outer(t2, [0, 0, -1]))
    t, F, M = read_force_moment_history(tmp_path / "postProcessing" / "forces")
    assert np.all(np.diff(t) > 0)
    assert t[0] == 0.0 and t[-1] == pytest.approx(1.5)
    assert np.allclose(F[t < 0.79], np.outer(t[t < 0.79], [1, 2, 3]))
    assert np.allclose(F[t >= 0.8], np.outer(t[t >= 0.8], [-1, 0, 0]))
    assert np.allclose(M[-1], [0, 0, -1.5])



def test_force_moment_history_of_a_case_that_wrote_nothing_is_empty(tmp_path):
    t, F, M = read_force_moment_history(tmp_path / "postProcessing" / "forces")
    assert t.shape == (0,) and F.shape == M.shape == (0, 3)


def _bin_file(path, times, lift, start=-1e-6, delta=0.02):
    """A v1912 forceBin.dat: per bin the total, pressure and viscous vectors (lift in z)."""
    n = lift.shape[1]
    head = [f"# Force bins", f"# bins          : {n}", f"# start         : {start:.8e}", f"# end           : {start + n * delta:.8e}",
            f"# delta         : {delta:.8e}", "# direction     : (0 1 0)",
            "# Time " + " ".join(f"{k}:(total_x total_y total_z) {k}:(pressure_x pressure_y pressure_z) "
                                 f"{k}:(viscous_x viscous_y viscous_z)" for k in range(n))]
    rows = [f"{t:g}\t" + "\t".join(f"(0.1 0 {z:.6e})\t(0.05 0 {0.9 * z:.6e})\t(0.05 0 {0.1 * z:.6e})" for z in lz)
            for t, lz in zip(times, lift)]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(head + rows) + "\n")


def test_force_bins_give_each_strips_total_force(tmp_path):
    post = tmp_path / "postProcessing" / "forces"
    lift = np.array([[1.0, 2.0, 3.0], [1.5, 2.5, 3.5], [2.0, 3.0, 4.0]])
    _bin_file(post / "0" / "forceBin.dat", [1, 2, 3], lift)
    t, edges, total = read_force_bins(post)
    assert t.tolist() == [1, 2, 3] and total.shape == (3, 3, 3)
    assert edges == pytest.approx(-1e-6 + 0.02 * np.arange(4))
    assert total[:, :, 2] == pytest.approx(lift) and total[:, :, 0] == pytest.approx(0.1)
    # a restart from time 2 replaces the later samples of the first run
    _bin_file(post / "2" / "forceBin.dat", [3, 4], lift[:2] + 10)
    t, _, total = read_force_bins(post)
    assert t.tolist() == [1, 2, 3, 4] and total[2, :, 2] == pytest.approx(lift[0] + 10)
    # another bin layout in the restart is refused
    _bin_file(post / "2" / "forceBin.dat", [3, 4], lift[:2], delta=0.03)
    with pytest.raises(ForceFileError, match="other bins"):
        read_force_bins(post)


def test_header_brackets_group_vectors_but_stay_inside_names():
    assert parse_header("# Time\t(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)") == [
        "Time", "total_x", "total_y", "total_z", "pressure_x", "pressure_y", "pressure_z"]
    assert parse_header("# Time Cd Cd(f) Cd(r)") == ["Time", "Cd", "Cd(f)", "Cd(r)"]


# ------------------------------------------------------------------ time folders

def test_time_folders(tmp_path):
    for name in ("0", "0.orig", "10", "2.5", "1e-05", "system", "nan", "1_0"):
        (tmp_path / name).mkdir()
    (tmp_path / "7").write_text("a file, not a time folder")
    assert time_of("0.0125") == 0.0125 and time_of("0.orig") is None and time_of("inf") is None
    assert [(t, p.name) for t, p in time_dirs(tmp_path)] == [(0.0, "0"), (1e-05, "1e-05"), (2.5, "2.5"), (10.0, "10")]
    assert latest_time_dir(tmp_path).name == "10"
    assert time_dirs(tmp_path / "absent") == [] and latest_time_dir(tmp_path / "absent") is None

"""cfd3d: the banded mesh family of the rotating case (mesh3d.BAND_FAMILY) and its near wake.

The banded levels are the family's background with the wing one level finer, a band of those
cells about the wing and a near-wake volume that follows the trailing edge round the spin axis
(geometry.rotor_near_wake_triangles).  Read from the dictionaries and STLs build_case writes (no
OpenFOAM run).
"""
import math
from collections import Counter

import numpy as np
import pytest

from monocopter.cfd3d import case3d, geometry, mesh3d
from monocopter.cfd3d.translating import hover_condition
from monocopter.vehicle import load_vehicle


def _unit_cube(n=(3, 4, 2)):
    g = np.stack(np.meshgrid(*[np.linspace(0, 1, k) for k in n], indexing="ij"), axis=-1)
    return g


def _edges_pair_up(tris):
    """Every directed edge has its reverse exactly once: closed, consistently oriented."""
    key = lambda p: tuple(np.round(p, 10))  # noqa: E731
    c = Counter((key(t[a]), key(t[b])) for t in tris for a, b in ((0, 1), (1, 2), (2, 0)))
    return all(c.get((b, a), 0) == n == 1 for (a, b), n in c.items())


def test_block_triangles_close_a_volume_with_outward_normals():
    cube = _unit_cube()
    tris = geometry.block_triangles(cube)
    assert geometry.enclosed_volume(tris) == pytest.approx(1.0, rel=1e-12)
    assert _edges_pair_up(tris)
    # a left-handed index order (i reversed) gives the same volume: _outward turns it round
    assert geometry.enclosed_volume(geometry.block_triangles(cube[::-1])) == pytest.approx(1.0, rel=1e-12)
    # each face's normal points away from the centre
    centre = np.array([0.5, 0.5, 0.5])
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    assert np.all(np.einsum("ij,ij->i", n, tris.mean(axis=1) - centre) > 0)


def test_banded_levels_share_the_family_background_with_a_finer_wing():
    for plain, banded in zip(mesh3d.FAMILY, mesh3d.BAND_FAMILY):
        a, b = mesh3d.LEVELS[plain], mesh3d.LEVELS[banded]
        assert a.counts == b.counts and a.n_layers == b.n_layers and a.disc_level == b.disc_level
        assert b.wing_level == (a.wing_level[0] + 1, a.wing_level[1] + 1)
        assert (a.band_chords, a.near_wake_chords) == (0.0, 0.0)
        assert (b.band_chords, b.near_wake_chords) == (0.1, 1.0)


def _trailing_edge_cfd(feather):
    v = load_vehicle("samarai")
    pl = geometry.placement(v, 0.0, math.radians(feather))
    return v, pl, pl.to_cfd(geometry.trailing_edge(v.wing))


@pytest.mark.parametrize("feather", [5.0, 20.0])
def test_trailing_edge_is_the_aft_end_of_each_station(feather):
    v, pl, te = _trailing_edge_cfd(feather)
    wing = pl.to_cfd(geometry.wing_triangles(v.wing)).reshape(-1, 3)
    # the station's farthest point from its leading edge, on the wing surface
    for k in (0, len(te) // 2, len(te) - 1):
        assert np.min(np.linalg.norm(wing - te[k], axis=1)) < 1e-9


@pytest.mark.parametrize("feather", [5.0, 20.0])
def test_rotor_near_wake_trails_the_trailing_edge_round_the_axis(feather):
    """The volume starts just ahead of the trailing edge and reaches one chord behind it along the
    circle (the vehicle turns with +Omega about z, so behind is decreasing azimuth), for the wing
    outboard of its point nearest the axis; it is closed and does not fold over itself."""
    v, pl, te = _trailing_edge_cfd(feather)
    chord = hover_condition(v).chord
    tris = geometry.rotor_near_wake_triangles(v.wing, pl, chord, 0.15 * chord, 0.05 * chord)
    assert _edges_pair_up(tris) and geometry.enclosed_volume(tris) > 0
    pts = tris.reshape(-1, 3)
    r_pts, phi_pts = np.hypot(pts[:, 0], pts[:, 1]), np.arctan2(pts[:, 1], pts[:, 0])
    r = np.hypot(te[:, 0], te[:, 1])
    tip = int(np.argmax(r))
    phi_tip = math.atan2(te[tip, 1], te[tip, 0])
    near_tip = np.abs(r_pts - r[tip] - 0.05 * chord) < 1e-9          # the outer end, one pad beyond the tip
    arc = (phi_tip - phi_pts[near_tip]) * r_pts[near_tip]              # distance behind the tip's edge
    assert arc.max() == pytest.approx(chord, rel=1e-6) and arc.min() == pytest.approx(-0.05 * chord, rel=1e-6)
    # thickness about the trailing edge, and the radial reach: tip + pad, root side inside the wing's
    assert pts[:, 2].max() == pytest.approx(te[:, 2].max() + 0.15 * chord, abs=1e-9)
    assert r_pts.max() == pytest.approx(r.max() + 0.05 * chord, rel=1e-9)
    # its volume is the thickness x the annulus swept: 1.05 chords of arc at every radius from the
    # trailing edge's point nearest the axis to the tip, each end one pad beyond
    r_min = min(np.hypot(*(te[k] + t * (te[k + 1] - te[k]))[:2]) for k in range(len(te) - 1)
                for t in np.linspace(0, 1, 401))
    annulus = 0.3 * chord * 1.05 * chord * (r.max() - r_min + 0.1 * chord)
    assert geometry.enclosed_volume(tris) == pytest.approx(annulus, rel=0.01)


def test_banded_rotor_case_writes_the_band_and_the_near_wake(tmp_path):
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile
    v = load_vehicle("samarai")
    chord = hover_condition(v).chord
    for mesh in ("fam1", "fam1-band"):
        case3d.build_case(case3d.CaseSpec(mesh=mesh, rpm=600, feather_deg=5, solver="rotatingFramePimpleFoam-absolute"),
                          tmp_path / mesh)
        snappy = ParsedParameterFile(str(tmp_path / mesh / "system" / "snappyHexMeshDict"))
        regions = snappy["castellatedMeshControls"]["refinementRegions"]
        stl = tmp_path / mesh / "constant" / "triSurface" / "nearWake.stl"
        if mesh == "fam1":
            assert "wing" not in regions and "nearWake" not in regions and not stl.exists()
            continue
        assert snappy["castellatedMeshControls"]["refinementSurfaces"]["wing"]["level"] == [6, 6]
        assert regions["wing"]["mode"] == "distance"
        (d1, l1), (d2, l2) = [[float(x) for x in pair] for pair in regions["wing"]["levels"]]
        assert (d1, l1, d2, l2) == (pytest.approx(0.1 * chord, rel=1e-5), 6, pytest.approx(0.3 * chord, rel=1e-5), 5)
        assert regions["nearWake"]["mode"] == "inside" and float(regions["nearWake"]["levels"][0][1]) == 6
        assert stl.read_text().startswith("solid nearWake")

"""Closed triangulated surfaces (STL) of the vehicle for the 3-D CFD, placed in the CFD frame.

The CFD frame is the wind frame of the flight state (frames.body_to_wind):
z along Omega, x the projection of the body's x on the plane normal to Omega.
Its origin is the spin pivot: the vehicle's CM by default (the body origin), or
an explicit point of the reference frame (used to spin the wing-only geometry
about the full vehicle's axis, see docs/cfd3d.md).  A point p_r of the vehicle
reference frame lands at

    p_cfd = C_wb (p_r - pivot_r)

so forces computed in the CFD frame are wind-frame components, and moments
taken about C_wb (cm_r - pivot_r) are moments about the CM.

The wing is lofted between its stations from the named section (NACA 4-digit or
a flat plate with round edges, thickness from the section name), pitched by the
station twist about the quarter chord; the flap is not deflected.  The disc is
a closed cylinder tilted about y.  The propeller is not modelled.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..frames import body_to_wind, rot_y
from ..sections.catalog import parse_section_name
from ..vehicle import Vehicle, mass_properties


def section_profile(name: str, n: int = 24) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Upper and lower surface of a named section, chord 1, leading edge at x=0.

    Returns (x, z_upper, z_lower), x from 0 to 1 with cosine spacing, n+1 points;
    both surfaces meet at x=0 and x=1 (closed trailing edge), so the profile is
    x-monotone and its caps can be triangulated strip by strip.
    """
    spec = parse_section_name(name)
    x = 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, n + 1)))
    t = spec.thickness
    if spec.kind == "naca4":
        yt = 5 * t * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4)
        yt[-1] = 0.0
    else:  # flat plate of constant thickness with semicircular edges of radius t/2
        r = 0.5 * t
        yt = np.full_like(x, r)
        le, te = x < r, x > 1 - r
        yt[le] = np.sqrt(np.clip(r**2 - (r - x[le]) ** 2, 0, None))
        yt[te] = np.sqrt(np.clip(r**2 - (x[te] - 1 + r) ** 2, 0, None))
    m, p = spec.camber, spec.camber_pos
    if m > 0 and spec.kind == "naca4":
        zc = np.where(x < p, m / p**2 * (2 * p * x - x**2), m / (1 - p) ** 2 * (1 - 2 * p + 2 * p * x - x**2))
    elif m > 0:  # circular-arc camber, m at mid-chord: parabola is close enough at these cambers
        zc = 4 * m * x * (1 - x)
    else:
        zc = np.zeros_like(x)
    return x, zc + yt, zc - yt


def _station_loop(wing, i: int, n: int) -> np.ndarray:
    """Closed loop (2n points: upper LE->TE, lower TE->LE exclusive) of station i, reference frame."""
    x, zu, zl = section_profile(wing.section[i], n)
    c, tw = wing.chord[i], wing.twist[i]
    xs = np.concatenate([x, x[-2:0:-1]]) - 0.25   # relative to the quarter chord
    zs = np.concatenate([zu, zl[-2:0:-1]])
    pts = np.stack([c * xs, np.zeros_like(xs), c * zs], axis=1) @ rot_y(tw).T
    return pts + np.array([wing.x_quarter_chord[i], wing.y[i], wing.z_quarter_chord[i]])


def _cap(loop: np.ndarray, n: int, flip: bool) -> list[np.ndarray]:
    """Triangulate a station's x-monotone profile: quads between upper[k] and lower[k]."""
    m = 2 * n
    up = [loop[k] for k in range(n + 1)]
    lo = [loop[0]] + [loop[m - k] for k in range(1, n)] + [loop[n]]
    tris = []
    for k in range(n):
        a, b, c, d = up[k], up[k + 1], lo[k + 1], lo[k]
        for t in ((a, b, c), (a, c, d)):
            if np.linalg.norm(np.cross(t[1] - t[0], t[2] - t[0])) > 1e-14:
                tris.append(np.array(t[::-1] if flip else t))
    return tris


def wing_triangles(wing, n_chord: int = 24) -> np.ndarray:
    """Closed surface of the wing, (N, 3, 3) triangle vertices [m], reference frame, normals outward."""
    loops = [_station_loop(wing, i, n_chord) for i in range(len(wing.y))]
    m = 2 * n_chord
    tris = []
    for a, b in zip(loops[:-1], loops[1:]):
        for k in range(m):
            k1 = (k + 1) % m
            tris.append(np.array([a[k], b[k], b[k1]]))
            tris.append(np.array([a[k], b[k1], a[k1]]))
    tris += _cap(loops[0], n_chord, flip=False)
    tris += _cap(loops[-1], n_chord, flip=True)
    return _outward(np.array(tris))


def wing_camber_triangles(wing, n_chord: int = 24) -> np.ndarray:
    """Open mid-surface (camber surface) of the wing, (N, 3, 3) [m], reference frame.

    The zero-thickness thin plate that snappyHexMesh turns into a baffle: a 2-3 mm
    thick wing would need sub-millimetre cells to survive castellation, which the
    quick and default meshes cannot afford (docs/cfd3d.md).  Triangle normals point
    to the suction side (+z at zero twist).
    """
    rows = []
    for i in range(len(wing.y)):
        x, zu, zl = section_profile(wing.section[i], n_chord)
        zc = 0.5 * (zu + zl)
        c = wing.chord[i]
        pts = np.stack([c * (x - 0.25), np.zeros_like(x), c * zc], axis=1) @ rot_y(wing.twist[i]).T
        rows.append(pts + np.array([wing.x_quarter_chord[i], wing.y[i], wing.z_quarter_chord[i]]))
    tris = []
    for a, b in zip(rows[:-1], rows[1:]):
        for k in range(n_chord):
            tris.append(np.array([a[k], a[k + 1], b[k + 1]]))
            tris.append(np.array([a[k], b[k + 1], b[k]]))
    return np.array(tris)


def disc_triangles(disc, n_seg: int = 48) -> np.ndarray:
    """Closed cylinder of the avionics disc, (N, 3, 3) [m], reference frame, normals outward."""
    th = np.linspace(0.0, 2 * np.pi, n_seg, endpoint=False)
    ring = np.stack([disc.radius * np.cos(th), disc.radius * np.sin(th), np.zeros_like(th)], axis=1)
    h = np.array([0.0, 0.0, 0.5 * disc.thickness])
    top, bot = ring + h, ring - h
    tris = []
    for k in range(n_seg):
        k1 = (k + 1) % n_seg
        tris += [[bot[k], bot[k1], top[k1]], [bot[k], top[k1], top[k]], [h, top[k], top[k1]], [-h, bot[k1], bot[k]]]
    R = rot_y(disc.tilt)
    return _outward(np.array(tris) @ R.T + np.asarray(disc.center, float))


def _sheet_triangles(q: np.ndarray, flip: bool) -> list[np.ndarray]:
    """Triangles of a structured sheet q (na, nb, 3), normals along da x db (reversed if flip)."""
    tris = []
    for a in range(q.shape[0] - 1):
        for b in range(q.shape[1] - 1):
            p00, p10, p11, p01 = q[a, b], q[a + 1, b], q[a + 1, b + 1], q[a, b + 1]
            for t in ((p00, p10, p11), (p00, p11, p01)):
                tris.append(np.array(t[::-1] if flip else t))
    return tris


def block_triangles(p: np.ndarray) -> np.ndarray:
    """Closed surface (N, 3, 3) of a structured block of points p (ni, nj, nk, 3), normals outward:
    a refinement volume of any curved shape for snappyHexMesh (mode inside needs it closed)."""
    p = np.asarray(p, float)
    faces = [(p[:, :, -1], False), (p[:, :, 0], True),                      # k ends: da x db = +k
             (p[-1], False), (p[0], True),                                    # i ends: (j, k)
             (p[:, -1].transpose(1, 0, 2), False), (p[:, 0].transpose(1, 0, 2), True)]  # j ends: (k, i)
    tris = [t for q, flip in faces for t in _sheet_triangles(q, flip)]
    return _outward(np.array(tris))


def _outward(tris: np.ndarray) -> np.ndarray:
    """Flip the whole surface if its signed volume is negative (normals pointing in)."""
    return tris if enclosed_volume(tris) > 0 else tris[:, ::-1, :]


def enclosed_volume(tris: np.ndarray) -> float:
    """Signed volume [m^3] of a closed triangulated surface (divergence theorem)."""
    return float(np.einsum("ij,ij->i", tris[:, 0], np.cross(tris[:, 1], tris[:, 2])).sum() / 6.0)


@dataclass(frozen=True)
class Placement:
    """Where the vehicle sits in the CFD frame for coning/feather [rad] about a pivot.

    pivot_r and cm_r are reference-frame points [m]; C_wb is the body -> wind rotation.
    """

    coning: float
    feather: float
    pivot_r: np.ndarray
    cm_r: np.ndarray

    @property
    def C_wb(self) -> np.ndarray:
        return body_to_wind(self.coning, self.feather)

    def to_cfd(self, p_r: np.ndarray) -> np.ndarray:
        """Reference-frame points [m] (..., 3) -> CFD (wind) frame points [m]."""
        return (np.asarray(p_r, float) - self.pivot_r) @ self.C_wb.T

    @property
    def cm_cfd(self) -> np.ndarray:
        """The CM in the CFD frame [m]: the centre of rotation for the reported moments."""
        return self.to_cfd(self.cm_r)


def placement(v: Vehicle, coning: float, feather: float, pivot_r=None) -> Placement:
    """The placement of vehicle v; pivot_r None = spin about the CM (free-flight hover)."""
    cm = mass_properties(v).cm
    pivot = cm if pivot_r is None else np.asarray(pivot_r, float)
    return Placement(coning, feather, pivot, cm)


def vehicle_surfaces(v: Vehicle, pl: Placement, n_chord: int = 24, n_seg: int = 48,
                     with_disc: bool = True, wing_mode: str = "plate") -> dict[str, np.ndarray]:
    """Named surfaces {"wing": tris, "disc": tris} in the CFD frame [m].

    wing_mode "plate": the open camber surface (meshed as a zero-thickness baffle);
    "solid": the closed lofted wing with its section thickness.
    """
    wing = wing_camber_triangles(v.wing, n_chord) if wing_mode == "plate" else wing_triangles(v.wing, n_chord)
    out = {"wing": pl.to_cfd(wing)}
    if with_disc and v.disc is not None:
        out["disc"] = pl.to_cfd(disc_triangles(v.disc, n_seg))
    return out


def trailing_edge(wing) -> np.ndarray:
    """The trailing edge of every station, (n, 3) [m], reference frame (as _station_loop places it)."""
    out = []
    for i in range(len(wing.y)):
        te = np.array([0.75 * wing.chord[i], 0.0, 0.0]) @ rot_y(wing.twist[i]).T
        out.append(te + np.array([wing.x_quarter_chord[i], wing.y[i], wing.z_quarter_chord[i]]))
    return np.array(out)


def rotor_near_wake_triangles(wing, pl: Placement, length: float, half_thickness: float, pad: float,
                              n_arc: int = 12, n_span: int = 48) -> np.ndarray:
    """Closed volume (N, 3, 3) [m], CFD frame, of the rotating wing's near wake: its trailing edge
    swept back along its circle about the spin axis (z; the vehicle turns with +Omega, so the wake
    trails at decreasing azimuth) from `pad` ahead of it to `length` behind (at most a quarter
    turn at the root), half_thickness above and below, the span's ends extended by pad.

    Only the stations outboard of the one nearest the axis, where the radius grows along the span,
    are swept: there the volume cannot fold over itself (snappyHexMesh's inside test needs that);
    the wing inboard of them turns slowly and keeps the band (mesh3d.wing_bands) only."""
    te = pl.to_cfd(trailing_edge(wing))
    # n_span points along the straight edges between the stations: a sheet ruled between a few
    # stations' arcs would cut inside the swept circles
    u = np.linspace(0.0, len(te) - 1.0, n_span)
    te = np.stack([np.interp(u, np.arange(len(te)), te[:, k]) for k in range(3)], axis=1)
    r = np.hypot(te[:, 0], te[:, 1])
    keep = [int(np.argmin(r))]
    for i in range(keep[0] + 1, len(r)):
        if r[i] > r[keep[-1]] + 1e-9:
            keep.append(i)
    if len(keep) < 2:
        raise ValueError("the wing has no stretch whose distance from the spin axis grows along the span")
    te, r = te[keep], r[keep]
    phi, z = np.arctan2(te[:, 1], te[:, 0]), te[:, 2]
    r = np.concatenate([[max(r[0] - pad, 0.25 * r[0])], r, [r[-1] + pad]])
    phi, z = np.concatenate([[phi[0]], phi, [phi[-1]]]), np.concatenate([[z[0]], z, [z[-1]]])
    s = np.linspace(-pad, length, n_arc)
    ang = phi[:, None] - np.clip(s[None, :] / r[:, None], -0.5 * np.pi, 0.5 * np.pi)
    p = np.empty((len(r), n_arc, 2, 3))
    for k, dz in enumerate((-half_thickness, half_thickness)):
        p[:, :, k, 0], p[:, :, k, 1] = r[:, None] * np.cos(ang), r[:, None] * np.sin(ang)
        p[:, :, k, 2] = z[:, None] + dz
    return block_triangles(p)


def write_stl(path: Path, name: str, tris: np.ndarray) -> None:
    """ASCII STL with one solid called `name` (its patch name in snappyHexMesh)."""
    lines = [f"solid {name}"]
    for t in tris:
        nrm = np.cross(t[1] - t[0], t[2] - t[0])
        nrm = nrm / (np.linalg.norm(nrm) or 1.0)
        lines.append(f"  facet normal {nrm[0]:.6e} {nrm[1]:.6e} {nrm[2]:.6e}\n    outer loop")
        lines += [f"      vertex {p[0]:.8e} {p[1]:.8e} {p[2]:.8e}" for p in t]
        lines.append("    endloop\n  endfacet")
    lines.append(f"endsolid {name}\n")
    Path(path).write_text("\n".join(lines))


def bounding_radius(surfaces: dict[str, np.ndarray]) -> float:
    """Largest distance [m] of any surface vertex from the CFD z axis (the swept radius)."""
    pts = np.concatenate([s.reshape(-1, 3) for s in surfaces.values()])
    return float(np.max(np.hypot(pts[:, 0], pts[:, 1])))

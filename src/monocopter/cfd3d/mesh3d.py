"""Mesh dictionaries of the 3-D case: a blockMesh O-grid cylinder along z (the spin axis)
and snappyHexMesh refinement at the wing, its tip and the near wake.

All lengths are in the CFD (wind) frame [m], scaled by the wing span b:
radius 5 b (seed Sec. II.A), 6 b below the vehicle (the hover wake goes down),
4 b above.  The O-grid has a square core of half-side `core_half` b and four
curved outer blocks; cells grow geometrically away from the core and away from
z = 0.

Two kinds of level.  `tiny` (the smoke test) and the legacy `coarse`, `medium`,
`fine` (what the shipped tables ran) mesh the wing as a zero-thickness plate
with no wall layers, and their cell sizes do not follow one ratio.  The family
`fam1`, `fam2`, `fam3` meshes the closed wing with its section thickness and
wall layers on the wing and disc, and every length of its spec (background
cells in each direction, hence the refinement regions' and surfaces' cells,
and the layers, whose thicknesses are relative to the local cell) shrinks by
the one ratio FAMILY_RATIO from a level to the next: the ladder that a grid
convergence index needs.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class MeshLevel:
    name: str
    n_core: int          # cells along each side of the square core
    n_radial: int        # cells from the core to the cylinder wall
    n_down: int          # cells below z = 0
    n_up: int            # cells above z = 0
    wing_level: tuple[int, int]   # snappy (min, max) refinement at the wing surface
    disc_level: tuple[int, int]
    tip_level: int       # refinement in a ring around the tip path (tip vortex)
    wake_level: int      # refinement in the cylinder swept by the vehicle and its near wake
    wing_mode: str = "plate"   # plate (zero-thickness baffle) | solid (closed wing with thickness)
    n_layers: int = 0          # wall-layer cells on the wing and disc (0: none)
    # A band of the wing's own cell size about the wing, band_chords chords thick (and one level
    # coarser out to three times that), and a box of them behind the trailing edge near_wake_chords
    # long: snappyHexMesh otherwise keeps only about two cells per level about a surface, and the
    # boundary layer's edge, the trailing-edge shear layer and the near wake fall in coarser cells
    # (docs/cfd3d.md, the infinite wing).  0: none.  The translating wing's near wake is a box
    # (translating.near_wake_box); the rotating case's follows the trailing edge's circle
    # (geometry.rotor_near_wake_triangles).
    band_chords: float = 0.0
    near_wake_chords: float = 0.0

    @property
    def counts(self) -> tuple[int, int, int, int]:
        """Background cell counts (core side, radial, below, above)."""
        return (self.n_core, self.n_radial, self.n_down, self.n_up)


# Wall layers, sizes relative to the local cell (so they scale with it): the final
# (outermost) layer 0.4 cell, growth 1.2 towards it; a layer is dropped where it would be
# thinner than 0.1 cell.
LAYER_EXPANSION = 1.2
LAYER_FINAL = 0.4
LAYER_MIN = 0.1

FAMILY_RATIO = 1.5
# The family's coarsest level: (core side, radial, below, above) background cells; the refinement
# levels and layers are the same on every level, so every cell size scales with the background.
FAMILY_BASE = (8, 4, 8, 4)
FAMILY_SURFACE = dict(wing_level=(5, 5), disc_level=(5, 5), tip_level=3, wake_level=2,
                      wing_mode="solid", n_layers=3)
FAMILY = ("fam1", "fam2", "fam3")
# The banded family: the same background, but the wing one level finer, with a band of its cells
# 0.1 chord thick about it and a near wake of them one chord long: the cells that brought the
# infinite wing's section to the 2-D table (+5 %, against +141 % on fam1; docs/cfd3d.md).
BAND_FAMILY = ("fam1-band", "fam2-band", "fam3-band")
BAND_SURFACE = dict(FAMILY_SURFACE, wing_level=(6, 6), band_chords=0.1, near_wake_chords=1.0)


def family_level(k: int, banded: bool = False) -> MeshLevel:
    """Level k (0 = coarsest) of the family (or of the banded family): background counts
    FAMILY_BASE x FAMILY_RATIO^k."""
    counts = []
    for n in FAMILY_BASE:
        x = n * FAMILY_RATIO ** k
        if abs(x - round(x)) > 1e-9:
            raise ValueError(f"family level {k}: {n} x {FAMILY_RATIO}^{k} = {x:g} cells is not a whole number")
        counts.append(int(round(x)))
    if banded:
        return MeshLevel(BAND_FAMILY[k], *counts, **BAND_SURFACE)
    return MeshLevel(FAMILY[k], *counts, **FAMILY_SURFACE)


LEVELS = {
    "tiny":   MeshLevel("tiny", 6, 4, 4, 3, (2, 2), (2, 2), 2, 1),
    "coarse": MeshLevel("coarse", 10, 6, 7, 5, (3, 3), (3, 3), 3, 2),
    "medium": MeshLevel("medium", 12, 7, 9, 6, (4, 4), (3, 3), 3, 2),
    "fine":   MeshLevel("fine", 20, 12, 14, 10, (5, 5), (4, 5), 5, 3),
    **{name: family_level(k) for k, name in enumerate(FAMILY)},
    **{name: family_level(k, banded=True) for k, name in enumerate(BAND_FAMILY)},
}


def wing_bands(lev: MeshLevel, chord: float) -> dict:
    """snappy_dict's distance bands about the wing (MeshLevel.band_chords of `chord` [m]: the
    wing's cells, then one level coarser out to three times that), {} when the level has none."""
    if lev.band_chords <= 0:
        return {}
    top = lev.wing_level[1]
    return {"wing": [(lev.band_chords * chord, top), (3 * lev.band_chords * chord, top - 1)]}


def wing_cell_size(lev: MeshLevel, dom: "Domain") -> float:
    """[m] the cell size at the wing surface: core cell / 2^(max wing level)."""
    return 2 * dom.core_half / lev.n_core / 2 ** lev.wing_level[1]


@dataclass(frozen=True)
class Domain:
    radius: float      # [m] cylinder radius
    z_down: float      # [m] distance of the bottom end below the vehicle
    z_up: float        # [m] distance of the top end above it
    core_half: float   # [m] half-side of the O-grid's square core

    @classmethod
    def for_span(cls, span: float, radius_spans: float = 5.0, down_spans: float = 6.0,
                 up_spans: float = 4.0, core_spans: float = 1.25) -> "Domain":
        return cls(radius_spans * span, down_spans * span, up_spans * span, core_spans * span)


def geometric_ratio(length: float, n: int, first: float) -> float:
    """blockMesh expansion ratio (last/first cell) of n cells over length whose first cell is `first`."""
    if n <= 1 or abs(length / n - first) < 1e-12 * length:
        return 1.0
    lo, hi = (1e-6, 1.0) if first > length / n else (1.0, 1e3)
    for _ in range(200):  # bisection on the growth factor q: first (q^n - 1)/(q - 1) = length
        q = 0.5 * (lo + hi)
        total = first * n if abs(q - 1) < 1e-12 else first * (q**n - 1) / (q - 1)
        lo, hi = (q, hi) if total < length else (lo, q)
    return float(q ** (n - 1))


def block_mesh_dict(dom: Domain, lev: MeshLevel) -> str:
    """blockMeshDict text: O-grid cylinder, patches side, bottom, top."""
    a, R = dom.core_half, dom.radius
    h = 2 * a / lev.n_core                       # core cell size, matched at the core's edges
    c = 1 / np.sqrt(2)
    zs = (-dom.z_down, 0.0, dom.z_up)
    sq = [(-a, -a), (a, -a), (a, a), (-a, a)]
    ring = [(-R * c, -R * c), (R * c, -R * c), (R * c, R * c), (-R * c, R * c)]
    verts = []
    for z in zs:  # index: 8*level + (0..3 core, 4..7 ring)
        verts += [(x, y, z) for x, y in sq] + [(x, y, z) for x, y in ring]
    r_ratio = 1.0 / geometric_ratio(R - a * np.sqrt(2), lev.n_radial, h)  # first cell at the wall
    zd_ratio = 1.0 / geometric_ratio(dom.z_down, lev.n_down, h)
    zu_ratio = geometric_ratio(dom.z_up, lev.n_up, h)
    blocks = []
    for layer, (nz, g) in enumerate(((lev.n_down, zd_ratio), (lev.n_up, zu_ratio))):
        b, t = 8 * layer, 8 * (layer + 1)
        core = [b + 0, b + 1, b + 2, b + 3, t + 0, t + 1, t + 2, t + 3]
        blocks.append(f"    hex ({' '.join(map(str, core))}) ({lev.n_core} {lev.n_core} {nz}) simpleGrading (1 1 {g:.6g})")
        for k in range(4):
            k1 = (k + 1) % 4
            hx = [b + 4 + k, b + 4 + k1, b + k1, b + k, t + 4 + k, t + 4 + k1, t + k1, t + k]
            blocks.append(f"    hex ({' '.join(map(str, hx))}) ({lev.n_core} {lev.n_radial} {nz}) "
                          f"simpleGrading (1 {r_ratio:.6g} {g:.6g})")
    edges = []
    mids = [(0.0, -R), (R, 0.0), (0.0, R), (-R, 0.0)]
    for lvl, z in enumerate(zs):
        for k in range(4):
            k1 = (k + 1) % 4
            mx, my = mids[k]
            edges.append(f"    arc {8 * lvl + 4 + k} {8 * lvl + 4 + k1} ({mx:.8g} {my:.8g} {z:.8g})")
    side, bottom, top = [], [], []
    for layer in range(2):
        b, t = 8 * layer, 8 * (layer + 1)
        for k in range(4):
            k1 = (k + 1) % 4
            side.append(f"            ({b + 4 + k} {b + 4 + k1} {t + 4 + k1} {t + 4 + k})")
    for lvl, lst in ((0, bottom), (2, top)):
        o = 8 * lvl
        quads = [(0, 3, 2, 1)] + [(4 + k, k, (k + 1) % 4, 4 + (k + 1) % 4) for k in range(4)]
        for q in quads:
            q = q if lvl == 0 else q[::-1]
            lst.append("            (" + " ".join(str(o + i) for i in q) + ")")
    vtxt = "\n".join(f"    ({x:.8g} {y:.8g} {z:.8g})" for x, y, z in verts)
    return f"""FoamFile {{ version 2.0; format ascii; class dictionary; object blockMeshDict; }}
convertToMeters 1;
vertices
(
{vtxt}
);
blocks
(
{chr(10).join(blocks)}
);
edges
(
{chr(10).join(edges)}
);
boundary
(
    side   {{ type patch; faces ( {chr(10).join(side)} ); }}
    bottom {{ type patch; faces ( {chr(10).join(bottom)} ); }}
    top    {{ type patch; faces ( {chr(10).join(top)} ); }}
);
"""


def rotor_regions(lev: MeshLevel, swept_radius: float, span: float) -> list[tuple[str, str, int]]:
    """Refinement regions of the rotating case: the cylinder swept by the vehicle from 0.1 b above
    to 0.5 b below it (the near wake) and a ring around the tip path (the tip vortex; the caller
    writes constant/triSurface/tipRing.stl, tip_ring_triangles)."""
    r = swept_radius
    return [("wake", f"type searchableCylinder; point1 (0 0 {-0.5 * span:.6g}); point2 (0 0 {0.1 * span:.6g}); "
             f"radius {1.1 * r:.6g};", lev.wake_level),
            ("tipRing", 'type triSurfaceMesh; file "tipRing.stl";', lev.tip_level)]


def snappy_dict(lev: MeshLevel, surfaces: dict[str, str], regions: list[tuple[str, str, int]],
                location: tuple[float, float, float], bands: dict[str, list[tuple[float, int]]] | None = None) -> str:
    """snappyHexMeshDict text.  surfaces: {patch name: STL file name in constant/triSurface};
    regions: [(name, geometry entry, level)] refined inside; bands: {surface name: [(distance [m],
    level), ...]} refined by distance from that surface (nearest first).

    With wing_mode plate the wing (an open camber surface) becomes a two-sided
    baffle (patches wing and wing_slave); with solid it is a closed surface like
    the others.  n_layers > 0 adds that many wall layers on every surface.
    """
    geo, ref = [], []
    for name, stl in surfaces.items():
        geo.append(f"    {name} {{ type triSurfaceMesh; file \"{stl}\"; }}")
        if name == "wing" and lev.wing_mode == "plate":
            lo, hi = lev.wing_level
            ref.append(f"        wing {{ level ({lo} {hi}); faceZone wing; faceType baffle; "
                       f"patchInfo {{ type wall; }} }}")
        else:
            lo, hi = lev.wing_level if name == "wing" else lev.disc_level
            ref.append(f"        {name} {{ level ({lo} {hi}); patchInfo {{ type wall; }} }}")
    geo += [f"    {name} {{ {entry} }}" for name, entry, _ in regions]
    region_text = "\n".join(f"        {name} {{ mode inside; levels ((1e15 {level})); }}" for name, _, level in regions)
    for name, levels in (bands or {}).items():
        if name not in surfaces:
            raise ValueError(f"distance band about '{name}': not a surface of the mesh ({', '.join(surfaces)})")
        pairs = " ".join(f"({d:.6g} {int(k)})" for d, k in levels)
        region_text = f"        {name} {{ mode distance; levels ({pairs}); }}\n" + region_text
    x, y, z = location
    layers = " ".join(f"{name} {{ nSurfaceLayers {lev.n_layers}; }}" for name in surfaces) if lev.n_layers else ""
    return f"""FoamFile {{ version 2.0; format ascii; class dictionary; object snappyHexMeshDict; }}
castellatedMesh true;
snap            true;
addLayers       {"true" if lev.n_layers else "false"};
geometry
{{
{chr(10).join(geo)}
}}
castellatedMeshControls
{{
    maxLocalCells 2000000;
    maxGlobalCells 8000000;
    minRefinementCells 0;
    maxLoadUnbalance 0.10;
    nCellsBetweenLevels 2;
    features ();
    refinementSurfaces
    {{
{chr(10).join(ref)}
    }}
    resolveFeatureAngle 30;
    refinementRegions
    {{
{region_text}
    }}
    locationInMesh ({x:.6g} {y:.6g} {z:.6g});
    allowFreeStandingZoneFaces true;
}}
snapControls
{{
    nSmoothPatch 3;
    tolerance 2.0;
    nSolveIter 30;
    nRelaxIter 5;
    nFeatureSnapIter 10;
    implicitFeatureSnap true;
    explicitFeatureSnap false;
    multiRegionFeatureSnap false;
}}
addLayersControls
{{
    relativeSizes true; layers {{ {layers} }}; expansionRatio {LAYER_EXPANSION}; finalLayerThickness {LAYER_FINAL};
    minThickness {LAYER_MIN}; nGrow 0; featureAngle 130; nRelaxIter 3; nSmoothSurfaceNormals 1; nSmoothNormals 3;
    nSmoothThickness 10; maxFaceThicknessRatio 0.5; maxThicknessToMedialRatio 0.3;
    minMedialAxisAngle 90; nBufferCellsNoExtrude 0; nLayerIter 50;
}}
meshQualityControls
{{
    #include "meshQualityDict"
}}
mergeTolerance 1e-6;
"""


def tip_ring_triangles(ring_radius: float, tube_radius: float, z0: float,
                       n_around: int = 48, n_tube: int = 12) -> np.ndarray:
    """Closed torus (N, 3, 3) [m] about the z axis: the refinement region of the tip vortex."""
    u = np.linspace(0, 2 * np.pi, n_around, endpoint=False)
    w = np.linspace(0, 2 * np.pi, n_tube, endpoint=False)
    U, W = np.meshgrid(u, w, indexing="ij")
    rr = ring_radius + tube_radius * np.cos(W)
    P = np.stack([rr * np.cos(U), rr * np.sin(U), z0 + tube_radius * np.sin(W)], axis=-1)
    tris = []
    for i in range(n_around):
        i1 = (i + 1) % n_around
        for j in range(n_tube):
            j1 = (j + 1) % n_tube
            tris.append([P[i, j], P[i1, j], P[i1, j1]])
            tris.append([P[i, j], P[i1, j1], P[i, j1]])
    return np.array(tris)

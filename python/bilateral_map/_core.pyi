"""Type stubs for bilateral_map._core (the pybind11 module built from bilateral_map.hpp)."""

from typing import Any, Callable, Dict, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str

Progress = Optional[Callable[[int, int], Optional[bool]]]
"""Called with (done, total) from the calling thread; returning False cancels (RuntimeError)."""

class MapOptions:
    """Map options. The defaults are the paper's layout; sides=2 needs region='path'."""

    bins: int
    """Bins along the path: intervals of d_p over [0, delta]."""
    theta: float
    """Path region width, relative to delta."""
    region: str
    """'path' or 'fuzzy'."""
    tau: float
    """Fuzzy region threshold, relative to delta."""
    sides: int
    """1, or 2: left and right of the directed path p -> q."""
    across: int
    """Bins of distance to the path (fuzzy region: of the excess)."""
    def __init__(
        self, bins: int = 20, theta: float = 0.3, region: str = "path", tau: float = 0.3, sides: int = 1, across: int = 1
    ) -> None: ...
    @staticmethod
    def paper() -> MapOptions:
        """The paper's layout (the defaults): 20 bins, theta 0.3."""
    @staticmethod
    def oriented() -> MapOptions:
        """20 along x 2 sides x 2 across, theta 0.5: tells left from right."""
    def size(self) -> int:
        """Values per map: bins x sides x across."""

class Mesh:
    """A triangle mesh built once from NumPy arrays, then shared by every query.

    vertices: (n, 3) float32 or float64 (rows may be strided: read in place).
    faces: (m, 3) of any integer type, 0-based.
    non_manifold: 'reject' (an error naming the edge) or 'drop_faces'.
    orientation: 'outward' (components turned to face out) or 'consistent'.
    graph: 'edges', 'unfolded' or 'strips' (distances with unfolded arcs; strip_depth 2..8).
    """

    def __init__(
        self,
        vertices: npt.ArrayLike,
        faces: npt.ArrayLike,
        non_manifold: str = "reject",
        weld: bool = False,
        weld_distance: float = 0.0,
        orientation: str = "outward",
        graph: str = "edges",
        strip_depth: int = 3,
    ) -> None: ...
    @property
    def vertex_count(self) -> int: ...
    @property
    def face_count(self) -> int: ...
    @property
    def edge_count(self) -> int: ...
    @property
    def component_count(self) -> int: ...
    @property
    def total_area(self) -> float: ...
    @property
    def report(self) -> dict:
        """What the build changed or found (counts of the caller's elements)."""
    @property
    def faces(self) -> npt.NDArray[np.uint32]:
        """The kept faces, oriented, as (face_count, 3) vertex ids."""
    @property
    def face_areas(self) -> npt.NDArray[np.float64]:
        """Area of each kept face."""
    def input_face(self, face: int) -> int:
        """The caller's index of a kept face."""

class Fields:
    """Distance fields of feature points."""

    @property
    def sources(self) -> npt.NDArray[np.uint32]: ...
    @property
    def distances(self) -> npt.NDArray[np.float64]:
        """(k, vertex_count) view; inf where unreachable."""
    def __len__(self) -> int: ...
    def path(self, i: int, target: int) -> npt.NDArray[np.uint32]:
        """The shortest path from source i to target, source first (empty if unreachable)."""

class MapSet:
    """A set of descriptors."""

    @property
    def values(self) -> npt.NDArray[np.float64]:
        """(count, size) view; defined maps sum to 1, undefined ones are zero."""
    @property
    def points(self) -> npt.NDArray[np.uint32]: ...
    @property
    def states(self) -> list[str]:
        """'defined', 'same_point', 'unreachable' or 'empty_region' per descriptor."""
    @property
    def defined(self) -> npt.NDArray[np.bool_]: ...
    @property
    def pairs(self) -> npt.NDArray[np.int64]:
        """(count, 2) feature indices (i, j) of each map (pairwise sets)."""
    pairwise: bool
    size: int
    sides: int
    across: int
    def __len__(self) -> int: ...

def geodesic_distances(mesh: Mesh, sources: Sequence[int], bound: float = ...) -> npt.NDArray[np.float64]:
    """Distances from the nearest source to every vertex (inf: unreachable or beyond the bound)."""

def shortest_path(mesh: Mesh, source: int, target: int) -> npt.NDArray[np.uint32]:
    """Vertex ids from source to target (empty if unreachable)."""

def farthest_point_fields(mesh: Mesh, count: int, seed: int = -1, threads: int = 1, progress: Progress = None) -> Fields:
    """Geodesic farthest-point sampling; the fields it computes are kept."""

def geodesic_fields(mesh: Mesh, points: Sequence[int], threads: int = 1, progress: Progress = None) -> Fields:
    """The distance fields of your own points."""

def pair_map(mesh: Mesh, p: int, q: int, options: MapOptions = ...) -> Tuple[npt.NDArray[np.float64], str]:
    """The map of the ordered pair (p, q): (values, state)."""

def pair_region(mesh: Mesh, p: int, q: int, options: MapOptions = ...) -> dict:
    """The region of (p, q): {'faces', 'bins', 'path', 'delta', 'state'}."""

def bilateral_maps(
    mesh: Mesh,
    fields: Fields,
    options: MapOptions = ...,
    threads: int = 1,
    progress: Progress = None,
    face_property: Optional[npt.ArrayLike] = None,
) -> MapSet:
    """All n(n-1) maps of the fields' sources, row by row; face_property (one value per input face) replaces area."""

def geodesic_maps(mesh: Mesh, fields: Fields, scale: float = 0.6, bins: int = 20, radius_reference: float = 0.0) -> MapSet:
    """The paper's single-point baseline: bins of d_p out to scale x the largest distance."""

def vote_correspondence(a: MapSet, b: MapSet, threads: int = 1) -> npt.NDArray[np.int64]:
    """Matches by voting (paper 4.1), best first: (k, 3) array of a, b, votes."""

def dense_correspondence(
    a: Mesh,
    b: Mesh,
    matches: npt.ArrayLike,
    mirror: bool = False,
    nearest: int = 10,
    rounds: int = 3,
    surface_points: bool = False,
    search: str = "local",
    threads: int = 1,
) -> Dict[str, Any]:
    """Every vertex of A mapped onto B: image (-1 unmatched), confidence, face, barycentric, landmarks, scale, rounds, offered, agreed, turned_over, low_confidence."""

def consistent_correspondence(
    a: MapSet,
    fields_a: Fields,
    b: MapSet,
    fields_b: Fields,
    candidates: int = 2,
    alpha: float = 0.0,
    rounds: int = 5,
    neighbours: int = 20,
    threads: int = 1,
) -> Tuple[npt.NDArray[np.int64], npt.NDArray[np.float64]]:
    """Matches that fit together (eq. 2-3), best first: ((k, 2) array of a, b; scores in [0, 1])."""

def nearest_correspondence(a: MapSet, b: MapSet) -> Tuple[npt.NDArray[np.int64], npt.NDArray[np.float64]]:
    """The single-point baseline: ((k, 2) array of a, b; distances), nearest first."""

def match(
    a: Mesh,
    b: Mesh,
    samples: int = 50,
    alike: bool = True,
    max_samples: int = 160,
    oriented: bool = True,
    dense: bool = True,
    refine: bool = True,
    candidates: int = 2,
    rival: bool = True,
    regional_rival: bool = True,
    rival_each_candidate: bool = True,
    polish: bool = True,
    spectral_flips: bool = True,
    surface_points: bool = False,
    threads: int = 1,
    progress: Progress = None,
) -> Dict[str, Any]:
    """Two meshes to their correspondence A -> B in one call: matches ((k, 2) of a, b, best first), scores, dense (as dense_correspondence's dict, refined as a whole unless refine=False; or None), refined, samples and samples_b (on A and B: `samples` on the smaller shape, the larger at its spacing unless alike=False), sides, signature_distance and curvature_distance (of the map kept: one of `candidates` sample counts, chosen by the second, or with rival=True a candidate's rival; each candidate's unless rival_each_candidate=False, then the best one's; a whole pair's map refined once more without the reach bound unless polish=False), rival and regional_rival (the kept map is a rival's, and a regional rival's), spectral_flip (B's eigenfunction whose sign the kept map's flip turned, 0: none, unless spectral_flips=False), coverage, low_confidence."""

def retrieval_signature(mesh: Mesh, points: int = 20, options: MapOptions = ..., threads: int = 1) -> MapSet:
    """The maps of `points` farthest-point samples (paper 4.2)."""

def set_distance(a: MapSet, b: MapSet) -> float:
    """Eq. (5): nearest-map distances summed both ways (inf if a side has no defined map)."""

def partial_distance(query: MapSet, shape: MapSet) -> float:
    """The directed half of eq. (5), for partial queries: the mean over the query's maps of the
    distance to the shape's nearest map (inf if a side has no defined map)."""

def rank_collection(
    query: MapSet,
    collection: Sequence[MapSet],
    ranking: str = "set_distance",
    neighbours: int = 10,
    threads: int = 1,
) -> Tuple[npt.NDArray[np.int64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The collection by increasing score against the query: (indices, scores, distances).
    ranking: 'set_distance' (eq. 5), 'local_scaling' or 'csls' (hub-aware), 'partial'
    (partial_distance, for queries that are parts of shapes)."""

class Collection:
    """Signatures held once, with each member's r_k, to rank queries against. Its recipe is its
    first member's; a collection file (bilateral_retrieve --save or --assemble) loads with
    Collection.load. shortlist > 0 compares exactly only the shortlist's members."""

    def __init__(self, ranking: str = "local_scaling", neighbours: int = 10, shortlist: int = 0) -> None: ...
    def add(self, signature: MapSet, name: str, threads: int = 1) -> None: ...
    def rank(
        self, query: MapSet, threads: int = 1, exclude: int = -1
    ) -> Tuple[npt.NDArray[np.int64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def __len__(self) -> int: ...
    def name(self, i: int) -> str: ...
    def radius(self, i: int) -> float: ...
    def signature(self, i: int) -> MapSet: ...
    @property
    def ranking(self) -> str: ...
    def save(self) -> bytes: ...
    @staticmethod
    def load(data: bytes) -> "Collection": ...

def save_signature(signature: MapSet, name: str = "") -> bytes:
    """The bytes of a signature file (.bms) holding the signature and its shape's name."""

def load_signature(data: bytes) -> Tuple[MapSet, str]:
    """(signature, name) from the bytes of a signature file."""

"""Bilateral maps for partial shape matching, from the bilateral_map C++ header.

van Kaick, Zhang, Hamarneh: "Bilateral Maps for Partial Matching", Computer Graphics Forum
2013. Meshes, fields and maps are NumPy arrays in and out; every call that computes releases
the GIL. Errors raise ValueError with the library's message (RuntimeError when a progress
callback cancels).

    import numpy as np, bilateral_map as bm
    c = bm.match(bm.Mesh(va, fa), bm.Mesh(vb, fb))      # c["matches"], c["dense"]["image"]
    # or step by step:
    mesh = bm.Mesh(vertices, faces)                     # (n, 3) float, (m, 3) int
    fields = bm.farthest_point_fields(mesh, 50)
    maps = bm.bilateral_maps(mesh, fields, bm.MapOptions.oriented())
    matches = bm.vote_correspondence(maps_a, maps_b)    # (k, 3): a, b, votes
    dense = bm.dense_correspondence(mesh_a, mesh_b, matches)  # dense["image"]: B vertex per A vertex
"""

from ._core import (
    Collection,
    MapOptions,
    Fields,
    MapSet,
    Mesh,
    __version__,
    pair_map,
    bilateral_maps,
    pair_region,
    farthest_point_fields,
    geodesic_distances,
    geodesic_fields,
    geodesic_maps,
    load_signature,
    match,
    consistent_correspondence,
    dense_correspondence,
    nearest_correspondence,
    partial_distance,
    rank_collection,
    retrieval_signature,
    save_signature,
    set_distance,
    shortest_path,
    vote_correspondence,
)

__all__ = [
    "Collection",
    "MapOptions",
    "Fields",
    "MapSet",
    "Mesh",
    "__version__",
    "pair_map",
    "bilateral_maps",
    "pair_region",
    "farthest_point_fields",
    "geodesic_distances",
    "geodesic_fields",
    "geodesic_maps",
    "load_signature",
    "match",
    "consistent_correspondence",
    "dense_correspondence",
    "nearest_correspondence",
    "partial_distance",
    "rank_collection",
    "retrieval_signature",
    "save_signature",
    "set_distance",
    "shortest_path",
    "vote_correspondence",
]

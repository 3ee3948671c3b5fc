"""The Python module against the C++ tools and the header's contract.

Run from the repository root with the module installed (README, Python): python -m pytest.
The comparison with the C++ tool finds it through BILATERAL_MAP_TOOLS (a build's tools/
folder) or under build*/tools/; without one it is skipped.
"""

import glob
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import bilateral_map as bm

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def icosphere(levels=3):
    """An icosahedron subdivided `levels` times, on the unit sphere (faces outward)."""
    t = (1 + 5**0.5) / 2
    v = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
         [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    f = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
         [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    for _ in range(levels):
        middle = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in middle:
                v.append([(v[a][k] + v[b][k]) / 2 for k in range(3)])
                middle[key] = len(v) - 1
            return middle[key]

        f = [g for a, b, c in f for g in ([a, mid(a, b), mid(c, a)], [b, mid(b, c), mid(a, b)], [c, mid(c, a), mid(b, c)],
                                           [mid(a, b), mid(b, c), mid(c, a)])]
    v = np.array(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=1, keepdims=True), np.array(f, dtype=np.int64)


def blob(levels=3):
    """A lumpy, asymmetric closed surface: maps differ from pair to pair."""
    v, f = icosphere(levels)
    r = 1 + 0.35 * np.sin(3 * v[:, 0]) * np.cos(2 * v[:, 1]) + 0.25 * v[:, 2] ** 3
    return v * (r[:, None] * np.array([1.6, 1.0, 0.8])), f


def tool(name):
    folders = [os.environ.get("BILATERAL_MAP_TOOLS", "")] + sorted(glob.glob(os.path.join(ROOT, "build*", "tools")))
    for folder in folders:
        path = os.path.join(folder, name)
        if folder and os.access(path, os.X_OK):
            return path
    pytest.skip(f"{name} not found: build the tools or set BILATERAL_MAP_TOOLS")


def write_off(path, v, f):
    with open(path, "w") as out:
        out.write(f"OFF\n{len(v)} {len(f)} 0\n")
        for p in v:
            out.write(f"{p[0]:.17g} {p[1]:.17g} {p[2]:.17g}\n")
        for t in f:
            out.write(f"3 {t[0]} {t[1]} {t[2]}\n")


@pytest.mark.parametrize("options", [bm.MapOptions.paper(), bm.MapOptions.oriented()], ids=["paper", "oriented"])
def test_maps_equal_the_cpp_tool_bit_for_bit(tmp_path, options):
    v, f = blob(3)
    write_off(tmp_path / "blob.off", v, f)
    points = [0, 17, 250, 333, 600]
    command = [tool("bilateral_descriptors"), str(tmp_path / "blob.off"), "--points", ",".join(map(str, points)), "--exact",
               "--sides", str(options.sides), "--across", str(options.across), "--theta", repr(options.theta)]
    lines = subprocess.run(command, check=True, capture_output=True, text=True).stdout.splitlines()
    mesh = bm.Mesh(v, f)
    maps = bm.bilateral_maps(mesh, bm.geodesic_fields(mesh, points), options)
    assert len(lines) == len(maps) == 20
    for line, values, (i, j) in zip(lines, maps.values, maps.pairs):
        words = line.split()
        assert [int(words[0]), int(words[1])] == [points[i], points[j]]
        assert np.array_equal(np.array([float(x) for x in words[2:]]), values)


def test_float32_and_float64_vertices_and_any_integer_faces():
    v, f = blob(2)
    rounded = bm.Mesh(v.astype(np.float32).astype(np.float64), f)
    reference = bm.bilateral_maps(rounded, bm.geodesic_fields(rounded, [0, 9, 40])).values
    for dtype in (np.int32, np.int64, np.uint16, np.uint32, np.uint64):
        mesh = bm.Mesh(v.astype(np.float32), f.astype(dtype))
        assert mesh.vertex_count == len(v) and mesh.face_count == len(f)
        maps = bm.bilateral_maps(mesh, bm.geodesic_fields(mesh, [0, 9, 40]))
        assert np.array_equal(maps.values, reference)


def test_strided_and_non_contiguous_arrays_are_read_right():
    v, f = blob(2)
    expected = bm.geodesic_distances(bm.Mesh(v, f), [3])
    wide = np.zeros((len(v), 5))
    wide[:, 1:4] = v  # rows strided by 40 bytes: read in place
    assert np.array_equal(bm.geodesic_distances(bm.Mesh(wide[:, 1:4], f), [3]), expected)
    fortran = np.asfortranarray(v)  # columns contiguous: copied first
    assert np.array_equal(bm.geodesic_distances(bm.Mesh(fortran, np.asfortranarray(f)), [3]), expected)
    assert np.array_equal(bm.geodesic_distances(bm.Mesh(v[::-1][::-1], f[:, [0, 1, 2]]), [3]), expected)


def test_wrong_shapes_and_types_are_refused():
    v, f = icosphere(1)
    with pytest.raises(ValueError, match=r"vertices must have shape \(n, 3\), got \(42, 2\)"):
        bm.Mesh(v[:, :2], f)
    with pytest.raises(ValueError, match=r"faces must have shape \(n, 3\), got \(240,\)"):
        bm.Mesh(v, f.ravel())
    with pytest.raises(ValueError, match="vertices must be float32 or float64, got dtype int64"):
        bm.Mesh(v.astype(np.int64), f)
    with pytest.raises(ValueError, match="faces must be an integer array, got dtype float64"):
        bm.Mesh(v, f.astype(np.float64))
    bad = f.copy()
    bad[3, 1] = -2
    with pytest.raises(ValueError, match="face 3 corner 1 refers to vertex -2, which is negative"):
        bm.Mesh(v, bad)


def test_every_error_path_raises_with_the_headers_message():
    v, f = icosphere(2)
    bad = f.copy()
    bad[5, 2] = len(v)
    with pytest.raises(ValueError, match=f"face 5 corner 2 refers to vertex {len(v)}, but the mesh has {len(v)} vertices"):
        bm.Mesh(v, bad)
    nan = v.copy()
    nan[7, 1] = np.nan
    with pytest.raises(ValueError, match="vertex 7 has a NaN y coordinate"):
        bm.Mesh(nan, f)
    fin = np.array([[0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, -1, 0], [0.5, 0, 1]], dtype=float)
    fin_faces = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    with pytest.raises(ValueError, match=r"edge \(0, 1\) is shared by 3 faces \(0, 1, 2\); at most two are allowed"):
        bm.Mesh(fin, fin_faces)
    assert bm.Mesh(fin, fin_faces, non_manifold="drop_faces").report["non_manifold_faces_dropped"] == 1
    with pytest.raises(ValueError, match="graph must be one of edges, unfolded, strips, got 'curved'"):
        bm.Mesh(v, f, graph="curved")
    with pytest.raises(ValueError, match="strip_depth must be between 2 and 8, got 9"):
        bm.Mesh(v, f, graph="strips", strip_depth=9)
    mesh = bm.Mesh(v, f)
    with pytest.raises(ValueError, match=f"q vertex {len(v)} is out of range: the mesh has {len(v)} vertices"):
        bm.pair_map(mesh, 0, len(v))
    with pytest.raises(ValueError, match="sides must be 1 or 2, got 3"):
        bm.pair_map(mesh, 0, 5, bm.MapOptions(sides=3))
    with pytest.raises(ValueError, match="sides = 2 needs the path region"):
        bm.bilateral_maps(mesh, bm.farthest_point_fields(mesh, 4), bm.MapOptions(sides=2, region="fuzzy"))
    with pytest.raises(ValueError, match="region must be one of path, fuzzy, got 'round'"):
        bm.MapOptions(region="round")
    with pytest.raises(ValueError, match="asked for 0 samples"):
        bm.farthest_point_fields(mesh, 0)
    with pytest.raises(ValueError, match="bilateral maps need at least 2 points, got 1"):
        bm.bilateral_maps(mesh, bm.geodesic_fields(mesh, [3]))
    paper = bm.bilateral_maps(mesh, bm.farthest_point_fields(mesh, 4))
    oriented = bm.bilateral_maps(mesh, bm.farthest_point_fields(mesh, 4), bm.MapOptions.oriented())
    with pytest.raises(ValueError, match=r"the map sets were made differently: layouts 20 x 1 x 1 and 20 x 2 x 2"):
        bm.vote_correspondence(paper, oriented)
    with pytest.raises(ValueError, match="the signatures were made differently: layouts"):
        bm.set_distance(paper, oriented)
    # Fields of another mesh, even one of the same size, are refused by the header.
    moved = bm.Mesh(v * 2.0, f)
    with pytest.raises(ValueError, match="the fields were computed on another mesh"):
        bm.geodesic_maps(moved, bm.farthest_point_fields(mesh, 4), 0.5)
    with pytest.raises(ValueError, match="the fields were computed on another mesh"):
        bm.bilateral_maps(moved, bm.farthest_point_fields(mesh, 4))
    with pytest.raises(ValueError, match="target vertex 99999 is out of range: the fields have"):
        bm.farthest_point_fields(mesh, 4).path(0, 99999)
    with pytest.raises(ValueError, match="voting needs bilateral"):
        bm.vote_correspondence(bm.geodesic_maps(mesh, bm.farthest_point_fields(mesh, 4), 0.5), paper)
    with pytest.raises(ValueError, match="the face property has 3 values, but the mesh was built from"):
        bm.bilateral_maps(mesh, bm.farthest_point_fields(mesh, 4), face_property=np.ones(3))


def test_the_pipeline_end_to_end():
    v, f = blob(3)
    mesh = bm.Mesh(v, f)
    assert mesh.report["components"] == 1 and mesh.report["boundary_edges"] == 0
    fields = bm.farthest_point_fields(mesh, 12)
    assert fields.distances.shape == (12, len(v)) and len(fields) == 12
    assert np.all(fields.distances[np.arange(12), fields.sources] == 0)
    path = fields.path(0, fields.sources[3])
    assert path[0] == fields.sources[0] and path[-1] == fields.sources[3]
    assert np.array_equal(bm.shortest_path(mesh, int(fields.sources[0]), int(fields.sources[3])), path)
    for options in (bm.MapOptions.paper(), bm.MapOptions.oriented(), bm.MapOptions(region="fuzzy", across=3)):
        maps = bm.bilateral_maps(mesh, fields, options, threads=2)
        assert maps.values.shape == (132, options.size()) and maps.pairs.shape == (132, 2)
        assert all(s == "defined" for s in maps.states) and maps.defined.all()
        assert np.allclose(maps.values.sum(axis=1), 1)
        one, state = bm.pair_map(mesh, int(fields.sources[2]), int(fields.sources[5]), options)
        assert state == "defined" and one.shape == (options.size(),)
        region = bm.pair_region(mesh, int(fields.sources[2]), int(fields.sources[5]), options)
        assert region["state"] == "defined" and len(region["faces"]) == len(region["bins"]) > 0
        assert region["bins"].max() < options.size()
        matches = bm.vote_correspondence(maps, maps)
        assert matches.shape[1] == 3 and np.array_equal(matches[:, 0], matches[:, 1])
    oriented = bm.bilateral_maps(mesh, fields, bm.MapOptions.oriented())
    pairs, scores = bm.consistent_correspondence(oriented, fields, oriented, fields, threads=2)
    assert pairs.shape[1] == 2 and len(pairs) == len(scores) >= 6
    assert np.array_equal(pairs[:, 0], pairs[:, 1]) and np.all((scores >= 0) & (scores <= 1))
    assert np.all(np.diff(scores) <= 0)  # best first
    with pytest.raises(ValueError, match="the maps and the fields of A were made on different meshes"):
        bm.consistent_correspondence(oriented, bm.farthest_point_fields(bm.Mesh(v * 2.0, f), 12), oriented, fields)
    with pytest.raises(ValueError, match="candidates must be between 1 and 64, got 0"):
        bm.consistent_correspondence(oriented, fields, oriented, fields, candidates=0)
    dense = bm.dense_correspondence(mesh, mesh, pairs, surface_points=True, threads=2)
    n = len(v)
    assert dense["image"].shape == (n,) and dense["confidence"].shape == (n,)
    assert dense["face"].shape == (n,) and dense["barycentric"].shape == (n, 3)
    matched = dense["image"] >= 0
    assert matched.mean() > 0.9 and np.mean(dense["image"][matched] == np.arange(n)[matched]) > 0.9
    assert np.allclose(dense["barycentric"][matched].sum(axis=1), 1)
    assert not dense["low_confidence"] and dense["agreed"] <= dense["offered"] == len(pairs)
    assert bm.dense_correspondence(mesh, mesh, pairs)["face"].shape == (0,)
    with pytest.raises(ValueError, match="matches must be a"):
        bm.dense_correspondence(mesh, mesh, np.arange(4))
    with pytest.raises(ValueError, match="match 0: B vertex"):
        bm.dense_correspondence(mesh, mesh, [[0, n + 5]])
    with pytest.raises(ValueError, match="search must be"):
        bm.dense_correspondence(mesh, mesh, pairs, search="fast")
    geodesic = bm.geodesic_maps(mesh, fields, 0.6)
    pairs, distances = bm.nearest_correspondence(geodesic, geodesic)
    assert np.array_equal(pairs[:, 0], pairs[:, 1]) and np.all(distances == 0)
    other = bm.Mesh(*icosphere(3))
    signatures = [bm.retrieval_signature(mesh, 8), bm.retrieval_signature(other, 8)]
    assert bm.set_distance(signatures[0], signatures[0]) == 0
    order, score, d = bm.rank_collection(signatures[0], signatures)
    assert list(order) == [0, 1] and d[0] == 0 < d[1] and np.array_equal(score, d)
    order, score, d = bm.rank_collection(signatures[0], signatures, ranking="local_scaling")
    assert list(order) == [0, 1] and score[0] == 0 < score[1]
    with pytest.raises(ValueError, match="ranking must be"):
        bm.rank_collection(signatures[0], signatures, ranking="nearest")
    # A part (the first 5 of 8 farthest points) finds its maps in the whole: distance 0.
    part = bm.retrieval_signature(mesh, 5)
    assert bm.partial_distance(part, signatures[0]) == 0 < bm.set_distance(part, signatures[0])
    order, score, d = bm.rank_collection(part, signatures, ranking="partial")
    assert list(order) == [0, 1] and d[0] == 0 and np.all(score > d)
    unfolded = bm.geodesic_distances(bm.Mesh(v, f, graph="strips"), [0])
    assert np.all(unfolded <= bm.geodesic_distances(mesh, [0]) + 1e-12)


def test_match_is_the_pipeline_in_one_call():
    v, f = blob(3)
    a, b = bm.Mesh(v, f), bm.Mesh(v * 1.5, f)  # a scaled copy: every vertex its own
    calls = []
    c = bm.match(a, b, samples=20, threads=2, progress=lambda done, total: calls.append((done, total)) or True)
    pairs, scores = c["matches"], c["scores"]
    assert pairs.shape[1] == 2 and len(pairs) == len(scores) >= 10
    assert np.array_equal(pairs[:, 0], pairs[:, 1]) and np.all(np.diff(scores) <= 0)
    image = c["dense"]["image"]
    assert image.shape == (len(v),) and np.mean(image == np.arange(len(v))) > 0.9
    assert c["coverage"] > 0.9 and not c["low_confidence"] and c["refined"]
    assert c["samples"] in (20, 28) and c["signature_distance"] >= 0 and c["curvature_distance"] >= 0
    # B has 2.25 times A's area: sampled alike, it has about as many more samples.
    assert 1.5 * c["samples"] < c["samples_b"] <= 160 and c["sides"] == 2
    # The rival is kept only when its map scores less (a whole pair: by curvature_distance).
    alone = bm.match(a, b, samples=20, rival=False)
    assert c["curvature_distance"] <= alone["curvature_distance"]
    assert not alone["rival"] and not alone["regional_rival"]
    assert c["rival"] or not c["regional_rival"]  # the regional rival is a rival
    # With one candidate, challenging each candidate or the best one alone is the same call.
    each = bm.match(a, b, samples=20, candidates=1)
    best_only = bm.match(a, b, samples=20, candidates=1, rival_each_candidate=False)
    assert np.array_equal(each["dense"]["image"], best_only["dense"]["image"])
    assert each["curvature_distance"] == best_only["curvature_distance"]
    assert each["rival"] == best_only["rival"]
    # The polish refines the kept map again: the same matching, its own map.
    unpolished = bm.match(a, b, samples=20, candidates=1, polish=False)
    assert np.array_equal(unpolished["matches"], each["matches"])
    assert unpolished["dense"]["image"].shape == each["dense"]["image"].shape
    # No flip of the right map's spectrum keeps the curvature better; without the flips, none is tried.
    assert c["spectral_flip"] == 0
    unflipped = bm.match(a, b, samples=20, candidates=1, spectral_flips=False)
    assert unflipped["spectral_flip"] == 0
    assert np.array_equal(unflipped["dense"]["image"], each["dense"]["image"])
    # A whole pair is not challenged by its mirror image (that is for small parts).
    assert c["part_mirror"] is False
    unmirrored = bm.match(a, b, samples=20, candidates=1, part_mirror=False)
    assert np.array_equal(unmirrored["dense"]["image"], each["dense"]["image"])
    # Nor is its sparse matching weighed by curvature.
    unweighed = bm.match(a, b, samples=20, candidates=1, part_curvature=False)
    assert np.array_equal(unweighed["matches"], each["matches"])
    unrefined = bm.match(a, b, samples=20, refine=False, alike=False)
    assert not unrefined["refined"] and unrefined["samples"] == unrefined["samples_b"] == 20
    assert unrefined["signature_distance"] == unrefined["curvature_distance"] == -1
    done = [d for d, _ in calls]
    assert done == sorted(done) and len({t for _, t in calls}) == 1 and calls[-1][0] == calls[-1][1]
    sparse = bm.match(a, b, samples=20, dense=False)
    assert sparse["dense"] is None and sparse["samples"] == 20
    with pytest.raises(ValueError, match="samples must be at least 2"):
        bm.match(a, b, samples=1)


def test_collections_and_signature_files(tmp_path):
    v, f = blob(3)
    shapes = [bm.Mesh(v, f), bm.Mesh(*icosphere(3)), bm.Mesh(v * np.array([1.0, 1.3, 0.7]), f)]
    signatures = [bm.retrieval_signature(mesh, 8) for mesh in shapes]
    held = bm.Collection(ranking="local_scaling", neighbours=2)
    assert len(held) == 0 and held.ranking == "local_scaling"
    assert [len(a) for a in held.rank(signatures[0])] == [0, 0, 0]
    for i, s in enumerate(signatures):
        held.add(s, f"shape{i}")
    assert len(held) == 3 and held.name(2) == "shape2" and held.radius(0) > 0
    # The same ranking as rank_collection, and a member left out of its own.
    expected = bm.rank_collection(signatures[2], signatures, ranking="local_scaling", neighbours=2)
    for got, want in zip(held.rank(signatures[2]), expected):
        assert np.array_equal(got, want)
    order, _, _ = held.rank(signatures[0], exclude=0)
    assert list(order) == [2, 1]
    with pytest.raises(IndexError, match="member 3 of a collection of 3"):
        held.name(3)
    with pytest.raises(ValueError, match="has 5 points; the collection's recipe has 8"):
        held.add(bm.retrieval_signature(shapes[0], 5), "fewer")
    with pytest.raises(ValueError, match="neighbours must be between 1 and 1024, got 0"):
        bm.Collection(neighbours=0)
    # A collection file round-trips bit for bit and ranks alike.
    loaded = bm.Collection.load(held.save())
    assert loaded.save() == held.save() and loaded.name(1) == "shape1"
    assert np.array_equal(loaded.rank(signatures[1])[1], held.rank(signatures[1])[1])
    with pytest.raises(ValueError, match="the file is truncated"):
        bm.Collection.load(held.save()[:100])
    # Signature files hold the shape's name; those of the C++ tool read the same.
    data = bm.save_signature(signatures[0], "blob.off")
    back, name = bm.load_signature(data)
    assert name == "blob.off" and np.array_equal(back.values, signatures[0].values)
    with pytest.raises(ValueError, match="this is not a signature file"):
        bm.load_signature(held.save())
    write_off(tmp_path / "blob.off", v, f)
    command = [tool("bilateral_retrieve"), "--points", "8", "--signature", str(tmp_path / "blob.off"),
               "-o", str(tmp_path / "blob.bms")]
    subprocess.run(command, check=True, capture_output=True)
    written, name = bm.load_signature((tmp_path / "blob.bms").read_bytes())
    assert name == str(tmp_path / "blob.off") and np.array_equal(written.values, signatures[0].values)


def test_progress_is_reported_and_an_exception_in_it_cancels():
    v, f = blob(2)
    mesh = bm.Mesh(v, f)
    seen = []
    bm.farthest_point_fields(mesh, 6, progress=lambda done, total: seen.append((done, total)))
    assert seen[-1] == (12, 12)  # the choice of each sample, then each field
    assert [done for done, _ in seen] == sorted(done for done, _ in seen)
    fields = bm.farthest_point_fields(mesh, 6)
    with pytest.raises(RuntimeError, match="cancelled by the progress callback"):
        bm.bilateral_maps(mesh, fields, progress=lambda done, total: False)

    def broken(done, total):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        bm.bilateral_maps(mesh, fields, progress=broken)


def test_the_gil_is_released_while_the_cpp_side_works():
    # Two Python threads make the same call at once, each timing its progress callbacks, which
    # run inside the C++ work. Were the GIL held, the two calls could only run one after the
    # other and their spans would not overlap; released, they interleave (on one core too).
    v, f = blob(4)
    mesh = bm.Mesh(v, f)
    fields = bm.farthest_point_fields(mesh, 30)
    barrier = threading.Barrier(2)
    spans = []

    def work():
        seen = []
        barrier.wait()
        bm.bilateral_maps(mesh, fields, bm.MapOptions.oriented(), progress=lambda done, total: seen.append(time.perf_counter()))
        spans.append((seen[0], seen[-2]))  # the last call comes after the work is done

    workers = [threading.Thread(target=work) for _ in range(2)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    (a0, a1), (b0, b1) = spans
    assert min(a1, b1) - max(a0, b0) > 0.5 * min(a1 - a0, b1 - b0)


def test_views_keep_their_owner_alive():
    v, f = icosphere(2)
    mesh = bm.Mesh(v, f)
    distances = bm.farthest_point_fields(mesh, 3).distances
    values = bm.bilateral_maps(mesh, bm.farthest_point_fields(mesh, 3)).values
    import gc

    gc.collect()
    assert np.isfinite(distances).all() and np.allclose(values.sum(axis=1), 1)
    assert not distances.flags.writeable and not values.flags.writeable  # read-only views of the C++ results

"""ctopt.Spline: every group and order, non-uniform knots, evaluation, files, the fit, and every
error path with its exception type and message."""

from __future__ import annotations

import json

import numpy as np
import pytest

import ctopt

SIZES = {"S3": 4, "SO3": 9, "SE3": 16, **{f"R{n}": n for n in range(1, 17)}}


def nonuniform_knots(order: int, segments: int = 5) -> np.ndarray:
    """2 order + segments - 1 knots with uneven spacing (and a repeated knot inside)."""
    steps = 0.3 + 0.2 * np.arange(2 * order + segments - 2) % 0.7
    knots = np.concatenate([[0.0], np.cumsum(steps)])
    knots[order + 1] = knots[order]  # a repeated knot inside the valid range
    return knots


def random_vertices(group: str, k: int, rng: np.random.Generator) -> np.ndarray:
    """K vertices of the group in file coordinates, consecutive ones close to each other."""
    if group.startswith("R"):
        return rng.normal(size=(k, SIZES[group]))
    rotations = []
    phi = np.zeros(3)
    for _ in range(k):
        phi = phi + rng.normal(scale=0.3, size=3)
        angle = np.linalg.norm(phi)
        axis = phi / angle
        q = np.concatenate([np.sin(angle / 2) * axis, [np.cos(angle / 2)]])
        rotations.append(q)
    if group == "S3":
        return np.array(rotations)
    out = []
    for q in rotations:
        x, y, z, w = q
        c = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                      [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                      [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        if group == "SO3":
            out.append(c.flatten(order="F"))
        else:
            m = np.eye(4)
            m[:3, :3] = c
            m[:3, 3] = rng.normal(size=3)
            out.append(m.flatten(order="F"))
    return np.array(out)


@pytest.mark.parametrize("group", list(SIZES))
@pytest.mark.parametrize("order", range(2, 17))
def test_every_group_and_order_constant_vertices_give_a_constant_spline(group, order):
    knots = nonuniform_knots(order)
    k = len(knots) - order
    vertex = random_vertices(group, 1, np.random.default_rng(order))[0]
    s = ctopt.Spline(group, order, knots, np.tile(vertex, (k, 1)))
    assert (s.group, s.order, s.num_control_vertices, s.vertex_size) == (group, order, k, SIZES[group])
    assert s.t_min == knots[order - 1] and s.t_max == knots[len(knots) - order]
    t = np.linspace(s.t_min, s.t_max, 7)
    r = s.evaluate(t, ["value", "derivative_1", "derivative_2", "derivative_3"])
    assert r["value"].shape == (7, SIZES[group])
    np.testing.assert_allclose(r["value"], np.tile(vertex, (7, 1)), rtol=0, atol=1e-12)
    for k_ in (1, 2, 3):
        np.testing.assert_allclose(r[f"derivative_{k_}"], 0.0, atol=1e-9)


@pytest.mark.parametrize("group", list(SIZES))
def test_every_group_interpolates_at_order_two_and_round_trips_through_a_file(group, tmp_path):
    rng = np.random.default_rng(7)
    knots = nonuniform_knots(2, 6)
    vertices = random_vertices(group, len(knots) - 2, rng)
    s = ctopt.Spline(group, 2, knots, vertices)
    # Order 2: the spline passes through vertex j at knot j + 1 (t_O = knots[1] is vertex 0) where
    # the interval starting there is not empty (a repeated knot skips a vertex), and at t_max.
    for j in range(len(vertices)):
        t = knots[j + 1]
        if s.t_min <= t <= s.t_max and (t == s.t_max or knots[j + 2] != t):
            np.testing.assert_allclose(s.evaluate(t), vertices[j], atol=1e-12)
    np.testing.assert_array_equal(s.control_vertices, vertices)
    np.testing.assert_array_equal(s.knots, knots)
    path = tmp_path / "s.json"
    s.save(str(path))
    assert json.loads(path.read_text())["group"] == group
    back = ctopt.Spline.load(str(path))
    assert back == s and not (back != s)
    t = np.linspace(s.t_min, s.t_max, 11)
    assert np.array_equal(back.evaluate(t), s.evaluate(t))


def de_boor_basis(knots, p, t):
    """All B_{i,p}(t), i = 0 … len(knots) − p − 2, by the Cox–De Boor recursion (independent of ctopt),
    degree by degree (O(p · len(knots)) operations, not the 2^p of the plain recursion)."""
    b = np.array([1.0 if knots[i] <= t < knots[i + 1] else 0.0 for i in range(len(knots) - 1)])
    for d in range(1, p + 1):
        nxt = np.zeros(len(knots) - d - 1)
        for i in range(len(nxt)):
            if knots[i + d] != knots[i]:
                nxt[i] += (t - knots[i]) / (knots[i + d] - knots[i]) * b[i]
            if knots[i + d + 1] != knots[i + 1]:
                nxt[i] += (knots[i + d + 1] - t) / (knots[i + d + 1] - knots[i + 1]) * b[i + 1]
        b = nxt
    return b


def test_r3_spline_is_the_classic_b_spline():
    # De Boor's recursion, independent of ctopt, on non-uniform knots.
    order, knots = 4, nonuniform_knots(4, 6)
    vertices = np.random.default_rng(3).normal(size=(len(knots) - order, 3))
    s = ctopt.Spline("R3", order, knots, vertices)
    for t in np.linspace(s.t_min, s.t_max - 1e-9, 9):
        np.testing.assert_allclose(s.evaluate(t), de_boor_basis(knots, order - 1, t) @ vertices, atol=1e-12)


@pytest.mark.parametrize("n", [1, 2, 4, 5, 7, 16])
@pytest.mark.parametrize("order", [2, 3, 6, 16])
def test_rn_splines_are_the_classic_b_spline_in_every_coordinate(n, order):
    # Rⁿ splines are made of R3 and R1 splines on the same knots (python/src/rn_spline_handle.hpp):
    # every coordinate, across the blocks' boundaries, is De Boor's B-spline of that coordinate,
    # and each block of coordinates is bit for bit the R3 / R1 spline of those coordinates alone.
    knots = nonuniform_knots(order, 4)
    rng = np.random.default_rng(100 * n + order)
    vertices = rng.normal(size=(len(knots) - order, n))
    s = ctopt.Spline(f"R{n}", order, knots, vertices)
    assert (s.group, s.vertex_size) == (f"R{n}", n)
    np.testing.assert_array_equal(s.control_vertices, vertices)
    what = ["value", "derivative_1", "derivative_2", "derivative_3"]
    t = np.linspace(s.t_min, s.t_max - 1e-9, 7)
    r = s.evaluate(t, what)
    for i, ti in enumerate(t):
        expected = de_boor_basis(knots, order - 1, ti) @ vertices
        np.testing.assert_allclose(r["value"][i], expected, atol=1e-12)
    offset = 0
    for width in [3] * (n // 3) + [1] * (n % 3):
        block = ctopt.Spline(f"R{width}", order, knots, vertices[:, offset:offset + width]).evaluate(t, what)
        for q in what:
            assert np.array_equal(r[q][:, offset:offset + width], block[q]), (q, offset)
        offset += width
    # The derivatives are the value's: central differences inside the valid range.
    h = 1e-6
    inner = np.linspace(s.t_min + 0.01, s.t_max - 0.01, 5)
    if order > 2:
        fd = (s.evaluate(inner + h) - s.evaluate(inner - h)) / (2 * h)
        np.testing.assert_allclose(s.evaluate(inner, "derivative_1"), fd, rtol=1e-5, atol=1e-5)


def test_rn_fit_is_the_fit_of_every_coordinate():
    # The fit of Section III.G is the same least-squares problem for every coordinate.
    t = np.linspace(0.0, 4.0, 41)
    n = 7
    samples = np.stack([np.sin((k + 1) * 0.15 * t) + 0.1 * k * t for k in range(n)], axis=1)
    knots = ctopt.uniform_knots(0.0, 4.0, 4, segments=8)
    s = ctopt.Spline.fit(f"R{n}", 4, knots, t, samples, accel_penalty=1e-4)
    assert s.group == f"R{n}" and s.control_vertices.shape == (11, n)
    for k in range(n):
        one = ctopt.Spline.fit("R1", 4, knots, t, samples[:, k], accel_penalty=1e-4)
        np.testing.assert_allclose(s.control_vertices[:, k], one.control_vertices[:, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(s.evaluate(t), samples, atol=0.05)
    # A cubic is reproduced exactly without the penalty.
    cubic = np.stack([t**3 - k * t for k in range(n)], axis=1)
    exact = ctopt.Spline.fit(f"R{n}", 4, knots, t, cubic, accel_penalty=0.0)
    np.testing.assert_allclose(exact.evaluate(t), cubic, atol=1e-9)


def test_s3_rates_are_consistent_with_the_value():
    s = ctopt.Spline("S3", 5, nonuniform_knots(5, 8), random_vertices("S3", 12, np.random.default_rng(1)))
    t = np.linspace(s.t_min + 0.1, s.t_max - 0.1, 5)
    r = s.evaluate(t, ["value", "derivative_1", "omega_body", "omega_inertial", "alpha_body"])
    assert list(r) == ["value", "derivative_1", "omega_body", "omega_inertial", "alpha_body"]
    h = 1e-6
    dq = (s.evaluate(t + h) - s.evaluate(t - h)) / (2 * h)
    np.testing.assert_allclose(r["derivative_1"], dq, atol=1e-6)

    def product(a, b):  # Hamilton product of [x, y, z, w] quaternions
        av, aw, bv, bw = a[:3], a[3], b[:3], b[3]
        return np.concatenate([aw * bv + bw * av + np.cross(av, bv), [aw * bw - av @ bv]])

    for i in range(len(t)):
        q, qd = r["value"][i], r["derivative_1"][i]
        q_inv = np.concatenate([-q[:3], [q[3]]])
        np.testing.assert_allclose(r["omega_body"][i], -2 * product(qd, q_inv)[:3], atol=1e-12)
        np.testing.assert_allclose(r["omega_inertial"][i], -2 * product(q_inv, qd)[:3], atol=1e-12)
    w = lambda x: s.evaluate(x, "omega_body")  # noqa: E731
    np.testing.assert_allclose(r["alpha_body"], (w(t + h) - w(t - h)) / (2 * h), atol=1e-5)


def test_evaluate_shapes_scalar_times_and_one_million_times():
    s = ctopt.Spline("S3", 4, ctopt.uniform_knots(0.0, 10.0, 4, spacing=1.0), random_vertices("S3", 13, np.random.default_rng(2)))
    assert s.evaluate(2.5).shape == (4,)
    assert s.evaluate(2.5, ["omega_body"])["omega_body"].shape == (3,)
    t = np.linspace(0.0, 10.0, 10**6)
    q = s.evaluate(t)
    assert q.shape == (10**6, 4) and q.dtype == np.float64 and q.flags["C_CONTIGUOUS"]
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    assert np.array_equal(q[::1000], s.evaluate(t[::1000]))
    assert s.evaluate([1, 2, 3]).shape == (3, 4)  # lists and integers convert
    assert s.evaluate(np.array([], dtype=float)).shape == (0, 4)


def test_fit_recovers_a_rotation_from_sign_flipped_samples():
    t = np.linspace(0.0, 20.0, 201)
    angle = 0.3 * t
    q = np.stack([np.zeros_like(t), np.zeros_like(t), np.sin(angle / 2), np.cos(angle / 2)], axis=1)
    q[::3] *= -1  # q and -q are one rotation: the association step must undo this
    knots = ctopt.uniform_knots(0.0, 20.0, 4, segments=20)
    s = ctopt.Spline.fit("S3", 4, knots, t, q, accel_penalty=0.0)
    assert s.group == "S3" and s.order == 4
    value = s.evaluate(t)
    dot = np.abs(np.sum(value * q, axis=1))
    assert np.max(2 * np.degrees(np.arccos(np.minimum(dot, 1.0)))) < 1e-3
    np.testing.assert_allclose(s.evaluate(t[5:-5], "omega_body")[:, 2], -0.3, atol=1e-4)
    # Without the association the flipped samples pull the ambient fit through zero: far off.
    bad = ctopt.Spline.fit("S3", 4, knots, t, q, accel_penalty=0.0, associate_signs=False).evaluate(t)
    assert np.max(2 * np.degrees(np.arccos(np.minimum(np.abs(np.sum(bad * q, axis=1)), 1.0)))) > 90.0


def test_fit_r3_and_se3():
    t = np.linspace(0.0, 5.0, 51)
    p = np.stack([t, t**2, np.sin(t)], axis=1)
    s = ctopt.Spline.fit("R3", 5, ctopt.uniform_knots(0.0, 5.0, 5, segments=10), t, p, accel_penalty=0.0)
    np.testing.assert_allclose(s.evaluate(t), p, atol=1e-3)
    m = np.tile(np.eye(4).flatten(order="F"), (len(t), 1))
    m[:, 12] = t  # translation x = t
    se3 = ctopt.Spline.fit("SE3", 3, ctopt.uniform_knots(0.0, 5.0, 3, segments=5), t, m)
    np.testing.assert_allclose(se3.evaluate(t)[:, 12], t, atol=1e-9)


def test_repr_and_uniform_knots():
    s = ctopt.Spline("SO3", 3, ctopt.uniform_knots(0.0, 2.0, 3, segments=4), np.tile(np.eye(3).flatten(), (6, 1)))
    assert repr(s) == "ctopt.Spline(group='SO3', order=3, 6 control vertices, 9 knots, valid on [0, 2])"
    np.testing.assert_array_equal(ctopt.uniform_knots(0.0, 2.0, 2, spacing=1.0), [-1.0, 0.0, 1.0, 2.0, 3.0])
    assert ctopt.SPLINE_GROUPS == tuple(SIZES)
    assert ctopt.QUANTITIES == ("value", "omega_body", "omega_inertial", "alpha_body", "derivative_1",
                                "derivative_2", "derivative_3")
    assert (ctopt.MIN_ORDER, ctopt.MAX_ORDER) == (2, 16)


# ---- errors --------------------------------------------------------------------------------------

def s3(order=4):
    return ctopt.Spline("S3", order, ctopt.uniform_knots(0.0, 3.0, order, segments=3),
                        np.tile([0.0, 0.0, 0.0, 1.0], (order + 2, 1)))


def test_construction_errors_name_the_value():
    knots = ctopt.uniform_knots(0.0, 3.0, 4, segments=3)
    good = np.tile([0.0, 0.0, 0.0, 1.0], (6, 1))
    bad = good.copy()
    bad[1] = [0, 0, 0.6, 0.9]
    with pytest.raises(ValueError, match=r"^ctopt\.Spline: control_vertices\[1\]: quaternion \[0, 0, 0\.6, 0\.9\] has "
                                         r"norm 1\.0816653826391966, expected 1 within 1e-08$"):
        ctopt.Spline("S3", 4, knots, bad)
    with pytest.raises(ValueError, match=r"^ctopt\.Spline: control_vertices: has 5 control vertices, expected "
                                         r"K = I - O = 10 - 4 = 6$"):
        ctopt.Spline("S3", 4, knots, good[:5])
    with pytest.raises(ValueError, match=r"^ctopt\.Spline: order: order 17 is not supported, expected an integer in "
                                         r"2 \.\.\. 16$"):
        ctopt.Spline("S3", 17, np.arange(40.0), np.tile([0.0, 0.0, 0.0, 1.0], (23, 1)))
    with pytest.raises(ValueError, match=r'^ctopt\.Spline: group: unknown group "S4", expected one of S3, SO3, SE3, '
                                         r'R1 \.\.\. R16$'):
        ctopt.Spline("S4", 4, knots, good)
    with pytest.raises(ValueError, match=r"^control_vertices: expected shape \(K, n\) \(n numbers per vertex\), got \(24,\)$"):
        ctopt.Spline("S3", 4, knots, good.flatten())
    with pytest.raises(ValueError, match=r"^knots: expected an array of numbers, got str$"):
        ctopt.Spline("S3", 4, "0 1 2", good)
    with pytest.raises(ValueError, match=r"^knots: expected shape \(N,\), got \(2, 5\)$"):
        ctopt.Spline("S3", 4, knots.reshape(2, 5), good)


def test_evaluate_errors():
    s = s3()
    with pytest.raises(ValueError, match=r"^times\[1\] = 3\.5 is outside the valid range \[0, 3\] of the spline$"):
        s.evaluate([1.0, 3.5])
    with pytest.raises(ValueError, match=r"^times\[0\] = nan is not a finite number, expected a time in the valid range \[0, 3\]$"):
        s.evaluate(float("nan"))
    with pytest.raises(ValueError, match=r"^what: unknown quantity 'omega', expected one of value, omega_body, "
                                         r"omega_inertial, alpha_body, derivative_1, derivative_2, derivative_3$"):
        s.evaluate(1.0, "omega")
    with pytest.raises(ValueError, match=r"^what: empty list, expected at least one quantity name$"):
        s.evaluate(1.0, [])
    with pytest.raises(ValueError, match=r"^what: expected quantity names \(str\), got int$"):
        s.evaluate(1.0, [1])
    r3 = ctopt.Spline("R3", 2, [0.0, 0.0, 1.0, 1.0], np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"^what: 'omega_body' needs a unit-quaternion spline \(group S3\), but this "
                                         r"spline has group R3$"):
        r3.evaluate(0.5, ["value", "omega_body"])
    with pytest.raises(ValueError, match=r"^times: expected shape \(N,\), got \(2, 2\)$"):
        s.evaluate(np.ones((2, 2)))
    r5 = ctopt.Spline("R5", 3, ctopt.uniform_knots(0.0, 1.0, 3, segments=2), np.zeros((4, 5)))
    with pytest.raises(ValueError, match=r"^what: 'alpha_body' needs a unit-quaternion spline \(group S3\), but this "
                                         r"spline has group R5$"):
        r5.evaluate(0.5, ["value", "alpha_body"])
    with pytest.raises(ValueError, match=r"^times\[2\] = 1\.5 is outside the valid range \[0, 1\] of the spline$"):
        r5.evaluate([0.0, 1.0, 1.5])


def test_file_errors(tmp_path):
    with pytest.raises(FileNotFoundError) as e:
        ctopt.Spline.load(str(tmp_path / "missing.json"))
    assert e.value.filename == str(tmp_path / "missing.json") and "No such file or directory" in str(e.value)
    with pytest.raises(IsADirectoryError):
        ctopt.Spline.load(str(tmp_path))
    with pytest.raises(FileNotFoundError):
        s3().save(str(tmp_path / "no" / "such" / "dir.json"))
    bad = tmp_path / "bad.json"
    bad.write_text('{"group": "S3", "order": 4,\n "knots": [0, 1, 2, 3, 4, 5, 6, 7],\n "control_vertices": [1]}')
    with pytest.raises(ValueError, match=r"^" + str(bad).replace(".", r"\.") + r":3:2[0-9]?: "):
        ctopt.Spline.load(str(bad))
    bad.write_text("{")
    with pytest.raises(ValueError, match=str(bad).replace(".", r"\.") + r":1:2: "):
        ctopt.Spline.load(str(bad))


def test_fit_errors():
    knots = ctopt.uniform_knots(0.0, 2.0, 4, segments=2)
    t = np.linspace(0.0, 2.0, 5)
    q = np.tile([0.0, 0.0, 0.0, 1.0], (5, 1))
    q[2] = [0.0, 0.0, 0.0, 2.0]
    with pytest.raises(ValueError, match=r"^samples\[2\]: S3::from_coeffs: quaternion \[0, 0, 0, 2\] has norm 2, expected 1 "
                                         r"within 1e-08 \(use S3::project to normalize\)$"):
        ctopt.Spline.fit("S3", 4, knots, t, q)
    with pytest.raises(ValueError, match=r"^samples: expected shape \(5, 4\) \(one row per time, group S3\), got \(4, 4\)$"):
        ctopt.Spline.fit("S3", 4, knots, t, q[:4])
    with pytest.raises(ValueError, match=r"^fit_spline: times\[0\] = 5 is outside the valid range \[0, 2\] of the "
                                         r"knot sequence$"):
        ctopt.Spline.fit("R2", 4, knots, t + 5.0, np.zeros((5, 2)))
    r5 = np.zeros((5, 5))
    r5[3, 4] = np.nan
    with pytest.raises(ValueError, match=r"^fit_spline: sample 3 \[0, 0, 0, 0, nan\] has a non-finite coefficient$"):
        ctopt.Spline.fit("R5", 4, knots, t, r5)
    with pytest.raises(ValueError, match=r"^group 'S9' is not known, expected one of S3, SO3, SE3, R1, R2, R3, R4, "
                                         r"R5, R6, R7, R8, R9, R10, R11, R12, R13, R14, R15, R16$"):
        ctopt.Spline.fit("S9", 4, knots, t, q)
    with pytest.raises(ValueError, match=r"^uniform_knots: give exactly one of spacing \(s\) and segments \(a count\)$"):
        ctopt.uniform_knots(0.0, 1.0, 4)
    with pytest.raises(ValueError, match=r"^KnotSequence::uniform: spacing -1 is invalid, expected a spacing > 0$"):
        ctopt.uniform_knots(0.0, 1.0, 4, spacing=-1.0)

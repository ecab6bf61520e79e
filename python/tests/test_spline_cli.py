"""ctopt.Spline.evaluate gives the doubles `ctopt eval` prints, bit for bit, for every group the
program evaluates (S3, R3, SO3, SE3), several orders and non-uniform knots."""

from __future__ import annotations

import numpy as np
import pytest

import ctopt

from test_spline import nonuniform_knots, random_vertices

CLI_COLUMNS = {"value": None, "omega_body": 3, "omega_inertial": 3, "alpha_body": 3}


def cli_eval(cli, spline_path, times_path, what):
    out = cli("eval", "--spline", str(spline_path), "--times", str(times_path), "--what", ",".join(what)).stdout
    rows = [line.split(",") for line in out.splitlines()]
    header, body = rows[0], rows[1:]
    return header, np.array([[float(x) for x in row] for row in body])


def same_bits(a, b):
    return a.shape == b.shape and np.array_equal(np.ascontiguousarray(a).view(np.uint64),
                                                 np.ascontiguousarray(b).view(np.uint64))


@pytest.mark.parametrize("group", ["S3", "R3", "SO3", "SE3"])
@pytest.mark.parametrize("order", [2, 3, 4, 7, 16])
def test_evaluate_equals_ctopt_eval_bit_for_bit(cli, tmp_path, group, order):
    rng = np.random.default_rng(100 * order + len(group))
    knots = nonuniform_knots(order, 9)
    s = ctopt.Spline(group, order, knots, random_vertices(group, len(knots) - order, rng))
    spline_path, times_path = tmp_path / "s.json", tmp_path / "t.txt"
    s.save(str(spline_path))
    # Random times in the valid range, both ends and the knots inside, in no particular order.
    inner = knots[(knots >= s.t_min) & (knots <= s.t_max)]
    times = np.concatenate([[s.t_max, s.t_min], rng.uniform(s.t_min, s.t_max, 200), inner])
    times_path.write_text("".join(f"{t!r}\n" for t in times))
    what = ["value", "omega_body", "omega_inertial", "alpha_body"] if group == "S3" else ["value"]
    header, table = cli_eval(cli, spline_path, times_path, what)
    assert header[0] == "t" and same_bits(table[:, 0], times)
    result = s.evaluate(times, what)
    column = 1
    for name in what:
        block = result[name]
        assert same_bits(table[:, column:column + block.shape[1]], block), name
        column += block.shape[1]
    assert column == table.shape[1]
    assert s.evaluate(times[3]).tolist() == table[3, 1:1 + s.vertex_size].tolist()


def test_a_file_written_by_the_program_loads_and_evaluates_the_same(cli, tmp_path):
    # The README example: a spline rotating about z at 0.2 rad/s, vertices [0, 0, sin 0.1k, cos 0.1k].
    k = np.arange(6)
    vertices = np.stack([0 * k, 0 * k, np.sin(0.1 * k), np.cos(0.1 * k)], axis=1)
    spline_path = tmp_path / "attitude.json"
    spline_path.write_text('{"group": "S3", "order": 4, "knots": [0, 1, 2, 3, 4, 5, 6, 7, 8, 9],\n'
                           ' "control_vertices": ' + str(vertices.tolist()) + '}\n')
    (tmp_path / "t.txt").write_text("3\n")
    s = ctopt.Spline.load(str(spline_path))
    header, table = cli_eval(cli, spline_path, tmp_path / "t.txt", ["value", "omega_body"])
    assert header == ["t", "qx", "qy", "qz", "qw", "omega_body_x", "omega_body_y", "omega_body_z"]
    r = s.evaluate(3.0, ["value", "omega_body"])
    assert same_bits(table[0, 1:], np.concatenate([r["value"], r["omega_body"]]))
    np.testing.assert_allclose(r["omega_body"], [0.0, 0.0, -0.2], atol=1e-15)

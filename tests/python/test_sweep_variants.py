"""A sweep's variants (surfctl.sweeps.variants): the grid's order, reproducible draws, ids that
survive a grown grid, and the malformed sweeps that are refused."""
import random

import pytest

from surfctl.sweeps.variants import make_variants, parse_sample, parse_vary, split_values, variant_id


def test_the_grid_is_the_product_first_key_slowest_with_the_fixed_overrides_first():
    vs = make_variants(fixed=[("simulation.max_duration", 7.0)],
                       vary=[("task.desired_force", [2, 3]), ("controller.k1", [15, 20, 25])])
    assert [dict(v.varied) for v in vs][:4] == [
        {"task.desired_force": 2, "controller.k1": 15}, {"task.desired_force": 2, "controller.k1": 20},
        {"task.desired_force": 2, "controller.k1": 25}, {"task.desired_force": 3, "controller.k1": 15}]
    assert len(vs) == 6 and [v.index for v in vs] == list(range(6))
    assert vs[0].overrides[0] == ("simulation.max_duration", 7.0)
    assert vs[0].set_arguments() == ["--set", "simulation.max_duration=7.0", "--set", "task.desired_force=2",
                                     "--set", "controller.k1=15"]


def test_draws_are_uniform_reproducible_and_shared_by_the_grid_points():
    kw = dict(vary=[("task.desired_force", [2, 3])], sample=[("controller.k1", 10.0, 30.0), ("plant.substeps", 3, 8)],
              samples=50, seed=7)
    a, b = make_variants(**kw), make_variants(**kw)
    assert [v.id for v in a] == [v.id for v in b] and len(a) == 100
    k1 = [dict(v.varied)["controller.k1"] for v in a[:50]]
    substeps = [dict(v.varied)["plant.substeps"] for v in a[:50]]
    assert all(10.0 <= x <= 30.0 and isinstance(x, float) for x in k1) and len(set(k1)) == 50
    assert set(substeps) <= set(range(3, 9)) and len(set(substeps)) >= 4 and all(isinstance(s, int) for s in substeps)
    # the second grid point takes the same draws
    assert [dict(v.varied)["controller.k1"] for v in a[50:]] == k1
    # the draws are Python's random.Random(seed) stream, in key order
    rng = random.Random(7)
    assert k1[0] == 10.0 + 20.0 * rng.random()
    assert make_variants(**dict(kw, seed=8))[0].id != a[0].id


def test_ids_depend_on_the_overrides_not_the_position():
    small = make_variants(vary=[("task.desired_force", [2, 3])])
    grown = make_variants(vary=[("task.desired_force", [1, 2, 3])])
    assert {v.id for v in small} < {v.id for v in grown}
    assert variant_id([("a", 1), ("b", 2.5)]) == variant_id([("b", 2.5), ("a", 1)])
    assert variant_id([("a", 1)]) != variant_id([("a", 1.0)]) != variant_id([("a", 1.0000000000000002)])


@pytest.mark.parametrize("kw,words", [
    (dict(fixed=[("task.delta", 0.03)], vary=[("task.delta", [0.02])]), "more than once"),
    (dict(vary=[("task.delta", [])]), "no values"),
    (dict(sample=[("controller.k1", 1.0, 2.0)]), "--samples N"),
    (dict(samples=3), "--sample KEY=LO:HI"),
])
def test_malformed_sweeps_are_refused(kw, words):
    with pytest.raises(ValueError, match=words):
        make_variants(**kw)


def test_vary_and_sample_arguments():
    assert split_values('1, [2, 3], "a,b"') == ["1", "[2, 3]", '"a,b"']
    assert parse_vary("task.target=[0.49,-0.16,0.13],[0.45,-0.18,0.1]") == (
        "task.target", [[0.49, -0.16, 0.13], [0.45, -0.18, 0.1]])
    assert parse_vary("plant.type=ode,double_integrator") == ("plant.type", ["ode", "double_integrator"])
    assert parse_vary("task.desired_force=2,3") == ("task.desired_force", [2, 3])
    assert make_variants(vary=[parse_vary("task.desired_force=2,3,2")])[-1].index == 1  # a repeated value runs once
    assert parse_sample("controller.k1=10:30.5") == ("controller.k1", 10, 30.5)
    for bad in ("controller.k1=10", "controller.k1=30:10", "controller.k1=a:b", "task.desired_force"):
        with pytest.raises(ValueError):
            parse_sample(bad) if "=" in bad and "force" not in bad else parse_vary(bad)


def test_integer_draws_are_distinct_so_no_variant_is_lost():
    kw = dict(vary=[("task.desired_force", [2, 3])], sample=[("plant.substeps", 1, 8)], samples=8, seed=0)
    variants = make_variants(**kw)
    assert len(variants) == 16  # 8 draws x 2 grid points: a repeated draw is drawn again, not dropped
    assert sorted(dict(v.varied)["plant.substeps"] for v in variants[:8]) == list(range(1, 9))
    assert [v.id for v in make_variants(**kw)] == [v.id for v in variants]
    with pytest.raises(ValueError, match=r"--samples 9: .* hold only 8 distinct draw"):
        make_variants(**dict(kw, samples=9))
    assert len(make_variants(sample=[("plant.substeps", 1, 2), ("controller.k1", 5.0, 5.0)], samples=2)) == 2

"""Particle-steps of the DEM stages, the cost measure of the report and the fidelity study."""

import pytest

from narrowbackfill.runs import dem_cost

SAMPLE = {
    "n_cushion": 10,  # discs of the first layer, fixed after the trim
    "layer_counts": [20, 44],
    "n_particles": 60,  # 4 trimmed
    "phase_steps": [
        {"phase": "layer 1/2", "steps": 100},
        {"phase": "layer 2/2", "steps": 50},
        {"phase": "trim", "steps": 4},
        {"phase": "rescale", "steps": 6},
    ],
    "steps": 160,
    "timing": {"wall_clock_s": 2.0},
}


def test_deposition_counts_only_the_discs_already_placed_and_the_cushion_once():
    # 100 steps with layer 1 (20 discs, the cushion among them), 50 with both layers (64), 10
    # after the trim with 60 (measured: a default b = 2 m deposit has 1,312 discs in its layers,
    # 73 of them the cushion, and 1,295 after the trim)
    assert dem_cost.deposit_particle_steps(SAMPLE) == 100 * 20 + 50 * 64 + 10 * 60


def test_a_resumed_deposition_is_scaled_to_its_total_steps():
    assert dem_cost.deposit_particle_steps({**SAMPLE, "steps": 320}) == 2 * dem_cost.deposit_particle_steps(SAMPLE)


def test_a_run_counts_all_its_discs_at_every_step():
    assert dem_cost.run_particle_steps({"n_particles": 7, "steps": {"total": 11}}) == 77


def test_cost_rows_add_up_to_the_total():
    run = {"n_particles": 5, "steps": {"total": 10}, "timing": {"wall_clock_s": 1.5}}
    rows = dem_cost.cost_rows([SAMPLE], [run, run], [run]).set_index("stage")
    assert rows.loc["wall translation", "particle_steps"] == 100 and rows.loc["wall translation", "runs"] == 2
    assert rows.loc["total", "particle_steps"] == pytest.approx(5800 + 100 + 50)
    assert rows.loc["total", "wall_clock_s"] == pytest.approx(2.0 + 3.0 + 1.5)


def test_a_biaxial_test_from_a_shared_sample_counts_only_its_own_steps():
    test = {
        "n_particles": 4,
        "steps": {"compression": 90, "friction": 2, "loading": 8, "total": 100, "this_job": 10},
        "timing": {"wall_clock_s": 1.0},
    }
    sample = {"n_particles": 4, "steps": 90, "timing": {"wall_clock_s": 3.0}}
    rows = dem_cost.cost_rows([], [], [test, test], [sample]).set_index("stage")
    assert rows.loc["calibration (biaxial tests)", "particle_steps"] == 2 * 40
    assert rows.loc["calibration (compressed samples)", "particle_steps"] == 360
    # the compression is counted once, not once per test
    assert rows.loc["total", "particle_steps"] == 4 * (90 + 2 * 10)
    assert rows.loc["total", "wall_clock_s"] == pytest.approx(5.0)


def test_the_cost_table_gives_each_stage_its_ratio_to_the_one_seed_build():
    from narrowbackfill.runs.dem_cost import ONE_SEED_BUILD, cost_rows

    wall = {"n_particles": 1000, "steps": {"total": 2_000_000}, "timing": {"wall_clock_s": 10.0}}
    table = cost_rows([], [wall], []).set_index("stage")
    assert table.loc["wall translation", "ratio_to_one_seed_build"] == pytest.approx(
        2e9 / ONE_SEED_BUILD["wall translation"]
    )
    assert table.loc["total", "one_seed_build"] == ONE_SEED_BUILD["total"]


def test_the_hosts_throughput_is_the_median_of_the_motions_and_the_tests():
    from narrowbackfill.runs.dem_cost import yade_throughput

    walls = [{"timing": {"phases": {"moving": {"particle_steps_per_s": rate}}}} for rate in (1e6, 3e6)]
    tests = [{"timing": {"particle_steps_per_s": 2e6}}, {"timing": {"particle_steps_per_s": None}}]
    assert yade_throughput(walls, tests) == pytest.approx(2e6)
    assert yade_throughput([], []) is None


def test_the_cost_floor_keeps_only_the_widest_deposit_of_each_seed_and_particle_size():
    def deposit(seed, b_m, radius_min_m, scale):
        return {
            **SAMPLE,
            "seed": seed,
            "b_m": b_m,
            "radius_min_m": radius_min_m,
            "radius_max_m": 2 * radius_min_m,
            "steps": 160 * scale,
        }

    samples = [
        deposit(1, 8.0, 0.045, 4),
        deposit(1, 2.0, 0.045, 1),
        deposit(1, 1.0, 0.023, 2),  # other radii: a packing of its own
        deposit(2, 8.0, 0.045, 3),
        deposit(2, 5.0, 0.045, 1),
    ]
    wall = {"n_particles": 1000, "steps": {"total": 1_000_000}, "timing": {"wall_clock_s": 10.0}}
    table = dem_cost.cost_rows(samples, [wall], [])
    kept = dem_cost.unavoidable_deposits(samples)
    assert sorted((s["seed"], s["b_m"]) for s in kept) == [(1, 1.0), (1, 8.0), (2, 8.0)]
    floor = dem_cost.cost_floor(samples, table)
    one = dem_cost.deposit_particle_steps(SAMPLE)
    assert floor["deposition_particle_steps"] == pytest.approx((4 + 2 + 3) * one)
    assert floor["particle_steps"] == pytest.approx(1e9 + 9 * one)
    assert floor["ratio_to_one_seed_build"] == pytest.approx(floor["particle_steps"] / dem_cost.ONE_SEED_BUILD["total"])


def test_one_more_seed_costs_the_mean_of_the_seeds_run():
    runs = [("a", 1, "paper"), ("a", 1, "plateau"), ("a", 2, "paper"), ("a", 2, "plateau"), ("c", 1, "paper")]
    metas = [{"n_particles": 10, "steps": {"total": steps}} for steps in (1, 3, 2, 6, 5)]
    samples = {("b2", 1): SAMPLE, ("b2", 2): {**SAMPLE, "steps": 320}}
    deposits, wall_runs = dem_cost.seed_costs(runs, metas, {"a": "b2", "c": "b2"}, samples)
    assert wall_runs == {"a": (40 + 80) / 2, "c": 50}
    assert deposits == {"b2": 1.5 * dem_cost.deposit_particle_steps(SAMPLE)}
    with pytest.raises(ValueError, match="width 'b8'"):
        dem_cost.seed_costs(runs, metas, {"a": "b8"}, samples)

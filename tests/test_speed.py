"""The speed benchmark's measurements (what they report, never how fast)."""

import pytest

from nesyc_cli.bench import scaling, speed


def test_growth_exponent_is_the_log_log_slope():
    points = [{"examples": n, "cpu_seconds": 0.1 * n**0.5} for n in (10, 40, 160)]
    assert scaling.growth_exponent(points) == pytest.approx(0.5)
    assert scaling.growth_exponent(points[:1]) is None


def test_the_induction_scale_curve_runs_nesyc_induce_on_growing_collected_sets():
    ballast = b"x" * (200 * 2**20)  # resident here: the measured process's peak must not count it
    result = speed.induction_scale(envs=("crafting",), episodes=(1, 3))
    del ballast
    assert result["collect"] == {"fail_rate": 0.6, "explore": 0.3, "seed": 0}
    points = result["envs"]["crafting"]["points"]
    assert [p["episodes"] for p in points] == [1, 3]
    assert points[0]["examples"] < points[1]["examples"]
    assert all(p["cpu_seconds"] > 0 and 10 < p["peak_mb"] < 150 for p in points)
    assert isinstance(result["envs"]["crafting"]["exponent"], float)


def test_scoring_alternates_its_two_sides(monkeypatch):
    order = []
    timed = speed._timed

    def recording(work):
        order.append(work)
        return timed(work)

    monkeypatch.setattr(speed, "_timed", recording)
    result = speed.scoring_speed(50, 5, rounds=3)
    assert len(order) == 6 and order[0] is not order[1]
    assert all(work is order[i % 2] for i, work in enumerate(order))  # batch, exact, batch, exact, ...
    assert result["agreement"] == 1.0 and result["rounds"] == 3

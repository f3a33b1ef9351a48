from __future__ import annotations

import pytest

from rigbench.sim.schedule import Rate


@pytest.mark.parametrize("rate_hz", [18.0, 20.0, 30.0, 50.0, 7.0])
def test_captures_fire_at_the_rate_over_a_long_run(rate_hz: float) -> None:
    r = Rate(rate_hz, 0.002)
    steps = 30_000  # 60 s
    fired = [k for k in range(steps) if r.due(k)]
    assert len(fired) == r.expected(steps) == int(60 * rate_hz)
    # Each capture fires on the first physics step at or after its due time.
    for n, k in enumerate(fired[:50]):
        assert k * 0.002 >= n / rate_hz - 1e-9
        assert (k - 1) * 0.002 < n / rate_hz or k == 0

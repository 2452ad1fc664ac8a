"""The paper run built by the Python set-up, bit for bit: its log digest (every log column but the
wall clock, every event, how the run ended; Simulation.core.log_digest, the C++ logDigest) against
the value in tests/data/paper_log_digest.txt, which tests/cpp/simulation/test_golden_digest.cpp
checks for the C++ build too. A change that alters the run updates that file in the same commit
and says why in its message."""
from pathlib import Path

import surfctl

STORED = Path(__file__).resolve().parents[1] / "data" / "paper_log_digest.txt"


def stored_digest() -> str:
    return next(line.strip() for line in STORED.read_text(encoding="utf-8").splitlines()
                if line.strip() and not line.startswith("#"))


def test_the_paper_run_logs_the_stored_bits():
    sim = surfctl.Simulation(surfctl.load_scenario("paper"))
    sim.run()
    assert sim.core.log_digest() == stored_digest()


def test_the_digest_sees_a_change_in_the_last_digits():
    scenario = surfctl.load_scenario("paper").with_overrides(max_duration=1.0)
    a = surfctl.Simulation(scenario)
    a.run()
    b = surfctl.Simulation(scenario.with_overrides(max_duration=1.0025))
    b.run()
    assert a.core.log_digest() != b.core.log_digest()
    again = surfctl.Simulation(scenario)
    again.run()
    assert again.core.log_digest() == a.core.log_digest()

"""A smoke test of the benchmarks at tiny sizes: the keys, and numbers that make sense (not timings)."""

import json

import pytest

from rbfnav.cli import main

KEYS = {
    "sim_steps_per_s",
    "reference_sim_steps_per_s",
    "speedup_vs_reference",
    "step_cost_ratio_large_vs_small",
    "compile_seconds",
}


@pytest.mark.slow
def test_bench_quick_json(capsys):
    assert main(["bench", "--quick", "--json"]) == 0
    captured = capsys.readouterr()
    out = captured.out
    result = json.loads(out)
    assert "rbfnav bench: 1/5 compiled simulation" in captured.err  # progress goes to stderr
    assert KEYS <= set(result) and out.count("\n") == 1
    assert result["sim_steps_per_s"] > 0 and result["reference_sim_steps_per_s"] > 0
    assert (
        result["speedup_vs_reference"]
        == result["sim_steps_per_s"] / result["reference_sim_steps_per_s"]
    )
    assert result["compile_seconds"] is None  # --quick skips the fresh-process compile

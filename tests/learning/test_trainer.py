"""The Trainer: training into a folder, with checkpoints, a stop, resuming and the model."""

from dataclasses import fields

import numpy as np
import pytest

from rbfnav import Config, ConfigError, TDLearner, Trainer, load_map, load_model
from rbfnav.learning.learner import Episode
from rbfnav.learning.training import EPISODE_COLUMNS, load_checkpoint
from rbfnav.sim import EpisodeCounts
from tests.helpers import EPISODES_CSV_HEADER


def _learner(seed=3):
    return TDLearner(load_map("paper-fig3"), Config(max_steps=1500), seed=seed)


def test_a_run_writes_its_checkpoints_and_its_model(tmp_path):
    seen = []
    trainer = Trainer(_learner(), tmp_path, 6, checkpoint_every=2, map_name="paper-fig3")
    outcome = trainer.run(callback=lambda r, p: None)
    assert not outcome.interrupted and len(outcome.records) == 6 and trainer.complete
    model = load_model(tmp_path / "model.npz")
    assert model.meta["episodes"] == 6 and model.meta["map"] == "paper-fig3"
    assert (model.prbf.weights == trainer.learner.prbf.weights).all()
    lines = (tmp_path / "episodes.csv").read_text().splitlines()
    assert len(lines) == 7  # the header and six episodes
    # the cadence: after episodes 2, 4 and 6 a checkpoint of that many episodes
    trainer = Trainer(_learner(), tmp_path / "b", 6, checkpoint_every=2)
    trainer.run(callback=lambda r, p: seen.append(_done(tmp_path / "b")))
    assert seen == [None, None, 2, 2, 4, 4]  # the callback runs before the episode's checkpoint


def test_episodes_csv_keeps_its_columns_one_row_per_record(tmp_path):
    """The columns of episodes.csv, in order, are the fields of a record, whose figures are the
    simulation's (EpisodeCounts); success is written as 0 or 1."""
    trainer = Trainer(_learner(), tmp_path, 3)
    trainer.run()
    header, *rows = (tmp_path / "episodes.csv").read_text().splitlines()
    assert header == EPISODES_CSV_HEADER == ",".join(EPISODE_COLUMNS)
    assert [f.name for f in fields(Episode)] == header.split(",")
    assert {f.name for f in fields(EpisodeCounts)} < set(header.split(","))
    assert len(rows) == len(trainer.learner.history) == 3
    for row, record in zip(rows, trainer.learner.history, strict=True):
        want = {**record.as_row(), "success": int(record.success)}
        assert row.split(",") == [str(v) for v in want.values()]


def _done(folder):
    if not (folder / "checkpoint.npz").exists():
        return None
    return load_checkpoint(folder / "checkpoint.npz").learner.episodes_done


def test_a_stopped_run_resumes_bit_for_bit(tmp_path):
    whole = Trainer(_learner(), tmp_path / "whole", 8)
    whole.run()
    stopped = Trainer(_learner(), tmp_path / "part", 8)
    outcome = stopped.run(callback=lambda record, path: record.episode < 2)
    assert outcome.interrupted and len(outcome.records) == 3
    assert not (tmp_path / "part" / "model.npz").exists()  # a stop writes no model
    again = Trainer.resume(tmp_path / "part")
    assert again.planned == 8 and again.learner.episodes_done == 3 and not again.complete
    again.run()
    a = load_model(tmp_path / "whole" / "model.npz")
    b = load_model(tmp_path / "part" / "model.npz")
    np.testing.assert_array_equal(a.prbf.weights, b.prbf.weights)
    assert (tmp_path / "whole" / "episodes.csv").read_text() == (
        tmp_path / "part" / "episodes.csv"
    ).read_text()
    more = Trainer.resume(tmp_path / "part", out=tmp_path / "more", episodes=2)
    assert more.planned == 10 and more.out == tmp_path / "more"


def test_a_plan_behind_the_episodes_done_or_a_negative_cadence_is_refused(tmp_path):
    learner = _learner()
    learner.learn(2)
    with pytest.raises(ConfigError, match="2 already done"):
        Trainer(learner, tmp_path, 1)
    with pytest.raises(ConfigError, match="checkpoint_every"):
        Trainer(learner, tmp_path, 5, checkpoint_every=-1)

import pytest
from PIL import Image

from rbfnav import ModelError, load_model, save_model
from rbfnav.cli import main
from rbfnav.experiments.rerun import rerun_training


def test_animate_replays_training_into_a_gif(tmp_path):
    out = tmp_path / "run"
    assert (
        main(
            [
                "train",
                "paper-fig3",
                "--out",
                str(out),
                "--episodes",
                "5",
                "--quiet",
                "--max-steps",
                "1500",
                "--seed",
                "4",
            ]
        )
        == 0
    )
    frames, X, Y = rerun_training(load_model(out / "model.npz"), every=2)
    assert [f.record.episode for f in frames] == [0, 2, 4]
    assert frames[0].value.shape == X.shape == Y.shape
    assert main(["animate", str(out), "--out", str(tmp_path / "learn.gif"), "--every", "2"]) == 0
    with Image.open(tmp_path / "learn.gif") as im:
        # 3 episodes drawn, each in 6 frames so that the GIF lasts 3 s at 6 fps
        assert im.n_frames == 18


def test_rerun_refuses_a_model_it_cannot_reproduce(tmp_path):
    out = tmp_path / "run"
    assert (
        main(
            [
                "train",
                "paper-fig3",
                "--out",
                str(out),
                "--episodes",
                "2",
                "--quiet",
                "--max-steps",
                "1000",
            ]
        )
        == 0
    )
    model = load_model(out / "model.npz")
    model.prbf.weights[3] += 1.0
    save_model(model, tmp_path / "tampered.npz")
    with pytest.raises(ModelError, match="did not reproduce"):
        rerun_training(load_model(tmp_path / "tampered.npz"))

from dataclasses import fields

import pytest

from rbfnav.config import Config, field_docs, from_mapping, load_config, load_preset, variants
from rbfnav.errors import ConfigError


def test_defaults_are_the_papers():
    c = Config()
    assert (c.reward, c.eta, c.gamma, c.learning_interval) == (10.0, 0.1, 0.9, 10)
    assert c.step_length == pytest.approx(c.speed * 10)


def test_every_field_has_a_docstring():
    docs = field_docs()
    assert {f.name for f in fields(Config)} == set(docs)
    assert all(len(d) > 10 for d in docs.values())


@pytest.mark.parametrize(
    "changes",
    [
        {"gamma": 0.0},
        {"gamma": 1.5},
        {"eta": 0.0},
        {"eta": 1.01},
        {"speed": -1.0},
        {"robot_radius": 0.0},
        {"sigma": float("nan")},
        {"reward": float("inf")},
        {"negative_reward": -0.1},
        {"n_candidates": 2},
        {"bypass": "sideways"},
        {"init": "zeros"},
        {"bypass_min_steps": 10, "bypass_max_steps": 5},
        {"sensor_range": 0.01},
        {"gradual_r0": -1.0},
        {"learning_interval": 0},
        {"max_steps": 1.5},
        {"eta": True},
        {"bypass": 3},
        {"candidate_filter": "sonar"},
        {"update": "mc"},
        {"spread": "all"},
        {"dyna": "vi"},
        {"ring_margin": -0.1},
        {"ring_range": 0.0},
        {"replay_sweeps": -1},
        {"replay_memory": 0},
        {"replay_sweeps": 2},
        {"dyna": "sweep"},
        {"dyna_every": -1},
        {"memory_cell": 0.0},
        {"start_offers": 0},
    ],
)
def test_out_of_range_parameters_are_refused(changes):
    with pytest.raises(ConfigError):
        from_mapping(changes)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"speed": 0}, "speed: must be > 0, got 0.0"),
        ({"init_scale": -1}, "init_scale: must be > 0, got -1.0"),
        ({"bypass_steps": 0}, "bypass_steps: must be >= 1, got 0"),
        ({"max_steps": 0}, "max_steps: must be >= 1, got 0"),
        ({"eta": 1.5}, "eta: must lie in (0, 1], got 1.5"),
        ({"gamma": 0}, "gamma: must lie in (0, 1], got 0.0"),
        ({"negative_reward": -2}, "negative_reward: is a magnitude and must be >= 0, got -2.0"),
        ({"stuck_check": -1}, "stuck_check: must be >= 0, got -1"),
        ({"n_candidates": 2}, "n_candidates: must be >= 3, got 2"),
        ({"n_candidates": 0}, "n_candidates: must be >= 1, got 0"),
        ({"ring_range": 0}, "ring_range: must be > 0, got 0.0"),
        ({"stall_window": -1}, "stall_window: must be >= 0, got -1"),
        ({"gradual_r0": 0}, "gradual_r0: must be > 0, got 0.0"),
        ({"gradual_dr": -0.5}, "gradual_dr: must be >= 0, got -0.5"),
        (
            {"bypass_min_steps": 10, "bypass_max_steps": 5},
            "bypass_max_steps: must be >= bypass_min_steps (10)",
        ),
        # several out of range: the first in validate's order is named
        ({"stall_window": -1, "speed": 0}, "speed: must be > 0, got 0.0"),
        ({"eta": 2, "max_steps": 0}, "max_steps: must be >= 1, got 0"),
        ({"gradual_dr": -1, "sensor_range": 0.01}, "sensor_range: must be >= speed"),
        ({"gradual_r0": -1, "bypass": "x"}, "gradual_r0: must be > 0, got -1.0"),
        ({"bypass": "x", "sigma": 100}, "bypass: must be one of"),
    ],
)
def test_out_of_range_messages_name_the_first_bad_field(changes, message):
    with pytest.raises(ConfigError) as err:
        from_mapping(changes)
    assert str(err.value).startswith(f"config: {message}")


def test_gamma_one_and_eta_one_are_allowed():
    c = from_mapping({"gamma": 1, "eta": 1})
    assert c.gamma == 1.0 and isinstance(c.gamma, float)


def test_unknown_key_is_named(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("eta: 0.2\netaa: 0.3\n")
    with pytest.raises(ConfigError, match="etaa") as exc:
        load_config(p)
    assert str(p) in str(exc.value)


def test_yaml_config_loads(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("eta: 0.2\nbypass: fixed\ngradual_r0: 1.5\n")
    c = load_config(p)
    assert (c.eta, c.bypass, c.gradual_r0) == (0.2, "fixed", 1.5)


def test_malformed_yaml_config(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("eta: [0.2\n")
    with pytest.raises(ConfigError, match="malformed YAML"):
        load_config(p)


def test_the_fast_preset_is_a_readable_file_of_options():
    from rbfnav.config import PRESETS_DIR, load_preset, preset_names

    assert "fast" in preset_names()
    fast = load_preset("fast")
    assert fast.candidate_filter == "ring" and fast.dyna == "sweep" and fast.update == "lookahead"
    # only the options beyond the paper and their settings change: the robot stays the paper's
    for name in (
        "speed",
        "robot_radius",
        "sensor_range",
        "learning_interval",
        "n_candidates",
        "reward",
        "gamma",
        "reflex_steps",
    ):
        assert getattr(fast, name) == getattr(Config(), name), name
    assert (PRESETS_DIR / "fast.yaml").read_text().count("#") >= 5  # commented for readers


def test_the_fast_online_preset_is_the_fast_preset_judged_with_its_planner_on(
    tmp_path, monkeypatch
):
    """``extends: fast``: the preset holds only what it changes; base fields pass through both."""
    from rbfnav import config as cfg

    online = cfg.load_preset("fast-online")
    assert online == cfg.load_preset("fast").replace(greedy_planning="dyna", dyna_every=5)
    base = Config(robot_radius=0.2)
    assert cfg.load_preset("fast-online", base).robot_radius == 0.2
    # a preset extending one that does not exist is refused in one line naming the choices
    (tmp_path / "broken.yaml").write_text("extends: slow\neta: 0.5\n")
    monkeypatch.setattr(cfg, "PRESETS_DIR", tmp_path)
    with pytest.raises(ConfigError, match=r"unknown preset 'slow'"):
        cfg.load_preset("broken")


def test_unknown_preset_names_the_choices():
    from rbfnav.config import load_preset

    with pytest.raises(ConfigError, match=r"unknown preset 'slow'.*fast"):
        load_preset("slow")


#: For each rule of the variant table, a setting that makes it bite.
ACTIVE = {
    "dyna": "sweep",
    "replay_sweeps": 2,
    "spread": "phi",
    "plan_margin": "graded",
    "stall_window": 6,
    "stall_knowledge": "block",
    "greedy_planning": "dyna",
}
#: What else a rule's option needs before its rule can bite (checked by Config's own checks).
CONTEXT = {
    "stall_knowledge": {"stall_window": 6, "candidate_filter": "ring"},
    "greedy_planning": {"dyna_every": 25, "candidate_filter": "ring"},
}


def test_every_rule_of_the_variant_table_is_covered():
    assert {r.option for r in variants.RULES} == set(ACTIVE)


@pytest.mark.parametrize("rule", variants.RULES, ids=lambda r: f"{r.option}-needs-{r.needs}")
def test_each_rule_refuses_its_combination_naming_both_options(rule):
    other = next(v for v in variants.OPTIONS[rule.needs] if v not in rule.allowed)
    with pytest.raises(ConfigError) as err:
        from_mapping(
            {**CONTEXT.get(rule.option, {}), rule.option: ACTIVE[rule.option], rule.needs: other},
            source="x.yaml",
        )
    message = str(err.value)
    assert message.startswith(f"x.yaml: {rule.option}: ")
    assert (
        f"{rule.needs}={rule.allowed[0]!r}" in message and f"got {rule.needs}={other!r}" in message
    )
    assert "\n" not in message
    # with an allowed value of the other option the setting is accepted (with what it needs)
    fine = {**CONTEXT.get(rule.option, {}), rule.option: ACTIVE[rule.option]}
    fine[rule.needs] = rule.allowed[0]
    if rule.option == "dyna" or rule.needs in ("candidate_filter", "dyna"):
        fine["candidate_filter"] = "ring"
    if rule.needs == "update":
        fine["eta"] = 1.0
    assert getattr(from_mapping(fine), rule.option) == ACTIVE[rule.option]


def test_phi_with_td_is_refused_not_ignored():
    """The combination the switchboard used to accept and silently ignore."""
    with pytest.raises(ConfigError, match="spread='phi' needs update='lookahead'"):
        from_mapping({"spread": "phi"})
    with pytest.raises(ConfigError, match="spread"):
        load_preset("fast").replace(update="td")
    assert load_preset("fast").replace(update="td", spread="nearest").update == "td"


@pytest.mark.parametrize("option", sorted(variants.OPTIONS))
def test_unknown_option_values_name_the_option_and_its_choices(option):
    with pytest.raises(
        ConfigError, match=f"{option}: must be one of {', '.join(variants.OPTIONS[option])}"
    ):
        from_mapping({option: "nonsense"})


def test_the_stall_knowledge_needs_the_stall_rule():
    with pytest.raises(ConfigError, match="stall_knowledge: needs the stall rule"):
        from_mapping({"candidate_filter": "ring", "dyna": "sweep", "stall_knowledge": "block"})
    assert load_preset("fast").replace(stall_knowledge="block").stall_knowledge == "block"


def test_presets_and_readings_are_one_overlay_with_one_error_for_a_bad_base(tmp_path):
    from rbfnav.config import overlay
    from rbfnav.experiments.readings import READINGS_DIR, load_reading

    (tmp_path / "a.yaml").write_text("extends: b\neta: 0.5\n")
    (tmp_path / "b.yaml").write_text("extends: c\neta: 0.2\ngamma: 0.8\n")
    (tmp_path / "c.yaml").write_text("gamma: 0.7\nspeed: 0.01\n")
    fields, chain = overlay(tmp_path, "a", "preset")
    assert fields == {"eta": 0.5, "gamma": 0.8, "speed": 0.01} and chain == ["a", "b", "c"]
    (tmp_path / "c.yaml").write_text("extends: a\n")
    with pytest.raises(ConfigError, match=r"preset 'a' extends itself: a -> b -> c -> a"):
        overlay(tmp_path, "a", "preset")
    (tmp_path / "c.yaml").write_text("extends: zz\n")
    with pytest.raises(ConfigError, match=r"unknown preset 'zz' \(presets: a, b, c\)"):
        overlay(tmp_path, "a", "preset")
    # the readings are the same overlay: their base's fields under their own
    wide = load_reading("wide-rbf")
    paper = load_reading("paper")
    assert wide.based_on == "paper" and wide.fields == {**paper.fields, **wide.own}
    fields, chain = overlay(READINGS_DIR, "wide-rbf", "reading", lambda d, p: d["config"])
    assert fields == wide.fields and chain == ["wide-rbf", "paper"]


def test_key_values_read_each_value_as_yaml_and_name_a_bad_item():
    from rbfnav.config.yamlfile import key_values

    assert key_values(["ring_range=1.5", "bypass=random", "robot_noise=0"]) == {
        "ring_range": 1.5,
        "bypass": "random",
        "robot_noise": 0,
    }
    assert from_mapping(key_values(["ring_range=1.5"]), load_preset("fast")).ring_range == 1.5
    for bad in ("ring_range", "=1.5", "eta=[1"):
        with pytest.raises(ConfigError, match="--set"):
            key_values([bad])

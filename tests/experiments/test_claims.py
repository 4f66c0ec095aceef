"""The claims' rules and verdicts on hand-made experiments."""

from rbfnav.experiments.claims import CLAIMS, judge_claims, verdict


def exp(figure, variant, median=None, reached=0.0, reading="paper", final=None, met0=0):
    return {
        "reading": reading,
        "figure": figure,
        "map": {"fig5": "paper-fig5", "fig6": "paper-fig6"}.get(figure, "paper-" + figure),
        "variant": variant,
        "median_episodes": median,
        "reached_fraction": reached,
        "met_before_learning": met0,
        "final": final,
    }


def by_name(claims, name):
    return next(c for c in claims if c["claim"] == name)


def test_verdicts_across_readings():
    assert verdict({"paper": True, "wide-rbf": True}) == "reproduced"
    assert verdict({"paper": True, "wide-rbf": False}) == "reproduced under reading paper"
    assert verdict({"paper": True, "a": True, "b": False}) == "reproduced under readings paper, a"
    assert verdict({"paper": False, "wide-rbf": False}) == "not reproduced under any reading"
    assert verdict({"paper": True}) == "reproduced under reading paper"
    assert verdict({"paper": None}) == "not judged"
    # the library's defaults are reported, not counted
    assert verdict({"paper": True, "defaults": False}) == "reproduced under reading paper"


def test_fig3_needs_negative_five_times_faster_and_reached():
    fast = [exp("fig3", "basic", None, 0.0), exp("fig3", "negative", 60.0, 0.8)]
    slow = [exp("fig3", "basic", 200.0, 1.0), exp("fig3", "negative", 60.0, 0.8)]
    met0 = [exp("fig3", "basic", 0.0, 1.0, met0=20), exp("fig3", "negative", 0.0, 1.0, met0=20)]
    assert by_name(judge_claims(fast, {}, ["paper"]), "fig3")["readings"]["paper"]["holds"] is True
    assert by_name(judge_claims(slow, {}, ["paper"]), "fig3")["readings"]["paper"]["holds"] is False
    j = by_name(judge_claims(met0, {}, ["paper"]), "fig3")
    assert j["readings"]["paper"]["holds"] is None and j["verdict"] == "not judged"


def test_fig4_compares_final_success_with_basic():
    def runs(neg, stuck):
        return [
            exp("fig4", "basic", final={"success_rate": 0.6}),
            exp("fig4", "negative", final={"success_rate": neg}),
            exp("fig4", "negative+stuck", final={"success_rate": stuck}),
        ]

    assert by_name(judge_claims(runs(0.3, 0.4), {}, ["paper"]), "fig4")["verdict"].startswith(
        "reproduced"
    )
    assert by_name(judge_claims(runs(0.3, 0.55), {}, ["paper"]), "fig4")["verdict"] == (
        "not reproduced"
    )


def test_gradual_and_the_claims_that_were_not_run_are_left_out():
    runs = [exp("fig6", "basic", None, 0.05), exp("fig6", "gradual", 400.0, 0.7)]
    claims = judge_claims(runs, {}, ["paper"])
    assert [c["claim"] for c in claims] == ["fig6"]
    assert claims[0]["readings"]["paper"]["holds"] is True


def test_safe_compares_contacts_and_clearance_with_the_potential_field():
    final = {"contacts_per_rollout": 0.2, "clearance_median": 0.25}
    runs = [exp("fig5", "bypass-random", final=final)]
    pf = {("paper-fig5", "PotentialField"): {"clearance_median": 0.3}}
    assert by_name(judge_claims(runs, pf, ["paper"]), "safe")["readings"]["paper"]["holds"]
    far = {("paper-fig5", "PotentialField"): {"clearance_median": 0.5}}
    assert not by_name(judge_claims(runs, far, ["paper"]), "safe")["readings"]["paper"]["holds"]


def test_the_safe_rule_on_the_bodys_clearance_is_the_rule_set_on_the_centres():
    """c >= 0.75 c_PF - 0.025 on the body's clearance is c + r >= 0.75 (c_PF + r) on the centre's
    (r = 0.1 m): free-candidates' 0.102 against 0.163 holds (0.202 against 0.263 by centre)."""
    for c, pf, centre_rule in [(0.102, 0.163, True), (0.09, 0.163, False), (0.2, 0.3, True)]:
        runs = [
            exp("fig5", "bypass-random", final={"contacts_per_rollout": 0.0, "clearance_median": c})
        ]
        planners = {("paper-fig5", "PotentialField"): {"clearance_median": pf}}
        holds = by_name(judge_claims(runs, planners, ["paper"]), "safe")["readings"]["paper"][
            "holds"
        ]
        assert holds == centre_rule == (c + 0.1 >= 0.75 * (pf + 0.1))


def test_every_claim_has_words_and_a_rule():
    assert len({c.name for c in CLAIMS}) == len(CLAIMS) >= 6
    assert all(c.text and c.rule for c in CLAIMS)

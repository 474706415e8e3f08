"""The paper-72 physical batch: one file per scenario, kept and skipped on rerun, rows and a docs section."""

import dataclasses
import json

import pytest

from benchmarks import physical_paper as pp
from socialmdp.rewards import AgentType, PhysicalGoal


@pytest.fixture
def light(monkeypatch):
    """The batch on light stand-ins for the paper's scenarios: their arrangements, with one-object goals and
    both robots at level 0 (the machinery under test does not depend on what is planned; a paper goal's
    first decision alone takes 10-20 s)."""
    def scenario(number, yellow_level=pp.YELLOW_LEVEL):
        s = pp.paper_scenario(number).with_levels(0, 0)
        return dataclasses.replace(s, yellow=AgentType(PhysicalGoal.parse("bucket->tree"), s.yellow.social),
                                   red=AgentType(PhysicalGoal.parse("log->construction_site"), s.red.social))
    monkeypatch.setattr(pp, "batch_scenario", scenario)


def _refuse(*args):
    raise AssertionError(f"scenario {args[0]} was run again though it is stored")


def test_the_batch_writes_one_file_per_scenario_and_skips_them_on_rerun(light, tmp_path, monkeypatch):
    lines = []
    docs = pp.run_batch(tmp_path, [1, 2], steps=2, progress=lines.append)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scenario_01.json", "scenario_02.json"]
    assert pp.scenario_row(docs[0])["steps"] == 2
    assert [d["scenario"]["number"] for d in docs] == [1, 2]
    assert all(len(d["steps"]) == 2 for d in docs)
    assert sum(line.startswith(("1/2 scenario", "2/2 scenario")) for line in lines) == 2
    monkeypatch.setattr(pp, "run_entry", _refuse)
    again = pp.run_batch(tmp_path, [1, 2], steps=2, progress=lines.append)
    assert again == docs and "2 stored" in lines[-3]
    assert pp.discrete_twins(docs, tmp_path / "discrete", steps=2) == [True, True]
    other = json.loads(json.dumps(docs[1]))
    other["steps"][0]["actions"]["red"] = "noop" if other["steps"][0]["actions"]["red"] != "noop" else "up"
    assert pp.discrete_twins([other], tmp_path / "discrete", steps=2) == [False]


def test_a_file_cut_short_or_of_other_settings_is_run_again(light, tmp_path, monkeypatch):
    pp.run_batch(tmp_path, [2], steps=1)
    path = pp.entry_path(tmp_path, 2)
    path.write_text(path.read_text()[:100])
    ran = []
    monkeypatch.setattr(pp, "run_entry", lambda n, *rest: ran.append(n) or _fake_doc(n))
    pp.run_batch(tmp_path, [2], steps=1)
    key = pp.physical_key(pp.batch_scenario(2), pp.batch_settings(1))
    path.write_text(json.dumps({**_fake_doc(2), "batch": {"schema": pp.SCHEMA, "run": key}}))
    pp.run_batch(tmp_path, [2], steps=1)     # stored and of the same key: kept
    pp.run_batch(tmp_path, [2], steps=3)     # another cap: another run
    assert ran == [2, 2]
    path.write_text(json.dumps({**_fake_doc(2), "batch": {"schema": pp.SCHEMA, "run": key}}))
    monkeypatch.setattr(pp, "physical_key", lambda *a: {**key, "physical_inputs": "0" * 16})
    pp.run_batch(tmp_path, [2], steps=1)     # other models or gains: another run
    assert ran == [2, 2, 2]


def _fake_doc(number, divergences=(), pushes=()):
    """A trajectory document with only what the rows read."""
    totals = {k: 0 for k in ("steps", "observed_steps", "matching_steps", "pushes", "pushes_delivered",
                             "pushes_partial", "pushes_failed", "time_limit_steps", "failed_commands",
                             "reissued_unchanged", "faults")}
    goal = {"goal": "tree", "physical": {"at_end": True}}
    return {"scenario": {"number": number, "yellow": {"level": 2}, "red": {"level": 2}}, "ended": "done",
            "freezes": {"runs": [{"category": "freeze"}, {"category": "blocking"}, {"category": "blocking"}]},
            "physical_report": {"totals": totals, "goals": {"yellow": goal, "red": goal},
                                "divergences": list(divergences), "pushes": list(pushes),
                                "time_limit_steps": [4]}}


def test_rows_count_freezes_apart_from_blocking_and_list_each_imperfection():
    push = {"t": 3, "robot": "red", "object": "log", "from": [5, 5], "intended": [4, 5], "observed": [5, 5],
            "result": "failed", "outcome": "timeout", "reason": "lost contact"}
    delivered = dict(push, t=1, result="delivered")
    diverged = {"t": 3, "entities": {"log": {"intended": [4, 5], "observed": [5, 5]}}}
    doc = _fake_doc(7, [diverged], [delivered, push])
    row = pp.scenario_row(doc)
    assert (row["scenario"], row["levels"], row["freezes"], row["blocking"]) == (7, "2/2", 1, 2)
    flaws = pp.imperfections(doc)
    assert [(f["t"], f["what"]) for f in flaws] == [(3, "push failed"), (3, "step mismatch"),
                                                    (4, "time limit")]
    assert flaws[0]["detail"] == ("red pushed the log (5, 5) -> (4, 5), ended at (5, 5) "
                                  "(timeout: lost contact)")


def test_the_docs_section_replaces_its_last_version_and_keeps_the_rest(tmp_path):
    path = tmp_path / "EVAL.md"
    path.write_text("# Evaluation\n\nThe observers' text.\n")
    pp.write_section(path, "## The paper's 72 under MuJoCo\n\nfirst\n")
    pp.write_section(path, "## The paper's 72 under MuJoCo\n\nsecond\n")
    text = path.read_text()
    assert text.startswith("# Evaluation\n\nThe observers' text.\n")
    assert "second" in text and "first" not in text and text.count(pp.BEGIN) == 1


@pytest.mark.parametrize("argv", [["--scenarios", "73"], ["--scenarios", "0"]])
def test_scenarios_outside_the_paper_are_refused(argv, tmp_path):
    with pytest.raises(SystemExit):
        pp.main(["--out", str(tmp_path), *argv])

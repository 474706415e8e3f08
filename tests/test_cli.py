"""The command line: listing scenarios, running one, and byte-identical reruns."""

import json

from socialmdp.cli import main


def test_scenarios_lists_72(capsys):
    assert main(["scenarios"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 72 and lines[34].startswith("#35")


def test_scenarios_of_one_draws_it_and_refuses_a_number_beyond_the_72(capsys):
    assert main(["scenarios", "--scenario", "35"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("#35") and len(out) == 1 + 11                # the line, then the 11 x 11 map
    assert main(["scenarios", "--scenario", "73"]) == 2                   # it printed nothing, status 0
    assert "scenario must be between 1 and 72, got 73" in capsys.readouterr().err


def run_small(tmp_path, name, *extra):
    scenario = tmp_path / "s.toml"
    scenario.write_text('layout = "small5"\nsteps = 3\n[yellow]\ngoal = "axe->tree"\nsocial = "cooperation"\n'
                        'level = 1\n[red]\ngoal = "axe->construction_site"\nlevel = 0\n')
    out = tmp_path / name
    code = main(["run", "--file", str(scenario), "--horizon", "4", "--seed", "3", "--out", str(out), *extra])
    return code, out


def test_run_writes_the_trajectory(tmp_path, capsys):
    code, out = run_small(tmp_path, "a.json")
    assert code == 0
    printed = capsys.readouterr().out
    assert "step  0" in printed and "thinks the other wants" in printed
    doc = json.loads(out.read_text())
    assert doc["schema_version"] == 1
    assert len(doc["steps"]) == 3
    step = doc["steps"][0]
    assert set(step["cells"]) == {"yellow", "red", "axe"}
    assert set(step["actions"]) == {"yellow", "red"}
    assert step["beliefs"]["red"] is None                          # level 0 keeps no belief
    assert abs(sum(step["beliefs"]["yellow"]["social"].values()) - 1) < 1e-9
    assert len(step["beliefs"]["yellow"]["joint"]) == len(doc["hypotheses"])
    assert step["seconds"]["yellow"] >= 0


def test_same_seed_same_file(tmp_path):
    _, a = run_small(tmp_path, "a.json", "--no-timings")
    _, b = run_small(tmp_path, "b.json", "--no-timings")
    assert a.read_bytes() == b.read_bytes()


def test_bad_input_exits_2_with_a_message(tmp_path, capsys):
    assert main(["run", "--scenario", "99"]) == 2
    assert "between 1 and 72, got 99" in capsys.readouterr().err
    assert main(["run", "--scenario", "1", "--layout", str(tmp_path / "none.txt")]) == 2


def test_a_level_above_the_maximum_is_refused_with_exit_2(capsys):
    from socialmdp.cli import main

    assert main(["run", "--scenario", "3", "--yellow-level", "99", "--steps", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["socialmdp: error: yellow level must be an integer from 0 to 4, got 99"]


def test_the_freeze_line_names_cycles_and_reports_blocking_apart():
    from socialmdp.cli import describe_freezes
    from socialmdp.world.freezes import Freeze

    line = describe_freezes([Freeze(0, 3, 10, "cycle", period=5), Freeze(1, 0, 6, category="blocking")], 5)
    frozen, blocking = line.split("; ")
    assert frozen.startswith("freezes") and "yellow goes round a loop of 5 states steps 3-12" in frozen
    assert blocking.startswith("blocking") and "red waits steps 0-5" in blocking
    assert describe_freezes([], 5).startswith("freezes: none")


def test_run_keeps_the_paper_objects_off_the_edge_with_an_object_margin(tmp_path, capsys):
    out = tmp_path / "ring.json"
    assert main(["run", "--scenario", "35", "--object-margin", "1", "--steps", "1", "--horizon", "2",
                 "--no-timings", "--out", str(out)]) == 0
    assert json.loads(out.read_text())["layout"]["object_margin"] == 1
    assert main(["run", "--file", str(tmp_path / "s.toml"), "--object-margin", "1"]) == 2
    assert "--object-margin 1" in capsys.readouterr().err

"""A participant's CSV: complete and on the scale, or refused with one line naming the problem; the folder of
submissions read back as the evaluation's ratings (means, the original's robots)."""

import numpy as np
import pytest

from socialmdp.study.data import load_study, parse_submission, read_study_ratings
from tests.study.conftest import answers_csv, scripted


def test_a_complete_submission_parses_with_the_original_robots(study):
    s = load_study(study)
    text = answers_csv(study, "P001", 2)
    sub = parse_submission(text, s, "P001", participant="P001")
    assert sub.participant == "P001" and sub.list == 2
    assert len(sub.rows) == 2 * 2 * 2  # 2 videos x 2 steps x 2 robots
    swap = [r for r in sub.rows if r["variant"] == "swap"]
    assert swap and all(r["robot"] != r["shown_as"] for r in swap)


@pytest.mark.parametrize("edit, message", [
    (lambda t: t.replace(",91,", ",101,", 1), "confidence cooperation=101 is outside the scale 0-100"),
    (lambda t: t.replace(",91,", ",-3,", 1), "confidence cooperation=-3 is outside the scale 0-100"),
    (lambda t: t.replace(",91,", ",nan,", 1), "outside the scale"),
    (lambda t: t.replace(",91,", ",lots,", 1), "must be numbers"),
    (lambda t: "\n".join(t.splitlines()[:-1]) + "\n",
     "missing steps: video .* has no answer for red at step 2"),
    (lambda t: t + t.splitlines()[-1] + "\n", "answered twice"),
    (lambda t: t.replace("construction_site", "moon", 1), "goal 'moon' is not one of"),
    (lambda t: t.replace("P001", "P002"), "participant P002 in the submission of P001"),
    (lambda t: t.replace("P001", "../etc"), "participant id '../etc' is not valid"),
    (lambda t: t.replace("participant,", "who,", 1), "missing column 'participant'"),
    (lambda t: t.splitlines()[0] + "\n", "no answers"),
])
def test_a_bad_submission_is_refused_with_one_line(study, edit, message):
    text = edit(answers_csv(study, "P001", 1))
    with pytest.raises(ValueError, match=message) as e:
        parse_submission(text, load_study(study), "P001", participant="P001")
    assert "\n" not in str(e.value)


def test_a_video_of_another_list_is_refused(study):
    s = load_study(study)
    text = answers_csv(study, "P001", 1).replace(",1,1,", ",2,1,")  # says list 2, holds list 1's videos
    with pytest.raises(ValueError, match="list 1, but line 2 says 2|is not in list 2"):
        parse_submission(text, s, "P001")


def test_the_data_folder_becomes_mean_ratings_per_scenario_step_and_robot(study):
    (study / "data" / "P001.csv").write_text(answers_csv(study, "P001", 1))
    doubled = lambda v, t, r: {k: (2 * x if k != "goal" and x <= 50 else x)  # noqa: E731
                               for k, x in scripted(v, t, r).items()}
    (study / "data" / "P002.csv").write_text(answers_csv(study, "P002", 1, answer=doubled))
    data = read_study_ratings(study / "data", known=range(1, 73))
    r = data.ratings
    assert data.participants == ("P001", "P002")
    assert sorted(set(r.scenario.tolist())) == [1, 2] and set(r.step.tolist()) == {1, 2}
    assert len(r.scenario) == 2 * 2 * 2  # scenario x step x robot, averaged over the two
    s = load_study(study)
    vid = s.lists[0][0]
    v = s.videos[vid]
    row = (r.scenario == v.scenario) & (r.step == 2) & (r.robot == ["yellow", "red"].index(v.role_of("red")))
    one = scripted(v.to_json(), 2, "red")
    expected = [(one[c] + (2 * one[c] if one[c] <= 50 else one[c])) / 2 for c in
                ("neutral", "cooperation", "conflict", "competition", "coercion", "exchange")]
    np.testing.assert_allclose(r.social[row][0], expected)
    assert len(data.last["scenario"]) == 2 * 2 * 2  # participants x videos x robots at the last step


def test_a_bad_file_in_the_data_folder_stops_the_reading(study):
    (study / "data" / "P001.csv").write_text(answers_csv(study, "P001", 1, drop=1))
    with pytest.raises(ValueError, match="P001.csv: missing steps"):
        read_study_ratings(study / "data", known=range(1, 73))


def test_unknown_scenarios_and_empty_folders_are_refused(study):
    with pytest.raises(ValueError, match="no submission"):
        read_study_ratings(study / "data", known=range(1, 73))
    (study / "data" / "P001.csv").write_text(answers_csv(study, "P001", 1))
    with pytest.raises(ValueError, match="scenario 2, which is not evaluated|scenario 1, which is not"):
        read_study_ratings(study / "data", known=[5])
    with pytest.raises(ValueError, match="not a study's data folder"):
        read_study_ratings(study, known=[1, 2])


def test_a_participant_file_is_also_a_ratings_csv_of_the_existing_format(study, tmp_path):
    from socialmdp.inference.experiments.evaluation import read_human_ratings

    path = tmp_path / "P001.csv"
    path.write_text(answers_csv(study, "P001", 2))
    sub = parse_submission(path.read_text(), load_study(study), "P001")
    old = read_human_ratings(path, known=range(1, 73))
    assert old.scenario.tolist() == [r["scenario"] for r in sub.rows]
    assert old.robot.tolist() == [["yellow", "red"].index(r["robot"]) for r in sub.rows]  # the original's
    assert old.step.tolist() == [r["step"] for r in sub.rows]

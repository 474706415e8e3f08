"""The study end to end in a real browser: headless Chromium (Debian's chromium and chromium-driver, through
Selenium) plays a scripted participant through consent, instructions and two videos, answering after every
step; the pilot server stores the submission; ``evaluate --human-ratings STUDY/data`` reports those ratings
back. 23 s on this project's 2-core machine when idle (50-60 s when seven agents share it), so it runs in
the default suite."""

from __future__ import annotations

import csv
import io
import shutil
import threading

import pytest

from socialmdp.cli import main
from socialmdp.scenarios import paper_scenarios
from socialmdp.study.data import load_study, read_submission
from socialmdp.study.design import list_of
from tests.study.conftest import NO_JSPSYCH, SOCIAL, jspsych_installed, scripted

webdriver = pytest.importorskip("selenium.webdriver",
                                reason="selenium is not installed (pip install -e '.[dev]')")
CHROMIUM = next((p for p in map(shutil.which, ("chromium", "chromium-browser", "google-chrome")) if p), None)
CHROMEDRIVER = shutil.which("chromedriver")
pytestmark = [
    pytest.mark.skipif(CHROMIUM is None or CHROMEDRIVER is None,
                       reason="needs Chromium and its driver (Debian: apt-get install chromium "
                              "chromium-driver; make setup does it as root)"),
    pytest.mark.skipif(not jspsych_installed(), reason=NO_JSPSYCH),
]
PARTICIPANT = "P002"  # list_of("P002", 3) == 2: the mirror of one video and the swap of the other


def chromium(tmp_path):
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--mute-audio",
                 "--autoplay-policy=no-user-gesture-required", "--window-size=1280,800",
                 f"--user-data-dir={tmp_path / 'chromium'}"):
        options.add_argument(flag)
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


def true_goal(scenario: int, role: str) -> str:
    s = paper_scenarios()[scenario - 1]
    return getattr(s, role).goal.label


def answer_for(video: dict, step: int, shown: str) -> dict:
    """The scripted answer: `scripted` confidences; the true goal for the robot shown yellow, another for
    red."""
    a = scripted(video, step, shown)
    truth = true_goal(video["scenario"], video["roles"][0 if shown == "yellow" else 1])
    a["goal"] = truth if shown == "yellow" else next(g for g in video["goals"] if g != truth)
    return a


def play(driver, url: str, order, videos: dict) -> None:
    """A scripted participant: consent, instructions, then every video of ``order``, answering `answer_for`
    after every step (and checking that the video is paused there, and that an empty answer is refused)."""
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import Select, WebDriverWait

    wait = WebDriverWait(driver, 30)
    driver.get(url)
    wait.until(lambda d: d.find_elements(By.XPATH, "//button[contains(., 'I agree')]"))[0].click()
    for _ in range(2):  # the instructions' two pages
        wait.until(lambda d: d.find_elements(By.ID, "jspsych-instructions-next"))[0].click()
    for vid in order:
        video = videos[vid]
        button = wait.until(lambda d: [b for b in d.find_elements(By.CSS_SELECTOR, ".smdp-play")
                                       if b.is_displayed()])
        button[0].click()
        for step in range(1, len(video["pauses"]) + 1):
            asking = wait.until(lambda d: d.execute_script("return document.body.dataset.smdpAsking"))
            assert asking == f"{vid}:{step}"
            paused, now = driver.execute_script(
                "const v = document.querySelector('video.smdp-video'); return [v.paused, v.currentTime];")
            assert paused and now == pytest.approx(video["pauses"][step - 1], abs=1e-3)
            if step == 1:  # an empty answer is refused in the page, and the video stays paused
                driver.find_element(By.CSS_SELECTOR, ".smdp-continue").click()
                assert "rate at least one" in driver.find_element(By.CSS_SELECTOR, ".smdp-error").text
                assert driver.execute_script("return document.body.dataset.smdpAsking") == asking
            values = {f"{shown}:{name}": answer_for(video, step, shown)[name]
                      for shown in ("yellow", "red") for name in SOCIAL}
            driver.execute_script(  # the sliders, as dragging them would leave them
                "for (const [name, value] of Object.entries(arguments[0])) {"
                "  const e = document.querySelector(`input[name='${name}']`);"
                "  e.value = value; e.dispatchEvent(new Event('input', {bubbles: true})); }", values)
            for shown in ("yellow", "red"):
                goal = answer_for(video, step, shown)["goal"]
                Select(driver.find_element(By.NAME, f"{shown}:goal")).select_by_value(goal)
            driver.find_element(By.CSS_SELECTOR, ".smdp-continue").click()
            wait.until(lambda d, before=asking:
                       d.execute_script("return document.body.dataset.smdpAsking") != before)
    wait.until(lambda d: d.execute_script("return document.body.dataset.finished"))


def test_a_scripted_participant_plays_the_study_and_evaluate_reads_the_ratings_back(study, served, tmp_path,
                                                                                   capsys):
    from selenium.webdriver.common.by import By

    assert list_of(PARTICIPANT, 3) == 2
    meta = load_study(study)
    videos = {k: v.to_json() for k, v in meta.videos.items()}
    order = meta.lists[1]
    assert {videos[i]["variant"] for i in order} == {"mirror", "swap"}
    driver = chromium(tmp_path)
    try:
        play(driver, f"{served}/index.html?participant={PARTICIPANT}", order, videos)
        # the page hashed the id as Python does
        assert driver.execute_script("return window.socialmdpStudy.list") == 2
        assert driver.execute_script("return document.body.dataset.finished") == "saved"
        assert "your answers are saved" in driver.find_element(By.TAG_NAME, "body").text
    finally:
        driver.quit()

    stored = study / "data" / f"{PARTICIPANT}.csv"
    sub = read_submission(stored, meta)  # what the page sent passes the same checks
    assert sub.list == 2 and [r["video"] for r in sub.rows][::4] == list(order)
    for r in sub.rows:
        a = answer_for(videos[r["video"]], r["step"], r["shown_as"])
        assert [r[c] for c in SOCIAL] == [a[c] for c in SOCIAL] and r["goal"] == a["goal"]

    out = tmp_path / "evaluation"
    assert main(["evaluate", "--scenarios", "1,2", "--steps", "2", "--observers", "social_mdp",
                 "--horizon", "2", "--observer-horizon", "2",  # short plans: the ratings are under test
                 "--no-targets", "--curves", "1,2", "--human-ratings", str(study / "data"),
                 "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert f"1 participant(s) ({PARTICIPANT}), 8 rated scenario steps and robots" in printed
    back = list(csv.DictReader(io.StringIO((out / "human_ratings_discrete.csv").read_text())))
    assert len(back) == 8
    for row in back:
        vid = next(i for i in order if videos[i]["scenario"] == int(row["scenario"]))
        shown = ("yellow", "red")[videos[vid]["roles"].index(row["robot"])]  # a swap exchanges them
        a = answer_for(videos[vid], int(row["step"]), shown)
        assert [float(row[c]) for c in SOCIAL] == [a[c] for c in SOCIAL]
    # Table II's human row: cooperation always on top; the right goal for half of the robots
    truths = [getattr(paper_scenarios()[videos[i]["scenario"] - 1], role).social.value
              for i in order for role in ("yellow", "red")]
    human = next(line for line in printed.splitlines() if line.startswith("| Human (ours)"))
    cells = [c.strip(" *") for c in human.strip("|").split("|")]
    columns = dict(zip(["cooperation", "conflict", "competition", "coercion", "exchange", "overall",
                        "physical", "neutral"], cells[1:]))
    assert columns["physical"] == "0.500"
    assert columns["cooperation"] == ("1.000" if "cooperation" in truths else "n/a")
    for x in ("conflict", "competition", "coercion", "exchange", "neutral"):
        assert columns[x] == ("0.000" if x in truths else "n/a")
    for kind in ("human_correlation_discrete.csv", "table2_human_discrete.csv", "human_scatter_discrete.png",
                 "curves_discrete.png"):
        assert (out / kind).is_file()


@pytest.mark.slow
def test_when_the_server_does_not_store_the_answers_the_page_offers_them_to_download(study, tmp_path):
    """A static server that cannot take a POST (501): the answers are not lost, the last page offers the CSV,
    and it is a complete submission."""
    from functools import partial
    from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer

    from selenium.webdriver.common.by import By

    from socialmdp.study.data import parse_submission

    handler = partial(SimpleHTTPRequestHandler, directory=str(study))
    handler.log_message = lambda *a: None
    srv = ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=srv.serve_forever, daemon=True)
    thread.start()
    meta = load_study(study)
    videos = {k: v.to_json() for k, v in meta.videos.items()}
    driver = chromium(tmp_path)
    try:
        play(driver, f"http://127.0.0.1:{srv.server_address[1]}/index.html?participant=P9&list=1",
             meta.lists[0], videos)
        assert driver.execute_script("return document.body.dataset.finished") == "failed"
        link = driver.find_element(By.CSS_SELECTOR, "a.smdp-download")
        assert link.get_attribute("download") == "P9.csv"
        text = driver.execute_async_script(
            "fetch(arguments[0]).then(r => r.text()).then(arguments[1]);", link.get_attribute("href"))
    finally:
        driver.quit()
        srv.shutdown()
        srv.server_close()
        thread.join(5)
    sub = parse_submission(text, meta, "download", participant="P9")
    assert sub.list == 1 and len(sub.rows) == 8
    assert list((study / "data").iterdir()) == []


@pytest.mark.slow
def test_a_participant_who_declines_consent_sees_so_and_nothing_is_stored(study, served, tmp_path):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    driver = chromium(tmp_path)
    try:
        driver.get(f"{served}/index.html?participant=P003")
        wait = WebDriverWait(driver, 30)
        wait.until(lambda d: d.find_elements(By.XPATH, "//button[contains(., 'I do not agree')]"))[0].click()
        wait.until(lambda d: d.execute_script("return document.body.dataset.finished"))
        assert driver.execute_script("return document.body.dataset.finished") == "declined"
        assert "chose not to take part" in driver.find_element(By.TAG_NAME, "body").text
    finally:
        driver.quit()
    assert list((study / "data").iterdir()) == []

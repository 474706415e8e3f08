"""``socialmdp study --stimuli DIR --out STUDY``: a self-contained static web experiment from a rendered set.

The study folder holds everything a browser needs, nothing from a CDN:

    index.html, experiment.js, plugin-video-steps.js, study.css   the page (from socialmdp/study/web/)
    consent.html, instructions.html                              editable templates
    config.js, study.json                                        the videos, lists and scale (page / Python)
    lists/list_NN.json                                           each list's videos, in order
    videos/                                                      the MP4s and posters, copied
    lib/jspsych/                                                 jsPsych and its plugins, from node_modules
    data/                                                        one CSV per participant (the server's)

It is written to a hidden folder beside ``STUDY`` and renamed when complete, so a failed build leaves nothing.
"""

from __future__ import annotations

import json
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

from socialmdp.study.data import DATA_COLUMNS, DATA_DIR, STUDY_FILE, STUDY_KIND, STUDY_SCHEMA_VERSION
from socialmdp.study.design import trial_lists
from socialmdp.study.stimulus_set import MANIFEST_NAME, read_stimulus_set, sha256_file

WEB = Path(__file__).parent / "web"
#: The page's own files, copied as they are.
PAGE_FILES = ("experiment.js", "plugin-video-steps.js", "study.css")
#: The templates a lab edits (``--consent`` and ``--instructions`` replace them).
TEMPLATES = ("consent.html", "instructions.html")
#: jsPsych's browser builds: the file in the study -> its path under node_modules.
LIBRARIES = {
    "jspsych.js": "jspsych/dist/index.browser.min.js",
    "jspsych.css": "jspsych/css/jspsych.css",
    "plugin-html-button-response.js": "@jspsych/plugin-html-button-response/dist/index.browser.min.js",
    "plugin-instructions.js": "@jspsych/plugin-instructions/dist/index.browser.min.js",
    "plugin-preload.js": "@jspsych/plugin-preload/dist/index.browser.min.js",
    "plugin-call-function.js": "@jspsych/plugin-call-function/dist/index.browser.min.js",
}
#: How the page saves: POST to ``socialmdp study serve`` (or any server with the same ``submit`` endpoint),
#: a download link (a static host), or JATOS's ``submitResultData``.
SAVE_METHODS = ("server", "download", "jatos")
SCALE = (0, 100)


def node_modules() -> Path:
    """Where jsPsych is installed: ``$SOCIALMDP_NODE_MODULES``, else ``socialmdp/study/web/node_modules``
    (``make setup`` runs ``npm ci`` there)."""
    return Path(os.environ.get("SOCIALMDP_NODE_MODULES", WEB / "node_modules"))


def library_versions(modules: Path) -> dict[str, str]:
    """The installed version of each npm package the study copies.

    Raises:
        ValueError: a package is missing (the message says how to install it).
    """
    versions = {}
    for rel in LIBRARIES.values():
        package = "/".join(rel.split("/")[:2]) if rel.startswith("@") else rel.split("/")[0]
        meta = modules / package / "package.json"
        if not (meta.is_file() and (modules / rel).is_file()):
            raise ValueError(f"jsPsych is not installed ({modules / rel} is missing): run `make setup`, or "
                             f"`npm ci --prefix {WEB}`")
        versions[package] = json.loads(meta.read_text(encoding="utf-8"))["version"]
    return versions


@dataclass(frozen=True)
class StudyOptions:
    """How a study is built.

    Attributes:
        lists: Number of counterbalanced lists (`socialmdp.study.design.trial_lists`).
        seed: Seeds the lists' orders.
        save: One of `SAVE_METHODS`.
        title: The page's title.
        consent: A consent page to use instead of the template.
        instructions: Instructions to use instead of the template.
    """

    lists: int = 6
    seed: int = 0
    save: str = "server"
    title: str = "Robots study"
    consent: Path | None = None
    instructions: Path | None = None

    def check(self) -> None:
        if self.lists < 1:
            raise ValueError(f"--lists must be >= 1, got {self.lists}")
        if self.save not in SAVE_METHODS:
            raise ValueError(f"--save must be one of {', '.join(SAVE_METHODS)}, got {self.save!r}")
        for flag, path in (("--consent", self.consent), ("--instructions", self.instructions)):
            if path is not None and not Path(path).is_file():
                raise ValueError(f"{flag} {str(path)!r} is not a file")


def check_out(out: Path) -> None:
    """Refuses an output that exists and is not an empty folder (a study is never rebuilt over its data)."""
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise ValueError(f"--out {str(out)!r} exists and is not an empty folder: choose a new one "
                         f"(a study is never written over another, nor over its data)")


def build_study(stimuli: str | Path, out: str | Path, options: StudyOptions = StudyOptions()) -> Path:
    """Writes the study folder (see the module docstring) and returns it.

    Raises:
        ValueError: one line: a bad set (`read_stimulus_set`), an output in use, jsPsych not installed, a bad
            option. Nothing is left behind.
    """
    stimuli, out = Path(stimuli), Path(out)
    options.check()
    check_out(out)
    videos = read_stimulus_set(stimuli)
    modules = node_modules()
    versions = library_versions(modules)
    lists = trial_lists(videos, options.lists, options.seed)
    study = {
        "kind": STUDY_KIND, "schema_version": STUDY_SCHEMA_VERSION, "title": options.title,
        "scale": {"min": SCALE[0], "max": SCALE[1]}, "save": options.save, "columns": list(DATA_COLUMNS),
        "seed": options.seed, "lists": lists, "videos": [v.to_json() for v in videos],
        "stimuli": {"folder": str(stimuli.resolve()),
                    "manifest_sha256": sha256_file(stimuli / MANIFEST_NAME)},
        "software": versions,
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.parent / f".{out.name}.partial-{os.getpid()}"
    shutil.rmtree(tmp, ignore_errors=True)
    try:
        _write(tmp, stimuli, study, videos, options, modules)
        if out.is_dir():
            out.rmdir()  # empty, as check_out made sure
        os.replace(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out


def _write(tmp: Path, stimuli: Path, study: dict, videos, options: StudyOptions, modules: Path) -> None:
    (tmp / "videos").mkdir(parents=True)
    (tmp / "lib" / "jspsych").mkdir(parents=True)
    (tmp / "lists").mkdir()
    (tmp / DATA_DIR).mkdir()
    for v in videos:
        shutil.copy2(stimuli / v.file, tmp / "videos" / v.file)
        if v.poster and (stimuli / v.poster).is_file():
            shutil.copy2(stimuli / v.poster, tmp / "videos" / v.poster)
    for name, rel in LIBRARIES.items():
        shutil.copy2(modules / rel, tmp / "lib" / "jspsych" / name)
    for name in PAGE_FILES:
        shutil.copy2(WEB / name, tmp / name)
    for name, chosen in zip(TEMPLATES, (options.consent, options.instructions)):
        shutil.copy2(WEB / name if chosen is None else chosen, tmp / name)
    jatos = '<script src="jatos.js"></script>' if options.save == "jatos" else ""
    page = (WEB / "index.html").read_text(encoding="utf-8")
    page = page.replace("{{title}}", _html(options.title)).replace("{{jatos}}", jatos)
    (tmp / "index.html").write_text(page, encoding="utf-8")
    for i, ids in enumerate(study["lists"], start=1):
        (tmp / "lists" / f"list_{i:02d}.json").write_text(json.dumps(ids, indent=1) + "\n", encoding="utf-8")
    page_config = {**study, "videos": {v["id"]: v for v in study["videos"]}}
    page_config.pop("stimuli")
    (tmp / "config.js").write_text("window.SOCIALMDP_STUDY = " + json.dumps(page_config, indent=1) + ";\n",
                                   encoding="utf-8")
    (tmp / STUDY_FILE).write_text(json.dumps(study, indent=1) + "\n", encoding="utf-8")


def _html(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")

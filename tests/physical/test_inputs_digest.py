"""The digest of what physics depends on beyond the settings: models and gains, not their READMEs."""

import shutil

import controllers.factory
import socialmdp.stimuli.stimulus as stimulus
from socialmdp.physical import assets
from socialmdp.settings import ScenarioChoice


def _digest(monkeypatch, models, gains) -> str:
    monkeypatch.setattr(assets, "MODELS_DIR", models)
    monkeypatch.setattr(controllers.factory, "GAINS_FILE", gains)
    assets.physical_inputs_digest.cache_clear()
    try:
        return assets.physical_inputs_digest()
    finally:
        assets.physical_inputs_digest.cache_clear()


def test_a_model_file_or_a_gain_changes_the_digest_and_a_readme_does_not(tmp_path, monkeypatch):
    models, gains = tmp_path / "models", tmp_path / "gains.toml"
    shutil.copytree(assets.MODELS_DIR, models)
    shutil.copy(controllers.factory.GAINS_FILE, gains)
    before = _digest(monkeypatch, models, gains)
    assert len(before) == 16 and before == _digest(monkeypatch, models, gains)
    (models / "README.md").write_text("edited\n")
    assert _digest(monkeypatch, models, gains) == before
    arena = models / "arena" / "arena.xml"
    arena.write_text(arena.read_text().replace('timestep="0.004"', 'timestep="0.002"'))
    stepped = _digest(monkeypatch, models, gains)
    assert stepped != before
    gains.write_text(gains.read_text().replace("push_speed = 0.25", "push_speed = 0.15"))
    assert _digest(monkeypatch, models, gains) not in (before, stepped)


def test_a_videos_fingerprint_holds_the_digest(monkeypatch):
    job = stimulus.scenario_jobs([ScenarioChoice(number=35)])[0]
    assert job.params["physical_inputs"] == assets.physical_inputs_digest()
    monkeypatch.setattr(stimulus, "physical_inputs_digest", lambda: "0" * 16)   # other models or gains
    assert stimulus.scenario_jobs([ScenarioChoice(number=35)])[0].fingerprint() != job.fingerprint()

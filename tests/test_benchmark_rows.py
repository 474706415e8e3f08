"""A benchmark section measures its rows, or takes rows measured part by part from JSON files."""

import json

from benchmarks.run import measured_rows, table


def test_rows_come_from_the_named_files_when_the_variable_is_set(tmp_path, monkeypatch):
    parts = [tmp_path / "a.json", tmp_path / "b.json"]
    parts[0].write_text(json.dumps([{"world": "small5", "agreement": 0.5}]))
    parts[1].write_text(json.dumps([{"world": "corridor6", "agreement": 0.75}]))
    monkeypatch.setenv("SOME_ROWS", ",".join(map(str, parts)))
    rows = measured_rows("SOME_ROWS", lambda: [{"measured": True}])
    assert [r["world"] for r in rows] == ["small5", "corridor6"]
    assert "| corridor6 | 0.75 |" in table(rows)


def test_rows_are_measured_when_the_variable_is_unset(monkeypatch):
    monkeypatch.delenv("SOME_ROWS", raising=False)
    assert measured_rows("SOME_ROWS", lambda: [{"measured": True}]) == [{"measured": True}]


def test_rows_read_from_files_say_when_they_were_measured(tmp_path, monkeypatch):
    from benchmarks.run import rows_note

    part = tmp_path / "agree.json"
    part.write_text("[]")
    monkeypatch.setenv("SOME_ROWS", str(part))
    assert "agree.json" in rows_note("SOME_ROWS") and "UTC" in rows_note("SOME_ROWS")
    monkeypatch.delenv("SOME_ROWS")
    assert rows_note("SOME_ROWS") == ""


def test_the_identity_table_appears_only_with_its_rows(tmp_path, monkeypatch):
    from benchmarks.run import identity_part

    monkeypatch.delenv("IDENTITY_ROWS", raising=False)
    assert identity_part() == []
    part = tmp_path / "identity.json"
    part.write_text(json.dumps([{"levels": "2/2", "discrete_identical": 72, "cpu_ms_per_step_new": 54.4}]))
    monkeypatch.setenv("IDENTITY_ROWS", str(part))
    text = "\n".join(identity_part())
    assert "| 2/2 | 72 | 54.4 |" in text and "identity.json" in text

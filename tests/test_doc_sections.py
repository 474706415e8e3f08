"""Marked sections of a generated page: replaced in place, appended when new, found in page order."""

import pytest

from socialmdp.doc_sections import marked, marked_sections, markers, write_marked


def test_a_section_is_replaced_in_place_and_the_rest_of_the_page_kept(tmp_path):
    page = tmp_path / "P.md"
    write_marked(page, "one", "first")                       # a missing page is created
    page.write_text("# Title\n\n" + page.read_text() + "\nafter\n")
    write_marked(page, "one", "second")
    write_marked(page, "two", "other")
    text = page.read_text()
    assert text.startswith("# Title\n\n") and "\nafter\n" in text
    assert "first" not in text and text.count(markers("one")[0]) == 1
    assert marked_sections(text) == [marked("one", "second"), marked("two", "other")]
    assert text.index("after") < text.index(markers("two")[0])   # a new section goes at the end


def test_a_section_name_the_markers_cannot_hold_is_refused():
    with pytest.raises(ValueError, match="section name"):
        markers("two words")
    assert marked_sections("<!-- a: begin -->\nno end\n") == []

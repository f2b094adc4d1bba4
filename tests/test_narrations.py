"""The EPIC-KITCHENS CSV readers: list cells are parsed, never evaluated, and every bad row
(an oversized field, a hostile cell) is one line naming the file and line."""
import time

import pytest

from nlu_data.narrations import NarrationFileError, parse_list_cell, read_narrations

HEADER = "narration,verb,verb_class,nouns,noun_classes\n"


def write(tmp_path, rows: str):
    path = tmp_path / "narrations.csv"
    path.write_text(HEADER + rows, encoding="utf-8")
    return path


def test_list_cells_parse_like_python_literals():
    assert parse_list_cell("['cup', 'top:counter']") == ["cup", "top:counter"]
    assert parse_list_cell('[\'a\', "chef\'s knife",]') == ["a", "chef's knife"]
    assert parse_list_cell(" [13, 3] ") == [13, 3]
    assert parse_list_cell("[]") == []


@pytest.mark.parametrize("cell", ["[__import__('os').getcwd()]", "['a' 'b']", "[1,,2]", "['a'", "{'a'}",
                                  "[" + "[" * 50_000 + "]" * 50_000 + "]"])
def test_list_cells_that_are_not_plain_lists_are_refused(cell):
    with pytest.raises(ValueError):
        parse_list_cell(cell)


def test_a_huge_nouns_cell_is_one_line_error_quickly(tmp_path):
    path = write(tmp_path, "open door,open,3,\"['door', " + "'x' " * 12_500 + "]\",[3]\n")
    start = time.perf_counter()
    with pytest.raises(NarrationFileError) as caught:
        read_narrations(path)
    assert time.perf_counter() - start < 2
    message = str(caught.value)
    assert "narrations.csv:2: column nouns is not a list" in message and len(message) < 400


def test_a_field_over_the_csv_limit_is_a_clear_error(tmp_path):
    path = write(tmp_path, "open door,open,3,['door'],[3]\n" + "x" * 200_000 + ",open,3,['door'],[3]\n")
    with pytest.raises(NarrationFileError, match=r"narrations.csv:3: a field is longer than the 131072"):
        read_narrations(path)


@pytest.mark.parametrize("verb_class", ["\u00b2", "9" * 5000, "-1"])
def test_a_verb_class_that_is_not_a_plain_number_is_named(tmp_path, verb_class):
    path = write(tmp_path, f"open door,open,{verb_class},['door'],[3]\n")
    with pytest.raises(NarrationFileError, match="column verb_class is not a number") as caught:
        read_narrations(path)
    assert len(str(caught.value)) < 400

"""Readable results: sensible digits, units kept, Markdown that renders as a table and stays literal."""

import numpy as np
import pytest

from shaketable_lab.result_table import ResultTable, format_number, format_quantity, result_table


@pytest.mark.parametrize("value, text", [
    (0.0010000000000000228, "0.001"), (1576.055529716661, "1576"), (5.770289871029441e-06, "5.77 × 10⁻⁶"),
    (np.float64(2.0000000000000004), "2"), (np.int64(67), "67"), (True, "yes"), (None, "—"), (float("nan"), "—"),
    ((2.0, 2.0), "2, 2"), (np.array([3, 5, 7]), "3, 5, 7"), (np.array([], dtype=int), "none"), (-0.25, "−0.25"),
    (1.2e7, "1.2 × 10⁷"), (complex(-70.71, 62.3), "−70.71 + 62.3j")])
def test_format_number(value, text):
    assert format_number(value) == text


def test_format_quantity_picks_a_prefix_for_si_units_only():
    assert format_quantity(3.75e-8, "m") == "37.5 nm"
    assert format_quantity(0.00068, "A") == "680 µA"
    assert format_quantity(10_000.0, "Hz") == "10 kHz"
    assert format_quantity(0.319, "g") == "0.319 g" and format_quantity(12.5, "%") == "12.5%"
    with pytest.raises(ValueError, match="digits"):
        format_quantity(1.0, "m", digits=0)
    with pytest.raises(TypeError, match="value"):
        format_quantity("1", "m")


def test_a_mapping_becomes_quantity_value_rows_in_markdown_and_text():
    table = result_table({"FF* (A)": 2.0000000000000004, "J at FF = 0": 0.0010280594745022565,
                          "band (A)": (2.0, 2.0), "K_f | note": "a*b*c"})
    md = table._repr_markdown_()
    assert md.splitlines()[:2] == ["| quantity | value |", "|---|---|"]
    assert "| FF\\* (A) | 2 |" in md and "| J at FF = 0 | 0.001028 |" in md
    assert "K\\_f \\| note" in md and "a\\*b\\*c" in md  # no emphasis, no extra column
    assert "0.0010280594745022565" not in str(table) and "J at FF = 0  0.001028" in str(table)


def test_rows_of_dicts_keep_column_order_and_report_bad_input():
    table = result_table([{"k": 1, "|Y_k| (µm)": 100441.995}, {"k": 3, "|Y_k| (µm)": 0.0375401477}], digits=3)
    assert isinstance(table, ResultTable) and table.columns == ["k", "|Y_k| (µm)"]
    assert table.cells() == [["1", "100442"], ["3", "0.0375"]]
    assert table.to_frame().shape == (2, 2)
    with pytest.raises(TypeError, match="results"):
        result_table(3.0)
    with pytest.raises(ValueError, match="rows"):
        ResultTable([])

"""report_match: a report made again says what the committed one says when its numbers moved by
round-off (the last printed digit, a small fraction of their stated error), and not when a number
moved by a tenth of its error, a count changed, a digit was dropped or the words differ."""

from __future__ import annotations

from pathlib import Path

import pytest

from luding_analysis.jobs.report_match import ERROR_FRACTION, line_differences, report_differences

ROW = "| μ = 0.01, coulomb net | 0.1 | 3 | 0.5374 ± 0.0032 | 384 ± 70 | 1.23e+03 | 7.38 | +20.0% ± 0.5% |"


@pytest.mark.parametrize("made", [
    ROW,
    ROW.replace("0.5374 ± 0.0032", "0.5375 ± 0.0032"),         # the last digit, across a rounding edge
    ROW.replace("0.5374 ± 0.0032", "0.5376 ± 0.0031"),         # within a tenth of the error
    ROW.replace("384 ± 70", "390 ± 73"),                       # a whole number with its error: to 7
    ROW.replace("1.23e+03", "1.24e+03"),                       # one unit of the last printed digit
    ROW.replace("7.38", "7.37"),
    ROW.replace("+20.0% ± 0.5%", "+20.1% ± 0.5%"),
])
def test_round_off_passes(made: str):
    assert line_differences(made, ROW) is None


@pytest.mark.parametrize("made", [
    ROW.replace("0.5374 ± 0.0032", "0.5378 ± 0.0032"),         # by 0.125 of its error
    ROW.replace("0.5374 ± 0.0032", "0.5374 ± 0.0040"),         # the error itself moved
    ROW.replace("384 ± 70", "392 ± 70"),
    ROW.replace("| 3 |", "| 4 |"),                             # a count: exactly
    ROW.replace("1.23e+03", "1.25e+03"),
    ROW.replace("7.38", "7.36"),
    ROW.replace("0.1 |", "0.3 |"),                             # the parameter's value
    ROW.replace("coulomb net", "coulomb repulsive"),           # the words
    ROW.replace("0.5374 ± 0.0032", "n.d."),                    # a number became n.d.
    ROW.replace("0.5374", "0.537"),                            # a digit fewer: a different text of digits
])
def test_a_real_change_fails(made: str):
    assert line_differences(made, ROW) is not None


def test_the_fraction_is_a_tenth():
    assert ERROR_FRACTION == 0.1


def test_names_with_digits_are_text():
    """A run's name, a seed inside it and the commit line are not numbers to a tolerance."""
    assert line_differences("| mu0.01_s4711 |", "| mu0.01_s4712 |") is not None
    assert line_differences("| mu0.01_s4711 | 0.5 |", "| mu0.01_s4711 | 0.5 |") is None
    assert line_differences("made at commit 1234abcd from", "made at commit 99ffee00aa from") is None


def test_a_csv_states_its_errors_in_the_sem_columns(tmp_path: Path):
    head = "parameter,case,value,seeds,e0 low mean,e0 low sem,p_x mean,p_x sem\n"
    committed = tmp_path / "committed.csv"
    committed.write_text(head + 'k_c/k_2,"μ = 0.01, coulomb net",0.1,3,0.697506,0.0559938,344.014,76.8015\n')
    made = tmp_path / "made.csv"
    made.write_text(head + 'k_c/k_2,"μ = 0.01, coulomb net",0.1,3,0.697911,0.0559701,344.9,76.80\n')
    assert report_differences(made, committed) == []
    made.write_text(head + 'k_c/k_2,"μ = 0.01, coulomb net",0.1,3,0.710000,0.0559938,344.014,76.8015\n')
    assert len(report_differences(made, committed)) == 1
    made.write_text(head + 'k_c/k_2,"μ = 0.01, coulomb net",0.1,2,0.697506,0.0559938,344.014,76.8015\n')
    assert len(report_differences(made, committed)) == 1   # the seeds: a count
    made.write_text(head)
    assert report_differences(made, committed) == ["made.csv: 1 lines made, 2 committed"]

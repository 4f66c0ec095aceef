"""One formatter per kind of value, and one spelling of a missing one."""

import math

from rbfnav.experiments import report


def test_a_missing_value_reads_the_same_in_every_formatter():
    for fmt in (report.fixed, report.general, report.whole, report.seconds, report.significant):
        assert fmt(None) == report.MISSING
        assert fmt(math.nan) == report.MISSING


def test_the_kinds_of_none_that_are_not_missing_say_what_they_mean():
    assert report.or_inf(None) == "inf" and report.or_inf(math.inf) == "inf"
    assert report.or_inf(1.23456, 3) == "1.235"
    assert report.episodes(None) == "not reached" and report.episodes(40.0) == "40"
    assert report.or_inf(math.nan) == report.episodes(math.nan) == report.MISSING


def test_numbers():
    assert report.fixed(0.956) == "0.96" and report.fixed(1.0, 3) == "1.000"
    assert report.whole(12345.4) == "12,345"
    assert report.seconds(3.14159) == "3.1" and report.seconds(1234.5) == "1,234"
    assert report.significant(0.012345) == "0.0123" and report.significant(1234.0) == "1,234"
    assert report.general(2.5e-4) == "0.00025" and report.general(12.5) == "12.5"
    # large counts stay numbers, never powers of ten
    assert report.episodes(1234567.0) == "1234567" and report.general(1234567.5) == "1234567.5"


def test_table():
    assert report.table(["a", "b"], [["1", "2"]]) == ["| a | b |", "|---|---|", "| 1 | 2 |"]

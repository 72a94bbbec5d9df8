"""Report tables: JSON pointers into the summary and the display format of numbers."""

import pytest

from thermograph.report.tables import fmt, num, pointer, resolve


@pytest.mark.parametrize("parts, ptr", [
    (("energy", "brake"), "/energy/brake"),
    (("groups", "a/b", "storage"), "/groups/a~1b/storage"),      # RFC 6901: / is ~1
    (("groups", "x~y"), "/groups/x~0y"),                          # and ~ is ~0
])
def test_pointer_escapes_and_resolves(parts, ptr):
    assert pointer(*parts) == ptr
    doc = {"energy": {"brake": 1.5}, "groups": {"a/b": {"storage": 2.5}, "x~y": 3.5}}
    assert resolve(doc, ptr) == {"/energy/brake": 1.5, "/groups/a~1b/storage": 2.5, "/groups/x~0y": 3.5}[ptr]


def test_missing_values_are_none_and_shown_as_a_dash():
    cell = num({"energy": {"fuel": None}}, "kJ", "energy", "fuel")
    assert cell == {"value": None, "unit": "kJ", "key": "/energy/fuel", "text": "—"}
    assert num({}, "kJ", "energy", "nosuch")["value"] is None


@pytest.mark.parametrize("value, unit, text", [
    (1885.55, "kJ", "1885.5"),      # one decimal for energies (1885.55 is 1885.549999... in binary)
    (46.269, "kPa", "46.27"),
    (115.04, "degC", "115.0"),
    (6038, "", "6038"),             # counts stay integers
    (1.56e-15, "relative", "1.56e-15"),
    (2.1e-11, "kJ", "2.10e-11"),    # a tiny closure is not shown as 0.0
    (0.0, "kJ", "0.0"),
    (True, "", "yes"),
])
def test_display_format(value, unit, text):
    assert fmt(value, unit) == text


def test_a_fixed_point_cycle_is_spelled_out():
    # audit R21: the run page said only fixed:2000:30:1200
    from thermograph.report.tables import run_rows
    def cycle(s):
        return next(r["text"] for r in run_rows(s) if r["label"] == "cycle")
    assert cycle({"cycle": "fixed:2000:30:1200", "duration_s": 1200.0}) == \
        "fixed:2000:30:1200 (2000 rev/min, 30 N m, 1200 s)"
    assert cycle({"cycle": "anedc"}) == "anedc"

"""One JSON object whose row lists are rendered chunk by chunk (issue 12): the same text as the whole
object written at once by ``files.json_text``, in either unit system, in memory or spilled to disk."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from aerotool.output import units
from aerotool.output.files import json_text
from aerotool.output.json_rows import JsonLists, _item_text


@pytest.fixture(autouse=True)
def imperial():
    """Imperial units unless a test asks for SI (a command run earlier in the session may have left SI on)."""
    units.use("imperial")
    units.use_throttle(None)


@pytest.fixture
def si():
    units.use("si")
    units.use_throttle("hp")
    try:
        yield
    finally:
        units.use("imperial")
        units.use_throttle(None)


ROWS = [{"x_cm": k / 10, "V_ft_s": 100.0 + k, "throttle": 80.0, "ok": k % 2 == 0, "n": k, "none": None,
         "nan": math.nan, "text": f'row "{k}"\n{100 + k} ft/s', "pair": [[1.5, -2.0], []], "nested": {"h_ft": 5.0}}
        for k in range(9)]
STAB = [{"x_cm": k / 10, "eigenvalues": [[-0.1, 2.0 + k], [-0.1, -2.0 - k]]} for k in range(5)]


def rendered(in_memory_bytes: int, chunk: int) -> str:
    out: list[bytes] = []
    with JsonLists(in_memory_bytes=in_memory_bytes) as lists:
        for start in range(0, len(ROWS), chunk):  # the two lists grow interleaved, as a sweep adds them
            lists.add("rows", ROWS[start:start + chunk])
            lists.add("stability", STAB[start:start + chunk])
        assert lists.count("rows") == len(ROWS) and lists.count("stability") == len(STAB)
        skeleton = {"aircraft": "A 100 ft/s", "empty": lists.placeholder("none yet"),
                    "variants": [{"x_np": -0.1, "stability": {"boundary_x_cm": None,
                                                              "rows": lists.placeholder("stability")}}],
                    "rows": lists.placeholder("rows"), "after": [1, 2]}
        lists.emit(skeleton, out.append)
    return b"".join(out).decode()


WHOLE = {"aircraft": "A 100 ft/s", "empty": [], "variants": [{"x_np": -0.1, "stability": {"boundary_x_cm": None,
                                                                                          "rows": STAB}}],
         "rows": ROWS, "after": [1, 2]}


@pytest.mark.parametrize("in_memory_bytes", [1 << 20, 64])  # kept in memory, or spilled to a file
@pytest.mark.parametrize("chunk", [1, 4, 100])
def test_the_text_is_that_of_the_whole_object(in_memory_bytes, chunk):
    text = rendered(in_memory_bytes, chunk)
    assert text == json_text(WHOLE)
    assert json.loads(text)["rows"][3]["V_ft_s"] == 103.0


def test_si_units_are_converted_as_for_the_whole_object(si):
    text = rendered(256, 3)
    assert text == json_text(WHOLE)
    row = json.loads(text)["rows"][2]
    assert row["V_m_s"] == pytest.approx(102.0 * 0.3048, rel=1e-15)
    assert row["throttle"] == pytest.approx(80.0 * 0.7456998715822702, rel=1e-15)  # hp -> kW
    assert row["nested"] == {"h_m": pytest.approx(5.0 * 0.3048)}


@pytest.mark.parametrize("item", [
    {"a": 1.5, "b": None, "c": True, "d": 'x"y\n\u00e9', "e": [1, [2.0, {}]], "f": {"g": [None]}, "h": 10**20,
     "i": math.nan, "j": -0.0, "k": 1e-300, "l": False, "m": math.inf, "o": np.float64(2.5), "p": np.bool_(True),
     "q": np.arange(3), 5: 1},
    {}, {"x": {}}, {"x": []}, [1, 2.0], "text", 2.5, None,
])
def test_one_item_is_written_as_json_dumps_writes_it(item):
    from aerotool.output.files import clean

    assert _item_text(item, None) == json.dumps(clean(item), indent=2)


def test_results_that_look_like_a_placeholder_stay_text():
    out: list[bytes] = []
    with JsonLists() as lists:
        lists.add("rows", [{"a": 1}])
        fake = "\x00aerotool-list-0123456789abcdef:rows\x00"
        lists.emit({"name": fake, "rows": lists.placeholder("rows")}, out.append)
    data = json.loads(b"".join(out))
    assert data == {"name": fake, "rows": [{"a": 1}]}


def test_odd_list_names_are_refused():
    with JsonLists() as lists:
        for bad in ('a"b', "a\\b", "a\x00b", "caf\u00e9"):
            with pytest.raises(ValueError, match="name"):
                lists.placeholder(bad)

"""A booking list in a real browser (issue 26): a 12-row CSV uploaded comes back as a
table with categories and best trailers, and downloads as Excel; with and without
JavaScript."""

from __future__ import annotations

import io
import re

import pytest
from openpyxl import load_workbook

from .conftest import log_in, screenshot

HEADER = ("booking_ref,description,mass_kg,length_m,width_m,height_m,cg_lateral_offset_m,cg_from_rear_m,"
          "cg_height_above_deck_m,trailer_type_id,site_id")
UNITS = [(60000, 1.5), (30000, 1.2), (90000, 1.4), (45000, 2.4), (20000, 1.0), (110000, 1.3), (15000, 2.8),
         (70000, 1.6), (52000, 1.5), (38000, 1.9), (25000, 0.9), (80000, 1.2)]


def _booking_list(tmp_path):
    lines = [HEADER] + [f"BK-{i:02d},unit {i},{mass},6,2.5,3,0,5,{height},," for i, (mass, height) in enumerate(UNITS)]
    path = tmp_path / "voyage-list.csv"
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize("javascript", [True, False], ids=["with-js", "without-js"])
def test_a_twelve_row_list_is_screened_shown_and_downloaded_as_excel(new_page, tmp_path, javascript):
    page = new_page(javascript=javascript)
    log_in(page, "pia")
    page.wait_for_url(re.compile(r"/assessments/new$"))
    page.goto("/screenings")
    page.set_input_files("#booking_list", str(_booking_list(tmp_path)))
    page.click("#upload-form button[type=submit]")
    page.wait_for_url(re.compile(r"/screenings/\d+$"))
    rows = page.locator("#screening-rows tbody tr")
    assert rows.count() == 12
    for index in range(12):
        row = rows.nth(index)
        assert row.get_attribute("data-category") in ("safe", "critical", "unsafe")
        assert "best of" in row.locator("td.trailer").inner_text()
    if javascript:
        screenshot(page, "booking-list-screened")
    page.select_option("#category", "safe")
    page.click("#filter button[type=submit]")
    page.wait_for_url(re.compile(r"category=safe"))
    shown = page.locator("#screening-rows tbody tr[data-category]")
    assert all(shown.nth(i).get_attribute("data-category") == "safe" for i in range(shown.count()))
    with page.expect_download() as download_info:
        page.click("#download-xlsx")
    workbook = load_workbook(io.BytesIO(open(download_info.value.path(), "rb").read()))
    lines = list(workbook.active.iter_rows(values_only=True))
    assert lines[0][:5] == ("row", "booking_ref", "trailer_type_id", "trailer_type", "category")
    assert {line[1] for line in lines[1:]} == {f"BK-{i:02d}" for i in range(12)}
    assert all(line[4] in ("safe", "critical", "unsafe", "not fitting") for line in lines[1:])
    assert page.console_errors == []

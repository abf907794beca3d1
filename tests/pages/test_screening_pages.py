"""The booking-list pages without a browser's scripts (issue 26): upload CSV or Excel,
refusals named by row and column with nothing stored, the result table filtered and sorted,
downloads, and assessments from ticked rows."""

import csv
import io

from openpyxl import Workbook, load_workbook
from sqlalchemy import func, select

from app.models import Assessment, Screening
from app.services import booking_files

HEADER = ",".join(booking_files.COLUMNS)


def _csv(*lines: str) -> bytes:
    return ("\n".join((HEADER, *lines)) + "\n").encode()


GOOD = _csv("BK-1,generator,60000,6,2.5,3,0,5,1.5,,",
            "BK-2,transformer,85000,5.2,2.6,3.4,0.05,4.8,1.7,2,",
            "BK-3,too heavy,-5,5.2,2.6,3.4,0.05,4.8,1.7,,")


def _upload(client, name: str, content: bytes, kind: str = "text/csv"):
    client.get("/screenings")
    return client.http.post("/screenings", data={"csrftoken": client.token()},
                            files={"booking_list": (name, content, kind)})


def _count(page_app, model) -> int:
    with page_app.state.session_factory() as session:
        return session.scalar(select(func.count()).select_from(model))


def test_a_csv_list_is_screened_and_shown_filtered_and_sorted(login_as, page_app):
    pia = login_as("pia")
    response = _upload(pia, "list.csv", GOOD)
    assert response.status_code == 303, response.text
    page = pia.get(response.headers["location"])
    assert page.status_code == 200
    html = page.text
    assert "BK-1" in html and "best of" in html
    # The bad row names its failing cell.
    assert "Row 3, <strong>cargo.mass_kg</strong>" in html
    bad_rows = pia.get(response.headers["location"] + "?category=errors").text
    assert "BK-3" in bad_rows and "BK-1" not in bad_rows
    by_margin = pia.get(response.headers["location"] + "?sort=margin").text
    assert by_margin.index("BK-") >= 0
    download = pia.get(response.headers["location"] + "/results.csv")
    lines = list(csv.reader(io.StringIO(download.text)))
    assert lines[0] == list(booking_files.RESULT_COLUMNS)
    assert any(line[1] == "BK-2" and line[2] == "2" for line in lines[1:])
    workbook = load_workbook(io.BytesIO(pia.get(response.headers["location"] + "/results.xlsx").content))
    assert [c.value for c in next(workbook.active.iter_rows(max_row=1))] == list(booking_files.RESULT_COLUMNS)
    # Tick the first two rows: two pending assessments.
    created = pia.post_form(response.headers["location"] + "/assessments", {"row": ["0", "1"]})
    assert created.status_code == 303 and "created=2" in created.headers["location"]
    assert _count(page_app, Assessment) == 2


def test_an_excel_list_is_screened(login_as):
    workbook = Workbook()
    sheet = workbook.active
    sheet.append(list(booking_files.COLUMNS))
    sheet.append(["BK-9", "crate", 12000, 3, 2, 2, 0, 5, 1, None, None])
    out = io.BytesIO()
    workbook.save(out)
    response = _upload(login_as("pia"), "list.xlsx", out.getvalue(), booking_files.EXCEL_TYPE)
    assert response.status_code == 303, response.text


def test_bad_files_are_refused_naming_row_and_column_and_nothing_is_stored(login_as, page_app):
    pia = login_as("pia")
    cases = [
        ("list.pdf", b"%PDF-1.4 not a list", "neither a CSV file nor an Excel workbook"),
        ("list.csv", b"\xff\xfe\x00binary", "neither a CSV file nor an Excel workbook"),
        ("list.csv", _csv("BK-1,generator,sixty,6,2.5,3,0,5,1.5,,"), "Row 2, column mass_kg: 'sixty' is not a number"),
        ("list.csv", _csv("BK-1,generator,60000,,2.5,3,0,5,1.5,,"), "Row 2, column length_m: the cell is empty"),
        ("list.csv", (HEADER + ",\n" + "BK-1,g,60000,6,2.5,3,0,5,1.5" + "," * (len(booking_files.COLUMNS) - 8) + "x\n")
         .encode(), f"Column {len(booking_files.COLUMNS) + 1} has no name"),
        ("list.csv", _csv(*["BK,g,60000,6,2.5,3,0,5,1.5,,"] * 2001), "2,001 units; at most 2,000"),
    ]
    for name, content, message in cases:
        response = _upload(pia, name, content)
        assert response.status_code == 422, (name, response.text[:300])
        assert message in response.text.replace("&#39;", "'"), (message, response.text[:2000])
    assert _count(page_app, Screening) == 0


def test_the_templates_download_and_read_back_as_lists(login_as):
    pia = login_as("pia")
    csv_template = pia.get("/screenings/template.csv")
    assert csv_template.status_code == 200 and csv_template.text.startswith(HEADER)
    assert booking_files.read_booking_list("t.csv", csv_template.content).problems == []
    excel = pia.get("/screenings/template.xlsx")
    parsed = booking_files.read_booking_list("t.xlsx", excel.content)
    # Two units of one box, and the yacht on its cradle: one unit of two items.
    assert parsed.problems == [] and len(parsed.rows) == 3
    assert [item["description"] for item in parsed.rows[2]["cargo"]["items"]] == ["cradle", "yacht"]


def test_an_upload_without_the_forms_token_or_over_the_body_limit_is_refused(login_as, page_app):
    pia = login_as("pia")
    pia.get("/screenings")
    for token in ("", "forged-token"):
        response = pia.http.post("/screenings", data={"csrftoken": token},
                                 files={"booking_list": ("list.csv", GOOD, "text/csv")})
        assert response.status_code == 403 and "Form expired" in response.text
    huge = _csv(*["BK-1,generator,60000,6,2.5,3,0,5,1.5,,"] * 30000)
    assert _upload(pia, "list.csv", huge).status_code == 413
    assert _count(page_app, Screening) == 0


# A booking list with a unit of items: the yacht on its cradle as two consecutive rows of one
# booking, beside a unit of one box. Columns by name, so that the lines read as a planner fills them.
def _items_csv(*rows: dict) -> bytes:
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=booking_files.COLUMNS)
    writer.writeheader()
    writer.writerows(rows)
    return out.getvalue().encode()


BOX_ROW = {"booking_ref": "BK-1", "description": "generator", "mass_kg": 60000, "length_m": 6, "width_m": 2.5,
           "height_m": 3, "cg_lateral_offset_m": 0, "cg_from_rear_m": 5, "cg_height_above_deck_m": 1.5}
CRADLE_ROW = {"booking_ref": "BK-Y", "description": "Sailing yacht on cradle", "item_description": "cradle",
              "mass_kg": 2000, "length_m": 8, "width_m": 2.4, "height_m": 0.6, "centre_from_rear_m": 6.1,
              "centre_lateral_offset_m": 0, "trailer_type_id": 2}
YACHT_ROW = {"booking_ref": "BK-Y", "item_description": "yacht", "mass_kg": 18000, "length_m": 11, "width_m": 4.2,
             "height_m": 4, "centre_from_rear_m": 6.1, "centre_lateral_offset_m": 0, "base_above_deck_m": 0.4,
             "cg_height_above_base_m": 1.6}
YACHT_ITEMS = [
    {"description": "cradle", "mass_kg": 2000.0, "length_m": 8.0, "width_m": 2.4, "height_m": 0.6,
     "centre_from_rear_m": 6.1, "centre_lateral_offset_m": 0.0},
    {"description": "yacht", "mass_kg": 18000.0, "length_m": 11.0, "width_m": 4.2, "height_m": 4.0,
     "centre_from_rear_m": 6.1, "centre_lateral_offset_m": 0.0, "base_above_deck_m": 0.4,
     "cg_height_above_base_m": 1.6},
]


def _xlsx(*rows: dict) -> bytes:
    workbook = Workbook()
    sheet = workbook.active
    sheet.append(list(booking_files.COLUMNS))
    for row in rows:
        sheet.append([row.get(name) for name in booking_files.COLUMNS])
    out = io.BytesIO()
    workbook.save(out)
    return out.getvalue()


def test_consecutive_item_rows_of_one_booking_are_one_unit_of_items():
    for name, content in (("list.csv", _items_csv(BOX_ROW, CRADLE_ROW, YACHT_ROW)),
                          ("list.xlsx", _xlsx(BOX_ROW, CRADLE_ROW, YACHT_ROW))):
        parsed = booking_files.read_booking_list(name, content)
        assert parsed.problems == [], (name, parsed.problems)
        box, yacht = parsed.rows
        assert box["cargo"]["mass_kg"] == 60000.0 and "items" not in box["cargo"]
        assert yacht == {"booking_ref": "BK-Y", "trailer_type_id": 2,
                         "cargo": {"description": "Sailing yacht on cradle", "items": YACHT_ITEMS}}, name


def test_a_list_of_items_only_needs_no_one_box_columns():
    columns = [c for c in booking_files.COLUMNS if c not in booking_files.BOX_CG_COLUMNS]
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=columns, extrasaction="ignore")
    writer.writeheader()
    writer.writerows([CRADLE_ROW, YACHT_ROW])
    parsed = booking_files.read_booking_list("items.csv", out.getvalue().encode())
    assert parsed.problems == [] and len(parsed.rows) == 1


def test_bad_item_rows_are_named_by_row_and_column():
    cases = [
        ((CRADLE_ROW, {**YACHT_ROW, "centre_lateral_offset_m": ""}),
         "Row 3, column centre_lateral_offset_m: the cell is empty; a figure is required."),
        ((CRADLE_ROW, {**YACHT_ROW, "height_m": "four"}), "Row 3, column height_m: 'four' is not a number."),
        ((CRADLE_ROW, {**YACHT_ROW, "cg_from_rear_m": 6}),
         ("Row 3, column cg_from_rear_m: an item's row gives its place with centre_from_rear_m and "
          "centre_lateral_offset_m, not a one-box CG; leave this cell empty.")),
        (({**BOX_ROW, "base_above_deck_m": 0.2},),
         ("Row 2, column base_above_deck_m: only a row with an item_description is an item; give it one, or "
          "leave this cell empty for a unit of one box.")),
        ((CRADLE_ROW, {**YACHT_ROW, "trailer_type_id": 3}),
         ("Row 3, column trailer_type_id: differs from row 2, the unit's first item; give it on the first item's "
          "row only, or the same on each.")),
        ((CRADLE_ROW, BOX_ROW, YACHT_ROW),
         "Row 4, column booking_ref: 'BK-Y' was a unit of items in row 2; keep a unit's items in consecutive rows."),
        ((CRADLE_ROW, YACHT_ROW, BOX_ROW, CRADLE_ROW),
         ("Row 5, column booking_ref: 'BK-Y' was a unit of items in rows 2–3; keep a unit's items in "
          "consecutive rows.")),
        (({**CRADLE_ROW, "booking_ref": ""},),
         ("Row 2, column booking_ref: the cell is empty; an item's row needs the booking reference that makes it "
          "one unit with its other items.")),
        ((CRADLE_ROW, *[YACHT_ROW] * 20), "Row 22, column item_description: unit 'BK-Y' has more than 20 items."),
    ]
    for rows, message in cases:
        for name, content in (("list.csv", _items_csv(*rows)), ("list.xlsx", _xlsx(*rows))):
            parsed = booking_files.read_booking_list(name, content)
            assert message in parsed.problems, (name, message, parsed.problems)
            assert parsed.rows == []
    missing = io.StringIO()
    writer = csv.DictWriter(missing, fieldnames=[c for c in booking_files.COLUMNS if c != "centre_from_rear_m"],
                            extrasaction="ignore")
    writer.writeheader()
    writer.writerows([BOX_ROW, CRADLE_ROW])
    assert booking_files.read_booking_list("list.csv", missing.getvalue().encode()).problems == [
        "The column 'centre_from_rear_m' is missing; it is required in a row with an item_description (row 3)."]


def test_an_uploaded_list_with_items_is_screened_like_the_api(login_as, page_app):
    pia = login_as("pia")
    response = _upload(pia, "list.csv", _items_csv(BOX_ROW, CRADLE_ROW, YACHT_ROW))
    assert response.status_code == 303, response.text
    from app.services import screenings

    with page_app.state.session_factory() as session:
        stored = session.scalars(select(Screening)).one()
        rows = stored.results
        assert [row["booking_ref"] for row in rows] == ["BK-1", "BK-Y"]
        assert rows[1]["errors"] == [] and len(rows[1]["results"]) == 1
        # The same as the unit's items given to the screening directly.
        direct, _ = screenings.screen_rows(session, [{"booking_ref": "BK-Y", "trailer_type_id": 2,
                                                      "cargo": {"items": YACHT_ITEMS}}])
    assert direct[0]["results"][0]["category"] == rows[1]["results"][0]["category"]
    assert direct[0]["results"][0]["tilt_margin_deg"] == rows[1]["results"][0]["tilt_margin_deg"]
    # An item out of range is the screening's to report, naming the unit and the item's field.
    bad = _upload(pia, "list.csv", _items_csv(CRADLE_ROW, {**YACHT_ROW, "mass_kg": -5}))
    page = pia.get(bad.headers["location"]).text
    assert "Row 1, <strong>cargo.items[1].mass_kg</strong>" in page

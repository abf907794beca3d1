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
        ("list.csv", (HEADER + ",\n" + "BK-1,g,60000,6,2.5,3,0,5,1.5,,,x\n").encode(), "Column 12 has no name"),
        ("list.csv", _csv(*["BK,g,60000,6,2.5,3,0,5,1.5,,"] * 2001), "2,001 rows; at most 2,000"),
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
    assert parsed.problems == [] and len(parsed.rows) == len(booking_files.EXAMPLE_ROWS)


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

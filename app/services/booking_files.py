"""Booking lists as files: a CSV or Excel upload read into screening rows, the templates
to fill in, and a screening's answer written back as CSV or Excel.

An upload is refused as a whole, with every problem named by row and column, when it is
not a CSV or Excel file, holds more rows than a screening takes, has a column without a
name, or a required cell empty or text in a number column: nothing is screened or stored
from it. Figures out of range are the screening's to report, row by row.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from typing import Any

from app import limits

TEXT_COLUMNS = ("booking_ref", "description")
ID_COLUMNS = ("trailer_type_id", "site_id")
NUMBER_COLUMNS = ("mass_kg", "length_m", "width_m", "height_m", "cg_lateral_offset_m", "cg_from_rear_m",
                  "cg_height_above_deck_m")
COLUMNS = ("booking_ref", "description", *NUMBER_COLUMNS, "trailer_type_id", "site_id")
REQUIRED = NUMBER_COLUMNS
EXAMPLE_ROWS = (
    ("BK-1001", "Diesel generator set", 60000, 6.0, 2.5, 3.0, 0.0, 5.0, 1.5, "", ""),
    ("BK-1002", "Transformer", 85000, 5.2, 2.6, 3.4, 0.05, 4.8, 1.7, "", ""),
)
EXCEL_TYPE = "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet"
RESULT_COLUMNS = ("row", "booking_ref", "trailer_type_id", "trailer_type", "category", "rule", "tilt_margin_deg",
                  "critical_drop_m", "best_trailer_type", "reason", "errors")

# What a person reads about a file.
NOT_A_LIST = "The file is neither a CSV file nor an Excel workbook (.xlsx); save the list as one of them."
NO_HEADER = "The file has no header row; the first row must name the columns, as in the template."
TOO_MANY = "The file has {count:,} rows; at most {limit:,} can be screened at once. Split the list."
NO_ROWS = "The file has a header but no rows to screen."
UNNAMED = "Column {column} has no name in the header row."
UNKNOWN = "Column {column} ('{name}') is not one the template knows; known columns: {known}."
MISSING = "The column '{name}' is missing; it is required."
EMPTY = "Row {row}, column {name}: the cell is empty; a figure is required."
NOT_A_NUMBER = "Row {row}, column {name}: '{value}' is not a number."
NOT_AN_ID = "Row {row}, column {name}: '{value}' is not a record number."


@dataclass(frozen=True)
class ParsedList:
    """The rows as the screening takes them, or the problems that refuse the file."""

    rows: list[dict[str, Any]]
    problems: list[str]


def _cells_of_csv(content: bytes) -> list[list[Any]] | None:
    try:
        text = content.decode("utf-8-sig")
    except UnicodeDecodeError:
        return None
    if "\x00" in text:
        return None
    try:
        dialect = csv.Sniffer().sniff(text.split("\n", 1)[0], delimiters=",;\t")
    except csv.Error:
        dialect = csv.excel
    return [row for row in csv.reader(io.StringIO(text), dialect) if any(cell.strip() for cell in row)]


def _cells_of_excel(content: bytes) -> list[list[Any]] | None:
    from openpyxl import load_workbook

    try:
        workbook = load_workbook(io.BytesIO(content), read_only=True, data_only=True)
    except Exception:  # openpyxl raises many kinds for a file that is not a workbook
        return None
    sheet = workbook.worksheets[0]
    rows = []
    # The body limit bounds the workbook, and so the rows read from it.
    for values in sheet.iter_rows(values_only=True):
        if any(value not in (None, "") for value in values):
            rows.append(["" if value is None else value for value in values])
    workbook.close()
    return rows


def read_booking_list(filename: str, content: bytes) -> ParsedList:
    """A CSV or Excel booking list as screening rows (see the module)."""
    name = (filename or "").lower()
    is_excel = name.endswith(".xlsx") or content[:4] == b"PK\x03\x04"
    cells = _cells_of_excel(content) if is_excel else _cells_of_csv(content)
    if cells is None or (not is_excel and not name.endswith((".csv", ".txt"))):
        return ParsedList([], [NOT_A_LIST])
    if not cells:
        return ParsedList([], [NO_HEADER])
    header, body = cells[0], cells[1:]
    if len(body) > limits.MAX_SCREENING_ROWS:
        return ParsedList([], [TOO_MANY.format(count=len(body), limit=limits.MAX_SCREENING_ROWS)])
    if not body:
        return ParsedList([], [NO_ROWS])
    problems = []
    names = []
    for position, value in enumerate(header, start=1):
        text = str(value).strip()
        if not text:
            if any(position <= len(row) and str(row[position - 1]).strip() for row in body):
                problems.append(UNNAMED.format(column=position))
            names.append(None)
            continue
        if text not in COLUMNS:
            problems.append(UNKNOWN.format(column=position, name=text, known=", ".join(COLUMNS)))
        names.append(text)
    for required in REQUIRED:
        if required not in names:
            problems.append(MISSING.format(name=required))
    if problems:
        return ParsedList([], problems)
    rows = []
    for number, cells_of_row in enumerate(body, start=2):
        values = {name: (cells_of_row[i] if i < len(cells_of_row) else "") for i, name in enumerate(names) if name}
        row, cargo = {}, {}
        for name, value in values.items():
            text = value.strip() if isinstance(value, str) else value
            if name in NUMBER_COLUMNS:
                if text == "" or text is None:
                    problems.append(EMPTY.format(row=number, name=name))
                    continue
                figure = _number(text)
                if figure is None:
                    problems.append(NOT_A_NUMBER.format(row=number, name=name, value=str(value)[:40]))
                    continue
                cargo[name] = figure
            elif name in ID_COLUMNS:
                if text in ("", None):
                    continue
                figure = _number(text)
                if figure is None or figure != int(figure):
                    problems.append(NOT_AN_ID.format(row=number, name=name, value=str(value)[:40]))
                    continue
                row[name] = int(figure)
            elif text not in ("", None):
                (row if name == "booking_ref" else cargo)[name] = str(text)
        row["cargo"] = cargo
        rows.append(row)
    return ParsedList([] if problems else rows, problems)


def _number(value: Any) -> float | None:
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value)
    try:
        figure = float(str(value).replace("\u2212", "-"))
    except ValueError:
        return None
    return figure if figure == figure and abs(figure) != float("inf") else None


def csv_template() -> bytes:
    out = io.StringIO()
    writer = csv.writer(out)
    writer.writerow(COLUMNS)
    writer.writerows(EXAMPLE_ROWS)
    return out.getvalue().encode()


def excel_bytes(header, rows) -> bytes:
    from openpyxl import Workbook

    workbook = Workbook(write_only=True)
    sheet = workbook.create_sheet("Booking list")
    sheet.append(list(header))
    for row in rows:
        sheet.append(list(row))
    out = io.BytesIO()
    workbook.save(out)
    return out.getvalue()


def excel_template() -> bytes:
    return excel_bytes(COLUMNS, EXAMPLE_ROWS)


def result_rows(screening) -> list[tuple]:
    """A screening's answer, one line per row and trailer type (a bad row: one line with its errors)."""
    lines = []
    for row in screening.results:
        errors = "; ".join(f"{e['field']}: {e['message']}" for e in row["errors"])
        best = next((r["trailer_type_name"] for r in row["results"]
                     if r["trailer_type_id"] == row["best_trailer_type_id"]), "")
        if not row["results"]:
            lines.append((row["index"] + 1, row["booking_ref"] or "", "", "", "", "", "", "", "", "", errors))
        for result in row["results"]:
            lines.append((row["index"] + 1, row["booking_ref"] or "", result["trailer_type_id"],
                          result["trailer_type_name"], result["category"] or "not fitting", result["rule"] or "",
                          "" if result["tilt_margin_deg"] is None else round(result["tilt_margin_deg"], 2),
                          "" if result["critical_bump_height_m"] is None else round(result["critical_bump_height_m"], 3),
                          best, result["reason"], errors))
    return lines


def results_csv(screening) -> bytes:
    out = io.StringIO()
    writer = csv.writer(out)
    writer.writerow(RESULT_COLUMNS)
    writer.writerows(result_rows(screening))
    return out.getvalue().encode()


def results_excel(screening) -> bytes:
    return excel_bytes(RESULT_COLUMNS, result_rows(screening))

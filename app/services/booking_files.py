"""Booking lists as files: a CSV or Excel upload read into screening rows, the templates
to fill in, and a screening's answer written back as CSV or Excel.

A unit is one row of one box, or several consecutive rows of items: a row with an
``item_description`` is one item of a cargo (a yacht, its cradle), its figures its own box
(``mass_kg``, ``length_m``, ``width_m``, ``height_m``) and its place on the deck
(``centre_from_rear_m``, ``centre_lateral_offset_m``, and optionally ``base_above_deck_m`` and
``cg_height_above_base_m``); consecutive item rows with the same ``booking_ref`` are one unit,
whose ``description``, ``trailer_type_id`` and ``site_id`` are given on its first row (or the
same on each).

An upload is refused as a whole, with every problem named by row and column, when it is
not a CSV or Excel file, holds more units than a screening takes, has a column without a
name, a required cell empty, text in a number column, or items that do not form a unit:
nothing is screened or stored from it. Figures out of range are the screening's to report,
unit by unit.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from typing import Any

from app import limits

TEXT_COLUMNS = ("booking_ref", "description", "item_description")
ID_COLUMNS = ("trailer_type_id", "site_id")
# A box's and an item's own figures.
SIZE_COLUMNS = ("mass_kg", "length_m", "width_m", "height_m")
# Where a one-box unit's centre of gravity is.
BOX_CG_COLUMNS = ("cg_lateral_offset_m", "cg_from_rear_m", "cg_height_above_deck_m")
NUMBER_COLUMNS = (*SIZE_COLUMNS, *BOX_CG_COLUMNS)
# Where an item stands on the deck: the first two required on an item's row.
ITEM_PLACE_COLUMNS = ("centre_from_rear_m", "centre_lateral_offset_m")
ITEM_OPTIONAL_COLUMNS = ("base_above_deck_m", "cg_height_above_base_m")
ITEM_NUMBER_COLUMNS = (*ITEM_PLACE_COLUMNS, *ITEM_OPTIONAL_COLUMNS)
COLUMNS = ("booking_ref", "description", *NUMBER_COLUMNS, "trailer_type_id", "site_id", "item_description",
           *ITEM_NUMBER_COLUMNS)
REQUIRED = NUMBER_COLUMNS
# Of each unit, what its first row says for all its items.
UNIT_COLUMNS = ("description", "trailer_type_id", "site_id")
EXAMPLE_ROWS = (
    ("BK-1001", "Diesel generator set", 60000, 6.0, 2.5, 3.0, 0.0, 5.0, 1.5, "", "", "", "", "", "", ""),
    ("BK-1002", "Transformer", 85000, 5.2, 2.6, 3.4, 0.05, 4.8, 1.7, "", "", "", "", "", "", ""),
    ("BK-1003", "Sailing yacht on cradle", 2000, 8.0, 2.4, 0.6, "", "", "", "", "", "cradle", 6.1, 0.0, "", ""),
    ("BK-1003", "", 18000, 11.0, 4.2, 4.0, "", "", "", "", "", "yacht", 6.1, 0.0, 0.4, 1.6),
)
EXCEL_TYPE = "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet"
RESULT_COLUMNS = ("row", "booking_ref", "trailer_type_id", "trailer_type", "category", "rule", "tilt_margin_deg",
                  "critical_drop_m", "best_trailer_type", "reason", "errors")

# What a person reads about a file.
NOT_A_LIST = "The file is neither a CSV file nor an Excel workbook (.xlsx); save the list as one of them."
NO_HEADER = "The file has no header row; the first row must name the columns, as in the template."
TOO_MANY = "The file has {count:,} units; at most {limit:,} can be screened at once. Split the list."
TOO_MANY_ROWS = ("The file has {count:,} rows; at most {limit:,} units of at most {items} items each can be "
                 "screened at once. Split the list.")
NO_ROWS = "The file has a header but no rows to screen."
UNNAMED = "Column {column} has no name in the header row."
UNKNOWN = "Column {column} ('{name}') is not one the template knows; known columns: {known}."
MISSING = "The column '{name}' is missing; it is required."
MISSING_FOR_ITEMS = "The column '{name}' is missing; it is required in a row with an item_description (row {row})."
EMPTY = "Row {row}, column {name}: the cell is empty; a figure is required."
NOT_A_NUMBER = "Row {row}, column {name}: '{value}' is not a number."
NOT_AN_ID = "Row {row}, column {name}: '{value}' is not a record number."
NOT_FOR_ITEMS = ("Row {row}, column {name}: an item's row gives its place with centre_from_rear_m and "
                 "centre_lateral_offset_m, not a one-box CG; leave this cell empty.")
NOT_FOR_A_BOX = ("Row {row}, column {name}: only a row with an item_description is an item; give it one, or "
                 "leave this cell empty for a unit of one box.")
NO_BOOKING_REF = ("Row {row}, column booking_ref: the cell is empty; an item's row needs the booking reference "
                  "that makes it one unit with its other items.")
NOT_CONSECUTIVE = ("Row {row}, column booking_ref: '{ref}' was a unit of items in {rows}; keep a unit's items "
                   "in consecutive rows.")
DIFFERS = ("Row {row}, column {name}: differs from row {first}, the unit's first item; give it on the first "
           "item's row only, or the same on each.")
TOO_MANY_ITEMS = "Row {row}, column item_description: unit '{ref}' has more than {limit} items."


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


def _is_empty(value: Any) -> bool:
    return value is None or (isinstance(value, str) and not value.strip())


@dataclass
class _Line:
    """One row of the file as read: its number in the file (the header is row 1), its cells
    by column, and whether it is an item's row."""

    number: int
    cells: dict[str, Any]

    @property
    def is_item(self) -> bool:
        return not _is_empty(self.cells.get("item_description"))

    def text(self, name: str) -> str:
        value = self.cells.get(name)
        return "" if _is_empty(value) else str(value).strip()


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
    most_rows = limits.MAX_SCREENING_ROWS * limits.MAX_CARGO_ITEMS
    if len(body) > most_rows:
        return ParsedList([], [TOO_MANY_ROWS.format(count=len(body), limit=limits.MAX_SCREENING_ROWS,
                                                    items=limits.MAX_CARGO_ITEMS)])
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
    if problems:
        return ParsedList([], problems)
    lines = [_Line(number, {name: (row[i] if i < len(row) else "") for i, name in enumerate(names) if name})
             for number, row in enumerate(body, start=2)]
    first_item = next((line for line in lines if line.is_item), None)
    boxes = any(not line.is_item for line in lines)
    for required in SIZE_COLUMNS + (BOX_CG_COLUMNS if boxes else ()):
        if required not in names:
            problems.append(MISSING.format(name=required))
    for required in ITEM_PLACE_COLUMNS if first_item else ():
        if required not in names:
            problems.append(MISSING_FOR_ITEMS.format(name=required, row=first_item.number))
    if problems:
        return ParsedList([], problems)
    units = _units(lines, problems)
    if len(units) > limits.MAX_SCREENING_ROWS:
        return ParsedList([], [TOO_MANY.format(count=len(units), limit=limits.MAX_SCREENING_ROWS)])
    rows = [_unit_row(unit, problems) for unit in units]
    return ParsedList([] if problems else rows, problems)


def _units(lines: list[_Line], problems: list[str]) -> list[list[_Line]]:
    """The file's rows as units: a box's row alone, consecutive item rows of one booking."""
    units: list[list[_Line]] = []
    seen: dict[str, list[_Line]] = {}
    for line in lines:
        ref = line.text("booking_ref")
        previous = units[-1] if units else None
        if not line.is_item:
            units.append([line])
            continue
        if not ref:
            problems.append(NO_BOOKING_REF.format(row=line.number))
        if previous and previous[0].is_item and ref and previous[0].text("booking_ref") == ref:
            previous.append(line)
            if len(previous) == limits.MAX_CARGO_ITEMS + 1:
                problems.append(TOO_MANY_ITEMS.format(row=line.number, ref=ref, limit=limits.MAX_CARGO_ITEMS))
            continue
        if ref in seen:
            earlier = seen[ref]
            rows = (f"row {earlier[0].number}" if len(earlier) == 1
                    else f"rows {earlier[0].number}–{earlier[-1].number}")
            problems.append(NOT_CONSECUTIVE.format(row=line.number, ref=ref, rows=rows))
        units.append([line])
        if ref:
            seen.setdefault(ref, units[-1])
    return units


def _figure(line: _Line, name: str, problems: list[str], required: bool) -> float | None:
    value = line.cells.get(name)
    if _is_empty(value):
        if required:
            problems.append(EMPTY.format(row=line.number, name=name))
        return None
    figure = _number(value.strip() if isinstance(value, str) else value)
    if figure is None:
        problems.append(NOT_A_NUMBER.format(row=line.number, name=name, value=str(value)[:40]))
    return figure


def _record_id(line: _Line, name: str, problems: list[str]) -> int | None:
    value = line.cells.get(name)
    if _is_empty(value):
        return None
    figure = _number(value.strip() if isinstance(value, str) else value)
    if figure is None or figure != int(figure):
        problems.append(NOT_AN_ID.format(row=line.number, name=name, value=str(value)[:40]))
        return None
    return int(figure)


def _unit_row(unit: list[_Line], problems: list[str]) -> dict[str, Any]:
    """One screening row of a unit's lines: a box's figures, or its items."""
    first = unit[0]
    row: dict[str, Any] = {}
    if first.text("booking_ref"):
        row["booking_ref"] = first.text("booking_ref")
    for name in ID_COLUMNS:
        value = _record_id(first, name, problems)
        if value is not None:
            row[name] = value
    cargo: dict[str, Any] = {}
    if first.text("description"):
        cargo["description"] = first.text("description")
    if not first.is_item:
        for name in ITEM_NUMBER_COLUMNS:
            if not _is_empty(first.cells.get(name)):
                problems.append(NOT_FOR_A_BOX.format(row=first.number, name=name))
        for name in NUMBER_COLUMNS:
            figure = _figure(first, name, problems, required=True)
            if figure is not None:
                cargo[name] = figure
        row["cargo"] = cargo
        return row
    for line in unit[1:]:
        for name in UNIT_COLUMNS:
            if line.text(name) and line.text(name) != first.text(name):
                problems.append(DIFFERS.format(row=line.number, name=name, first=first.number))
    items = []
    for line in unit:
        item: dict[str, Any] = {"description": line.text("item_description")}
        for name in BOX_CG_COLUMNS:
            if not _is_empty(line.cells.get(name)):
                problems.append(NOT_FOR_ITEMS.format(row=line.number, name=name))
        for name in SIZE_COLUMNS + ITEM_NUMBER_COLUMNS:
            figure = _figure(line, name, problems, required=name not in ITEM_OPTIONAL_COLUMNS)
            if figure is not None:
                item[name] = figure
        items.append(item)
    cargo["items"] = items
    row["cargo"] = cargo
    return row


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

"""From login to a printed loading approval, in a real browser."""

from __future__ import annotations

import re
from urllib.parse import urlsplit

from .conftest import log_in, screenshot


def _at(path: str):
    """A URL matcher on the path alone (a ?next=... query must not match)."""
    return lambda url: urlsplit(url).path == path

CARGO = {
    "#description": "Transformer 40 t, on skid",
    "#booking_ref": "BK-7781",
    "#mass_t": "40",
    "#length_m": "6",
    "#width_m": "2.4",
    "#height_m": "3.2",
    "#cg_from_rear_m": "4",
    "#cg_lateral_offset_m": "0",
    "#cg_height_above_deck_m": "1.2",
}


def _fill_cargo(page, **changes) -> None:
    page.select_option("#trailer_type_id", label="Houcon RR-GC-40ft/120t")
    for selector, value in {**CARGO, **changes}.items():
        page.fill(selector, value)


def test_logging_in_from_the_keyboard(new_page):
    page = new_page()
    page.goto("/assessments/new")
    assert page.url.endswith("/login?next=/assessments/new")
    screenshot(page, "login", full_page=False, readme=True)
    page.focus("#username")
    page.keyboard.type("pia")
    page.keyboard.press("Tab")
    assert page.evaluate("document.activeElement.id") == "password"
    page.keyboard.type("pia-planner-password")
    page.keyboard.press("Enter")
    page.wait_for_url(_at("/assessments/new"))
    assert page.locator("h1").inner_text() == "New assessment"
    assert "pia · Planner" in page.locator(".who").inner_text()


def test_a_wrong_password_shows_a_message(new_page):
    page = new_page()
    page.goto("/login")
    page.fill("#username", "pia")
    page.fill("#password", "wrong-password")
    page.click("button[type=submit]")
    assert page.locator("[role=alert]").inner_text() == "Wrong user name or password."


def test_the_live_preview_shows_the_category_and_the_pictures_while_typing(new_page):
    page = new_page()
    log_in(page, "pia")
    page.wait_for_url(_at("/assessments/new"))
    _fill_cargo(page)
    banner = page.locator("#result .banner")
    banner.wait_for()
    assert banner.get_attribute("data-category") == "safe"
    assert banner.locator(".word").inner_text().strip().lower() == "safe"
    # Rear view, plan view and tilt curve; the envelope's picture is for a site's conditions.
    assert page.locator("#result svg.picture").count() == 3
    assert "Houcon RR-GC-40ft/120t" in page.locator("#trailer-figures").inner_text()
    screenshot(page, "assessment-result")
    # Raising the centre of gravity turns the preview critical without pressing anything.
    page.fill("#cg_height_above_deck_m", "2.0")
    page.wait_for_selector("#result .banner[data-category=critical]")
    assert "less than the required" in page.locator("#result .banner").inner_text()
    # A bad value shows its message next to the field as soon as it is typed.
    page.fill("#cg_height_above_deck_m", "4")
    message = page.locator("#cg_height_above_deck_m-error")
    message.wait_for(state="visible")
    page.locator("#cg_height_above_deck_m").scroll_into_view_if_needed()
    assert "inside the cargo" in message.inner_text()
    screenshot(page, "assessment-invalid-field", full_page=False)
    assert page.console_errors == []


def test_the_form_works_without_javascript(new_page):
    page = new_page(javascript=False)
    log_in(page, "pia")
    page.wait_for_url(_at("/assessments/new"))
    _fill_cargo(page)
    page.click("button[value=check]")
    banner = page.locator("#result .banner")
    assert banner.get_attribute("data-category") == "safe"
    # Rear view, plan view and tilt curve; the envelope's picture is for a site's conditions.
    assert page.locator("#result svg.picture").count() == 3


def test_save_then_another_approver_approves_and_the_report_opens(new_page):
    planner = new_page()
    log_in(planner, "pia")
    planner.wait_for_url(_at("/assessments/new"))
    _fill_cargo(planner)
    planner.locator("#result .banner").wait_for()
    planner.click("button[value=save]")
    planner.wait_for_url(re.compile(r".*/assessments/\d+\?saved=1$"))
    assessment_path = re.search(r"(/assessments/\d+)", planner.url).group(1)
    assert "Pending approval" in planner.locator("h1").inner_text()
    assert planner.locator("button", has_text="Approve").count() == 0
    screenshot(planner, "assessment-saved")

    approver = new_page()
    log_in(approver, "anna")
    approver.wait_for_url("**/assessments?status=pending")
    approver.click(f"a[href='{assessment_path}']")
    approver.fill("#comment", "Lashing as per plan L-7; walking pace over the ramp.")
    approver.click("button:has-text('Approve')")
    approver.wait_for_url(f"**{assessment_path}?decided=approved")
    assert "Assessment approved" in approver.locator(".flash").inner_text()
    assert "Approved" in approver.locator("h1").inner_text()
    assert approver.locator("button:has-text('Approve')").count() == 0
    screenshot(approver, "assessment-approved")

    approver.click("a:has-text('Printable report')")
    approver.wait_for_url(f"**{assessment_path}/report")
    sheet = approver.locator("article.sheet")
    text = sheet.inner_text()
    assert "Loading approval" in text
    assert "Approved by anna" in text
    assert "Lashing as per plan L-7" in text
    assert approver.locator("article.sheet svg").count() == 3
    assert approver.locator("#print-button").is_visible()
    screenshot(approver, "report")
    with approver.expect_download() as download_info:
        approver.click("a:has-text('Download PDF')")
    download = download_info.value
    assert download.suggested_filename.startswith("loading-approval-")
    with open(download.path(), "rb") as pdf:
        assert pdf.read(5) == b"%PDF-"
    assert approver.console_errors == []


def test_an_approver_cannot_approve_their_own_assessment(new_page):
    approver = new_page()
    log_in(approver, "otto")
    approver.goto("/assessments/new")
    _fill_cargo(approver, **{"#booking_ref": "BK-OWN"})
    approver.click("button[value=save]")
    approver.wait_for_url(re.compile(r".*/assessments/\d+\?saved=1$"))
    decision = approver.locator("section[aria-labelledby=decision-heading]").inner_text()
    assert "another approver must approve or reject it" in decision
    assert approver.locator("button:has-text('Approve')").count() == 0
    assert approver.locator("button:has-text('Reject')").count() == 0

"""A cargo of several items on the new-assessment form, in a real browser (issue 26): the
page's script adds and moves the items in place, the live preview follows, and the saved
assessment lists both; without the script the same buttons work through the server."""

from __future__ import annotations

import re
from urllib.parse import urlsplit

from .conftest import log_in, screenshot

CRADLE = {"description": "cradle", "mass_t": "2", "length_m": "8", "width_m": "2.4", "height_m": "0.6",
          "centre_from_rear_m": "6.1", "centre_lateral_offset_m": "0"}
YACHT = {"description": "yacht", "mass_t": "18", "length_m": "11", "width_m": "4.2", "height_m": "4",
         "centre_from_rear_m": "6.1", "centre_lateral_offset_m": "0", "base_above_deck_m": "0.4",
         "cg_height_above_base_m": "1.6"}


def _start(page) -> None:
    log_in(page, "pia")
    page.wait_for_url(lambda url: urlsplit(url).path == "/assessments/new")
    page.select_option("#trailer_type_id", label="Houcon RR-GC-40ft/120t")
    page.fill("#description", "Sailing yacht on cradle")
    page.fill("#booking_ref", "BK-Y7")


def _fill_item(page, number: int, figures: dict[str, str]) -> None:
    for name, value in figures.items():
        page.fill(f"#item{number}_{name}", value)


def _descriptions(page) -> list[str]:
    return page.locator("#cargo-items fieldset.item textarea, #cargo-items fieldset.item input[id$=_description]") \
        .evaluate_all("nodes => nodes.map(node => node.value)")


def test_two_items_are_added_previewed_reordered_and_saved(new_page):
    page = new_page()
    _start(page)
    assert page.locator("#cargo-items").is_hidden()
    page.check("#cargo_shape_items")
    assert page.locator("#cargo-items").is_visible() and page.locator("#cargo-box").is_hidden()
    _fill_item(page, 1, CRADLE)
    # The cradle alone is assessed as the planner types.
    banner = page.locator("#result .banner")
    banner.wait_for()
    alone = page.locator("#result [data-figure=tilt-margin]").inner_text()
    assert "overhangs" not in page.locator("#result").inner_text()
    page.click("button[value=add_item]")
    page.locator("#item2").wait_for()
    # The new item's first field has the focus, and nothing was posted as a page.
    assert page.evaluate("document.activeElement.id") == "item2_description"
    assert urlsplit(page.url).path == "/assessments/new"
    _fill_item(page, 2, YACHT)
    page.wait_for_function(
        "() => (document.querySelector('#result .findings') || {}).textContent?.includes('Item 2 (yacht) overhangs')")
    assert page.locator("#result [data-figure=tilt-margin]").inner_text() != alone
    assert page.locator("#result [data-figure=overhang]").inner_text() == "0.80 / 0.80 / 0.00 / 0.00\u00a0m"
    screenshot(page, "assessment-items", readme=True)
    # Moving the yacht up renumbers it, keeps its figures, and the words follow.
    page.click("button[value=move_up_2]")
    page.wait_for_function("() => document.querySelector('#item1_description').value === 'yacht'")
    assert _descriptions(page) == ["yacht", "cradle"]
    assert page.input_value("#item1_base_above_deck_m") == "0.4"
    page.wait_for_function(
        "() => (document.querySelector('#result .findings') || {}).textContent?.includes('Item 1 (yacht) overhangs')")
    assert page.console_errors == []
    page.click("button[value=save]")
    page.wait_for_url(re.compile(r"/assessments/\d+\?saved=1$"))
    rows = page.locator("table.items tbody tr")
    assert rows.count() == 2
    assert rows.nth(0).locator("th").inner_text() == "1. yacht"
    assert rows.nth(1).locator("th").inner_text() == "2. cradle"
    assert "Item 1 (yacht) overhangs the deck by 0.80 m on the left, 0.80 m on the right." in page.content()


def test_without_javascript_the_same_buttons_edit_the_items_on_the_server(new_page):
    page = new_page(javascript=False)
    _start(page)
    page.check("#cargo_shape_items")
    page.click("button[value=check]")
    page.wait_for_load_state()
    assert page.locator("#cargo-items").is_visible()
    _fill_item(page, 1, CRADLE)
    page.click("button[value=add_item]")
    page.wait_for_load_state()
    assert page.input_value("#item1_mass_t") == "2" and page.locator("#item2").is_visible()
    _fill_item(page, 2, {**YACHT, "mass_t": "-5"})
    page.click("button[value=save]")
    page.wait_for_load_state()
    assert page.locator("#item2_mass_t-error").inner_text() == "Must be within 0.01–1000 t."
    page.fill("#item2_mass_t", "18")
    page.click("button[value=save]")
    page.wait_for_url(re.compile(r"/assessments/\d+\?saved=1$"))
    assert page.locator("table.items tbody tr").count() == 2

"""The site chooser on the new-assessment form, in a real browser: the chosen site's
conditions and their source, its tolerance defaults in the cargo's tolerance fields, an
override that changes the live preview, and the saved assessment's page and report."""

from __future__ import annotations

import re

from .conftest import log_in
from .test_planner_to_approval import _at, _fill_cargo

STERN_RAMP = "Stern ramp, loading"
TOLERANCE_FIELDS = ("#tol_cg_height_m", "#tol_cg_lateral_m", "#tol_cg_along_m", "#tol_mass_pct")
# On the stern ramp, as seeded: ±0.2 m height, ±0.05 m lateral, ±0.25 m along, ±3 % mass.
RAMP_TOLERANCES = ["0.2", "0.05", "0.25", "3"]


def _text(locator) -> str:
    """What a person reads: the element's text, no-break spaces as spaces."""
    return locator.inner_text().replace("\u00a0", " ").replace("\u202f", " ")


def _row(page, table: str, heading: str):
    """The value cell of the row named ``heading`` in ``table``."""
    return page.locator(f"{table} tr", has=page.locator("th", has_text=re.compile(f"^{re.escape(heading)}$"))).locator("td")


def _figure(page, term: str):
    return page.locator("#result .figure", has=page.locator("dt", has_text=term)).locator("dd")


def _on_the_form(new_page):
    page = new_page()
    log_in(page, "pia")
    page.wait_for_url(_at("/assessments/new"))
    _fill_cargo(page)
    # The default site first: level, still ground, the declared CG taken as exact.
    page.locator("#result .banner[data-category=safe]").wait_for()
    return page


def _choose_the_stern_ramp(page) -> None:
    page.select_option("#site_id", label=STERN_RAMP)
    page.locator("#site-conditions", has_text=STERN_RAMP).wait_for()
    page.locator("#result .banner[data-category=unsafe]").wait_for()


def test_choosing_the_stern_ramp_shows_its_conditions_with_their_source(new_page):
    page = _on_the_form(new_page)
    assert "Level quay, still air" in _text(page.locator("#site-conditions"))
    assert [page.get_attribute(field, "placeholder") for field in TOLERANCE_FIELDS] == ["0", "0", "0", "0"]

    _choose_the_stern_ramp(page)
    panel = _text(page.locator("#site-conditions"))
    assert "Level quay" not in panel
    for words in ("heel 1.0°", "slope 7.0°", "a 15 m turn at 5.0 km/h", "wind 15 m/s",
                  "a route of 2 level changes", "±0.20 m height"):
        assert words in panel, words
    assert "Source: representative — verify against the ship's ramp drawing" in panel
    # The empty condition fields show the site's values.
    assert page.get_attribute("#heel_deg", "placeholder") == "1"
    assert page.get_attribute("#turn_radius_m", "placeholder") == "15"
    # The result names the site and its conditions, and the worst case within its tolerances decides.
    assert _text(page.locator("#site-result-heading")).startswith(f"Site: {STERN_RAMP}")
    assert _text(_row(page, "#result", "Heel")) == "1.0°"
    assert _text(_row(page, "#result", "Slope (+ front higher)")) == "7.0°"
    assert "Worst case (decides)" in _text(page.locator("#result"))
    assert page.locator("#result", has_text="Towed over the site's route").count() == 1
    assert page.console_errors == []


def test_the_sites_tolerance_defaults_show_in_the_cargos_tolerance_fields(new_page):
    page = _on_the_form(new_page)
    _choose_the_stern_ramp(page)
    fieldset = page.locator("fieldset", has=page.locator("legend", has_text="CG tolerances of this cargo"))
    inputs = [fieldset.locator(field) for field in TOLERANCE_FIELDS]
    assert [field.get_attribute("placeholder") for field in inputs] == RAMP_TOLERANCES
    # Empty, so the placeholder is what a planner sees in each field.
    assert [field.input_value() for field in inputs] == ["", "", "", ""]
    assert all(field.is_visible() for field in inputs)
    # Back on the level quay its defaults (none) come back.
    page.select_option("#site_id", label="Level quay, still air (default)")
    page.locator("#result .banner[data-category=safe]").wait_for()
    assert [field.get_attribute("placeholder") for field in inputs] == ["0", "0", "0", "0"]
    assert page.console_errors == []


def test_overriding_the_heel_changes_the_live_preview(new_page):
    page = _on_the_form(new_page)
    _choose_the_stern_ramp(page)
    assert _text(_figure(page, "Tilt margin")) == "rolls over"
    critical_drop_on_the_ramp = _text(_figure(page, "Critical drop height"))

    # Level ground across the unit: the worst case within the tolerances no longer rolls over.
    page.fill("#heel_deg", "0")
    page.locator("#result .banner[data-category=critical]").wait_for()
    assert _text(_row(page, "#result", "Heel")) == "0.0°"
    assert re.fullmatch(r"\d+\.\d°", _text(_figure(page, "Tilt margin")))
    assert _text(_figure(page, "Critical drop height")) != critical_drop_on_the_ramp
    assert "heel deg entered for this assessment" in _text(page.locator("#result"))
    # The other conditions stay the site's.
    assert _text(_row(page, "#result", "Slope (+ front higher)")) == "7.0°"
    assert page.get_attribute("#heel_deg", "placeholder") == "1"
    assert page.console_errors == []


def test_the_saved_assessment_shows_its_site_and_conditions_on_its_page_and_report(new_page):
    page = _on_the_form(new_page)
    _choose_the_stern_ramp(page)
    page.fill("#heel_deg", "0")
    page.locator("#result .banner[data-category=critical]").wait_for()
    page.click("button[value=save]")
    page.wait_for_url(re.compile(r".*/assessments/\d+\?saved=1$"))
    path = re.search(r"(/assessments/\d+)", page.url).group(1)

    assert _text(page.locator("#site-result-heading")) == f"Site: {STERN_RAMP} version 1"
    conditions = "table[aria-labelledby=site-result-heading]"
    assert _text(_row(page, conditions, "Heel")) == "0.0°"
    assert _text(_row(page, conditions, "Slope (+ front higher)")) == "7.0°"
    assert _text(_row(page, conditions, "Turn")) == "15 m radius at 5.0 km/h"
    assert "heel deg entered for this assessment" in _text(page.locator("main"))

    page.goto(f"{path}/report")
    # Page 1 names the site and its conditions, beside the decision and the signatures.
    site = page.locator("p.site-name")
    assert STERN_RAMP in _text(site)
    assert "site profile version 1; heel deg entered for this assessment" in _text(site)
    conditions = page.locator("table.site-conditions")
    for label, value in (("Heel (toward either side)", "0.0°"), ("Slope (+ front higher)", "7.0°"),
                         ("Turn radius / speed", "15 m / 5.0 km/h")):
        assert _text(conditions.locator(f'th:text-is("{label}") + td')) == value

    # The list names the site, and its filter finds the assessment.
    page.goto("/assessments")
    page.select_option("#filter-site", label=STERN_RAMP)
    page.click("button:has-text('Filter')")
    page.wait_for_url(re.compile(r".*site_id=\d+"))
    row = page.locator("tbody tr", has=page.locator(f"a[href='{path}']"))
    assert _text(row.locator("td[data-label=Site]")) == STERN_RAMP
    assert page.console_errors == []

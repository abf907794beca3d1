"""The pages at phone and desktop width, and the report as printed: nothing spills out of
its box, and the text in the pictures is big enough to read.

They also take the README's screenshots (test-artifacts/readme/; `make screenshots` publishes them)."""

from __future__ import annotations

import re

import pytest

from .conftest import ARTIFACTS, README_SCREENSHOTS, log_in, screenshot
from .test_planner_to_approval import _fill_cargo

PHONE, DESKTOP = 390, 1366
SCREEN_TEXT_PX = 9.0
"""The smallest picture text on a screen [CSS px]."""
PRINT_TEXT_PT = 8.0
"""The smallest picture text on paper [pt]."""

# Elements wider than their parent, ignoring what scrolls or clips inside its own box;
# and text in a picture that runs outside the picture (a cut legend or title).
OVERFLOWS = """() => {
  const problems = [];
  const root = document.documentElement;
  if (root.scrollWidth > root.clientWidth + 1) {
    problems.push(`the page scrolls sideways: ${root.scrollWidth} px in ${root.clientWidth} px`);
  }
  const name = (el) => el.tagName.toLowerCase() + (el.id ? "#" + el.id : "") +
    (typeof el.className === "string" && el.className ? "." + el.className.trim().split(/\\s+/).join(".") : "");
  const clips = (el) => getComputedStyle(el).overflowX !== "visible";
  // Out of the flow (the skip link, visually hidden table headings): not laid out in a parent.
  const placed = (el) => { for (let e = el; e; e = e.parentElement) {
    const position = getComputedStyle(e).position;
    if (position === "absolute" || position === "fixed") return true; } return false; };
  for (const el of document.querySelectorAll("body *")) {
    const parent = el.parentElement;
    if (!parent || el.closest("svg") && el.tagName.toLowerCase() !== "svg") continue;
    const style = getComputedStyle(el);
    if (style.display === "none" || placed(el)) continue;
    if (clips(parent)) continue;
    const box = el.getBoundingClientRect(), outer = parent.getBoundingClientRect();
    if (box.width === 0 && box.height === 0) continue;
    if (box.left < outer.left - 1 || box.right > outer.right + 1) {
      problems.push(`${name(el)} (${Math.round(box.left)}–${Math.round(box.right)}) overflows ` +
                    `${name(parent)} (${Math.round(outer.left)}–${Math.round(outer.right)})`);
    }
  }
  for (const svg of document.querySelectorAll("svg.picture")) {
    const frame = svg.getBoundingClientRect();
    for (const text of svg.querySelectorAll("text")) {
      const box = text.getBoundingClientRect();
      if (box.left < frame.left - 1 || box.right > frame.right + 1 || box.top < frame.top - 1 ||
          box.bottom > frame.bottom + 1) {
        problems.push(`"${text.textContent}" runs out of ${svg.querySelector("title").textContent}`);
      }
    }
  }
  return problems;
}"""

# The rendered size of every text in the pictures [CSS px]: its font size times the
# picture's scale from its own coordinates to the page.
PICTURE_TEXT = """() => {
  const sizes = [];
  for (const svg of document.querySelectorAll("svg.picture")) {
    const scale = svg.getBoundingClientRect().width / svg.viewBox.baseVal.width;
    for (const text of svg.querySelectorAll("text")) {
      sizes.push({picture: svg.querySelector("title").textContent, text: text.textContent,
                  px: parseFloat(getComputedStyle(text).fontSize) * scale});
    }
  }
  return sizes;
}"""


# Right edges of the words in each numeric column of the report's results table, against
# its heading's words.
NUMBER_COLUMNS = """() => {
  const right = (cell) => { const r = document.createRange(); r.selectNodeContents(cell);
                            return r.getBoundingClientRect().right; };
  const table = document.querySelector("table.sides");
  const headings = [...table.querySelectorAll("thead th")];
  const problems = [];
  headings.forEach((heading, column) => {
    if (!heading.classList.contains("num")) return;
    for (const row of table.querySelectorAll("tbody tr")) {
      const cell = row.children[column];
      if (Math.abs(right(cell) - right(heading)) > 1.5) {
        problems.push(`${heading.textContent}: "${cell.textContent}" ends at ${right(cell)}, its heading at ${right(heading)}`);
      }
    }
  });
  return problems;
}"""


def _check_layout(page, minimum_px: float) -> None:
    assert page.evaluate(OVERFLOWS) == []
    sizes = page.evaluate(PICTURE_TEXT)
    assert sizes, "no picture text found"
    small = [s for s in sizes if s["px"] < minimum_px - 0.01]
    assert small == [], small[:5]


@pytest.fixture(scope="module")
def approved_assessment(browser, live_server):
    """The path of an assessment pia saved and anna approved, with the browser contexts' cleanup."""
    contexts = []

    def page_for(user):
        context = browser.new_context(base_url=live_server, viewport={"width": DESKTOP, "height": 900})
        contexts.append(context)
        page = context.new_page()
        log_in(page, user)
        page.wait_for_load_state()
        return page

    planner = page_for("pia")
    planner.goto("/assessments/new")
    _fill_cargo(planner, **{"#booking_ref": "BK-LAYOUT-1"})
    planner.locator("#result .banner").wait_for()
    planner.click("button[value=save]")
    planner.wait_for_url(re.compile(r".*/assessments/\d+\?saved=1$"))
    path = re.search(r"(/assessments/\d+)", planner.url).group(1)
    approver = page_for("anna")
    approver.goto(path)
    approver.fill("#comment", "Lashing as per plan L-7.")
    approver.click("button:has-text('Approve')")
    approver.wait_for_url(f"**{path}?decided=approved")
    yield path
    for context in contexts:
        context.close()


@pytest.fixture
def page_at(browser, live_server):
    """``page_at(width)``: a page logged in as anna in a window of that width."""
    contexts = []

    def _open(width: int, user: str = "anna"):
        context = browser.new_context(base_url=live_server, viewport={"width": width, "height": 844 if width == PHONE else 900})
        context.set_default_timeout(20_000)
        contexts.append(context)
        page = context.new_page()
        log_in(page, user)
        page.wait_for_load_state()
        return page

    yield _open
    for context in contexts:
        context.close()


@pytest.mark.parametrize("width", [PHONE, DESKTOP])
def test_the_form_with_its_result(page_at, width):
    page = page_at(width, "pia")
    page.goto("/assessments/new")
    _fill_cargo(page)
    page.locator("#result .banner[data-category=safe]").wait_for()
    page.locator("#result-bar .badge.safe").wait_for(state="attached")
    _check_layout(page, SCREEN_TEXT_PX)
    banner = page.locator("#result .banner")
    reason = banner.locator("p").last
    # The banner's words use its width instead of a narrow column beside the category.
    assert reason.bounding_box()["width"] > 0.8 * banner.bounding_box()["width"] - 60
    screenshot(page, f"form-{width}")
    if width == DESKTOP:
        screenshot(page, "assessment-result", readme=True)
        assert not page.locator("#result-bar").is_visible()
        return
    # While typing high up in the form the result's gist stays on screen.
    page.locator("#mass_t").scroll_into_view_if_needed()
    page.fill("#mass_t", "41")
    page.locator("#result-bar .badge").wait_for()
    bar = page.locator("#result-bar").bounding_box()
    assert 0 <= bar["y"] and bar["y"] + bar["height"] <= 844 + 1
    assert "tilt margin" in page.locator("#result-bar").inner_text()
    screenshot(page, "form-phone-typing", full_page=False, readme=True)
    page.fill("#mass_t", "4e")
    page.wait_for_selector("#preview-state:has-text('Preview: correct Mass')")
    assert page.locator("#mass_t-error").inner_text() == "Not a number. Enter digits, e.g. 1.25."


@pytest.mark.parametrize("width", [PHONE, DESKTOP])
def test_the_form_on_the_stern_ramp(page_at, width):
    page = page_at(width, "pia")
    page.goto("/assessments/new")
    _fill_cargo(page)
    page.locator("#result .banner[data-category=safe]").wait_for()
    page.select_option("#site_id", label="Stern ramp, loading")
    page.locator("#site-conditions", has_text="Stern ramp, loading").wait_for()
    page.locator("#result .banner[data-category=unsafe]").wait_for()
    # The three pictures of level ground, the envelope, and the towing over the ramp's route.
    assert page.locator("#result svg.picture").count() > 4
    _check_layout(page, SCREEN_TEXT_PX)
    screenshot(page, f"form-stern-ramp-{width}")
    if width == DESKTOP:
        # The site, its conditions and the fields that override them, beside the result.
        page.evaluate("document.querySelector('label[for=site_id]').scrollIntoView({block: 'start'}); scrollBy(0, -16)")
        screenshot(page, "assessment-stern-ramp", full_page=False, readme=True)


@pytest.mark.parametrize("width", [PHONE, DESKTOP])
def test_the_assessment_list(page_at, approved_assessment, width):
    page = page_at(width)
    page.goto("/assessments")
    assert page.locator(f"a[href='{approved_assessment}']").count() == 1
    _check_layout_without_pictures(page)
    screenshot(page, f"list-{width}", readme=width == PHONE)


def _check_layout_without_pictures(page) -> None:
    assert page.evaluate(OVERFLOWS) == []


@pytest.mark.parametrize("width", [PHONE, DESKTOP])
def test_the_assessment_detail(page_at, approved_assessment, width):
    page = page_at(width)
    page.goto(approved_assessment)
    assert page.locator("svg.picture").count() == 3
    _check_layout(page, SCREEN_TEXT_PX)
    # The saved assessment draws the simulation beside the analytic curve.
    assert page.locator("svg .curve-simulation").count() == 1
    screenshot(page, f"detail-{width}", readme=True)
    if width == DESKTOP:
        screenshot(page, "assessment-approved", readme=True)


@pytest.mark.parametrize("width", [PHONE, DESKTOP])
def test_the_report_on_screen(page_at, approved_assessment, width):
    page = page_at(width)
    page.goto(f"{approved_assessment}/report")
    assert page.locator("article.sheet svg.picture").count() == 3
    _check_layout(page, SCREEN_TEXT_PX)
    screenshot(page, f"report-{width}")
    if width == DESKTOP:
        screenshot(page, "report", readme=True)


def test_the_report_as_printed_on_a4(page_at, approved_assessment):
    # An A4 page is 794 CSS px wide; the sheet's text column then is 182 mm, as in the PDF.
    page = page_at(794)
    page.emulate_media(media="print")
    page.goto(f"{approved_assessment}/report")
    _check_layout(page, PRINT_TEXT_PT * 4 / 3)
    # The results table: every figure ends where its column's heading ends.
    assert page.evaluate(NUMBER_COLUMNS) == []
    screenshot(page, "report-print")


def test_the_pdf_report_for_the_readme(page_at, approved_assessment):
    import pypdfium2

    page = page_at(DESKTOP)
    response = page.request.get(f"{approved_assessment}/report.pdf")
    assert response.ok and response.body().startswith(b"%PDF-")
    pdf = pypdfium2.PdfDocument(response.body())
    assert len(pdf) >= 2
    # What is signed is on page 1.
    first = pdf[0].get_textpage().get_text_range()
    assert "Approved by anna" in first and "date and signature" in first and "Level quay" in first
    ARTIFACTS.mkdir(exist_ok=True)
    README_SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    for stale in README_SCREENSHOTS.glob("report-pdf-page-*.png"):
        stale.unlink()
    for number in range(len(pdf)):
        image = pdf[number].render(scale=1.5).to_pil()
        image.save(ARTIFACTS / f"report-pdf-page-{number + 1}.png")
        image.save(README_SCREENSHOTS / f"report-pdf-page-{number + 1}.png")


# The category word's box holds the word, with room before the text beside (or below) it.
BANNER_GAP = """() => {
  const word = document.querySelector("#result .banner .word");
  const text = word.nextElementSibling;
  const range = document.createRange(); range.selectNodeContents(word);
  const inked = range.getBoundingClientRect(), box = word.getBoundingClientRect(), next = text.getBoundingClientRect();
  return {inkRight: inked.right, boxRight: box.right, inkBottom: inked.bottom, nextLeft: next.left, nextTop: next.top};
}"""


@pytest.mark.parametrize("width", [PHONE, DESKTOP])
def test_the_critical_banner_has_a_gap_before_its_text(page_at, width):
    page = page_at(width, "pia")
    page.goto("/assessments/new")
    _fill_cargo(page, **{"#cg_height_above_deck_m": "2.0"})
    page.locator("#result .banner[data-category=critical]").wait_for()
    box = page.evaluate(BANNER_GAP)
    assert box["inkRight"] <= box["boxRight"] + 0.5, box
    if width == DESKTOP:
        assert box["nextLeft"] - box["inkRight"] >= 8, box
    else:
        assert box["nextTop"] >= box["inkBottom"], box
    screenshot(page, f"banner-critical-{width}")


@pytest.mark.parametrize("path, name", [("/catalogue/trailer-types", "trailer-catalogue"), ("/catalogue/sites", "site-catalogue")])
def test_the_catalogue_tables_scroll_inside_their_card_on_a_phone(page_at, path, name):
    page = page_at(PHONE, "adam")
    page.goto(path)
    assert page.evaluate(OVERFLOWS) == []
    scroller = page.evaluate("""() => { const s = document.querySelector(".card .table-scroll");
        return {scroll: s.scrollWidth, client: s.clientWidth}; }""")
    assert scroller["scroll"] > scroller["client"], scroller
    screenshot(page, f"{name}-{PHONE}", readme=True)


# Inputs of fields that share a row of a form, by the row: their tops must be one.
INPUT_ROWS = """() => {
  const rows = {};
  for (const field of document.querySelectorAll(".fields > .field")) {
    const input = field.querySelector("input, select, textarea");
    if (!input) continue;
    const row = Math.round(field.getBoundingClientRect().top);
    (rows[row] = rows[row] || []).push({name: input.name, top: input.getBoundingClientRect().top});
  }
  return Object.values(rows).filter((inputs) => inputs.length > 1)
    .map((inputs) => inputs.map((i) => [i.name, Math.round(i.top)]));
}"""


@pytest.mark.parametrize("width", [PHONE, DESKTOP])
def test_admin_form_inputs_line_up_when_a_label_wraps(page_at, width):
    page = page_at(width, "adam")
    page.goto("/catalogue/trailer-types/new")
    rows = page.evaluate(INPUT_ROWS)
    wrapped = page.evaluate("""() => [...document.querySelectorAll(".fields > .field > label")]
        .some((label) => label.getBoundingClientRect().height > 1.6 * parseFloat(getComputedStyle(label).lineHeight))""")
    if width == DESKTOP:
        assert rows and wrapped, "expected a row of fields with a wrapped label"
    for inputs in rows:
        assert len({top for _, top in inputs}) == 1, inputs
    assert page.evaluate(OVERFLOWS) == []
    screenshot(page, f"trailer-form-{width}")

// Live preview: the form works without this script; with it, the result follows the typing.
(function () {
  "use strict";
  var form = document.getElementById("assessment-form");
  if (!form || !window.fetch) { return; }
  var result = document.getElementById("result");
  var trailerPanel = document.getElementById("trailer-figures");
  var sitePanel = document.getElementById("site-conditions");
  var state = document.getElementById("preview-state");
  var resultBar = document.getElementById("result-bar");
  var boxPanel = document.getElementById("cargo-box");
  var itemsPanel = document.getElementById("cargo-items");
  var ITEM_ACTION = /^(add_item|remove_item_\d+|move_up_\d+|move_down_\d+)$/;
  var token = form.querySelector("input[name='{{ CSRF_FORM_FIELD }}']").value;
  var touched = {};
  var timer = null;
  var sequence = 0;

  function showErrors(errors) {
    var nodes = form.querySelectorAll("[data-error-for]");
    for (var i = 0; i < nodes.length; i++) {
      var name = nodes[i].getAttribute("data-error-for");
      var message = touched[name] ? errors[name] : null;
      var field = nodes[i].closest(".field");
      var input = form.elements[name];
      nodes[i].textContent = message || "";
      nodes[i].hidden = !message;
      if (field) { field.classList.toggle("invalid", !!message); }
      if (input && input.setAttribute) {
        if (message) { input.setAttribute("aria-invalid", "true"); } else { input.removeAttribute("aria-invalid"); }
      }
    }
  }

  // One box or several items: only the chosen one's fields are shown (and assessed).
  function showShape() {
    var items = form.elements.cargo_shape && form.elements.cargo_shape.value === "items";
    boxPanel.hidden = items;
    itemsPanel.hidden = !items;
  }

  // An item added, removed or moved: the server draws the list again, as without the script.
  function showItems(html, focus) {
    itemsPanel.innerHTML = html;
    // The fields are numbered anew: a figure typed is one to check, an empty one is not yet.
    var inputs = itemsPanel.querySelectorAll("input[name^=item], textarea[name^=item]");
    for (var i = 0; i < inputs.length; i++) { touched[inputs[i].name] = !!inputs[i].value; }
    var item = document.getElementById("item" + focus);
    if (!item) { return; }
    var first = item.querySelector("input:not([type=hidden]), textarea");
    if (first && !first.value) { first.focus(); } else { item.focus(); }
  }

  function preview(action) {
    var mine = ++sequence;
    var body = new URLSearchParams(new FormData(form));
    body.delete("action");
    if (action) { body.set("action", action); }
    state.textContent = "Updating preview…";
    fetch("/pages-api/preview", {
      method: "POST",
      credentials: "same-origin",
      headers: { "X-CSRFToken": token, "Accept": "application/json" },
      body: body
    }).then(function (response) {
      if (!response.ok) { throw new Error(String(response.status)); }
      return response.json();
    }).then(function (data) {
      // An edit of the items is shown even when typing has sent a newer preview since.
      if (data.items_html) { showItems(data.items_html, data.focus_item); }
      if (mine !== sequence) {
        if (data.items_html) { schedule(); }
        return;
      }
      trailerPanel.innerHTML = data.trailer_html;
      sitePanel.innerHTML = data.site_html;
      // An empty condition or tolerance field shows the chosen site's value.
      var placeholders = data.site_placeholders || {};
      Object.keys(placeholders).forEach(function (name) {
        var input = form.elements[name];
        if (input) { input.placeholder = placeholders[name]; }
      });
      if (data.result_html !== null) { result.innerHTML = data.result_html; }
      resultBar.innerHTML = data.result_bar_html;
      showErrors(data.errors || {});
      // One short announcement instead of re-reading the whole result panel; a wrong value
      // is named, an empty one is only still to complete.
      var wrong = data.invalid_labels || [];
      state.textContent = data.category ? "Preview updated: " + data.category_word
        : wrong.length ? "Preview: correct " + wrong.join(", ") : "Preview: fields to complete";
    }).catch(function () {
      if (mine === sequence) { state.textContent = "Preview unavailable; press Check."; }
    });
  }

  function schedule(event) {
    if (event && event.target && event.target.name) { touched[event.target.name] = true; }
    if (timer) { clearTimeout(timer); }
    timer = setTimeout(preview, 300);
  }

  form.addEventListener("input", schedule);
  form.addEventListener("change", function (event) {
    if (event.target && event.target.name === "cargo_shape") { showShape(); }
    schedule(event);
  });
  form.addEventListener("click", function (event) {
    var button = event.target.closest ? event.target.closest("button[name=action]") : null;
    if (!button || button.disabled || !ITEM_ACTION.test(button.value)) { return; }
    event.preventDefault();
    if (timer) { clearTimeout(timer); timer = null; }
    preview(button.value);
  });
})();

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

  function preview() {
    var mine = ++sequence;
    var body = new URLSearchParams(new FormData(form));
    body.delete("action");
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
      if (mine !== sequence) { return; }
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
  form.addEventListener("change", schedule);
})();

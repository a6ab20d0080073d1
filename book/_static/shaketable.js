// shaketable-lab: after MathJax has typeset the page, give every equation wider than its column
// its own horizontal scroll box (MathJax 3 does not break lines), and make every box that does
// scroll reachable from the keyboard (WCAG 2.1.1). Re-checked when the window is resized.
(function () {
  "use strict";
  function fit() {
    document.querySelectorAll('mjx-container[jax="CHTML"]:not([display="true"])').forEach(function (c) {
      c.classList.remove("stl-wide-math");
      var column = c.parentElement ? c.parentElement.clientWidth : 0;
      if (column > 0 && c.getBoundingClientRect().width > column) {
        c.classList.add("stl-wide-math");
      }
    });
    var boxes = 'mjx-container[jax="CHTML"][display="true"], mjx-container.stl-wide-math, ' +
      ".cell_output .output.text_html, .pst-scrollable-table-container";
    document.querySelectorAll(boxes).forEach(function (box) {
      var scrolls = box.scrollWidth > box.clientWidth + 1;
      if (scrolls && !box.hasAttribute("tabindex")) {
        box.setAttribute("tabindex", "0");
        box.dataset.stlTabstop = "1";
      } else if (!scrolls && box.dataset.stlTabstop) {
        box.removeAttribute("tabindex");
        delete box.dataset.stlTabstop;
      }
    });
  }
  function start() {
    var mj = window.MathJax;
    var ready = mj && mj.startup && mj.startup.promise ? mj.startup.promise : Promise.resolve();
    ready.then(fit);
    var timer = null;
    window.addEventListener("resize", function () {
      window.clearTimeout(timer);
      timer = window.setTimeout(fit, 150);
    });
  }
  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", start);
  } else {
    start();
  }
})();

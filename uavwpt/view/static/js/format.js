/* uavwpt plan view: DOM helpers, number and time formats, the route colours.
   Every string that comes from a plan is put in the page with textContent, never as HTML. */
(function (ns) {
  "use strict";

  var SVG_NS = "http://www.w3.org/2000/svg";

  /* An element with attributes and children (strings become text nodes). */
  function el(tag, attrs, children) {
    var node = document.createElement(tag);
    setAll(node, attrs);
    append(node, children);
    return node;
  }

  function svg(tag, attrs, children) {
    var node = document.createElementNS(SVG_NS, tag);
    setAll(node, attrs);
    append(node, children);
    return node;
  }

  function setAll(node, attrs) {
    Object.keys(attrs || {}).forEach(function (k) {
      var v = attrs[k];
      if (v === null || v === undefined || v === false) return;
      if (k === "text") node.textContent = String(v);
      else if (k === "class") node.setAttribute("class", v);
      else node.setAttribute(k, v === true ? "" : String(v));
    });
  }

  function append(node, children) {
    [].concat(children || []).forEach(function (c) {
      if (c === null || c === undefined || c === false) return;
      node.appendChild(typeof c === "object" ? c : document.createTextNode(String(c)));
    });
  }

  /* `then` on a click, and on Enter or Space while the node has the focus. */
  function activate(node, then) {
    node.addEventListener("click", then);
    node.addEventListener("keydown", function (e) {
      if (e.key === "Enter" || e.key === " ") { e.preventDefault(); then(); }
    });
    return node;
  }

  function clear(node) {
    while (node.firstChild) node.removeChild(node.firstChild);
    return node;
  }

  function fixed(v, digits) {
    return v === null || v === undefined || !isFinite(v) ? "–" : Number(v).toFixed(digits);
  }

  function metres(m) {
    if (!isFinite(m)) return "–";
    return Math.abs(m) >= 10000 ? fixed(m / 1000, 1) + " km"
      : Math.abs(m) >= 1000 ? fixed(m / 1000, 2) + " km" : fixed(m, 0) + " m";
  }

  /* 754 s -> "12:34", 4000 s -> "1:06:40" */
  function duration(s) {
    if (!isFinite(s)) return "–";
    var t = Math.round(s), h = Math.floor(t / 3600), m = Math.floor((t % 3600) / 60),
        sec = t % 60;
    return (h ? h + ":" + pad(m) : String(m)) + ":" + pad(sec);
  }

  function pad(n) { return (n < 10 ? "0" : "") + n; }

  /* A clock from a plan's RFC 3339 take-off time, kept in the offset it was given in (not
     the browser's zone): clock.at(s) is the time s seconds after take-off. */
  function clockOf(iso) {
    if (!iso) return null;
    var epoch = Date.parse(iso);
    if (!isFinite(epoch)) return null;
    var m = /([+-])(\d\d):?(\d\d)$/.exec(iso);
    var offset = m ? (m[1] === "-" ? -1 : 1) * (Number(m[2]) * 60 + Number(m[3])) : 0;
    var zone = m ? m[1] + m[2] + ":" + m[3] : "UTC";
    return {
      zone: zone,
      at: function (s, seconds) {
        var d = new Date(epoch + s * 1000 + offset * 60000).toISOString();
        return d.slice(11, seconds ? 19 : 16);
      },
      day: new Date(epoch + offset * 60000).toISOString().slice(0, 10)
    };
  }

  /* A step of 1, 2 or 5 times a power of ten near `rough`. */
  function niceStep(rough) {
    if (!(rough > 0)) return 1;
    var p = Math.pow(10, Math.floor(Math.log10(rough))), f = rough / p;
    return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
  }

  var TIME_STEPS = [1, 2, 5, 10, 15, 30, 60, 120, 300, 600, 900, 1800, 3600, 7200, 10800,
                    21600, 43200, 86400];

  /* A time step (s) a clock reads well, near `rough`. */
  function timeStep(rough) {
    for (var i = 0; i < TIME_STEPS.length; i++) if (TIME_STEPS[i] >= rough) return TIME_STEPS[i];
    return niceStep(rough / 86400) * 86400;
  }

  /* Distinct colours for UAVs: a qualitative palette, then golden-angle hues. */
  var PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
                 "#8c564b", "#e377c2", "#bcbd22", "#393b79", "#637939", "#843c39"];

  function routeColour(i) {
    if (i < PALETTE.length) return PALETTE[i];
    var hue = (i * 137.508) % 360;
    return "hsl(" + hue.toFixed(1) + ", 65%, " + (i % 2 ? 38 : 48) + "%)";
  }

  /* Dash patterns per UAV type (the first solid), for the map and the legend. */
  var DASHES = [null, "10 5", "3 5", "12 4 3 4"];

  function typeDash(i) { return DASHES[i % DASHES.length]; }

  ns.fmt = {
    el: el, svg: svg, clear: clear, activate: activate, fixed: fixed, metres: metres, duration: duration,
    clockOf: clockOf, niceStep: niceStep, timeStep: timeStep, routeColour: routeColour, typeDash: typeDash
  };
})(window.uavwpt = window.uavwpt || {});

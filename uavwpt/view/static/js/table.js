/* uavwpt plan view: the summary per route (sorted by any column, a click on its header)
   and the unassigned IoTDs with their codes. */
(function (ns) {
  "use strict";

  var fmt = ns.fmt, el = fmt.el;
  var COLUMNS = [
    {key: "uav", title: "UAV", value: function (r) { return r.uav; },
     text: function (r) { return r.label; }, total: function () { return "all"; }},
    {key: "type", title: "type", value: function (r) { return r.type; }, varies: true},
    {key: "depot", title: "depot", value: function (r) { return r.depot; }, varies: true},
    {key: "hovers", title: "hovers", value: function (r) { return r.hoverIds.length; },
     total: sum(function (r) { return r.hoverIds.length; }, 0)},
    {key: "energy", title: "energy Wh", value: function (r) { return r.energy_wh; },
     text: function (r) { return fmt.fixed(r.energy_wh, 2); },
     total: sum(function (r) { return r.energy_wh; }, 2)},
    {key: "length", title: "length m", value: function (r) { return r.length_m; },
     text: function (r) { return fmt.fixed(r.length_m, 0); },
     total: sum(function (r) { return r.length_m; }, 0)},
    {key: "duration", title: "time", value: function (r) { return r.duration_s; },
     text: function (r) { return fmt.duration(r.duration_s); }},
    {key: "battery", title: "battery", value: function (r) { return r.battery_used; },
     text: function (r) {
       return r.battery_used === null ? "–" : fmt.fixed(100 * r.battery_used, 1) + " %";
     }},
    {key: "data", title: "data MB", value: function (r) { return r.data_mb; },
     text: function (r) { return fmt.fixed(r.data_mb, 2); },
     total: sum(function (r) { return r.data_mb; }, 2)}
  ];

  function compare(a, b) {
    if (a === b) return 0;
    if (a === null || a === undefined) return 1;
    if (b === null || b === undefined) return -1;
    if (typeof a === "number" && typeof b === "number") return a - b;
    return String(a).localeCompare(String(b), undefined, {numeric: true});
  }

  function sum(f, digits) {
    return function (routes) {
      return fmt.fixed(routes.reduce(function (s, r) { return s + (f(r) || 0); }, 0), digits);
    };
  }

  /* The columns worth showing: type and depot only where routes differ in them. */
  function columnsOf(routes) {
    return COLUMNS.filter(function (c) {
      if (!c.varies) return true;
      return routes.some(function (r) { return c.value(r) !== c.value(routes[0]); });
    });
  }

  /* The summary table; handlers.select(routeIndex) on a row's click. */
  function drawSummary(table, model, handlers) {
    fmt.clear(table);
    var routes = model.routes, columns = columnsOf(routes);
    var order = {key: null, dir: 1}, rows = [];
    var head = el("tr"), body = el("tbody");
    var fill = function () {
      var shown = routes.slice();
      if (order.key) {
        var col = columns.filter(function (c) { return c.key === order.key; })[0];
        shown.sort(function (a, b) {
          return order.dir * compare(col.value(a), col.value(b)) || a.index - b.index;
        });
      }
      fmt.clear(body);
      shown.forEach(function (r) { body.appendChild(rows[r.index]); });
    };
    columns.forEach(function (c) {
      var th = el("th", {scope: "col", "data-key": c.key, "aria-sort": "none", tabindex: 0},
                  [el("span", {text: c.title})]);
      var sortBy = function () {
        order.dir = order.key === c.key ? -order.dir : 1;
        order.key = c.key;
        head.querySelectorAll("th").forEach(function (h) {
          h.setAttribute("aria-sort", h === th ? (order.dir > 0 ? "ascending" : "descending")
            : "none");
        });
        fill();
      };
      head.appendChild(fmt.activate(th, sortBy));
    });
    routes.forEach(function (r) {
      var dot = el("span", {class: "dot", "aria-hidden": "true"});
      dot.style.background = r.colour;  // CSSOM: no style attribute for the CSP to refuse
      var tr = el("tr", {"data-uav": r.uav, "data-index": r.index, tabindex: 0},
                  columns.map(function (c, k) {
                    var text = String((c.text || c.value)(r));
                    return el("td", {class: c.varies || !k ? null : "num"},
                              k ? [text] : [dot, text]);
                  }));
      fmt.activate(tr, function () { handlers.select(r.index); });
      rows[r.index] = tr;
    });
    var total = el("tr", {class: "total"}, columns.map(function (c, k) {
      return el("td", {class: k && !c.varies ? "num" : null,
                       text: c.total ? c.total(routes) : ""});
    }));
    table.appendChild(el("thead", {}, [head]));
    table.appendChild(body);
    table.appendChild(el("tfoot", {}, [total]));
    fill();
    return {
      highlight: function (sel) {
        rows.forEach(function (tr, k) { tr.classList.toggle("selected", k === sel); });
      }
    };
  }

  function drawUnassigned(table, model) {
    fmt.clear(table);
    table.appendChild(el("thead", {}, [el("tr", {}, ["IoTD", "code", "hover point", "reason"]
      .map(function (t) { return el("th", {scope: "col", text: t}); }))]));
    var body = el("tbody");
    model.unassigned.forEach(function (u) {
      body.appendChild(el("tr", {}, [el("td", {text: u.id}), el("td", {text: u.code}),
                                     el("td", {text: u.hover === null ? "–" : u.hover}),
                                     el("td", {text: u.reason})]));
    });
    table.appendChild(body);
  }

  ns.table = {drawSummary: drawSummary, drawUnassigned: drawUnassigned};
})(window.uavwpt = window.uavwpt || {});

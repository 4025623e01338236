/* uavwpt plan view: the timeline (a Gantt row per route: flight, charge, collect, return)
   and beneath it the battery left along each route with the battery and its reserve, both
   as SVG on one time axis (clock times when the plan has start_time). */
(function (ns) {
  "use strict";

  var fmt = ns.fmt, svg = fmt.svg;
  var ROW = 16, GAP = 4, TOP = 22, LEFT = 118, RIGHT = 12;
  var PHASES = ["flight", "charge", "collect", "return"];
  var J_PER_WH = 3600;

  function axis(width, tmax, clock) {
    var span = width - LEFT - RIGHT;
    var x = function (t) { return LEFT + (tmax > 0 ? t / tmax : 0) * span; };
    var step = fmt.timeStep(tmax / Math.max(2, Math.floor(span / 80)));
    var ticks = [];
    for (var t = 0; t <= tmax + 1e-9; t += step) ticks.push(t);
    var label = function (t) {
      return clock ? clock.at(t, step < 60) : fmt.duration(t);
    };
    var t = function (px) { return tmax > 0 ? (px - LEFT) / span * tmax : 0; };
    return {x: x, t: t, ticks: ticks, label: label};
  }

  var tip = null;

  /* The chart's readout beside the mouse (lines of text), or hidden for null. */
  function readout(e, lines) {
    if (!tip) {
      tip = fmt.el("div", {class: "chart-tip", role: "tooltip"});
      document.body.appendChild(tip);
    }
    tip.hidden = !lines;
    if (!lines) return;
    fmt.clear(tip);
    lines.forEach(function (line) { tip.appendChild(fmt.el("div", {text: line})); });
    tip.style.left = Math.min(e.clientX + 14, window.innerWidth - tip.offsetWidth - 4) + "px";
    tip.style.top = e.clientY + 14 + "px";
  }

  function ticksOf(group, ax, top, bottom, width) {
    ax.ticks.forEach(function (t) {
      var x = ax.x(t), end = x > width - RIGHT - 30;  // the last label kept inside
      group.appendChild(svg("line", {x1: x, x2: x, y1: top - 4, y2: bottom, class: "tick"}));
      group.appendChild(svg("text", {x: end ? width - 2 : x, y: top - 8, class: "tick-label",
                                     "text-anchor": end ? "end" : "middle",
                                     text: ax.label(t)}));
    });
  }

  function rowsOf(model) {
    return model.routes.filter(function (r) { return r.steps && r.steps.length; });
  }

  function horizon(model) {
    var tmax = 0;
    rowsOf(model).forEach(function (r) {
      tmax = Math.max(tmax, r.steps[r.steps.length - 1].arrival_s);
    });
    return tmax;
  }

  /* The Gantt chart; handlers.select(routeIndex) when a row is clicked. */
  function drawTimeline(container, model, handlers, widthPx) {
    fmt.clear(container);
    var routes = rowsOf(model), rows = [];
    if (!routes.length) return {highlight: function () {}};
    var width = Math.max(widthPx || container.clientWidth || 0, 420), tmax = horizon(model);
    var ax = axis(width, tmax, model.clock);
    var height = TOP + routes.length * (ROW + GAP) + 4;
    var chart = svg("svg", {width: width, height: height, class: "timeline",
                            role: "list", "aria-label": "timeline per route"});
    var grid = svg("g", {class: "grid"});
    ticksOf(grid, ax, TOP, height, width);
    chart.appendChild(grid);
    routes.forEach(function (r, k) {
      var y = TOP + k * (ROW + GAP);
      var row = svg("g", {class: "timeline-row", "data-uav": r.uav, "data-index": r.index,
                          role: "listitem", tabindex: 0});
      row.appendChild(svg("rect", {x: 0, y: y - GAP / 2, width: width, height: ROW + GAP,
                                   class: "row-bg"}));
      row.appendChild(svg("rect", {x: 4, y: y + 3, width: 10, height: ROW - 6,
                                   fill: r.colour}));
      row.appendChild(svg("text", {x: 19, y: y + ROW / 2, class: "row-label",
                                   "dominant-baseline": "central",
                                   text: r.label + (model.types.length > 1 ? " · " + r.type
                                     : "")}));
      var phases = ns.model.phases(model, r);
      phases.forEach(function (p) {
        var x0 = ax.x(p.from), x1 = ax.x(p.to);
        row.appendChild(svg("rect", {x: x0, y: y, width: Math.max(x1 - x0, 0.5),
                                     height: ROW, class: "phase phase-" + p.phase}));
      });
      row.addEventListener("mousemove", function (e) {  // one readout, not a title per bar
        var t = ax.t(e.clientX - chart.getBoundingClientRect().left);
        var p = phases.filter(function (q) { return q.from <= t && t <= q.to; })[0];
        readout(e, p ? [r.label + ": " + p.phase + " " + fmt.duration(p.to - p.from),
                        ax.label(p.from) + "–" + ax.label(p.to)] : null);
      });
      row.addEventListener("mouseleave", function (e) { readout(e, null); });
      fmt.activate(row, function () { handlers.select(r.index); });
      rows[r.index] = row;
      chart.appendChild(row);
    });
    container.appendChild(chart);
    return {
      highlight: function (sel) {
        mark(rows, sel);
        rows.forEach(function (row, i) {
          row.setAttribute("aria-selected", i === sel ? "true" : "false");
        });
      }
    };
  }

  /* The battery left per route; the battery and the reserve of each UAV type as lines. */
  function drawBattery(container, model, widthPx) {
    fmt.clear(container);
    var routes = rowsOf(model), lines = [], curves = {};
    if (!routes.length) return {highlight: function () {}, curves: curves};
    var width = Math.max(widthPx || container.clientWidth || 0, 420), height = 190;
    var bottom = height - 8;
    var tmax = horizon(model), ax = axis(width, tmax, model.clock);
    var limits = {};
    routes.forEach(function (r) {
      curves[r.index] = ns.model.batteryCurve(model, r);
      var full = curves[r.index][0][1];
      var key = r.type + "|" + full + "|" + (r.reserve_j || 0);
      limits[key] = limits[key] || {type: r.type, full: full, reserve: r.reserve_j || 0};
    });
    var top = Object.keys(limits).reduce(function (m, k) {
      return Math.max(m, limits[k].full);
    }, 0) || 1;
    var y = function (j) { return bottom - (j / top) * (bottom - TOP); };
    var chart = svg("svg", {width: width, height: height, class: "battery",
                            "aria-label": "battery left along each route"});
    var grid = svg("g", {class: "grid"});
    ticksOf(grid, ax, TOP, bottom, width);
    var whStep = fmt.niceStep(top / J_PER_WH / 4);
    for (var wh = 0; wh * J_PER_WH <= top + 1e-9; wh += whStep) {
      grid.appendChild(svg("text", {x: LEFT - 6, y: y(wh * J_PER_WH), class: "tick-label",
                                    "text-anchor": "end", "dominant-baseline": "central",
                                    text: fmt.fixed(wh, whStep < 1 ? 1 : 0) + " Wh"}));
    }
    chart.appendChild(grid);
    var many = Object.keys(limits).length > 1, marks = [];
    Object.keys(limits).forEach(function (k) {
      var l = limits[k], name = many ? " (" + l.type + ")" : "";
      marks.push({at: y(l.full), below: true, cls: "limit-battery", text: "battery " +
                  fmt.fixed(l.full / J_PER_WH, 1) + " Wh" + name});
      if (l.reserve > 0) {
        marks.push({at: y(l.reserve), below: false, cls: "limit-reserve", text: "reserve " +
                    fmt.fixed(l.reserve / J_PER_WH, 2) + " Wh" + name});
      }
    });
    limitLines(chart, width, marks.filter(function (m) { return m.below; }));
    limitLines(chart, width, marks.filter(function (m) { return !m.below; }));
    chart.appendChild(svg("line", {x1: LEFT, x2: width - RIGHT, y1: y(0), y2: y(0),
                                   class: "limit-empty"}));
    routes.forEach(function (r) {
      var points = curves[r.index].map(function (p) {
        return ax.x(p[0]).toFixed(2) + "," + y(p[1]).toFixed(2);
      }).join(" ");
      var end = curves[r.index][curves[r.index].length - 1];
      var line = svg("polyline", {points: points, stroke: r.colour, class: "battery-line",
                                  fill: "none", "data-uav": r.uav, "data-index": r.index,
                                  "data-end-j": end[1]},
                     [svg("title", {text: r.label + ": " + fmt.fixed(end[1] / J_PER_WH, 2) +
                       " Wh left at landing"})]);
      lines[r.index] = line;
      chart.appendChild(line);
    });
    container.appendChild(chart);
    return {
      curves: curves,
      highlight: function (sel) {
        mark(lines, sel);
        if (lines[sel]) lines[sel].parentNode.appendChild(lines[sel]);  // on top
      }
    };
  }

  /* nodes[sel] selected, the others faded (none while sel is null); gaps skipped. */
  function mark(nodes, sel) {
    nodes.forEach(function (node, i) {
      node.classList.toggle("selected", i === sel);
      node.classList.toggle("faded", sel !== null && i !== sel);
    });
  }

  /* Lines of one kind (battery: labels right, under the line; reserve: left, over it),
     those closer than a label's height sharing one label, so none crosses another line. */
  function limitLines(chart, width, marks) {
    marks.sort(function (a, b) { return a.at - b.at; });
    var groups = [];
    marks.forEach(function (m) {
      var last = groups[groups.length - 1];
      if (last && m.at - last[last.length - 1].at < 12) last.push(m);
      else groups.push([m]);
    });
    groups.forEach(function (group) {
      var below = group[0].below, g = svg("g", {class: group[0].cls});
      group.forEach(function (m) {
        g.appendChild(svg("line", {x1: LEFT, x2: width - RIGHT, y1: m.at, y2: m.at}));
      });
      g.appendChild(svg("text", {
        x: below ? width - RIGHT - 2 : LEFT + 4,
        y: below ? group[group.length - 1].at + 11 : group[0].at - 3,
        "text-anchor": below ? "end" : "start",
        text: group.map(function (m) { return m.text; }).join(" · ")}));
      chart.appendChild(g);
    });
  }

  function phaseKey(container) {
    fmt.clear(container);
    PHASES.forEach(function (p) {
      container.appendChild(fmt.el("span", {}, [
        fmt.svg("svg", {width: 14, height: 10, "aria-hidden": "true"},
                [fmt.svg("rect", {width: 14, height: 10, class: "phase phase-" + p})]), p]));
    });
  }

  ns.timeline = {drawTimeline: drawTimeline, drawBattery: drawBattery, phaseKey: phaseKey};
})(window.uavwpt = window.uavwpt || {});

/* uavwpt plan view: the map (Leaflet). On tiles (UAVWPT_TILE_URL) for a plan with lat/lon;
   otherwise in the plan's own metres (L.CRS.Simple: a unit is a metre) on a grid, which
   needs no network and draws plans without an origin. */
(function (ns) {
  "use strict";

  var fmt = ns.fmt, marks = ns.marks, el = fmt.el;
  var LABEL_SPACING_PX = 24;
  var GROUP_M = 60;  // unassigned IoTDs of one code this close share a label  // hover numbers shown once route neighbours are this far apart
  var MAX_WIND_ARROWS = 200;  // a wind field's points drawn at most (evenly taken)
  var WIND_COLOUR = "#0f766e";
  var COMPASS = ["N", "NNE", "NE", "ENE", "E", "ESE", "SE", "SSE", "S", "SSW", "SW", "WSW",
                 "W", "WNW", "NW", "NNW"];

  function escapeHtml(s) {  // the tile attribution is shown as text (Leaflet takes HTML)
    return String(s).replace(/[&<>"']/g, function (c) {
      return {"&": "&amp;", "<": "&lt;", ">": "&gt;", "\"": "&quot;", "'": "&#39;"}[c];
    });
  }

  function tipOf(lines) {  // a tooltip's content: lines of text, the first bold
    return el("div", {class: "tip"}, lines.map(function (line, i) {
      return el(i ? "div" : "strong", {text: line});
    }));
  }

  function median(values) {
    if (!values.length) return null;
    var v = values.slice().sort(function (a, b) { return a - b; });
    return v[Math.floor(v.length / 2)];
  }

  /* Draw `model` into `container`; handlers.select(routeIndex | null) on clicks. */
  function draw(container, model, tiles, handlers) {
    var geo = !!(tiles && tiles.url) && model.geographic;
    var map = L.map(container, {
      crs: geo ? L.CRS.EPSG3857 : L.CRS.Simple, preferCanvas: true, zoomSnap: 0.25,
      zoomDelta: 0.5, minZoom: geo ? 2 : -14, maxZoom: geo ? 21 : 8,
      renderer: L.canvas({padding: 0.3, tolerance: 4})
    });
    if (geo) {
      L.tileLayer(tiles.url, {attribution: escapeHtml(tiles.attribution || ""),
                              maxZoom: 21, maxNativeZoom: 19}).addTo(map);
    } else {
      new marks.Grid().addTo(map);
    }
    L.control.scale({imperial: false, maxWidth: 160}).addTo(map);

    var lon0 = geo && model.depots.length ? model.depots[0].lon : 0;
    var at = geo
      ? function (p) { return p.lat === null ? null : [p.lat, lon0 + ns.model.wrap(p.lon - lon0)]; }
      : function (p) { return p.x === null ? null : [p.y, p.x]; };

    var all = [];
    model.depots.concat(model.hovers, model.iotds, model.unassigned).forEach(function (p) {
      var q = at(p);
      if (q) all.push(q);
    });
    model.routes.forEach(function (r) {
      r.path.forEach(function (p) { var q = at(p); if (q) all.push(q); });
    });
    var legend = drawLegend(map, model, handlers);
    var room = legend.width() + 16;  // the first view keeps the plan clear of the legend
    if (all.length) {
      map.fitBounds(L.latLngBounds(all), {paddingTopLeft: [24, 24],
                                          paddingBottomRight: [room, 24]});
    } else map.setView([0, 0], 0);

    var labelZoom = labelZoomOf(map, model, at);
    var showLabels = function () { marks.labels.shown = map.getZoom() >= labelZoom; };
    map.on("zoom zoomend", showLabels);
    showLabels();

    drawZones(map, model, at, geo);
    var tip = L.tooltip({direction: "top", offset: [0, -6], opacity: 0.95});
    var links = L.polyline([], {color: "#374151", weight: 1, dashArray: "3 3", opacity: 0.8,
                                interactive: false});
    var iotdsOf = {};
    model.iotds.forEach(function (d) { (iotdsOf[d.hover] = iotdsOf[d.hover] || []).push(d); });
    var linkTo = function (hover, points) {
      var h = model.hoverById[hover], from = h && at(h);
      links.setLatLngs(from ? points.map(function (p) { return [from, at(p)]; })
        .filter(function (pair) { return pair[1]; }) : []);
    };

    /* A Points layer of `items` (at() of each), with the shared tooltip, the IoTD links
       while the mouse is on a point, and a click's route. */
    var points = function (items, options, lines, hover, route) {
      var shown = items.filter(function (p) { return at(p); });
      if (!shown.length) return null;
      var layer = new marks.Points(shown.map(at), options).addTo(map), current = -1;
      layer.on("mousemove", function () {
        if (layer.hit === current || layer.hit < 0) return;
        current = layer.hit;
        var item = shown[current];
        tip.setContent(tipOf(lines(item))).setLatLng(layer.latLngAt(current));
        map.openTooltip(tip);
        var h = hover && hover(item);
        if (h) linkTo(h, item.iotdIds ? iotdsOf[h] || [] : [item]);
      });
      layer.on("mouseout", function () {
        current = -1;
        map.closeTooltip(tip);
        links.setLatLngs([]);
      });
      layer.on("click", function (e) {
        var r = route && layer.hit >= 0 ? route(shown[layer.hit]) : null;
        if (r === null || r === undefined) return;
        L.DomEvent.stopPropagation(e);
        handlers.select(r);
      });
      return layer;
    };
    var routeOfHover = function (id) {
      var h = model.hoverById[id];
      return h ? h.route : null;
    };

    var windArrows = drawWind(map, model, at, geo, points);

    points(model.iotds, {radius: 2, stroke: false, fillColor: "#6b7280", fillOpacity: 0.85},
           function (d) { return ["IoTD " + d.id, "hover point " + d.hover]; },
           function (d) { return d.hover; }, function (d) { return routeOfHover(d.hover); });

    var lines = model.routes.map(function (r) {
      var path = r.path.map(at).filter(Boolean), leg = -1;
      var line = L.polyline(path, {color: r.colour, weight: 3, opacity: 0.9, dashArray: r.dash,
                                   lineJoin: "round"})
        .bindTooltip(routeTip(r, -1), {sticky: true})
        .on("click", function (e) { L.DomEvent.stopPropagation(e); handlers.select(r.index); })
        .addTo(map);
      if (r.legs) {  // the tooltip names the leg under the mouse and its airspeed
        line.on("mousemove", function (e) {
          var k = nearestLeg(map, r, at, e.containerPoint);
          if (k !== leg) { leg = k; line.setTooltipContent(routeTip(r, k)); }
        });
      }
      return line;
    });
    var legLabels = model.routes.map(function (r) { return drawLegLabels(map, r, at); });
    model.routes.forEach(function (r) {
      var vias = r.path.filter(function (p) { return p.type === "via"; });
      if (vias.length) {
        new marks.Points(vias.map(at).filter(Boolean), {radius: 3, color: r.colour,
          weight: 1.5, fillColor: "#fff", fillOpacity: 1, interactive: false}).addTo(map);
      }
    });
    links.addTo(map);

    var hoverLines = function (h) {
      var r = h.route === null ? null : model.routes[h.route];
      return ["hover point " + h.id,
              r ? "#" + h.order + " of " + r.label + " (" + r.type + ")" : "not routed",
              h.iotdIds.length + " IoTDs, " + fmt.fixed(h.data_mb, 2) + " MB",
              "charge " + fmt.fixed(h.charge_s, 1) + " s, collect " +
                fmt.fixed(h.collect_s, 1) + " s"];
    };
    var hoverId = function (h) { return h.id; };
    var stops = model.routes.map(function (r) {  // a layer per route: its numbered stops
      var hovers = r.hoverIds.map(function (id) { return model.hoverById[id]; })
        .filter(Boolean);
      return points(hovers, {fillColor: r.colour, color: "#fff", weight: 1, fillOpacity: 1,
                             radius: 3.5, bigRadius: 8, labels: hovers.map(function (h) {
                               return String(h.order);
                             })}, hoverLines, hoverId, function () { return r.index; });
    });
    points(model.hovers.filter(function (h) { return h.route === null; }),
           {fillColor: "#9ca3af", color: "#fff", weight: 1, fillOpacity: 1, radius: 3.5,
            bigRadius: 6}, hoverLines, hoverId, null);

    var groups = unassignedGroups(model);
    points(model.unassigned, {shape: "cross", radius: 4.5, color: "#b00020", weight: 2,
                              fill: false, labelRight: true,
                              labelAlways: Object.keys(groups).length <= 40,
                              labels: model.unassigned.filter(function (u) { return at(u); })
                                .map(function (u) {
                                  var g = groups[u.group];
                                  return g[0] === u ? u.code + (g.length > 1 ? " ×" + g.length
                                    : "") : "";
                                })},
           function (u) { return ["IoTD " + u.id + " unassigned: " + u.code, u.reason]; },
           null, null);

    points(model.depots, {shape: "square", radius: 6, color: "#fff", weight: 2,
                          fillColor: "#111827", fillOpacity: 1},
           function (d) { return ["depot " + d.id]; }, null, null);

    map.on("click", function () { handlers.select(null); });

    return {
      map: map,
      highlight: function (sel) {
        lines.forEach(function (line, i) {
          line.setStyle({weight: i === sel ? 6 : 3,
                         opacity: sel === null || i === sel ? 0.9 : 0.2});
          if (i === sel) line.bringToFront();
        });
        stops.forEach(function (layer, i) {
          if (!layer) return;
          var mine = sel === null || i === sel;
          layer.setStyle({fillOpacity: mine ? 1 : 0.3, opacity: mine ? 1 : 0.3});
          if (sel !== null && mine) layer.bringToFront();  // over its route's wider line
        });
        legLabels.forEach(function (layer, i) {
          if (!layer) return;
          layer.setStyle({fillOpacity: sel === null || i === sel ? 1 : 0.3});
          if (i === sel) layer.bringToFront();
        });
        legend.highlight(sel);
      },
      /* A point on a route (the middle of its longest leg on screen), in page pixels. */
      anchor: function (i) {
        var path = lines[i].getLatLngs(), best = null, bestLength = -1;
        for (var k = 1; k < path.length; k++) {
          var a = map.latLngToContainerPoint(path[k - 1]),
              b = map.latLngToContainerPoint(path[k]);
          if (a.distanceTo(b) > bestLength) { bestLength = a.distanceTo(b); best = [a, b]; }
        }
        var box = container.getBoundingClientRect();
        return best ? {x: box.left + (best[0].x + best[1].x) / 2,
                       y: box.top + (best[0].y + best[1].y) / 2} : null;
      },
      windArrows: windArrows,
      remove: function () { map.remove(); }
    };
  }

  /* A route's tooltip: its figures, and leg k's airspeed (ground speed, heading) when the
     route's steps carry one (k < 0: none). */
  function routeTip(r, k) {
    var lines = [r.label + " · " + r.type, r.hoverIds.length + " hover points, " +
                 fmt.metres(r.length_m) + ", " + fmt.fixed(r.energy_wh, 2) + " Wh"];
    var leg = r.legs && k >= 0 ? r.legs[k] : null;
    if (leg && leg.airspeed !== null) {
      lines.push("leg " + (k + 1) + " of " + r.legs.length + ": airspeed " +
                 fmt.fixed(leg.airspeed, 1) + " m/s" +
                 (leg.ground === null ? "" : ", ground " + fmt.fixed(leg.ground, 1) + " m/s") +
                 (leg.heading === null ? "" : ", heading " + fmt.fixed(leg.heading, 0) + "°"));
    }
    return tipOf(lines);
  }

  /* The leg of route r nearest to the container point p (-1 if none is on the map). */
  function nearestLeg(map, r, at, p) {
    var best = -1, within = Infinity;
    for (var k = 0; k + 1 < r.path.length; k++) {
      var a = at(r.path[k]), b = at(r.path[k + 1]);
      if (!a || !b) continue;
      var d = L.LineUtil.pointToSegmentDistance(p, map.latLngToContainerPoint(a),
                                                map.latLngToContainerPoint(b));
      if (d < within) { within = d; best = k; }
    }
    return best;
  }

  /* Each leg's airspeed at its middle, in the route's colour outlined in white, shown with
     the hover numbers (zoomed in far enough); null for a route without airspeeds. */
  function drawLegLabels(map, r, at) {
    if (!r.legs) return null;
    var mids = [], texts = [];
    r.legs.forEach(function (leg, k) {
      var a = r.path[k] && at(r.path[k]), b = r.path[k + 1] && at(r.path[k + 1]);
      if (leg.airspeed === null || !a || !b) return;
      mids.push([(a[0] + b[0]) / 2, (a[1] + b[1]) / 2]);
      texts.push(fmt.fixed(leg.airspeed, 1) + " m/s");
    });
    if (!mids.length) return null;
    return new marks.Points(mids, {shape: "none", fill: false, stroke: false, radius: 26,
                                   fillOpacity: 1, labels: texts, labelColour: r.colour,
                                   labelHalo: true, interactive: false}).addTo(map);
  }

  /* Where the map draws a wind field's point: the fields at() reads (lat, lon on tiles,
     x, y in metres), through the plan's affine fit where the point is in the other kind;
     null where it cannot be placed. */
  function windPlace(model, geo) {
    var fit = null;
    return function (p) {
      if (geo && p.lat !== null) return {lat: p.lat, lon: p.lon};
      if (!geo && p.x !== null) return {x: p.x, y: p.y};
      fit = fit || (geo ? ns.model.affineToLatLon(model) : ns.model.affineToXY(model));
      if (!fit) return null;
      var q = geo ? fit(p.x, p.y) : fit(p.lat, p.lon);
      return geo ? {lat: q[0], lon: q[1]} : {x: q[0], y: q[1]};
    };
  }

  /* The plan's wind: a constant one in the corner, an arrow with its speed and where it
     blows from; a field as an arrow at each point (at most MAX_WIND_ARROWS, evenly taken),
     its length growing with the wind's speed, and a note in the corner. The count of
     arrows drawn. */
  function drawWind(map, model, at, geo, points) {
    var w = model.wind;
    if (!w) return 0;
    var drawn = 1;
    if (w.kind === "field") {
      var place = windPlace(model, geo), n = w.points.length, cap = MAX_WIND_ARROWS;
      var shown = w.points.filter(function (p, i) {
        return n <= cap || Math.floor(i * cap / n) !== Math.floor((i - 1) * cap / n);
      }).map(function (p) {
        var q = place(p);
        return q && Object.assign({}, p, {x: null, y: null, lat: null, lon: null}, q);
      }).filter(function (q) { return q && at(q); });
      var top = Math.max.apply(null, shown.map(function (q) { return q.speed; }).concat([1e-9]));
      var arrows = shown.map(function (q) {
        var px = 8 + 14 * q.speed / top;
        return [q.u / q.speed * px || 0, -q.v / q.speed * px || 0];  // the screen's y is down
      });
      var layer = points(shown, {shape: "arrow", radius: 11, color: WIND_COLOUR, weight: 2,
                                 fill: false, arrows: arrows},
                         function (q) {
                           return [windText(q), "u " + fmt.fixed(q.u, 1) + " m/s, v " +
                                   fmt.fixed(q.v, 1) + " m/s"];
                         }, null, null);
      drawn = layer ? shown.length : 0;
    }
    windBox(map, w, drawn);
    return drawn;
  }

  function windText(w) {
    return "wind " + fmt.fixed(w.speed, 1) + " m/s from " + fmt.fixed(w.from, 0) + "° (" +
      COMPASS[Math.round(w.from / 22.5) % 16] + ")";
  }

  /* The corner's wind box: a constant wind's arrow (pointing where it blows) and figures,
     or a field's points and range of speeds. */
  function windBox(map, w, drawn) {
    var Box = L.Control.extend({
      options: {position: "bottomleft"},
      onAdd: function () {
        var box = el("div", {class: "wind leaflet-bar", id: "wind", "data-kind": w.kind});
        if (w.kind === "constant") {
          var s = fmt.svg("svg", {width: 34, height: 34, viewBox: "0 0 34 34",
                                  class: "wind-arrow", role: "img",
                                  "aria-label": "wind arrow, blowing towards " +
                                    fmt.fixed((w.from + 180) % 360, 0) + "°"});
          s.appendChild(fmt.svg("circle", {cx: 17, cy: 17, r: 15.5}));
          s.appendChild(fmt.svg("path", {d: "M17 28 V6 M11 12 L17 6 L23 12",
                                         transform: "rotate(" +
                                           fmt.fixed((w.from + 180) % 360, 1) + " 17 17)"}));
          box.appendChild(s);
          box.appendChild(el("span", {text: windText(w)}));
        } else {
          var speeds = w.points.map(function (p) { return p.speed; });
          box.appendChild(el("span", {text: "wind field: " + w.points.length + " points" +
            (drawn < w.points.length ? " (" + drawn + " drawn)" : "") + ", " +
            fmt.fixed(Math.min.apply(null, speeds), 1) + "–" +
            fmt.fixed(Math.max.apply(null, speeds), 1) + " m/s"}));
        }
        L.DomEvent.disableClickPropagation(box);
        return box;
      }
    });
    new Box().addTo(map);
  }

  /* The unassigned IoTDs in groups that share one label: those of a hover point left out
     whole, else those of one code within GROUP_M of the group's first. */
  function unassignedGroups(model) {
    var groups = {}, loose = [];
    model.unassigned.forEach(function (u) {
      var near = u.hover !== null || u.x === null ? null : loose.filter(function (g) {
        return g.code === u.code && Math.hypot(g.x - u.x, g.y - u.y) <= GROUP_M;
      })[0];
      u.group = u.hover !== null ? "hover " + u.hover : near ? near.group
        : "near " + loose.push(u);
      (groups[u.group] = groups[u.group] || []).push(u);
    });
    return groups;
  }

  /* The zoom from which hover numbers are drawn: route neighbours LABEL_SPACING_PX apart. */
  function labelZoomOf(map, model, at) {
    var gaps = [];
    model.routes.forEach(function (r) {
      var prev = null;
      r.hoverIds.forEach(function (id) {
        var h = model.hoverById[id], q = h && at(h);
        if (!q) return;
        var p = map.project(q, 0);
        if (prev) gaps.push(p.distanceTo(prev));
        prev = p;
      });
    });
    var m = median(gaps);
    return m ? Math.log2(LABEL_SPACING_PX / m) : map.getZoom();
  }

  function drawZones(map, model, at, geo) {
    var toLatLon = null;
    model.zones.forEach(function (z) {
      var polys;
      if (geo && z.lonlat) {
        polys = z.lonlat.map(function (poly) {
          return poly.map(function (ring) {
            return ring.map(function (pos) { return at({lat: pos[1], lon: pos[0]}); });
          });
        });
      } else if (geo) {  // a metre request with origin: its zones in metres only
        toLatLon = toLatLon || ns.model.affineToLatLon(model);
        if (!toLatLon) return;
        polys = z.xy.map(function (poly) {
          return poly.map(function (ring) {
            return ring.map(function (xy) { return toLatLon(xy[0], xy[1]); });
          });
        });
      } else {
        polys = z.xy.map(function (poly) {
          return poly.map(function (ring) {
            return ring.map(function (xy) { return [xy[1], xy[0]]; });
          });
        });
      }
      var band = (z.floor_m || 0) + "–" + (z.ceiling_m === null ? "∞" : z.ceiling_m) + " m";
      L.polygon(polys, z.applies
        ? {color: "#c62828", weight: 1.5, fillColor: "#ef5350", fillOpacity: 0.25}
        : {color: "#757575", weight: 1, dashArray: "4 4", fillColor: "#9e9e9e",
           fillOpacity: 0.1})
        .bindTooltip(tipOf(["no-fly zone " + z.id, band + (z.applies ? ", avoided"
          : ", does not apply to this fleet's altitudes")]), {sticky: true})
        .addTo(map);
    });
  }

  function swatch(colour, dash, kind) {
    var s = fmt.svg("svg", {width: 26, height: 12, viewBox: "0 0 26 12", "aria-hidden": "true",
                            class: "swatch"});
    if (kind === "line") {
      s.appendChild(fmt.svg("line", {x1: 1, y1: 6, x2: 25, y2: 6, stroke: colour,
                                     "stroke-width": 3, "stroke-dasharray": dash || null}));
    } else if (kind === "square") {
      s.appendChild(fmt.svg("rect", {x: 8, y: 1, width: 10, height: 10, fill: colour,
                                     stroke: "#fff"}));
    } else if (kind === "cross") {
      s.appendChild(fmt.svg("path", {d: "M9 2 L17 10 M9 10 L17 2", stroke: colour,
                                     "stroke-width": 2}));
    } else if (kind === "zone") {
      s.appendChild(fmt.svg("rect", {x: 2, y: 1, width: 22, height: 10, fill: "#ef5350",
                                     "fill-opacity": 0.3, stroke: colour}));
    } else {
      s.appendChild(fmt.svg("circle", {cx: 13, cy: 6, r: kind === "dot" ? 2 : 4.5,
                                       fill: colour, stroke: kind === "via" ? "#2563eb" : null}));
    }
    return s;
  }

  /* The legend: routes grouped by UAV type (a colour per UAV, a dash per type), then a key
     of the marks. */
  function drawLegend(map, model, handlers) {
    var items = [];
    var Legend = L.Control.extend({
      options: {position: "topright"},
      onAdd: function () {
        var box = el("div", {class: "legend leaflet-bar", id: "legend"});
        model.types.forEach(function (type, t) {
          var routes = model.routes.filter(function (r) { return r.typeIndex === t; });
          var depots = routes.map(function (r) { return r.depot; })
            .filter(function (d, i, all) { return all.indexOf(d) === i; });
          box.appendChild(el("div", {class: "legend-type"}, [
            swatch("#374151", fmt.typeDash(t), "line"),
            el("span", {text: type + (depots.length ? " · " + depots.join(", ") : "")})]));
          var list = el("ul", {class: "legend-routes"});
          routes.forEach(function (r) {
            var li = el("li", {class: "legend-route", "data-uav": r.uav, "data-index": r.index,
                               tabindex: 0, role: "button"},
                        [swatch(r.colour, r.dash, "line"),
                         el("span", {text: r.label + " · " + r.hoverIds.length + " hovers"})]);
            fmt.activate(li, function () { handlers.select(r.index); });
            items[r.index] = li;
            list.appendChild(li);
          });
          box.appendChild(list);
        });
        var key = el("div", {class: "legend-key"}, [
          el("span", {}, [swatch("#111827", null, "square"), "depot"]),
          el("span", {}, [swatch("#1f77b4", null, "circle"), "hover point (#)"]),
          el("span", {}, [swatch("#6b7280", null, "dot"), "IoTD"])]);
        if (model.unassigned.length) {
          key.appendChild(el("span", {}, [swatch("#b00020", null, "cross"), "unassigned"]));
        }
        if (model.zones.length) {
          key.appendChild(el("span", {}, [swatch("#c62828", null, "zone"), "no-fly zone"]));
        }
        if (model.routes.some(function (r) {
          return r.path.some(function (p) { return p.type === "via"; });
        })) key.appendChild(el("span", {}, [swatch("#fff", null, "via"), "via point"]));
        box.appendChild(key);
        L.DomEvent.disableClickPropagation(box);
        L.DomEvent.disableScrollPropagation(box);
        return box;
      }
    });
    var control = new Legend().addTo(map);
    return {
      width: function () { return control.getContainer().offsetWidth; },
      highlight: function (sel) {
        items.forEach(function (li, i) {
          li.classList.toggle("selected", i === sel);
          li.setAttribute("aria-pressed", i === sel ? "true" : "false");
        });
      }
    };
  }

  ns.map = {draw: draw};
})(window.uavwpt = window.uavwpt || {});

/* uavwpt plan view: the map (Leaflet). On tiles (UAVWPT_TILE_URL) for a plan with lat/lon;
   otherwise in the plan's own metres (L.CRS.Simple: a unit is a metre) on a grid, which
   needs no network and draws plans without an origin. */
(function (ns) {
  "use strict";

  var fmt = ns.fmt, marks = ns.marks, el = fmt.el;
  var LABEL_SPACING_PX = 24;
  var GROUP_M = 60;  // unassigned IoTDs of one code this close share a label  // hover numbers shown once route neighbours are this far apart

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

    points(model.iotds, {radius: 2, stroke: false, fillColor: "#6b7280", fillOpacity: 0.85},
           function (d) { return ["IoTD " + d.id, "hover point " + d.hover]; },
           function (d) { return d.hover; }, function (d) { return routeOfHover(d.hover); });

    var lines = model.routes.map(function (r) {
      var path = r.path.map(at).filter(Boolean);
      return L.polyline(path, {color: r.colour, weight: 3, opacity: 0.9, dashArray: r.dash,
                               lineJoin: "round"})
        .bindTooltip(tipOf([r.label + " · " + r.type, r.hoverIds.length + " hover points, " +
                            fmt.metres(r.length_m) + ", " + fmt.fixed(r.energy_wh, 2) + " Wh"]),
                     {sticky: true})
        .on("click", function (e) { L.DomEvent.stopPropagation(e); handlers.select(r.index); })
        .addTo(map);
    });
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
      remove: function () { map.remove(); }
    };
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

/* uavwpt plan view: what a loaded document is, and the one model the page draws, made from
   a plan JSON (docs/plan.md) or a plan's GeoJSON FeatureCollection. */
(function (ns) {
  "use strict";

  var fmt = ns.fmt;
  var EARTH_M = 6371008.8;  // mean radius: a GeoJSON alone is drawn on a local plane
  var RAD = Math.PI / 180;

  /* "plan", "geojson", "job" (a job view), "layout" (a request body) or null. */
  function kindOf(doc) {
    if (!doc || typeof doc !== "object" || Array.isArray(doc)) return null;
    if (doc.type === "FeatureCollection" && Array.isArray(doc.features)) return "geojson";
    if (Array.isArray(doc.routes) && Array.isArray(doc.hover_points)) return "plan";
    if (typeof doc.job_id === "string" && typeof doc.status === "string") return "job";
    if (Array.isArray(doc.iotds)) return "layout";
    return null;
  }

  function num(v) { return typeof v === "number" && isFinite(v) ? v : null; }

  function point(p) {
    return {x: num(p.x), y: num(p.y), lat: num(p.lat), lon: num(p.lon)};
  }

  function empty(source) {
    return {source: source, geographic: false, types: [], depots: [], hovers: [],
            hoverById: {}, routes: [], iotds: [], unassigned: [], zones: [], clock: null,
            plan: null, geojson: null, feasible: null, wind: null};
  }

  /* A leg's airspeed, ground speed and heading, or null when no leg carries an airspeed:
     from the plan's steps (the leg that leaves each) or a GeoJSON route's airspeeds_mps. */
  function legsOf(r) {
    var legs;
    if (Array.isArray(r.steps)) {
      legs = r.steps.slice(0, -1).map(function (s) {
        return {airspeed: num(s.airspeed_mps), ground: num(s.ground_speed_mps),
                heading: num(s.heading_deg)};
      });
    } else if (Array.isArray(r.airspeeds_mps)) {
      legs = r.airspeeds_mps.map(function (v) {
        return {airspeed: num(v), ground: null, heading: null};
      });
    } else return null;
    return legs.some(function (l) { return l.airspeed !== null; }) ? legs : null;
  }

  /* Where a wind (u towards the east, v towards the north) blows from, degrees clockwise
     from north. */
  function fromDeg(u, v) {
    return u === 0 && v === 0 ? 0 : (Math.atan2(-u, -v) / RAD + 360) % 360;
  }

  function vector(u, v) {
    return {u: u, v: v, speed: Math.hypot(u, v), from: fromDeg(u, v)};
  }

  /* The plan's summary.wind as {kind: "constant", u, v, speed, from} or {kind: "field",
     points: [{x, y, lat, lon, u, v, speed, from}]}; null without one. */
  function windOf(w) {
    if (!w || typeof w !== "object") return null;
    if (Array.isArray(w.points)) {
      var points = w.points.map(function (p) {
        var u = num(p.u_mps), v = num(p.v_mps);
        return u === null || v === null ? null : Object.assign(point(p), vector(u, v));
      }).filter(Boolean);
      return points.length ? {kind: "field", points: points} : null;
    }
    var speed = num(w.speed_mps), from = num(w.from_deg);
    if (speed !== null && from !== null) {
      return Object.assign(vector(-speed * Math.sin(from * RAD), -speed * Math.cos(from * RAD)),
                           {kind: "constant", speed: speed, from: from});
    }
    var u = num(w.u_mps), v = num(w.v_mps);
    return u === null || v === null ? null : Object.assign(vector(u, v), {kind: "constant"});
  }

  /* Route records shared by both sources; `r` has the plan's route fields. */
  function route(m, r, i, path) {
    var type = String(r.uav_type === undefined ? "default" : r.uav_type);
    if (m.types.indexOf(type) < 0) m.types.push(type);
    var e = r.energy_j || {};
    var label = "UAV " + r.uav;
    if (r.airframe !== undefined && r.airframe !== null) label = "airframe " + r.airframe;
    if (r.sortie !== undefined && r.sortie !== null) label += " · sortie " + r.sortie;
    return {
      index: i, uav: r.uav, type: type, typeIndex: m.types.indexOf(type),
      depot: r.depot === undefined ? "depot" : String(r.depot), label: label,
      hoverIds: (r.hover_point_ids || []).map(String), length_m: num(r.length_m),
      duration_s: num(r.duration_s), energy_wh: num(e.total) === null ? null : e.total / 3600,
      battery_used: num(r.battery_used), data_mb: num(r.data_mb),
      reserve_j: num(r.reserve_j), steps: r.steps || null, path: path,
      legs: legsOf(r), colour: fmt.routeColour(i)
    };
  }

  function number(m) {
    m.routes.forEach(function (r) {
      r.dash = fmt.typeDash(r.typeIndex);
      r.hoverIds.forEach(function (id, j) {
        var h = m.hoverById[id];
        if (h) { h.route = r.index; h.order = j + 1; }
      });
    });
    return m;
  }

  function fromPlan(plan) {
    var m = empty("plan");
    m.plan = plan;
    m.depots = (plan.depots || []).map(function (d) {
      return Object.assign(point(d), {id: String(d.id)});
    });
    m.hovers = plan.hover_points.map(function (h) {
      var out = Object.assign(point(h), {
        id: String(h.id), iotdIds: (h.iotd_ids || []).map(String), data_mb: num(h.data_mb),
        charge_s: num(h.charge_s), collect_s: num(h.collect_s), energy_j: num(h.energy_j),
        type: h.uav_type, route: null, order: null});
      m.hoverById[out.id] = out;
      return out;
    });
    m.routes = plan.routes.map(function (r, i) {
      var path = (r.steps || []).map(function (s) {
        return Object.assign(point(s), {type: s.type});
      });
      return route(m, r, i, path);
    });
    m.iotds = (plan.allocations || []).map(function (a) {
      return Object.assign(point(a), {id: String(a.iotd_id), hover: String(a.hover_point_id)});
    });
    m.unassigned = (plan.unassigned || []).map(function (u) {
      return Object.assign(point(u), {
        id: String(u.id), code: String(u.code), reason: String(u.reason || ""),
        hover: u.hover_point_id === null || u.hover_point_id === undefined ? null
          : String(u.hover_point_id)});
    });
    var air = plan.airspace;
    m.zones = air && Array.isArray(air.zones) ? air.zones.map(function (z) {
      var g = z.polygon || {};
      var lonlat = air.given_in === "lonlat" && g.coordinates
        ? (g.type === "Polygon" ? [g.coordinates] : g.coordinates) : null;
      return {id: String(z.id), applies: !!z.applies, floor_m: num(z.floor_m),
              ceiling_m: num(z.ceiling_m), xy: z.xy || [], lonlat: lonlat};
    }) : [];
    m.geographic = m.depots.length > 0 && m.depots.every(function (d) {
      return d.lat !== null && d.lon !== null;
    });
    var first = plan.routes.length && plan.routes[0].steps && plan.routes[0].steps[0];
    m.clock = first ? fmt.clockOf(first.arrival_time) : null;
    m.feasible = plan.summary ? !!plan.summary.feasible : null;
    m.wind = windOf(plan.summary && plan.summary.wind);
    return number(m);
  }

  /* A local plane (metres) for a GeoJSON drawn without tiles: x east, y north of the
     middle of its bbox, longitudes the short way round. */
  function plane(fc) {
    var box = Array.isArray(fc.bbox) && fc.bbox.length === 4 ? fc.bbox : null;
    var lat0 = box ? (box[1] + box[3]) / 2 : 0;
    var lon0 = box ? box[0] + wrap(box[2] - box[0]) / 2 : 0;
    if (!box) {
      var any = fc.features.find(function (f) {
        return f.geometry && f.geometry.type === "Point";
      });
      if (any) { lon0 = any.geometry.coordinates[0]; lat0 = any.geometry.coordinates[1]; }
    }
    var k = Math.cos(lat0 * RAD) * EARTH_M * RAD;
    return function (pos) {
      return {lon: pos[0], lat: pos[1], x: wrap(pos[0] - lon0) * k,
              y: (pos[1] - lat0) * EARTH_M * RAD};
    };
  }

  function wrap(dlon) { return ((dlon + 540) % 360) - 180; }

  function lines(g) {
    if (!g) return [];
    if (g.type === "LineString") return [g.coordinates];
    if (g.type === "MultiLineString") return g.coordinates;
    return [];
  }

  function fromGeojson(fc) {
    var m = empty("geojson");
    m.geojson = fc;
    m.geographic = true;
    var at = plane(fc);
    var routes = [], seen = {};
    fc.features.forEach(function (f) {
      var p = f.properties || {}, g = f.geometry;
      var here = g && g.type === "Point" ? at(g.coordinates) : {x: null, y: null,
                                                                lat: null, lon: null};
      if (p.kind === "depot") {
        m.depots.push(Object.assign(here, {id: String(p.id)}));
      } else if (p.kind === "hover_point") {
        var h = Object.assign(here, {id: String(p.id), iotdIds: (p.iotd_ids || []).map(String),
          data_mb: num(p.data_mb), charge_s: num(p.charge_s), collect_s: num(p.collect_s),
          energy_j: num(p.energy_j), type: p.uav_type, route: null, order: null});
        m.hovers.push(h);
        m.hoverById[h.id] = h;
      } else if (p.kind === "iotd" && p.code) {
        m.unassigned.push(Object.assign(here, {id: String(p.id), code: String(p.code),
          reason: String(p.reason || ""), hover: p.hover_point_id === null ||
            p.hover_point_id === undefined ? null : String(p.hover_point_id)}));
      } else if (p.kind === "iotd") {
        m.iotds.push(Object.assign(here, {id: String(p.id), hover: String(p.hover_point_id)}));
      } else if (p.kind === "route") {
        routes.push({props: p, parts: lines(g)});
      } else if (p.kind === "no_fly_zone" && g) {
        var polys = g.type === "Polygon" ? [g.coordinates] : g.coordinates;
        m.zones.push({id: String(p.id), applies: !!p.applies, floor_m: num(p.floor_m),
          ceiling_m: num(p.ceiling_m), lonlat: polys, xy: polys.map(function (poly) {
            return poly.map(function (ring) {
              return ring.map(function (pos) { var q = at(pos); return [q.x, q.y]; });
            });
          })});
      }
    });
    m.depots.concat(m.hovers).forEach(function (q) { seen[q.lon + "," + q.lat] = true; });
    m.routes = routes.map(function (r, i) {
      var path = [];
      r.parts.forEach(function (part) {
        part.forEach(function (pos) {
          var q = at(pos);
          var last = path[path.length - 1];
          if (last && last.lon === q.lon && last.lat === q.lat) return;  // cut: a part joins
          if (Math.abs(Math.abs(pos[0]) - 180) < 1e-12 && last) return;   // the cut's ends
          q.type = seen[pos[0] + "," + pos[1]] ? "stop" : "via";
          path.push(q);
        });
      });
      return route(m, r.props, i, path);
    });
    return number(m);
  }

  /* Least squares (x, y) -> (lat, lon), affine, from the plan's points with both: zones a
     plan gives in metres are drawn on tiles with it (a few metres off at 10 km). */
  function affineToLatLon(m) {
    return affine(m, function (p) { return [p.x, p.y]; },
                  function (p, lon0) { return [p.lat, lon0 + wrap(p.lon - lon0)]; });
  }

  /* The other way, (lat, lon) -> (x, y): a wind field given in lat/lon on a map in metres. */
  function affineToXY(m) {
    var lon0 = null;
    var fit = affine(m, function (p, first) {
      lon0 = first;
      return [p.lat, first + wrap(p.lon - first)];
    }, function (p) { return [p.x, p.y]; });
    return fit && function (lat, lon) { return fit(lat, lon0 + wrap(lon - lon0)); };
  }

  /* The affine map, fitted by least squares, from inOf(p) to outOf(p) over the plan's
     points with both x, y and lat, lon (each given the first's longitude); null for fewer
     than 3 or points on a line. */
  function affine(m, inOf, outOf) {
    var pts = m.depots.concat(m.hovers, m.iotds).filter(function (p) {
      return p.x !== null && p.lat !== null;
    });
    if (pts.length < 3) return null;
    var ata = [[0, 0, 0], [0, 0, 0], [0, 0, 0]], at0 = [0, 0, 0], at1 = [0, 0, 0];
    var lon0 = pts[0].lon, c = inOf(pts[0], lon0);  // inputs from the first: well conditioned
    pts.forEach(function (p) {
      var q = inOf(p, lon0), out = outOf(p, lon0), row = [q[0] - c[0], q[1] - c[1], 1];
      for (var i = 0; i < 3; i++) {
        for (var j = 0; j < 3; j++) ata[i][j] += row[i] * row[j];
        at0[i] += row[i] * out[0];
        at1[i] += row[i] * out[1];
      }
    });
    var a = solve3(ata, at0), b = solve3(ata, at1);
    if (!a || !b) return null;
    return function (x, y) {
      x -= c[0]; y -= c[1];
      return [a[0] * x + a[1] * y + a[2], b[0] * x + b[1] * y + b[2]];
    };
  }

  function det3(m) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
      - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
      + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  }

  function solve3(m, v) {  // Cramer's rule
    var d = det3(m);
    if (!d) return null;
    return [0, 1, 2].map(function (c) {
      return det3(m.map(function (row, r) {
        return row.map(function (x, k) { return k === c ? v[r] : x; });
      })) / d;
    });
  }

  /* The battery left along a route, [[s from take-off, J], ...]: full at take-off, down
     linearly while flying and while hovering, each step's battery_left_j as it leaves. */
  function batteryCurve(m, r) {
    if (!r.steps || !r.steps.length) return [];
    var s0 = r.steps[0];
    var out = [[s0.arrival_s, s0.battery_left_j + s0.energy_used_j]];
    r.steps.forEach(function (s, k) {
      if (k === 0) return;
      var before = r.steps[k - 1].battery_left_j, after = s.battery_left_j;
      if (s.type === "hover" && s.departure_s > s.arrival_s) {
        var h = m.hoverById[String(s.hover_point_id)];
        var spent = h && h.energy_j !== null ? h.energy_j : 0;
        out.push([s.arrival_s, Math.min(before, Math.max(after, after + spent))]);
      }
      out.push([s.departure_s, after]);
    });
    return out;
  }

  /* The timeline of a route: [{phase, from, to, step}], phase flight, charge, collect or
     return (the flight home after the last hover). */
  function phases(m, r) {
    var steps = r.steps || [], out = [];
    var last = -1;
    steps.forEach(function (s, k) { if (s.type === "hover") last = k; });
    for (var k = 1; k < steps.length; k++) {
      var s = steps[k], prev = steps[k - 1];
      var phase = k > last ? "return" : "flight";
      var tail = out[out.length - 1];
      if (tail && tail.phase === phase && prev.type === "via") tail.to = s.arrival_s;
      else if (s.arrival_s > prev.departure_s) {
        out.push({phase: phase, from: prev.departure_s, to: s.arrival_s, step: k});
      }
      if (s.type === "hover") {
        var h = m.hoverById[String(s.hover_point_id)];
        var charge = h && h.charge_s !== null ? h.charge_s : 0;
        var split = Math.min(s.departure_s, s.arrival_s + charge);
        out.push({phase: "charge", from: s.arrival_s, to: split, step: k});
        if (s.departure_s > split) {
          out.push({phase: "collect", from: split, to: s.departure_s, step: k});
        }
      }
    }
    return out;
  }

  ns.model = {kindOf: kindOf, fromPlan: fromPlan, fromGeojson: fromGeojson,
              affineToLatLon: affineToLatLon, affineToXY: affineToXY, batteryCurve: batteryCurve,
              phases: phases, wrap: wrap, windOf: windOf};
})(window.uavwpt = window.uavwpt || {});

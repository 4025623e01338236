/* uavwpt plan view: the page. Loads a plan (job, file, paste, drop, layout), draws the map,
   timeline, battery, summary and unassigned IoTDs, keeps one route selected across them,
   and exports the GeoJSON and mission files. window.uavwptView is its handle for tests and
   measurements. */
(function (ns) {
  "use strict";

  var fmt = ns.fmt, src = ns.sources, model = ns.model;
  var $ = function (id) { return document.getElementById(id); };
  var data = src.config(), served = data.mode === "served";
  var state = {model: null, name: "", views: null, sel: null, drawMs: null, pending: null};

  function say(text, kind) {
    var node = $("status");
    node.textContent = text;
    node.className = kind || "";
  }

  function select(i) {
    if (!state.views) return;
    state.sel = i === undefined ? null : i;
    ["map", "timeline", "battery", "summary"].forEach(function (k) {
      state.views[k].highlight(state.sel);
    });
    var r = state.sel === null ? null : state.model.routes[state.sel];
    if (r) $("mission-uav").value = String(r.uav);
  }

  function describe(m, name) {
    var parts = [m.routes.length + " routes",
                 m.hovers.length + " hover points",
                 m.iotds.length + m.unassigned.length + " IoTDs"];
    if (m.unassigned.length) parts.push(m.unassigned.length + " unassigned");
    if (m.zones.length) parts.push(m.zones.length + " no-fly zones");
    if (m.feasible !== null) parts.push(m.feasible ? "feasible" : "not feasible");
    if (m.source === "geojson") parts.push("(GeoJSON: no timeline)");
    return (name ? name + ": " : "") + parts.join(", ");
  }

  /* Draw a plan ("plan") or its GeoJSON ("geojson"): state.drawMs is the time from here
     (the model made, the map, timeline, battery and tables drawn) to the frame that shows
     it. */
  function show(kind, doc, name) {
    var t0 = performance.now();
    var m = kind === "plan" ? model.fromPlan(doc) : model.fromGeojson(doc);
    document.body.dataset.state = "drawing";
    if (state.views) state.views.map.remove();
    state.views = null;
    state.model = m;
    state.name = name || "";
    state.sel = null;
    var h = {select: select}, width = $("timeline").clientWidth;  // read before drawing
    try {
      state.views = {
        map: ns.map.draw($("map"), m, data.tiles, h),
        timeline: ns.timeline.drawTimeline($("timeline"), m, h, width),
        battery: ns.timeline.drawBattery($("battery"), m, width),
        summary: ns.table.drawSummary($("summary"), m, h)
      };
    } catch (err) {  // a document the model took but the drawing did not: a clean map
      $("map").replaceWith(fmt.el("div", {id: "map"}));
      state.model = null;
      throw err;
    }
    fmt.clear($("phase-key"));
    if (m.source === "plan") ns.timeline.phaseKey($("phase-key"));
    $("timeline-note").textContent = m.source === "geojson"
      ? "(a GeoJSON file has no steps: load the plan JSON)"
      : m.clock ? "clock times, " + m.clock.day + " " + m.clock.zone : "from take-off, m:s";
    $("battery-note").textContent = m.source === "geojson" ? "(none in a GeoJSON file)"
      : "the battery's limit and reserve dashed";
    $("summary-note").textContent = m.routes.length + " routes";
    $("unassigned-card").hidden = !m.unassigned.length;
    $("unassigned-note").textContent = m.unassigned.length ? String(m.unassigned.length) : "";
    ns.table.drawUnassigned($("unassigned"), m);
    exportsFor(m);
    say(describe(m, state.name), m.feasible === false ? "warn" : "ok");
    requestAnimationFrame(function () {  // Leaflet's canvas draw is in this frame,
      requestAnimationFrame(function () {  // and this one starts once it is painted
        state.drawMs = performance.now() - t0;
        document.body.dataset.state = "ready";
      });
    });
  }

  function exportsFor(m) {
    var uavs = $("mission-uav");
    fmt.clear(uavs);
    m.routes.forEach(function (r) {
      uavs.appendChild(fmt.el("option", {value: r.uav, text: "UAV " + r.uav}));
    });
    var geo = m.geographic, own = m.plan && data.plan === m.plan;
    var why = !geo ? "the plan has no lat/lon (a layout in metres without origin)"
      : served || own || m.source === "geojson" ? "" : "a dropped plan's exports need the service";
    $("export-geojson").disabled = !!why;
    $("export-geojson").title = why || "the plan as GeoJSON";
    var missions = !why && m.source === "plan" && m.routes.length > 0;
    uavs.disabled = $("mission-format").disabled = $("export-mission").disabled = !missions;
    $("export-mission").title = missions ? "a mission file of the UAV's route"
      : why || "missions need the plan JSON";
  }

  /* With API keys and none entered yet: ask for one, then `then` (true: asked). */
  function keyFirst(why, then) {
    if (!data.keys || src.key.get()) return false;
    state.pending = then;
    askKey("The service needs an API key " + why + ".");
    say("waiting for the API key…", "busy");
    return true;
  }

  function failed(err) {
    document.body.dataset.state = state.model ? "ready" : "empty";
    if (err instanceof src.ApiError && err.status === 401) {
      askKey("The service needs an API key: " + err.message);
    } else {
      state.pending = null;  // a key would not mend it: nothing to retry
    }
    say(err.message || String(err), "error");
  }

  /* A parsed document: a plan, its GeoJSON, a job view or a layout (planned, served). */
  function load(doc, name) {
    var kind = model.kindOf(doc);
    if (kind === "job") {
      if (doc.plan) return load(doc.plan, name);
      throw new Error((name || "it") + " is a job without a plan (" + doc.status + ")");
    }
    if (kind === "plan" || kind === "geojson") return show(kind, doc, name);
    if (kind === "layout") {
      if (!served) throw new Error("a layout is planned by the service: open it at /v1/view");
      if (keyFirst("to plan a layout", function () { return load(doc, name); })) return;
      say("planning " + (name || "the layout") + " (fast plan)…", "busy");
      document.body.dataset.state = "loading";
      state.pending = function () { return load(doc, name); };
      return src.fastPlan(doc).then(function (plan) {
        state.pending = null;
        show("plan", plan, (name ? name + " " : "") + "planned");
      });
    }
    throw new Error((name || "it") + " is not a plan, a plan's GeoJSON or a layout");
  }

  function loadText(text, name) {
    try {
      return Promise.resolve(load(src.parse(text, name), name)).catch(failed);
    } catch (err) {
      failed(err);
      return Promise.resolve();
    }
  }

  function loadFile(file) {
    if (!file) return Promise.resolve();
    say("reading " + file.name + "…", "busy");
    return file.text().then(function (text) { return loadText(text, file.name); }, failed);
  }

  function loadJob(id) {
    if (keyFirst("to load job " + id, function () { return loadJob(id); })) return;
    say("loading job " + id + "…", "busy");
    document.body.dataset.state = "loading";
    state.pending = function () { return loadJob(id); };
    return src.jobPlan(id, function (view) {
      var p = view.progress || {};
      say("job " + id + " " + view.status + (p.stage ? ": " + p.stage : "") +
          (p.iteration ? ", iteration " + p.iteration : "") + "…", "busy");
    }).then(function (plan) {
      state.pending = null;
      show("plan", plan, "job " + id);
    }).catch(failed);
  }

  function askKey(why) {
    $("key-why").textContent = why || "";
    $("key-input").value = "";
    if (!$("key-dialog").open) $("key-dialog").showModal();
    $("key-input").focus();
  }

  function useKey() {
    var value = $("key-input").value.trim();
    $("key-dialog").close();
    if (!value) return;
    src.key.set(value);
    var then = state.pending;
    state.pending = null;
    if (then) Promise.resolve().then(then).catch(failed);
  }

  function exportGeojson() {
    var m = state.model;
    if (!m) return;
    var base = (state.name || "plan").replace(/\.[a-z]+$/i, "").replace(/[^\w.-]+/g, "-");
    if (m.source === "geojson") {
      return src.save(new Blob([JSON.stringify(m.geojson)], {type: "application/geo+json"}),
                      base + ".geojson");
    }
    if (!served) {
      return src.save(new Blob([JSON.stringify(data.geojson)],
                               {type: "application/geo+json"}), base + ".geojson");
    }
    if (keyFirst("for the GeoJSON", exportGeojson)) return;
    say("asking the service for the GeoJSON…", "busy");
    return src.geojsonOf(m.plan).then(function (blob) {
      src.save(blob, base + ".geojson");
      say(describe(m, state.name), "ok");
    }).catch(failed);
  }

  function exportMission() {
    var m = state.model, uav = Number($("mission-uav").value),
        format = $("mission-format").value;
    if (!m || !m.plan) return;
    if (!served) {
      var text = format === "fence" ? data.fence : data.missions[String(uav)];
      if (!text) return say(format === "fence" ? "no no-fly zone applies: no fence"
        : "UAV " + uav + " has no mission", "warn");
      return src.save(new Blob([text], {type: "text/plain"}),
                      format === "fence" ? "uav" + uav + ".fence.waypoints"
                        : "uav" + uav + ".waypoints");
    }
    if (keyFirst("for the mission", exportMission)) return;
    say("asking the service for UAV " + uav + "'s mission…", "busy");
    return src.missionOf(m.plan, uav, format).then(function (out) {
      src.save(out.blob, out.name);
      say(describe(m, state.name), "ok");
    }).catch(failed);
  }

  function wire() {
    document.querySelectorAll(".served-only").forEach(function (node) {
      node.hidden = !served;
      if (node.tagName === "OPTION") node.disabled = !served;
    });
    $("file-input").addEventListener("change", function (e) {
      loadFile(e.target.files[0]);
      e.target.value = "";
    });
    $("paste-open").addEventListener("click", function () { $("paste-dialog").showModal(); });
    $("paste-cancel").addEventListener("click", function () { $("paste-dialog").close(); });
    $("paste-load").addEventListener("click", function () {
      $("paste-dialog").close();
      loadText($("paste-text").value, "pasted text");
    });
    $("key-open").addEventListener("click", function () { askKey(""); });
    $("key-cancel").addEventListener("click", function () { $("key-dialog").close(); });
    $("key-forget").addEventListener("click", function () {
      src.key.forget();
      $("key-dialog").close();
      say("API key forgotten", "ok");
    });
    $("key-use").addEventListener("click", useKey);
    $("key-input").addEventListener("keydown", function (e) {
      if (e.key === "Enter") useKey();
    });
    $("export-geojson").addEventListener("click", exportGeojson);
    $("export-mission").addEventListener("click", exportMission);
    document.addEventListener("paste", function (e) {
      var t = e.target && e.target.tagName;
      if (t === "TEXTAREA" || t === "INPUT") return;
      var text = e.clipboardData && e.clipboardData.getData("text");
      if (text) { e.preventDefault(); loadText(text, "pasted text"); }
    });
    document.addEventListener("dragover", function (e) {
      e.preventDefault();
      document.body.classList.add("dragging");
    });
    document.addEventListener("dragleave", function (e) {
      if (!e.relatedTarget) document.body.classList.remove("dragging");
    });
    document.addEventListener("drop", function (e) {
      e.preventDefault();
      document.body.classList.remove("dragging");
      var dt = e.dataTransfer;
      if (dt && dt.files && dt.files.length) loadFile(dt.files[0]);
      else if (dt && dt.getData("text")) loadText(dt.getData("text"), "dropped text");
    });
    var redraw = null;
    window.addEventListener("resize", function () {  // the SVG charts follow the width
      clearTimeout(redraw);
      redraw = setTimeout(function () {
        if (!state.views) return;
        var h = {select: select};
        state.views.timeline = ns.timeline.drawTimeline($("timeline"), state.model, h);
        state.views.battery = ns.timeline.drawBattery($("battery"), state.model);
        select(state.sel);
      }, 150);
    });
  }

  function start() {
    wire();
    if (served) {
      var job = new URLSearchParams(location.search).get("job");
      if (job) loadJob(job);
    } else if (data.plan) {
      show("plan", data.plan, data.name);
    } else if (data.geojson) {
      show("geojson", data.geojson, data.name);
    }
  }

  window.uavwptView = {
    get drawMs() { return state.drawMs; },
    get selected() { return state.sel; },
    get model() { return state.model; },
    get map() { return state.views ? state.views.map.map : null; },
    get windArrows() { return state.views ? state.views.map.windArrows : null; },
    select: select,
    load: function (doc, name) { return Promise.resolve(load(doc, name)).catch(failed); },
    routeAnchor: function (i) { return state.views.map.anchor(i); },
    batteryCurve: function (i) { return state.views.battery.curves[i]; }
  };

  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})(window.uavwpt = window.uavwpt || {});

/* uavwpt plan view: where plans come from and where exports go. Served, the page talks
   to the API it came from (relative URLs: /v1/view -> /v1/jobs/..., /v1/plan, ...), with
   the API key the operator entered, kept in this tab's session storage. Opened from disk,
   it has what `uavwpt view` put in it. */
(function (ns) {
  "use strict";

  var STORAGE = "uavwpt.apiKey";

  function config() {
    var node = document.getElementById("uavwpt-data");
    var data = node ? JSON.parse(node.textContent) : {};
    data.mode = data.mode === "served" ? "served" : "file";
    return data;
  }

  var key = {
    get: function () {
      try { return sessionStorage.getItem(STORAGE) || ""; } catch (e) { return ""; }
    },
    set: function (value) {
      try { sessionStorage.setItem(STORAGE, value); } catch (e) { /* storage off: unkept */ }
    },
    forget: function () {
      try { sessionStorage.removeItem(STORAGE); } catch (e) { /* nothing kept */ }
    }
  };

  /* An answer that is not 2xx: its status and problem+json body. */
  function ApiError(status, problem) {
    this.status = status;
    this.problem = problem || {};
    this.message = describe(status, this.problem);
  }

  function describe(status, problem) {
    var text = (problem.title || "HTTP " + status) + (problem.detail ? ": " + problem.detail
      : "");
    var errors = Array.isArray(problem.errors) ? problem.errors.slice(0, 5).map(function (e) {
      return (e.loc ? e.loc + ": " : "") + (e.msg || "");
    }) : [];
    return text + (errors.length && !problem.detail ? " (" + errors.join("; ") + ")" : "");
  }

  function call(method, path, body, accept) {
    var headers = {"Accept": accept || "application/json"};
    if (body !== undefined) headers["Content-Type"] = "application/json";
    if (key.get()) headers.Authorization = "Bearer " + key.get();
    return fetch(new URL(path, location.href).toString(), {
      method: method, headers: headers, cache: "no-store", credentials: "omit",
      referrerPolicy: "no-referrer", body: body === undefined ? undefined : JSON.stringify(body)
    }).then(function (resp) {
      if (resp.ok) return resp;
      return resp.json().catch(function () { return null; }).then(function (problem) {
        throw new ApiError(resp.status, problem);
      });
    });
  }

  function sleep(ms) { return new Promise(function (done) { setTimeout(done, ms); }); }

  /* The plan of a job, polling while it is queued or running (progress to onProgress). */
  function jobPlan(id, onProgress) {
    return call("GET", "jobs/" + encodeURIComponent(id)).then(function (resp) {
      var wait = Number(resp.headers.get("Retry-After")) || 2;
      return resp.json().then(function (view) {
        if (view.status === "succeeded" && view.plan) return view.plan;
        if (view.status === "queued" || view.status === "running") {
          onProgress(view);
          return sleep(wait * 1000).then(function () { return jobPlan(id, onProgress); });
        }
        throw new Error("job " + id + " " + view.status + (view.reason ? ": " + view.reason
          : ""));
      });
    });
  }

  /* A layout planned by the service as a fast plan. */
  function fastPlan(layout) {
    var body = Object.assign({}, layout, {mode: "fast"});
    delete body.callback_url;  // a fast answer sends none; the field would only be refused
    return call("POST", "plan", body).then(function (resp) { return resp.json(); });
  }

  function filenameOf(resp, fallback) {
    var m = /filename="?([^";]+)"?/.exec(resp.headers.get("Content-Disposition") || "");
    return m ? m[1] : fallback;
  }

  function geojsonOf(plan) {
    return call("POST", "geojson", {plan: plan}, "application/geo+json")
      .then(function (resp) { return resp.blob(); });
  }

  function missionOf(plan, uav, format) {
    return call("POST", "missions", {plan: plan, uav: uav, format: format}, "*/*")
      .then(function (resp) {
        return resp.blob().then(function (blob) {
          return {blob: blob, name: filenameOf(resp, "uav" + uav + ".waypoints")};
        });
      });
  }

  function save(blob, name) {
    var a = document.createElement("a");
    a.href = URL.createObjectURL(blob);
    a.download = name;
    document.body.appendChild(a);
    a.click();
    a.remove();
    setTimeout(function () { URL.revokeObjectURL(a.href); }, 5000);
  }

  function parse(text, name) {
    try {
      return JSON.parse(text);
    } catch (e) {
      throw new Error((name || "the text") + " is not JSON: " + e.message);
    }
  }

  ns.sources = {config: config, key: key, ApiError: ApiError, jobPlan: jobPlan,
                fastPlan: fastPlan, geojsonOf: geojsonOf, missionOf: missionOf, save: save,
                parse: parse};
})(window.uavwpt = window.uavwpt || {});

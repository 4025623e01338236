/* uavwpt plan view: the map's marks, drawn on Leaflet's canvas renderer (one canvas for
   thousands of points): hover points numbered in route order, depot squares, unassigned
   IoTDs' crosses with their reason codes, wind arrows, legs' airspeeds, and the metric
   grid. Labels are canvas text:
   whatever a plan's ids hold, they are never markup. (Points implements the hooks
   Leaflet 1.9.4's canvas renderer calls on its paths, _project, _update, _updatePath and
   _containsPoint: pinned with the vendored version.) */
(function (ns) {
  "use strict";

  var FONT = "600 10px system-ui, -apple-system, 'Segoe UI', sans-serif";

  /* Whether the map is zoomed in far enough for labels: set by the map for each zoom. */
  var labels = {shown: false};

  function text(ctx, label, x, y, colour, align, alpha, halo) {
    ctx.save();
    ctx.globalAlpha = alpha === undefined ? 1 : alpha;
    ctx.font = FONT;
    ctx.textAlign = align || "center";
    ctx.textBaseline = "middle";
    if (halo) {  // a white outline: readable on the line it labels
      ctx.strokeStyle = "#fff";
      ctx.lineWidth = 3;
      ctx.lineJoin = "round";
      ctx.strokeText(label, x, y);
    }
    ctx.fillStyle = colour;
    ctx.fillText(label, x, y);
    ctx.restore();
  }

  /* An arrow centred on p along d (pixels, tail to tip), its head 5 px long. */
  function arrow(ctx, p, d) {
    var n = Math.hypot(d[0], d[1]);
    if (!(n > 0)) return;
    var ux = d[0] / n, uy = d[1] / n, tx = p.x + d[0] / 2, ty = p.y + d[1] / 2;
    ctx.moveTo(p.x - d[0] / 2, p.y - d[1] / 2); ctx.lineTo(tx, ty);
    ctx.moveTo(tx - 5 * ux + 3 * uy, ty - 5 * uy - 3 * ux); ctx.lineTo(tx, ty);
    ctx.lineTo(tx - 5 * ux - 3 * uy, ty - 5 * uy + 3 * ux);
  }

  /* Many points as one canvas layer (one draw, one hit test, one projection loop: a K=1000
     plan has 5000 IoTDs): circles, squares (depots), crosses (unassigned IoTDs), arrows
     (`arrows`: per point [dx, dy] in pixels, the wind) or nothing ("none": a label alone),
     each with an optional label, centred (hover numbers; `labelHalo`: outlined in white,
     the legs' airspeeds) or to the right (reason codes).
     `hit` is the index of the point under the mouse after Leaflet's hit test. */
  var Points = L.Path.extend({
    options: {shape: "circle", radius: 4, bigRadius: null, fill: true, labels: null,
              labelColour: "#fff", labelRight: false, labelAlways: false, labelHalo: false,
              arrows: null},

    initialize: function (latlngs, options) {
      L.setOptions(this, options);
      this._latlngs = latlngs.map(function (q) { return L.latLng(q); });
      this._pts = [];
      this.hit = -1;
    },

    /* (Not getLatLng: Leaflet takes a layer that has one for a marker.) */
    latLngAt: function (i) { return this._latlngs[i]; },

    _labelled: function () {
      return !!this.options.labels && (labels.shown || this.options.labelAlways);
    },

    _project: function () {
      var map = this._map, o = this.options;
      this._r = labels.shown && o.bigRadius ? o.bigRadius : o.radius;
      this._pts = this._latlngs.map(function (q) { return map.latLngToLayerPoint(q); });
      this._updateBounds();
    },

    _updateBounds: function () {
      if (!this._pts.length) { this._pxBounds = undefined; return; }
      var b = L.bounds(this._pts), pad = this._r + (this.options.weight || 0) + 1;
      var right = pad;
      if (this._labelled() && this.options.labelRight) {  // the codes' text is redrawn too
        right += 8 + 6.5 * Math.max.apply(null, this.options.labels.map(function (t) {
          return t.length;
        }));
      }
      this._pxBounds = L.bounds(b.min.subtract([pad, pad]), b.max.add([right, pad]));
    },

    _update: function () {
      if (this._map) this._updatePath();
    },

    _empty: function () { return !this._pts.length; },

    _updatePath: function () {
      var ren = this._renderer;
      if (!ren._drawing || this._empty()) return;
      var ctx = ren._ctx, r = Math.max(Math.round(this._r), 1), o = this.options;
      ctx.beginPath();
      this._pts.forEach(function (p, i) {
        if (o.shape === "none") return;
        if (o.shape === "arrow") {
          arrow(ctx, p, o.arrows[i]);
        } else if (o.shape === "square") {
          ctx.rect(p.x - r, p.y - r, 2 * r, 2 * r);
        } else if (o.shape === "cross") {
          ctx.moveTo(p.x - r, p.y - r); ctx.lineTo(p.x + r, p.y + r);
          ctx.moveTo(p.x - r, p.y + r); ctx.lineTo(p.x + r, p.y - r);
        } else {
          ctx.moveTo(p.x + r, p.y);
          ctx.arc(p.x, p.y, r, 0, Math.PI * 2, false);
        }
      });
      ren._fillStroke(ctx, this);
      if (!this._labelled()) return;
      var alpha = o.shape === "cross" ? o.opacity : o.fillOpacity;
      for (var i = 0; i < this._pts.length; i++) {
        if (!o.labels[i]) continue;
        var p = this._pts[i];
        if (o.labelRight) text(ctx, o.labels[i], p.x + r + 3, p.y, o.color, "left", alpha);
        else {
          text(ctx, o.labels[i], p.x, p.y + 0.5, o.labelColour, "center", alpha, o.labelHalo);
        }
      }
    },

    _containsPoint: function (p) {
      var best = -1, within = this._r + this._clickTolerance();
      for (var i = 0; i < this._pts.length; i++) {
        var d = p.distanceTo(this._pts[i]);
        if (d <= within) { within = d; best = i; }
      }
      this.hit = best;
      return best >= 0;
    }
  });

  /* A grid every 1, 2 or 5 x 10^n metres with its spacing named, on a canvas of its own
     under the map's panes (CRS.Simple: a unit is a metre). */
  var Grid = L.Layer.extend({
    onAdd: function (map) {
      this._canvas = L.DomUtil.create("canvas", "uavwpt-grid", map.getContainer());
      map.on("move zoom resize viewreset", this._draw, this);
      this._draw();
    },
    onRemove: function (map) {
      map.off("move zoom resize viewreset", this._draw, this);
      L.DomUtil.remove(this._canvas);
    },
    _draw: function () {
      var map = this._map, size = map.getSize(), ratio = window.devicePixelRatio || 1;
      var c = this._canvas;
      c.width = size.x * ratio; c.height = size.y * ratio;
      c.style.width = size.x + "px"; c.style.height = size.y + "px";
      var ctx = c.getContext("2d");
      ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
      var b = map.getBounds(), west = b.getWest(), east = b.getEast();
      var step = ns.fmt.niceStep((east - west) / 8), minor = step / 5;
      var south = b.getSouth(), north = b.getNorth();
      var lines = function (every, colour) {
        ctx.strokeStyle = colour;
        ctx.lineWidth = 1;
        ctx.beginPath();
        var x, y, p;
        for (x = Math.ceil(west / every) * every; x <= east; x += every) {
          p = map.latLngToContainerPoint([south, x]);
          ctx.moveTo(Math.round(p.x) + 0.5, 0); ctx.lineTo(Math.round(p.x) + 0.5, size.y);
        }
        for (y = Math.ceil(south / every) * every; y <= north; y += every) {
          p = map.latLngToContainerPoint([y, west]);
          ctx.moveTo(0, Math.round(p.y) + 0.5); ctx.lineTo(size.x, Math.round(p.y) + 0.5);
        }
        ctx.stroke();
      };
      lines(minor, "#eef1f4");
      lines(step, "#d5dbe1");
      ctx.font = "11px system-ui, sans-serif";
      ctx.fillStyle = "#7a8591";
      ctx.textBaseline = "top";
      for (var x = Math.ceil(west / step) * step; x <= east; x += step) {
        var px = map.latLngToContainerPoint([south, x]).x;
        ctx.fillText(label(x), px + 3, 3);
      }
      ctx.textBaseline = "bottom";
      for (var y = Math.ceil(south / step) * step; y <= north; y += step) {
        var py = map.latLngToContainerPoint([y, west]).y;
        ctx.fillText(label(y), 3, py - 2);
      }
    }
  });

  function label(v) {
    var r = Math.round(v * 1000) / 1000;
    return Math.abs(r) >= 1000 ? ns.fmt.fixed(r / 1000, Math.abs(r) % 1000 ? 1 : 0) + " km"
      : r + " m";
  }

  ns.marks = {labels: labels, Points: Points, Grid: Grid};
})(window.uavwpt = window.uavwpt || {});

/* uavwpt plan view: the map's marks, drawn on Leaflet's canvas renderer (one canvas for
   thousands of points): a hover point with its number in route order, a depot square, an
   unassigned IoTD's cross with its reason code, and the metric grid. Labels are canvas
   text: whatever a plan's ids hold, they are never markup. (These extend Leaflet 1.9.4's
   canvas marks through its private _updatePath/_updateBounds, pinned with the vendored
   version.) */
(function (ns) {
  "use strict";

  var FONT = "600 10px system-ui, -apple-system, 'Segoe UI', sans-serif";

  /* Whether the map is zoomed in far enough for labels: set by the map for each zoom. */
  var labels = {shown: false};

  function text(ctx, label, x, y, colour, align) {
    ctx.save();
    ctx.globalAlpha = 1;
    ctx.font = FONT;
    ctx.textAlign = align || "center";
    ctx.textBaseline = "middle";
    ctx.fillStyle = colour;
    ctx.fillText(label, x, y);
    ctx.restore();
  }

  var Hover = L.CircleMarker.extend({
    options: {label: "", labelColour: "#fff", radius: 4, bigRadius: 7},
    _project: function () {
      this._radius = this.options.radius = labels.shown ? this.options.bigRadius
        : this.options.smallRadius || 4;
      L.CircleMarker.prototype._project.call(this);
    },
    _updatePath: function () {
      L.CircleMarker.prototype._updatePath.call(this);
      var r = this._renderer;
      if (!r._drawing || !labels.shown || !this.options.label || this._empty()) return;
      text(r._ctx, this.options.label, this._point.x, this._point.y + 0.5,
           this.options.labelColour);
    }
  });

  var Depot = L.CircleMarker.extend({
    options: {radius: 7},
    _updatePath: function () {
      var r = this._renderer;
      if (!r._drawing || this._empty()) return;
      var p = this._point, s = this._radius, ctx = r._ctx;
      ctx.beginPath();
      ctx.rect(p.x - s, p.y - s, 2 * s, 2 * s);
      r._fillStroke(ctx, this);
    }
  });

  var Cross = L.CircleMarker.extend({
    options: {radius: 5, label: "", labelAlways: false},
    _labelled: function () {
      return this.options.label && (labels.shown || this.options.labelAlways);
    },
    _updateBounds: function () {
      L.CircleMarker.prototype._updateBounds.call(this);
      if (this._labelled()) {  // the code's text to the right is redrawn with the mark
        var w = 8 + 6.5 * this.options.label.length;
        this._pxBounds.max = this._pxBounds.max.add([w, 0]);
      }
    },
    _updatePath: function () {
      var r = this._renderer;
      if (!r._drawing || this._empty()) return;
      var p = this._point, s = this._radius, ctx = r._ctx;
      ctx.beginPath();
      ctx.moveTo(p.x - s, p.y - s); ctx.lineTo(p.x + s, p.y + s);
      ctx.moveTo(p.x - s, p.y + s); ctx.lineTo(p.x + s, p.y - s);
      r._fillStroke(ctx, this);
      if (this._labelled()) text(ctx, this.options.label, p.x + s + 3, p.y, "#b00020", "left");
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

  ns.marks = {labels: labels, Hover: Hover, Depot: Depot, Cross: Cross, Grid: Grid};
})(window.uavwpt = window.uavwpt || {});

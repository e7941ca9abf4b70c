/*
 * t2a viewer, part 2: what is under the mouse. Adds to window.t2aView.Viewer
 * (viewer.js) the click handling, the info panel's text for a face or a
 * component, and the occlusion tests that hide covered label numbers and that
 * labelPoints() reports. Frames as in viewer.js (t2a's build frame, metres, z up).
 */
(function () {
  "use strict";
  var Viewer = window.t2aView && window.t2aView.Viewer;
  if (!Viewer || Viewer.prototype.pick) return;
  var T = window.T2A_THREE;
  var FAIL_TEXT = "cannot build";

  /**
   * Show a label's number only where its anchor (just off its face) is not behind
   * something drawn, and never over another number (the larger region keeps its
   * number), as in the pictures: one ray per label after each turn or zoom of
   * the view, not per frame.
   */
  Viewer.prototype.hideHiddenNumbers = function () {
    if (!this.labelSprites) return;
    var eye = this.camera.position, ray = new T.Raycaster(), self = this;
    var targets = this._targets().filter(function (t) { return t[0] !== "mesh"; })
      .map(function (t) { return t[1]; });
    this.camera.updateMatrixWorld();
    var r = this.canvas.getBoundingClientRect();
    // a number's box on screen, pixels (numberSprite draws about 60 % of its sprite)
    var boxH = 0.6 * r.height * this._numberHeight() / (2 * Math.tan((this.camera.fov * Math.PI / 180) / 2));
    var regions = this.data.faces.regions, kept = [];
    this.labelSprites.slice().sort(function (a, b) {
      return regions[b.userData.region].faces - regions[a.userData.region].faces;
    }).forEach(function (s) {
      var to = s.position.clone().sub(eye), dist = to.length();
      ray.set(eye, to.normalize());
      ray.far = dist * 0.999;
      var covered = ray.intersectObjects(targets, false).length > 0;
      var p = s.position.clone().project(self.camera);
      var x = (p.x + 1) / 2 * r.width, y = (1 - p.y) / 2 * r.height;
      var boxW = boxH * String(s.userData.label).length * 0.7;
      covered = covered || kept.some(function (k) {
        return Math.abs(k[0] - x) < (k[2] + boxW) / 2 && Math.abs(k[1] - y) < boxH;
      });
      if (!covered) kept.push([x, y, boxW]);
      s.userData.covered = covered;
    });
    this.setStep(this._step);
  };

  Viewer.prototype._listenForClicks = function () {
    var self = this, down = null;
    this.canvas.addEventListener("pointerdown", function (e) { down = [e.clientX, e.clientY]; });
    this.canvas.addEventListener("pointerup", function (e) {
      if (!down || e.button !== 0) return;
      var moved = Math.abs(e.clientX - down[0]) + Math.abs(e.clientY - down[1]);
      down = null;
      if (moved > 4) return;  // an orbit drag, not a click
      var r = self.canvas.getBoundingClientRect();
      self.pick(e.clientX - r.left, e.clientY - r.top);
    });
  };

  /** [layer, object] of each shown layer that a click can hit (not the cell). */
  Viewer.prototype._targets = function () {
    var self = this;
    return [["cubes", this.cubes], ["panels", this.panels], ["labels", this.faceMesh], ["mesh", this.meshObject]]
      .filter(function (t) { return t[1] && self.layers[t[0]]; });
  };

  Viewer.prototype._ray = function (x, y) {
    var r = this.canvas.getBoundingClientRect();
    var ray = new T.Raycaster();
    ray.setFromCamera(new T.Vector2((x / r.width) * 2 - 1, -(y / r.height) * 2 + 1), this.camera);
    return ray;
  };

  /** The nearest visible thing under canvas pixel (x, y); a labeled face wins over the cube it lies on. */
  Viewer.prototype._hit = function (x, y) {
    var ray = this._ray(x, y), hits = [];
    this._targets().forEach(function (t) {
      ray.intersectObject(t[1], false).forEach(function (h) { h.layer = t[0]; hits.push(h); });
    });
    if (!hits.length) return null;
    var eps = (this.data.faces ? this.data.faces.pitch : 0.1) * 0.02;
    hits.sort(function (a, b) { return a.distance - b.distance; });
    var first = hits[0];
    for (var i = 1; i < hits.length && hits[i].distance - first.distance < eps; i++) {
      if (hits[i].layer === "labels" && first.layer === "cubes") return hits[i];
    }
    return first;
  };

  Viewer.prototype.pick = function (x, y) {
    var hit = this._hit(x, y), out = null;
    if (!hit) out = null;
    else if (hit.layer === "labels") out = this._faceInfo(this.faceRegion[Math.floor(hit.faceIndex / 2)]);
    else if (hit.layer === "cubes") out = this._componentInfo(this.cubeIndex[hit.instanceId]);
    else if (hit.layer === "panels") out = this._componentInfo(this.panelIndex[hit.instanceId]);
    else out = { kind: "mesh", text: "the mesh (the shape the cubes approximate)" };
    this.info.textContent = out ? out.text : "";
    this.requestRender();
    return out;
  };

  Viewer.prototype._faceInfo = function (ri) {
    var reg = this.data.faces.regions[ri];
    var lines = [
      reg.label !== null ? "label " + reg.label : "unlabeled face region",
      "direction " + reg.direction + " · " + reg.faces + " voxel faces · " + reg.area.toFixed(3) + " m²",
      "part " + (reg.parts.length ? reg.parts.join(", ") : "-"),
      reg.assigned ? "carries panels" : "no panels",
    ];
    if (!reg.reachable) lines.push("unreachable: " + reg.reason);
    return { kind: "face", region: ri, label: reg.label, direction: reg.direction, text: lines.join("\n") };
  };

  Viewer.prototype._kindText = function (i) {
    var v = this.voxelOf;
    return (this.isPanel[i] ? "panel" : "cube") + " at voxel (" + v[3 * i] + ", " + v[3 * i + 1] + ", " + v[3 * i + 2] + ")";
  };

  Viewer.prototype._componentInfo = function (i) {
    var d = this.data, lines = [this._kindText(i)];
    var label = this.labelOf[i], face = this.faceOf[i], part = this.partOf[i];
    lines.push("build step " + i + " of " + this.count + " (from 0, as in components.csv)");
    if (label >= 0) lines.push("label " + label);
    if (face !== 255) lines.push("direction " + d.directions[face]);
    lines.push("part " + (part >= 0 ? d.components.part_names[part] : "-"));
    var status = this.robotStatus[i];
    if (!d.robot.checked) lines.push("robot: not checked");
    else if (status === 1) lines.push("robot: can build it");
    else if (status === 2) {
      var why = this.robotReason[i];
      lines.push("robot: " + FAIL_TEXT + (why >= 0 ? " (" + d.robot.reasons[why] + ")" : ""));
    } else lines.push("robot: not in the check");
    var u = this.utilization[i];
    if (!d.stability.checked) lines.push("stability: not checked");
    else if (isNaN(u)) lines.push("stability: not among the most used connections");
    else {
      var c = this.utilizationCase[i];
      lines.push("stability: " + Math.round(u * 100) + " % of a magnet connection's capacity, " +
        (c < 0 ? "under gravity" : "in load case " + d.stability.cases[c]) +
        (u > 1 ? " (it does not hold)" : ""));
    }
    return {
      kind: this.isPanel[i] ? "panel" : "cube", index: i, label: label >= 0 ? label : null,
      direction: face !== 255 ? d.directions[face] : null, text: lines.join("\n"),
    };
  };

  /**
   * The canvas pixel (CSS pixels from the top left) of component i's centre, or of
   * the centre of its side facing direction ("+x" ... "-z") when given.
   */
  Viewer.prototype.componentPoint = function (i, direction) {
    var r = this.canvas.getBoundingClientRect(), c = this.centre, s = this.size;
    var p = new T.Vector3(c[3 * i], c[3 * i + 1], c[3 * i + 2]);
    if (direction) {
      var d = this.data.directions.indexOf(direction), axis = d >> 1;
      if (d < 0) throw new Error("direction must be one of " + this.data.directions.join(", "));
      p.setComponent(axis, p.getComponent(axis) + (d & 1 ? -0.5 : 0.5) * s[3 * i + axis]);
    }
    this.camera.updateMatrixWorld();
    p.project(this.camera);
    return { x: (p.x + 1) / 2 * r.width, y: (1 - p.y) / 2 * r.height };
  };

  /** Per label: the canvas pixel of its number and whether its face is what one sees there. */
  Viewer.prototype.labelPoints = function () {
    var self = this, r = this.canvas.getBoundingClientRect();
    this.camera.updateMatrixWorld();
    return (this.labelSprites || []).map(function (s) {
      var p = s.position.clone().project(self.camera);
      var x = (p.x + 1) / 2 * r.width, y = (1 - p.y) / 2 * r.height;
      var inside = p.z < 1 && x >= 0 && y >= 0 && x <= r.width && y <= r.height;
      var hit = inside && self.layers.labels ? self._hit(x, y) : null;
      var seen = !!hit && hit.layer === "labels" && self.faceRegion[Math.floor(hit.faceIndex / 2)] === s.userData.region;
      return { label: s.userData.label, x: x, y: y, visible: seen };
    });
  };
})();

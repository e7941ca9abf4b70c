/*
 * t2a viewer: a planned design in 3D, drawn with three.js (window.T2A_THREE,
 * the vendored bundle of t2a/view/vendor/).
 *
 * Python (t2a.view.viewer_html) writes, per viewer, a <div id=ID> and a
 * <script type="application/json" id="ID-data"> holding t2a.view.data's dict;
 * then it calls window.t2aView.mount(ID). This file defines window.t2aView
 * once per page, however many viewers the page holds.
 *
 * Frames: the build frame of t2a, metres, z up, x width, y depth, the front
 * faces -y, the object standing on z = 0. Components are drawn in plan
 * order: at build step k the first k are shown and component k-1 (the one
 * just placed) is highlighted.
 *
 * For tests and page scripts each viewer exposes (window.t2aView.viewers[ID],
 * the last mounted one also as window.t2aViewer):
 *   ready               a Promise, resolved after the first frame is drawn
 *   count               the number of components of the plan
 *   step() / setStep(k) the build step shown (0..count)
 *   visibleCount()      how many components are drawn now (step and toggles)
 *   setLayer(name, on)  show or hide "mesh", "cubes", "panels", "labels", "cell"
 *   pick(x, y)          what is under canvas pixel (x, y) (CSS pixels from the
 *                       canvas's top left); shows it in the info panel
 *   labelPoints()       per label: its number's canvas pixel and whether the
 *                       labeled face is the first thing seen there
 *   componentPoint(i, d) the canvas pixel of component i's centre (or of its side
 *                       facing direction d, "+x" ... "-z")
 *   play() / pause()    run the build from step 0 (or stop it)
 */
(function () {
  "use strict";
  if (window.t2aView) return;
  var T = window.T2A_THREE;
  var LAYERS = ["mesh", "cubes", "panels", "labels", "cell"];
  var LAYER_NAMES = { mesh: "mesh", cubes: "cubes", panels: "panels", labels: "labels", cell: "cell" };
  var HIGHLIGHT = 0x0091ea;

  /** A typed array from t2a.view.data.encode_array's {dtype, shape, b64}. */
  function decode(arr) {
    var bin = atob(arr.b64);
    var bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    switch (arr.dtype) {
      case "f4": return new Float32Array(bytes.buffer);
      case "i4": return new Int32Array(bytes.buffer);
      case "i2": return new Int16Array(bytes.buffer);
      case "u1": return bytes;
      default: throw new Error("unknown array dtype " + arr.dtype);
    }
  }

  /** A three.js colour from sRGB 0-255 (the pictures' colours). */
  function rgb(c) { return new T.Color().setRGB(c[0] / 255, c[1] / 255, c[2] / 255, T.SRGBColorSpace); }

  /** A small texture: white with a dark border, so boxes and faces show their edges. */
  function edgeTexture(shade) {
    var c = document.createElement("canvas");
    c.width = c.height = 64;
    var g = c.getContext("2d");
    g.fillStyle = "#fff";
    g.fillRect(0, 0, 64, 64);
    g.strokeStyle = shade;
    g.lineWidth = 4;
    g.strokeRect(0, 0, 64, 64);
    var tex = new T.CanvasTexture(c);
    tex.colorSpace = T.SRGBColorSpace;
    tex.anisotropy = 4;
    return tex;
  }

  /** A sprite showing a label's number, black on a white outline as in the pictures. */
  function numberSprite(text) {
    var c = document.createElement("canvas");
    c.width = 128;
    c.height = 64;
    var g = c.getContext("2d");
    g.font = "bold 44px system-ui, sans-serif";
    g.textAlign = "center";
    g.textBaseline = "middle";
    g.lineWidth = 9;
    g.strokeStyle = "#fff";
    g.strokeText(text, 64, 34);
    g.fillStyle = "#000";
    g.fillText(text, 64, 34);
    var tex = new T.CanvasTexture(c);
    tex.colorSpace = T.SRGBColorSpace;
    // no depth test: a number is never cut by the faces around it; hideHiddenNumbers
    // hides the numbers whose anchor something else covers
    var mat = new T.SpriteMaterial({ map: tex, sizeAttenuation: false, depthTest: false });
    var s = new T.Sprite(mat);
    s.renderOrder = 2;
    return s;
  }

  function el(tag, attrs, text) {
    var e = document.createElement(tag);
    for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  }

  function Viewer(root, data) {
    this.root = root;
    this.data = data;
    this.count = data.components.count;
    this.layers = { mesh: false, cubes: true, panels: true, labels: true, cell: false };
    this._step = this.count;
    this._playing = null;
    this._frame = 0;
    this._buildDom();
    this._buildScene();
    this._frameCamera();
    this.setStep(this.count);
    var self = this;
    // ready after the first frame: the one requestRender asked for (callbacks of one
    // animation frame run in order), or this one if none was drawn
    this.ready = new Promise(function (resolve) {
      requestAnimationFrame(function () {
        if (!self._frames) self.render();
        resolve(self);
      });
    });
  }

  Viewer.prototype._buildDom = function () {
    var self = this;
    var root = this.root;
    root.textContent = "";
    this.stage = el("div", { class: "t2a-stage" });
    this.info = el("div", { class: "t2a-info", "aria-live": "polite" });
    this.stage.appendChild(this.info);
    this.stage.appendChild(el("div", { class: "t2a-hint" },
      "drag: turn · wheel: zoom · right drag: pan · click: what is it"));
    var bar = el("div", { class: "t2a-bar" });
    var steps = el("div", { class: "t2a-steps" });
    this.playButton = el("button", { type: "button", title: "play the build" }, "▶ play");
    this.playButton.addEventListener("click", function () {
      if (self._playing) self.pause(); else self.play();
    });
    this.slider = el("input", {
      type: "range", min: "0", max: String(this.count), value: String(this.count),
      "aria-label": "build step",
    });
    this.slider.addEventListener("input", function () {
      self.pause();
      self.setStep(Number(self.slider.value));
    });
    this.stepText = el("span", { class: "t2a-steptext" });
    steps.appendChild(this.playButton);
    steps.appendChild(this.slider);
    steps.appendChild(this.stepText);
    bar.appendChild(steps);
    this.toggles = {};
    LAYERS.forEach(function (name) {
      if (name === "mesh" && !self.data.mesh) return;
      if (name === "labels" && !self.data.faces) return;
      var box = el("input", { type: "checkbox", "data-layer": name });
      box.checked = self.layers[name];
      box.addEventListener("change", function () { self.setLayer(name, box.checked); });
      var lab = el("label");
      lab.appendChild(box);
      lab.appendChild(document.createTextNode(" " + LAYER_NAMES[name]));
      bar.appendChild(lab);
      self.toggles[name] = box;
    });
    root.appendChild(this.stage);
    root.appendChild(bar);
  };

  Viewer.prototype._buildScene = function () {
    var d = this.data;
    var renderer = new T.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    renderer.setClearColor(0xffffff, 1);
    this.renderer = renderer;
    this.canvas = renderer.domElement;
    this.canvas.setAttribute("tabindex", "0");
    this.stage.insertBefore(this.canvas, this.stage.firstChild);

    var scene = new T.Scene();
    this.scene = scene;
    this.camera = new T.PerspectiveCamera(35, 1, 0.01, 1000);
    this.camera.up.set(0, 0, 1);
    scene.add(new T.HemisphereLight(0xffffff, 0x8a8f99, 1.6));
    var sun = new T.DirectionalLight(0xffffff, 1.6);
    sun.position.set(0.35, -0.3, 1.0);
    this.camera.add(sun);
    this.camera.add(sun.target);
    sun.target.position.set(0, 0, -1);
    scene.add(this.camera);

    this.groups = {};
    this._buildComponents(d.components, d.colors);
    if (d.faces) this._buildFaces(d.faces);
    if (d.mesh) this._buildMesh(d.mesh, d.colors.mesh);
    this._buildCell(d.cell);
    for (var name in this.groups) this.groups[name].visible = this.layers[name];

    var self = this;
    this.controls = new T.OrbitControls(this.camera, this.canvas);
    this.controls.addEventListener("change", function () { self.requestRender(); });
    this.controls.addEventListener("end", function () { self.hideHiddenNumbers(); });
    this._listenForClicks();
    new ResizeObserver(function () { self._resize(); }).observe(this.stage);
    this._resize();
  };

  /** Cubes and panels as two InstancedMeshes, each holding its components in plan order. */
  Viewer.prototype._buildComponents = function (c, colors) {
    var centre = decode(c.center), size = decode(c.size), panel = decode(c.panel);
    this.centre = centre;
    this.size = size;
    this.isPanel = panel;
    this.labelOf = decode(c.label);
    this.faceOf = decode(c.face);
    this.voxelOf = decode(c.voxel);
    this.partOf = decode(c.part);
    this.robotStatus = decode(this.data.robot.status);
    this.robotReason = decode(this.data.robot.reason);
    this.utilization = decode(this.data.stability.utilization);
    this.utilizationCase = decode(this.data.stability.case);
    var n = c.count, nPanels = 0;
    for (var i = 0; i < n; i++) nPanels += panel[i];
    // index -> position in its own InstancedMesh, and each mesh's list of plan indices
    this.cubeIndex = new Int32Array(n - nPanels);
    this.panelIndex = new Int32Array(nPanels);
    // before[k]: components of each kind among the first k (for setStep)
    this.cubesBefore = new Int32Array(n + 1);
    this.panelsBefore = new Int32Array(n + 1);
    var box = new T.BoxGeometry(1, 1, 1);
    var tex = edgeTexture("#4a4f57");
    this.cubes = new T.InstancedMesh(box, new T.MeshLambertMaterial({ color: rgb(colors.cube), map: tex }), n - nPanels);
    this.panels = new T.InstancedMesh(box, new T.MeshLambertMaterial({ color: rgb(colors.panel), map: tex }), nPanels);
    var m = new T.Matrix4(), ic = 0, ip = 0;
    for (i = 0; i < n; i++) {
      m.makeScale(size[3 * i], size[3 * i + 1], size[3 * i + 2]);
      m.setPosition(centre[3 * i], centre[3 * i + 1], centre[3 * i + 2]);
      if (panel[i]) { this.panels.setMatrixAt(ip, m); this.panelIndex[ip++] = i; }
      else { this.cubes.setMatrixAt(ic, m); this.cubeIndex[ic++] = i; }
      this.cubesBefore[i + 1] = ic;
      this.panelsBefore[i + 1] = ip;
    }
    this._tintFailures();
    this.cubes.computeBoundingSphere();
    this.panels.computeBoundingSphere();
    this.groups.cubes = this.cubes;
    this.groups.panels = this.panels;
    this.scene.add(this.cubes, this.panels);
    this.highlight = new T.Mesh(box, new T.MeshBasicMaterial({ color: HIGHLIGHT, transparent: true, opacity: 0.6, depthTest: false }));
    this.highlight.renderOrder = 3;
    this.highlightEdges = new T.LineSegments(new T.EdgesGeometry(box), new T.LineBasicMaterial({ color: HIGHLIGHT, depthTest: false }));
    this.highlightEdges.renderOrder = 4;
    this.highlight.add(this.highlightEdges);
    this.highlight.visible = false;
    this.scene.add(this.highlight);
  };

  /** Components the robot check failed turn red: per-instance colours, the material white. */
  Viewer.prototype._tintFailures = function () {
    var red = rgb([211, 47, 47]), self = this;
    var fails = function (i) { return self.robotStatus[i] === 2; };
    [[this.cubes, this.cubeIndex], [this.panels, this.panelIndex]].forEach(function (kind) {
      var mesh = kind[0], index = kind[1];
      if (!Array.prototype.some.call(index, fails)) return;
      var base = mesh.material.color.clone();
      mesh.material.color.set(0xffffff);
      for (var j = 0; j < index.length; j++) mesh.setColorAt(j, fails(index[j]) ? red : base);
      mesh.instanceColor.needsUpdate = true;
    });
  };

  /** The labeled faces: one square per exterior voxel face, coloured per region, and numbers. */
  Viewer.prototype._buildFaces = function (f) {
    // faces come in the build order of the cubes they lie on (t2a.view.data._face_data)
    var centre = decode(f.center), dir = decode(f.direction), region = decode(f.region);
    var step = decode(f.step);
    // each square floats f.lift off its cube, under the panels: a depth offset
    // instead would grow with distance and show the faces through the panels
    var colors = decode(f.colors), h = f.pitch / 2, lift = f.lift, n = dir.length;
    var pos = new Float32Array(n * 12), nor = new Float32Array(n * 12);
    var col = new Float32Array(n * 12), uv = new Float32Array(n * 8), index = new Uint32Array(n * 6);
    var signs = [[-1, -1], [1, -1], [1, 1], [-1, 1]];
    for (var i = 0; i < n; i++) {
      var axis = dir[i] >> 1, sign = dir[i] & 1 ? -1 : 1;
      var u = (axis + 1) % 3, v = (axis + 2) % 3, r = region[i];
      for (var k = 0; k < 4; k++) {
        // counter-clockwise seen from outside: reversed on faces pointing down an axis
        var s = signs[sign > 0 ? k : 3 - k], o = 12 * i + 3 * k;
        pos[o] = centre[3 * i]; pos[o + 1] = centre[3 * i + 1]; pos[o + 2] = centre[3 * i + 2];
        pos[o + axis] += sign * lift;
        pos[o + u] += s[0] * h;
        pos[o + v] += s[1] * h;
        nor[o + axis] = sign;
        col[o] = colors[3 * r] / 255; col[o + 1] = colors[3 * r + 1] / 255; col[o + 2] = colors[3 * r + 2] / 255;
        uv[8 * i + 2 * k] = (s[0] + 1) / 2;
        uv[8 * i + 2 * k + 1] = (s[1] + 1) / 2;
      }
      index.set([4 * i, 4 * i + 1, 4 * i + 2, 4 * i, 4 * i + 2, 4 * i + 3], 6 * i);
    }
    for (var j = 0; j < col.length; j++) col[j] = srgbToLinear(col[j]);  // vertex colours are linear
    var g = new T.BufferGeometry();
    g.setAttribute("position", new T.BufferAttribute(pos, 3));
    g.setAttribute("normal", new T.BufferAttribute(nor, 3));
    g.setAttribute("uv", new T.BufferAttribute(uv, 2));
    g.setAttribute("color", new T.BufferAttribute(col, 3));
    g.setIndex(new T.BufferAttribute(index, 1));
    g.computeBoundingSphere();
    var mat = new T.MeshLambertMaterial({ vertexColors: true, map: edgeTexture("#9aa0a8") });
    this.faceMesh = new T.Mesh(g, mat);
    this.faceRegion = region;
    // facesBefore[k]: faces on the first k components; firstStep: a region's earliest face
    this.facesBefore = new Int32Array(this.count + 1);
    var firstStep = f.regions.map(function () { return Infinity; });
    for (i = 0; i < n; i++) {
      if (step[i] < this.count) this.facesBefore[step[i] + 1]++;
      firstStep[region[i]] = Math.min(firstStep[region[i]], step[i]);
    }
    for (i = 1; i <= this.count; i++) this.facesBefore[i] += this.facesBefore[i - 1];
    var group = new T.Group();
    group.add(this.faceMesh);
    this.labelSprites = [];
    var self = this;
    f.regions.forEach(function (reg, ri) {
      if (reg.label === null || !reg.anchor) return;
      var s = numberSprite(String(reg.label));
      s.position.set(reg.anchor[0], reg.anchor[1], reg.anchor[2]);
      s.userData = { region: ri, label: reg.label, firstStep: firstStep[ri], covered: false };
      group.add(s);
      self.labelSprites.push(s);
    });
    this.groups.labels = group;
    this.scene.add(group);
  };

  function srgbToLinear(c) {
    return c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4);
  }

  Viewer.prototype._buildMesh = function (mesh, color) {
    var g = new T.BufferGeometry();
    g.setAttribute("position", new T.BufferAttribute(decode(mesh.vertices), 3));
    g.setIndex(new T.BufferAttribute(new Uint32Array(decode(mesh.faces).buffer), 1));
    g.computeVertexNormals();
    g.computeBoundingSphere();
    var mat = new T.MeshLambertMaterial({
      color: rgb(color), flatShading: true, transparent: true, opacity: 0.55,
      side: T.DoubleSide, depthWrite: false,
    });
    this.meshObject = new T.Mesh(g, mat);
    this.meshObject.renderOrder = 1;
    this.groups.mesh = this.meshObject;
    this.scene.add(this.meshObject);
  };

  /** The cell: build plate (or turntable top), robot base, its reach on z = 0, S0 and S1. */
  Viewer.prototype._buildCell = function (cell) {
    var group = new T.Group();
    var plateMat = new T.MeshLambertMaterial({ color: 0xdfe3e8, transparent: true, opacity: 0.8 });
    var t = cell.plate.thickness, plate;
    if (cell.plate.shape === "round") {
      plate = new T.Mesh(new T.CylinderGeometry(cell.plate.radius, cell.plate.radius, t, 64), plateMat);
      plate.rotation.x = Math.PI / 2;
    } else {
      plate = new T.Mesh(new T.BoxGeometry(cell.plate.size[0], cell.plate.size[1], t), plateMat);
    }
    plate.position.z = -t / 2;
    group.add(plate);
    var base = new T.Mesh(new T.CylinderGeometry(0.12, 0.12, 0.2, 32), new T.MeshLambertMaterial({ color: 0x3c4654 }));
    base.rotation.x = Math.PI / 2;
    base.position.set(cell.base[0], cell.base[1], cell.base[2] + 0.1);
    group.add(base);
    var reach = new T.Mesh(new T.RingGeometry(cell.reach - 0.01, cell.reach, 128),
      new T.MeshBasicMaterial({ color: 0x1565c0, side: T.DoubleSide, transparent: true, opacity: 0.6 }));
    reach.position.set(cell.base[0], cell.base[1], 0.001);
    group.add(reach);
    [[cell.s0, 0x8a94a6], [cell.s1, 0xe88c30]].forEach(function (s) {
      var m = new T.Mesh(new T.SphereGeometry(0.03, 16, 12), new T.MeshLambertMaterial({ color: s[1] }));
      m.position.set(s[0][0], s[0][1], s[0][2]);
      group.add(m);
    });
    this.groups.cell = group;
    this.scene.add(group);
  };

  /**
   * Fit the object (and the cell, with withCell) in view. The first time from
   * front-left-above, as the first labeled picture; later along the current view.
   */
  Viewer.prototype._frameCamera = function (withCell) {
    var box = new T.Box3(), c = this.centre, s = this.size, p = new T.Vector3();
    for (var i = 0; i < this.count; i++) {
      box.expandByPoint(p.set(c[3 * i] - s[3 * i] / 2, c[3 * i + 1] - s[3 * i + 1] / 2, c[3 * i + 2] - s[3 * i + 2] / 2));
      box.expandByPoint(p.set(c[3 * i] + s[3 * i] / 2, c[3 * i + 1] + s[3 * i + 1] / 2, c[3 * i + 2] + s[3 * i + 2] / 2));
    }
    if (withCell) box.union(new T.Box3().setFromObject(this.groups.cell));
    var centre = box.getCenter(new T.Vector3());
    var radius = Math.max(box.getSize(new T.Vector3()).length() / 2, 1e-3);
    var dist = radius / Math.sin((this.camera.fov * Math.PI / 180) / 2) * 1.05;
    var view = this._framed
      ? this.camera.position.clone().sub(this.controls.target).normalize()
      : new T.Vector3(-1, -1.25, 0.9).normalize();
    this._framed = true;
    this.camera.position.copy(centre).addScaledVector(view, dist);
    this.camera.near = dist / 100;
    this.camera.far = dist * 20;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(centre);
    this.controls.update();
    this.hideHiddenNumbers();
  };

  Viewer.prototype._resize = function () {
    var w = Math.max(this.stage.clientWidth, 1), h = Math.max(this.stage.clientHeight, 1);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  };

  Viewer.prototype.requestRender = function () {
    var self = this;
    if (this._frame) return;
    this._frame = requestAnimationFrame(function () { self._frame = 0; self.render(); });
  };

  /**
   * Draw one frame. Label numbers keep a constant size on screen, as large as in
   * the pictures, but shrink with the faces when the object is zoomed out far.
   */
  Viewer.prototype.render = function () {
    if (this.labelSprites && this.labelSprites.length) {
      var h = this._numberHeight();
      this.labelSprites.forEach(function (sp) { sp.scale.set(2 * h, h, 1); });
    }
    this.renderer.render(this.scene, this.camera);
    this._frames = (this._frames || 0) + 1;
  };

  /** The height of a number sprite (three.js screen-sized sprite units) at this zoom. */
  Viewer.prototype._numberHeight = function () {
    var dist = this.camera.position.distanceTo(this.controls.target);
    var pitchOnScreen = this.data.faces.pitch / (2 * dist * Math.tan((this.camera.fov * Math.PI / 180) / 2));
    return Math.min(0.045, Math.max(0.018, 0.9 * pitchOnScreen));
  };

  Viewer.prototype.step = function () { return this._step; };

  /** Show the first k components (0 <= k <= count); highlight component k-1. */
  Viewer.prototype.setStep = function (k) {
    k = Math.max(0, Math.min(this.count, Math.round(Number(k)) || 0));
    this._step = k;
    this.cubes.count = this.cubesBefore[k];
    this.panels.count = this.panelsBefore[k];
    this.slider.value = String(k);
    if (this.faceMesh) {
      this.faceMesh.geometry.setDrawRange(0, 6 * this.facesBefore[k]);
      this.labelSprites.forEach(function (s) { s.visible = !s.userData.covered && s.userData.firstStep < k; });
    }
    var current = k - 1;
    var show = current >= 0 && (k < this.count || this._playing !== null);
    this.highlight.visible = show;
    if (show) {
      var c = this.centre, s = this.size, pad = 1.04;
      this.highlight.position.set(c[3 * current], c[3 * current + 1], c[3 * current + 2]);
      this.highlight.scale.set(s[3 * current] * pad, s[3 * current + 1] * pad, s[3 * current + 2] * pad);
    }
    this.stepText.textContent = "step " + k + " / " + this.count +
      (current >= 0 && k < this.count ? ": " + this._kindText(current) : "");
    this.requestRender();
    return k;
  };

  Viewer.prototype.visibleCount = function () {
    return (this.layers.cubes ? this.cubes.count : 0) + (this.layers.panels ? this.panels.count : 0);
  };

  Viewer.prototype.setLayer = function (name, on) {
    if (!(name in this.groups)) throw new Error("no layer " + name + "; layers: " + Object.keys(this.groups).join(", "));
    var changed = this.layers[name] !== !!on;
    this.layers[name] = !!on;
    this.groups[name].visible = !!on;
    if (this.toggles[name]) this.toggles[name].checked = !!on;
    if (name === "cell" && changed) this._frameCamera(!!on);  // the cell is larger than the object
    else this.hideHiddenNumbers();
  };

  /** Run the build from step 0 (or from the current step when it is not the last). */
  Viewer.prototype.play = function () {
    var self = this;
    var from = this._step >= this.count ? 0 : this._step;
    var seconds = Math.min(15, Math.max(3, this.count * 0.1));
    var start = performance.now() - (from / this.count) * seconds * 1000;
    this._playing = 0;
    this.playButton.textContent = "❚❚ pause";
    var tick = function (now) {
      if (self._playing === null) return;
      var k = Math.min(self.count, Math.floor(((now - start) / 1000 / seconds) * self.count) + 1);
      self.setStep(k);
      if (k >= self.count) { self.pause(); return; }
      self._playing = requestAnimationFrame(tick);
    };
    this._playing = requestAnimationFrame(tick);
  };

  Viewer.prototype.pause = function () {
    if (this._playing === null) return;
    cancelAnimationFrame(this._playing);
    this._playing = null;
    this.playButton.textContent = "▶ play";
    this.setStep(this._step);
  };

  function mount(id) {
    var root = document.getElementById(id);
    var script = document.getElementById(id + "-data");
    if (!root || !script) throw new Error("t2a viewer: no element #" + id + " or #" + id + "-data");
    var viewer;
    try {
      if (!T) throw new Error("three.js did not load");
      viewer = new Viewer(root, JSON.parse(script.textContent));
    } catch (err) {
      root.textContent = "";
      root.appendChild(el("div", { class: "t2a-error" }, "The 3D view could not start: " + err.message +
        " (it needs a browser with WebGL; the pictures below show the same design)."));
      viewer = { ready: Promise.reject(err), error: err };
      viewer.ready.catch(function () {});
    }
    window.t2aView.viewers[id] = viewer;
    window.t2aViewer = viewer;
    return viewer;
  }

  window.t2aView = { mount: mount, viewers: {}, Viewer: Viewer };
})();

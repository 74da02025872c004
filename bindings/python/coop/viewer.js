// Interactive view of the runs of a coop results folder (coop.view; docs/view.md).
//
// Reads the JSON of the script element #coop-view-data (written by
// coop/view.py: per run and per decimated sample, the joint positions of every arm, the tip
// angles, p_a, p̄_a, h_r, h_a and |p̄_a − p_a|) and draws it with three.js (THREE, inlined
// before this script), OrbitControls for orbit/pan/zoom. No network access.
//
// The planar scene lies in the world's x–y plane (y up, gravity −y), z towards the viewer.
// window.coopView exposes the state and a few methods to the tests (bindings/python/tests).
(function () {
  "use strict";

  var root = document.getElementById("coop-view");
  var data = JSON.parse(document.getElementById("coop-view-data").textContent);
  var canvas = root.querySelector("canvas");
  var ui = {
    play: root.querySelector("[data-role=play]"),
    time: root.querySelector("[data-role=time]"),
    timeText: root.querySelector("[data-role=time-text]"),
    speed: root.querySelector("[data-role=speed]"),
    run: root.querySelector("[data-role=run]"),
    scale: root.querySelector("[data-role=scale]"),
    values: root.querySelector("[data-role=values]"),
    layers: root.querySelectorAll("[data-layer]"),
    reset: root.querySelector("[data-role=reset]")
  };

  var LINK_WIDTH = 0.028, LINK_THICKNESS = 0.012, OBJECT_WIDTH = 0.022, OBJECT_THICKNESS = 0.03;
  var COMPRESSION = new THREE.Color("#2166ac"), ZERO = new THREE.Color("#4d4d4d"),
      TENSION = new THREE.Color("#b2182b");

  // ---- geometry of the scene -------------------------------------------------------------
  function bounds() {
    var lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
    function add(x, y) {
      lo[0] = Math.min(lo[0], x); lo[1] = Math.min(lo[1], y);
      hi[0] = Math.max(hi[0], x); hi[1] = Math.max(hi[1], y);
    }
    data.arms.forEach(function (a) { add(a.base[0], a.base[1]); });
    data.runs.forEach(function (r) {
      r.joints.forEach(function (flat) {
        for (var i = 0; i < flat.length; i += 2) { add(flat[i], flat[i + 1]); }
      });
    });
    var pad = 0.05;
    return {lo: [lo[0] - pad, lo[1] - pad], hi: [hi[0] + pad, hi[1] + pad]};
  }
  var box = bounds();
  var spanX = box.hi[0] - box.lo[0], spanY = box.hi[1] - box.lo[1];
  var GAP = 0.25 * spanX;

  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true,
                                        preserveDrawingBuffer: true});
  } catch (e) {
    // No WebGL (disabled, or no GPU and no software fallback): say so where the view would be.
    root.querySelector("[data-role=values]").textContent =
        "No interactive view: this browser gives no WebGL context (" + e.message + ").";
    root.dataset.error = "webgl";
    console.error("coop view: no WebGL context: " + e.message);
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xffffff, 1);
  var scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.65));
  var sun = new THREE.DirectionalLight(0xffffff, 0.55);
  sun.position.set(0.3, 0.5, 1.0);
  scene.add(sun);
  var camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
  var controls = new THREE.OrbitControls(camera, canvas);
  controls.enableDamping = false;
  controls.screenSpacePanning = true;

  function material(colour) { return new THREE.MeshLambertMaterial({color: colour}); }
  function lineMaterial(colour, dashed) {
    return dashed ? new THREE.LineDashedMaterial({color: colour, dashSize: 0.012, gapSize: 0.008})
                  : new THREE.LineBasicMaterial({color: colour});
  }
  function polyline(flat, colour, dashed, z) {
    var pts = new Float32Array(flat.length / 2 * 3);
    for (var i = 0, j = 0; i < flat.length; i += 2, j += 3) {
      pts[j] = flat[i]; pts[j + 1] = flat[i + 1]; pts[j + 2] = z;
    }
    var geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(pts, 3));
    var line = new THREE.Line(geometry, lineMaterial(colour, dashed));
    if (dashed) { line.computeLineDistances(); }
    return line;
  }

  var unitBox = new THREE.BoxGeometry(1, 1, 1);
  var jointCylinder = new THREE.CylinderGeometry(1, 1, 1, 20);
  jointCylinder.rotateX(Math.PI / 2);
  var sphere = new THREE.SphereGeometry(1, 16, 12);

  // A run's name above its drawing: a sprite of text drawn on a 2D canvas.
  function textSprite(text, colour) {
    var c = document.createElement("canvas"), ctx = c.getContext("2d"), px = 40;
    ctx.font = "600 " + px + "px sans-serif";
    c.width = Math.ceil(ctx.measureText(text).width) + 16;
    c.height = Math.ceil(1.4 * px);
    ctx.font = "600 " + px + "px sans-serif";
    ctx.fillStyle = colour;
    ctx.textBaseline = "middle";
    ctx.fillText(text, 8, c.height / 2);
    var texture = new THREE.CanvasTexture(c);
    texture.minFilter = THREE.LinearFilter;  // no mipmaps: WebGL 1 takes any texture size
    texture.generateMipmaps = false;
    var sprite = new THREE.Sprite(new THREE.SpriteMaterial({map: texture, depthTest: false}));
    var h = 0.06;
    sprite.scale.set(h * c.width / c.height, h, 1);
    return sprite;
  }

  // One group per run: arms (flat links, joints), base, object bar, contact frames, paths,
  // wrench arrows. Layers are THREE.Group children toggled by the checkboxes.
  function makeRunView(run, index) {
    var group = new THREE.Group();
    var layers = {};
    ["arms", "object", "frames", "paths", "internal", "external"].forEach(function (name) {
      layers[name] = new THREE.Group();
      group.add(layers[name]);
    });
    var grid = new THREE.GridHelper(Math.max(spanX, spanY), 10, 0xcccccc, 0xe6e6e6);
    grid.rotation.x = Math.PI / 2;
    grid.position.set(0.5 * (box.lo[0] + box.hi[0]), 0.5 * (box.lo[1] + box.hi[1]), -0.02);
    group.add(grid);
    var linkMat = material(0x555555), jointMat = material(0xf0f0f0), baseMat = material(0x888888);
    var arms = data.arms.map(function (arm) {
      var base = new THREE.Mesh(unitBox, baseMat);
      base.scale.set(0.07, 0.025, 0.03);
      base.position.set(arm.base[0], arm.base[1] - 0.0125, 0);
      layers.arms.add(base);
      var links = arm.links.map(function () {
        var m = new THREE.Mesh(unitBox, linkMat);
        layers.arms.add(m);
        return m;
      });
      var joints = arm.links.map(function () {
        var m = new THREE.Mesh(jointCylinder, jointMat);
        m.scale.set(0.018, 0.018, LINK_THICKNESS * 1.6);
        layers.arms.add(m);
        return m;
      });
      return {links: links, joints: joints};
    });
    var bar = new THREE.Mesh(unitBox, material(0x4d4d4d));
    layers.object.add(bar);
    var contacts = [];
    for (var c = 0; c < 2; c++) {
      var axes = new THREE.AxesHelper(0.06);
      axes.position.z = 0.02;
      layers.frames.add(axes);
      contacts.push(axes);
    }
    layers.paths.add(polyline(run.p_a_ref, 0x000000, true, 0.001));
    layers.paths.add(polyline(run.p_a, new THREE.Color(run.colour), false, 0.002));
    var marker = new THREE.Mesh(sphere, material(run.colour));
    marker.scale.setScalar(0.008);
    layers.paths.add(marker);
    var refMarker = new THREE.Mesh(sphere, material(0x000000));
    refMarker.scale.setScalar(0.006);
    layers.paths.add(refMarker);
    function arrow(colour) {
      var a = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.1,
                                    colour, 0.025, 0.015);
      a.position.z = 0.025;
      return a;
    }
    var internal = [arrow(0xc2185b), arrow(0xc2185b)];
    var external = [arrow(0x00897b), arrow(0x00897b)];
    internal.forEach(function (a) { layers.internal.add(a); });
    external.forEach(function (a) { layers.external.add(a); });
    var label = textSprite(run.label, run.colour);
    label.position.set(0.5 * (box.lo[0] + box.hi[0]), box.hi[1] + 0.01, 0);
    group.add(label);
    group.position.x = index * (spanX + GAP);
    scene.add(group);
    return {run: run, group: group, layers: layers, arms: arms, bar: bar, contacts: contacts,
            marker: marker, refMarker: refMarker, internal: internal, external: external};
  }

  var views = data.runs.map(makeRunView);
  var times = data.runs.reduce(function (a, r) { return r.t.length > a.length ? r.t : a; },
                               data.runs[0].t);
  var state = {frame: 0, selection: "0", playing: false, speed: 1, scale: 1, renders: 0};

  // Index of the last sample at or before t (a run that stopped early holds its last sample).
  function sampleAt(run, t) {
    var lo = 0, hi = run.t.length - 1;
    if (t >= run.t[hi]) { return hi; }
    while (hi - lo > 1) {
      var mid = (lo + hi) >> 1;
      if (run.t[mid] <= t + 1e-12) { lo = mid; } else { hi = mid; }
    }
    return lo;
  }

  function placeLink(mesh, x0, y0, x1, y1) {
    var dx = x1 - x0, dy = y1 - y0, len = Math.hypot(dx, dy);
    mesh.position.set(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0);
    mesh.rotation.z = Math.atan2(dy, dx);
    mesh.scale.set(Math.max(len, 1e-6), LINK_WIDTH, LINK_THICKNESS);
  }

  function setArrow(a, x, y, fx, fy, metresPerNewton) {
    var len = Math.hypot(fx, fy) * metresPerNewton;
    a.position.x = x; a.position.y = y;
    a.visible = len > 1e-4;
    if (!a.visible) { return; }
    a.setDirection(new THREE.Vector3(fx / Math.hypot(fx, fy), fy / Math.hypot(fx, fy), 0));
    var head = Math.min(0.025, 0.5 * len);
    a.setLength(len, head, 0.6 * head);
  }

  function forceColour(fx) {
    var s = Math.max(-1, Math.min(1, fx / data.scales.force_span));
    return s < 0 ? ZERO.clone().lerp(COMPRESSION, -s) : ZERO.clone().lerp(TENSION, s);
  }

  function update(view, t) {
    var run = view.run, i = sampleAt(run, t);
    view.sample = i;
    view.arms.forEach(function (a, k) {
      var flat = run.joints[k], n = data.arms[k].links.length + 1, o = i * n * 2;
      for (var j = 0; j + 1 < n; j++) {
        placeLink(a.links[j], flat[o + 2 * j], flat[o + 2 * j + 1],
                  flat[o + 2 * j + 2], flat[o + 2 * j + 3]);
        a.joints[j].position.set(flat[o + 2 * j], flat[o + 2 * j + 1], 0);
      }
    });
    var tips = [0, data.arms.length - 1].map(function (k) {
      var n = data.arms[k].links.length + 1, o = (i * n + n - 1) * 2;
      return [run.joints[k][o], run.joints[k][o + 1], run.tip_angle[k][i]];
    });
    placeLink(view.bar, tips[0][0], tips[0][1], tips[1][0], tips[1][1]);
    view.bar.scale.set(Math.hypot(tips[1][0] - tips[0][0], tips[1][1] - tips[0][1]),
                       OBJECT_WIDTH, OBJECT_THICKNESS);
    view.bar.position.z = 0.005;
    var fx = run.h_r[3 * i], fy = run.h_r[3 * i + 1];
    view.bar.material.color.copy(forceColour(fx));
    tips.forEach(function (tip, c) {
      view.contacts[c].position.x = tip[0];
      view.contacts[c].position.y = tip[1];
      view.contacts[c].rotation.z = tip[2];
      // Per contact: h_1s = ½h_a − h_r, h_2s = ½h_a + h_r (docs/model.md §8); force parts.
      var sign = c === 0 ? -1 : 1;
      setArrow(view.internal[c], tip[0], tip[1], sign * fx, sign * fy,
               state.scale * data.scales.internal);
      setArrow(view.external[c], tip[0], tip[1], 0.5 * run.h_a[3 * i], 0.5 * run.h_a[3 * i + 1],
               state.scale * data.scales.external);
    });
    view.marker.position.set(run.p_a[2 * i], run.p_a[2 * i + 1], 0.01);
    view.refMarker.position.set(run.p_a_ref[2 * i], run.p_a_ref[2 * i + 1], 0.01);
  }

  function visibleViews() {
    return state.selection === "all" ? views : [views[Number(state.selection)]];
  }

  function fmt(v, digits) {
    var s = v.toFixed(digits);
    if (Number(s) === 0) { s = (0).toFixed(digits); }
    return (s.charAt(0) === "-" ? "\u2212" + s.slice(1) : "+" + s);
  }

  function valuesText(t) {
    var lines = ["t = " + t.toFixed(3) + " s", ""];
    visibleViews().forEach(function (v) {
      var r = v.run, i = v.sample;
      lines.push(r.name + (r.partial && t > r.t[r.t.length - 1] ? " (stopped early)" : ""));
      lines.push("  h_r  f_x " + fmt(r.h_r[3 * i], 3) + " N");
      lines.push("       f_y " + fmt(r.h_r[3 * i + 1], 3) + " N");
      lines.push("       m   " + fmt(r.h_r[3 * i + 2], 3) + " N\u00b7m");
      lines.push("  |p\u0304_a \u2212 p_a| " + (1e3 * r.err[i]).toFixed(4) + " mm");
      lines.push("");
    });
    return lines.join("\n");
  }

  function frameCamera() {
    var shown = visibleViews();
    var x0 = box.lo[0] + shown[0].group.position.x;
    var x1 = box.hi[0] + shown[shown.length - 1].group.position.x;
    var cx = 0.5 * (x0 + x1), cy = 0.5 * (box.lo[1] + box.hi[1]);
    var width = x1 - x0, height = spanY;
    var fov = camera.fov * Math.PI / 180;
    var dist = 1.1 * Math.max(height, width / camera.aspect) / (2 * Math.tan(fov / 2));
    controls.target.set(cx, cy, 0);
    camera.position.set(cx + 0.04 * dist, cy - 0.16 * dist, dist);
    camera.up.set(0, 1, 0);
    camera.lookAt(controls.target);
    controls.update();
  }

  function resize() {
    var w = canvas.clientWidth, h = canvas.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }

  function draw() {
    var t = times[state.frame];
    var shown = visibleViews();
    views.forEach(function (v) { v.group.visible = shown.indexOf(v) >= 0; });
    shown.forEach(function (v) { update(v, t); });
    views.forEach(function (v) {
      ui.layers.forEach(function (input) {
        v.layers[input.dataset.layer].visible = input.checked;
      });
    });
    ui.time.value = String(state.frame);
    ui.timeText.textContent = "t = " + t.toFixed(3) + " s";
    ui.values.textContent = valuesText(t);
    renderer.render(scene, camera);
    state.renders++;
  }

  // Screen box [x0, y0, x1, y1] (CSS px from the canvas' top-left) of the arms' joints and
  // tips of the shown runs at the current frame: where a change of time must show.
  function armsScreenBox() {
    var lo = [Infinity, Infinity], hi = [-Infinity, -Infinity], p = new THREE.Vector3();
    var w = canvas.clientWidth, h = canvas.clientHeight;
    visibleViews().forEach(function (v) {
      v.group.updateMatrixWorld(true);
      v.arms.forEach(function (a, k) {
        var flat = v.run.joints[k], n = data.arms[k].links.length + 1, o = v.sample * n * 2;
        for (var j = 0; j < n; j++) {
          p.set(flat[o + 2 * j], flat[o + 2 * j + 1], 0).applyMatrix4(v.group.matrixWorld);
          p.project(camera);
          var x = (p.x + 1) / 2 * w, y = (1 - p.y) / 2 * h;
          lo[0] = Math.min(lo[0], x); lo[1] = Math.min(lo[1], y);
          hi[0] = Math.max(hi[0], x); hi[1] = Math.max(hi[1], y);
        }
      });
    });
    return [lo[0], lo[1], hi[0], hi[1]];
  }

  // ---- controls ----------------------------------------------------------------------------
  ui.time.max = String(times.length - 1);
  data.runs.forEach(function (r, k) {
    var o = document.createElement("option");
    o.value = String(k);
    o.textContent = r.label;
    ui.run.appendChild(o);
  });
  if (data.runs.length > 1) {
    var all = document.createElement("option");
    all.value = "all";
    all.textContent = "all runs side by side";
    ui.run.appendChild(all);
  }
  ui.time.addEventListener("input", function () {
    state.frame = Number(ui.time.value);
    draw();
  });
  ui.run.addEventListener("change", function () {
    state.selection = ui.run.value;
    frameCamera();
    draw();
  });
  ui.speed.addEventListener("change", function () { state.speed = Number(ui.speed.value); });
  ui.scale.addEventListener("input", function () {
    state.scale = Math.pow(10, Number(ui.scale.value));
    draw();
  });
  ui.layers.forEach(function (input) { input.addEventListener("change", draw); });
  ui.reset.addEventListener("click", function () { frameCamera(); draw(); });
  controls.addEventListener("change", function () {
    if (!state.playing) { renderer.render(scene, camera); state.renders++; }
  });

  var clock = {last: 0, t: 0};
  function tick(now) {
    if (!state.playing) { return; }
    var dt = clock.last ? (now - clock.last) / 1000 : 0;
    clock.last = now;
    clock.t += dt * state.speed;
    var end = times[times.length - 1];
    if (clock.t > end) { clock.t = 0; }
    state.frame = Math.min(times.length - 1, sampleAt({t: times}, clock.t));
    draw();
    requestAnimationFrame(tick);
  }
  ui.play.addEventListener("click", function () {
    state.playing = !state.playing;
    ui.play.textContent = state.playing ? "pause" : "play";
    if (state.playing) {
      clock.last = 0;
      clock.t = times[state.frame] >= times[times.length - 1] ? 0 : times[state.frame];
      requestAnimationFrame(tick);
    }
  });
  window.addEventListener("resize", function () { resize(); draw(); });

  resize();
  frameCamera();
  draw();

  window.coopView = {
    state: state,
    times: times,
    runs: data.runs.map(function (r) { return r.name; }),
    shownRuns: function () { return visibleViews().map(function (v) { return v.run.name; }); },
    armsScreenBox: armsScreenBox,
    draw: draw
  };
  root.dataset.ready = "1";
})();

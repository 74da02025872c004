// Interactive view of the runs of a coop results folder (coop.view; docs/view.md).
//
// Reads the JSON of the script element #coop-view-data (written by coop/view.py: per run and
// per decimated sample, the world positions of every arm's base, joints and tip, the tip
// frames, the object's pose and reference, the force each arm exerts on the object, the
// internal wrenches and the pose errors) and draws it with three.js (THREE, inlined before
// this script), OrbitControls for orbit/pan/zoom. No network access.
//
// One scene for both forms: a planar run lies in the world's x–y plane (y up, gravity −y, flat
// links, z towards the viewer); a spatial one is drawn with capsules along the links, the
// world's up being −g. window.coopView exposes the state and a few methods to the tests
// (bindings/python/tests).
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
  var LINK_RADIUS = 0.03, JOINT_RADIUS = 0.042;  // spatial arms: capsules along the links
  var COMPRESSION = new THREE.Color("#2166ac"), ZERO = new THREE.Color("#4d4d4d"),
      TENSION = new THREE.Color("#b2182b");
  var planar = data.planar;

  // ---- the scene's axes: up (−g), right (x made orthogonal to up), back (towards the viewer)
  var up = new THREE.Vector3().fromArray(data.up).normalize();
  var right = new THREE.Vector3(1, 0, 0);
  if (Math.abs(right.dot(up)) > 0.9) { right.set(0, 1, 0); }
  right.addScaledVector(up, -right.dot(up)).normalize();
  var back = new THREE.Vector3().crossVectors(right, up);

  // ---- geometry of the scene: extent along right, up and back of every point of every run
  function bounds() {
    var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    var v = new THREE.Vector3();
    function add(x, y, z) {
      v.set(x, y, z);
      var c = [v.dot(right), v.dot(up), v.dot(back)];
      for (var k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], c[k]); hi[k] = Math.max(hi[k], c[k]); }
    }
    data.runs.forEach(function (r) {
      r.points.forEach(function (flat) {
        for (var i = 0; i < flat.length; i += 3) { add(flat[i], flat[i + 1], flat[i + 2]); }
      });
      for (var i = 0; i < r.p.length; i += 3) { add(r.p[i], r.p[i + 1], r.p[i + 2]); }
    });
    var pad = planar ? 0.05 : 0.1;
    return {lo: [lo[0] - pad, lo[1] - pad, lo[2] - pad], hi: [hi[0] + pad, hi[1] + pad, hi[2] + pad]};
  }
  var box = bounds();
  var spanX = box.hi[0] - box.lo[0], spanY = box.hi[1] - box.lo[1], spanZ = box.hi[2] - box.lo[2];
  var GAP = 0.25 * spanX;
  // World point of scene coordinates (along right, up, back).
  function scenePoint(a, b, c) {
    return new THREE.Vector3().addScaledVector(right, a).addScaledVector(up, b)
        .addScaledVector(back, c);
  }
  var centre = scenePoint(0.5 * (box.lo[0] + box.hi[0]), 0.5 * (box.lo[1] + box.hi[1]),
                          0.5 * (box.lo[2] + box.hi[2]));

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
  sun.position.copy(scenePoint(0.3, 0.5, 1.0));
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
  // A polyline through flat (x, y, z) triples, moved by `lift` along back (planar: in front of
  // the links' plane).
  function polyline(flat, colour, dashed, lift) {
    var pts = new Float32Array(flat.length);
    for (var i = 0; i < flat.length; i += 3) {
      pts[i] = flat[i] + lift * back.x;
      pts[i + 1] = flat[i + 1] + lift * back.y;
      pts[i + 2] = flat[i + 2] + lift * back.z;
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
  var linkCylinder = new THREE.CylinderGeometry(1, 1, 1, 16);  // along y, centred
  var sphere = new THREE.SphereGeometry(1, 16, 12);
  var Y = new THREE.Vector3(0, 1, 0);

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
    var h = planar ? 0.06 : 0.05 * Math.max(1, spanY);
    sprite.scale.set(h * c.width / c.height, h, 1);
    return sprite;
  }

  // One group per run: arms, bases, object, contact frames, paths, wrench arrows. Layers are
  // THREE.Group children toggled by the checkboxes.
  function makeRunView(run, index) {
    var group = new THREE.Group();
    var layers = {};
    ["arms", "object", "frames", "paths", "internal", "external"].forEach(function (name) {
      layers[name] = new THREE.Group();
      group.add(layers[name]);
    });
    // The grid: the plane of a planar scene, behind it; the floor of a spatial one.
    var grid = new THREE.GridHelper(Math.max(spanX, planar ? spanY : spanZ), 10, 0xcccccc,
                                    0xe6e6e6);
    grid.quaternion.setFromUnitVectors(Y, planar ? back : up);
    grid.position.copy(planar ? centre.clone().addScaledVector(back, -0.02)
                              : centre.clone().addScaledVector(up, box.lo[1] - centre.dot(up)));
    group.add(grid);
    var linkMat = material(0x555555), jointMat = material(planar ? 0xf0f0f0 : 0x9e9e9e),
        baseMat = material(0x888888);
    var arms = data.arms.map(function (arm, k) {
      var base = new THREE.Mesh(unitBox, baseMat);
      var b = run.points[k];
      if (planar) {
        base.scale.set(0.07, 0.025, 0.03);
        base.position.set(b[0], b[1] - 0.0125, 0);
      } else {
        base.scale.setScalar(0.12);
        base.quaternion.setFromUnitVectors(Y, up);
        base.position.set(b[0], b[1], b[2]).addScaledVector(up, -0.06);
      }
      layers.arms.add(base);
      var links = [], joints = [];
      for (var j = 0; j + 1 < arm.points; j++) {
        var link = new THREE.Mesh(planar ? unitBox : linkCylinder, linkMat);
        layers.arms.add(link);
        links.push(link);
        var joint = new THREE.Mesh(planar ? jointCylinder : sphere, jointMat);
        if (planar) {
          joint.scale.set(0.018, 0.018, LINK_THICKNESS * 1.6);
        } else {
          joint.scale.setScalar(JOINT_RADIUS);
        }
        layers.arms.add(joint);
        joints.push(joint);
      }
      return {links: links, joints: joints};
    });
    var body;
    if (data.object.kind === "box") {
      var s = data.object.size, R = data.object.axes;
      // See-through, so that the contact frames and arrows at the grasps stay visible.
      var inner = new THREE.Mesh(unitBox, new THREE.MeshLambertMaterial(
          {color: 0x4d4d4d, transparent: true, opacity: 0.55, depthWrite: false}));
      inner.scale.set(Math.max(s[0], 1e-3), Math.max(s[1], 1e-3), Math.max(s[2], 1e-3));
      inner.quaternion.setFromRotationMatrix(new THREE.Matrix4().set(
          R[0], R[1], R[2], 0, R[3], R[4], R[5], 0, R[6], R[7], R[8], 0, 0, 0, 0, 1));
      inner.position.fromArray(data.object.com);
      body = new THREE.Group();
      body.add(inner);
      body.userData.mesh = inner;
    } else {
      body = new THREE.Mesh(unitBox, material(0x4d4d4d));
      body.userData.mesh = body;
    }
    layers.object.add(body);
    var contacts = data.arms.map(function () {
      var axes = new THREE.AxesHelper(planar ? 0.06 : 0.1);
      layers.frames.add(axes);
      return axes;
    });
    layers.paths.add(polyline(run.p_ref, 0x000000, true, 0.001));
    layers.paths.add(polyline(run.p, new THREE.Color(run.colour), false, 0.002));
    var marker = new THREE.Mesh(sphere, material(run.colour));
    marker.scale.setScalar(planar ? 0.008 : 0.012);
    layers.paths.add(marker);
    var refMarker = new THREE.Mesh(sphere, material(0x000000));
    refMarker.scale.setScalar(planar ? 0.006 : 0.009);
    layers.paths.add(refMarker);
    function arrow(colour) {
      return new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.1,
                                   colour, 0.025, 0.015);
    }
    var internal = data.arms.map(function () { return arrow(0xc2185b); });
    var external = data.arms.map(function () { return arrow(0x00897b); });
    internal.forEach(function (a) { layers.internal.add(a); });
    external.forEach(function (a) { layers.external.add(a); });
    var label = textSprite(run.label, run.colour);
    label.position.copy(centre).addScaledVector(up, 0.5 * spanY + 0.01);
    group.add(label);
    group.position.copy(right).multiplyScalar(index * (spanX + GAP));
    scene.add(group);
    return {run: run, group: group, layers: layers, arms: arms, body: body, contacts: contacts,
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

  var va = new THREE.Vector3(), vb = new THREE.Vector3(), vd = new THREE.Vector3();
  // A link from a to b: a flat box turned about z (planar), else a cylinder along a → b.
  function placeLink(mesh, a, b, width, thickness) {
    vd.subVectors(b, a);
    var len = Math.max(vd.length(), 1e-6);
    mesh.position.addVectors(a, b).multiplyScalar(0.5);
    if (planar) {
      mesh.rotation.set(0, 0, Math.atan2(vd.y, vd.x));
      mesh.scale.set(len, width, thickness);
    } else {
      mesh.quaternion.setFromUnitVectors(Y, vd.divideScalar(len));
      mesh.scale.set(width, len, width);
    }
  }

  function point(flat, o, out) { return out.set(flat[o], flat[o + 1], flat[o + 2]); }

  function setArrow(a, origin, f, metresPerNewton) {
    var norm = f.length(), len = norm * metresPerNewton;
    a.position.copy(origin);
    if (planar) { a.position.z = 0.025; }
    a.visible = len > 1e-4;
    if (!a.visible) { return; }
    a.setDirection(f.clone().divideScalar(norm));
    var head = Math.min(planar ? 0.025 : 0.04, 0.5 * len);
    a.setLength(len, head, 0.6 * head);
  }

  function forceColour(fx) {
    var s = Math.max(-1, Math.min(1, fx / data.scales.force_span));
    return s < 0 ? ZERO.clone().lerp(COMPRESSION, -s) : ZERO.clone().lerp(TENSION, s);
  }

  function update(view, t) {
    var run = view.run, i = sampleAt(run, t);
    view.sample = i;
    var tips = [];
    view.arms.forEach(function (a, k) {
      var flat = run.points[k], n = data.arms[k].points, o = i * n * 3;
      for (var j = 0; j + 1 < n; j++) {
        point(flat, o + 3 * j, va);
        point(flat, o + 3 * j + 3, vb);
        placeLink(a.links[j], va, vb, planar ? LINK_WIDTH : LINK_RADIUS, LINK_THICKNESS);
        a.joints[j].position.copy(va);
      }
      tips.push(point(flat, o + 3 * (n - 1), new THREE.Vector3()));
    });
    var body = view.body, mesh = body.userData.mesh;
    if (data.object.kind === "box") {
      body.position.fromArray(run.p, 3 * i);
      body.quaternion.set(run.quat[4 * i + 1], run.quat[4 * i + 2], run.quat[4 * i + 3],
                          run.quat[4 * i]);
    } else {
      var first = tips[0], last = tips[tips.length - 1];
      placeLink(body, first, last, planar ? OBJECT_WIDTH : 0.6 * LINK_RADIUS, OBJECT_THICKNESS);
      if (planar) { body.position.z = 0.005; }
    }
    mesh.material.color.copy(run.tension ? forceColour(run.tension[i]) : ZERO);
    // Per contact: internal part f_i − mean f, external part mean f (the planar two-arm
    // h_1s = ½h_a − h_r, h_2s = ½h_a + h_r of docs/model.md §8); force parts only.
    var forces = run.forces.map(function (f) { return point(f, 3 * i, new THREE.Vector3()); });
    var mean = new THREE.Vector3();
    forces.forEach(function (f) { mean.add(f); });
    mean.divideScalar(forces.length);
    tips.forEach(function (tip, c) {
      view.contacts[c].position.copy(tip);
      if (planar) { view.contacts[c].position.z = 0.02; }
      view.contacts[c].quaternion.set(run.tip_quat[c][4 * i + 1], run.tip_quat[c][4 * i + 2],
                                      run.tip_quat[c][4 * i + 3], run.tip_quat[c][4 * i]);
      setArrow(view.internal[c], tip, forces[c].clone().sub(mean),
               state.scale * data.scales.internal);
      setArrow(view.external[c], tip, mean, state.scale * data.scales.external);
    });
    view.marker.position.fromArray(run.p, 3 * i).addScaledVector(back, planar ? 0.01 : 0);
    view.refMarker.position.fromArray(run.p_ref, 3 * i)
        .addScaledVector(back, planar ? 0.01 : 0);
  }

  function visibleViews() {
    return state.selection === "all" ? views : [views[Number(state.selection)]];
  }

  function fmt(v, digits) {
    var s = v.toFixed(digits);
    if (Number(s) === 0) { s = (0).toFixed(digits); }
    return (s.charAt(0) === "-" ? "\u2212" + s.slice(1) : "+" + s);
  }

  // "fx" → "f_x", "mz" → "m_z", "m" → "m", padded to three characters.
  function componentName(c) {
    var name = c.length > 1 ? c.charAt(0) + "_" + c.slice(1) : c;
    return (name + "   ").slice(0, 3);
  }

  function valuesText(t) {
    var lines = ["t = " + t.toFixed(3) + " s", ""];
    visibleViews().forEach(function (v) {
      var r = v.run, i = v.sample, width = r.wrench.length / r.t.length, o = i * width;
      lines.push(r.name + (r.partial && t > r.t[r.t.length - 1] ? " (stopped early)" : ""));
      data.wrenches.forEach(function (w) {
        var name = (w[0] + "    ").slice(0, 5);
        w[1].forEach(function (c, k) {
          var unit = c.charAt(0) === "m" ? " N\u00b7m" : " N";
          lines.push((k === 0 ? "  " + name : "       ") + componentName(c) + " " +
                     fmt(r.wrench[o + k], 3) + unit);
        });
        o += w[1].length;
      });
      lines.push("  " + data.position_error + " " + (1e3 * r.err[i]).toFixed(4) + " mm");
      if (r.err_R) { lines.push("  orientation " + (1e3 * r.err_R[i]).toFixed(4) + " mrad"); }
      lines.push("");
    });
    return lines.join("\n");
  }

  function frameCamera() {
    var shown = visibleViews();
    var offset0 = shown[0].group.position.dot(right);
    var offset1 = shown[shown.length - 1].group.position.dot(right);
    var x0 = box.lo[0] + offset0, x1 = box.hi[0] + offset1;
    var target = centre.clone().addScaledVector(right, 0.5 * (offset0 + offset1));
    var width = x1 - x0, height = spanY;
    var fov = camera.fov * Math.PI / 180;
    var dist = 1.1 * Math.max(height, width / camera.aspect) / (2 * Math.tan(fov / 2));
    controls.target.copy(target);
    if (planar) {
      camera.position.copy(target).addScaledVector(right, 0.04 * dist)
          .addScaledVector(up, -0.16 * dist).addScaledVector(back, dist);
    } else {
      // From the front, a little above and to the right.
      dist += 0.5 * spanZ;
      camera.position.copy(target).addScaledVector(right, 0.25 * dist)
          .addScaledVector(up, 0.35 * dist).addScaledVector(back, dist);
    }
    camera.up.copy(up);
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
        var flat = v.run.points[k], n = data.arms[k].points, o = v.sample * n * 3;
        for (var j = 0; j < n; j++) {
          point(flat, o + 3 * j, p).applyMatrix4(v.group.matrixWorld);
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

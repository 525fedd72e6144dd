// wos replay page (wos view, docs/viewer.md): draws the run data of the "wos-data" script element
// with three.js. z is up, metres and radians everywhere, as in wos. The page's state for tests is
// written to #wos-status (data-ready, data-errors, data-time, the projected pelvis, the sole
// centres as drawn); the URL hash sets the time, the camera and the layers:
//   #t=3.5&play=0&eye=x,y,z&target=x,y,z&hide=forces,map&width=1280&height=720
(function () {
  'use strict';

  const status = document.getElementById('wos-status');
  let errors = 0;
  const messages = [];
  function noteError(text) {
    errors += 1;
    messages.push(String(text));
    status.dataset.errors = String(errors);
    status.dataset.messages = messages.join(' | ');
  }
  window.addEventListener('error', function (e) { noteError(e.message); });
  const consoleError = console.error.bind(console);
  console.error = function () {
    noteError(Array.prototype.join.call(arguments, ' '));
    consoleError.apply(null, arguments);
  };

  // ---- Data -----------------------------------------------------------------------------------
  const startMs = performance.now();
  const data = JSON.parse(document.getElementById('wos-data').textContent);
  const parsedMs = performance.now();
  function bytes(b64) {
    const s = atob(b64 || '');
    const u = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) u[i] = s.charCodeAt(i);
    return u.buffer;
  }
  function f32(b64) { return new Float32Array(bytes(b64)); }
  function u32(b64) { return new Uint32Array(bytes(b64)); }

  const hash = {};
  location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
    const i = kv.indexOf('=');
    if (i > 0) hash[decodeURIComponent(kv.slice(0, i))] = decodeURIComponent(kv.slice(i + 1));
  });
  function vec3(text) {
    const v = String(text || '').split(',').map(Number);
    return v.length === 3 && v.every(isFinite) ? new THREE.Vector3(v[0], v[1], v[2]) : null;
  }

  const times = f32(data.frames.t);
  const poses = f32(data.frames.poses);
  const nBodies = data.bodies.length;
  const frameCount = times.length;
  const series = {};
  Object.keys(data.series || {}).forEach(function (k) { series[k] = f32(data.series[k]); });
  const tStart = frameCount ? times[0] : 0;
  const tEnd = frameCount ? times[frameCount - 1] : 0;
  document.title = 'wos replay: ' + data.title;
  document.getElementById('title').textContent = data.title;

  // ---- Scene ----------------------------------------------------------------------------------
  const view = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xe9eef3);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.02, 300);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x5a5a5a, 0.75));
  const sun = new THREE.DirectionalLight(0xffffff, 0.55);
  sun.position.set(3, -4, 9);
  scene.add(sun);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;

  const layerNames = {
    terrain: 'terrain', robot: 'robot', planned: 'planned footsteps', landed: 'landed footsteps',
    swings: 'swing paths', com: 'CoM', zmp: 'ZMP', box: 'moving box', forces: 'contact forces',
    obstacles: 'moving obstacles', map: 'elevation map', replan: 'replan\'s plan',
    tree: 'planner tree', goal: 'goal'
  };
  const layers = {};
  Object.keys(layerNames).forEach(function (k) {
    layers[k] = new THREE.Group();
    layers[k].name = k;
    scene.add(layers[k]);
  });

  function colour(rgba) { return new THREE.Color(rgba[0], rgba[1], rgba[2]); }
  function material(rgba) {
    return new THREE.MeshLambertMaterial({
      color: colour(rgba), transparent: rgba[3] < 1, opacity: rgba[3]
    });
  }
  function alongZ(geometry) {  // three's cylinders run along y, MuJoCo's along z
    geometry.rotateX(Math.PI / 2);
    return geometry;
  }
  function meshGeometry(m) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(f32(m.vertices), 3));
    g.setIndex(new THREE.BufferAttribute(u32(m.faces), 1));
    g.computeVertexNormals();
    return g;
  }
  function geomObject(g) {
    const s = g.size, mat = material(g.rgba);
    switch (g.shape) {
      case 'box': return new THREE.Mesh(new THREE.BoxBufferGeometry(2 * s[0], 2 * s[1], 2 * s[2]), mat);
      case 'sphere': return new THREE.Mesh(new THREE.SphereBufferGeometry(s[0], 20, 14), mat);
      case 'ellipsoid': {
        const m = new THREE.Mesh(new THREE.SphereBufferGeometry(1, 20, 14), mat);
        m.scale.set(s[0], s[1], s[2]);
        return m;
      }
      case 'cylinder':
        return new THREE.Mesh(alongZ(new THREE.CylinderBufferGeometry(s[0], s[0], 2 * s[1], 20)), mat);
      case 'capsule': {
        const c = new THREE.Group();
        c.add(new THREE.Mesh(alongZ(new THREE.CylinderBufferGeometry(s[0], s[0], 2 * s[1], 20, 1, true)), mat));
        [-1, 1].forEach(function (e) {
          const cap = new THREE.Mesh(new THREE.SphereBufferGeometry(s[0], 20, 10), mat);
          cap.position.z = e * s[1];
          c.add(cap);
        });
        return c;
      }
      case 'plane':
        return new THREE.Mesh(new THREE.PlaneBufferGeometry(2 * (s[0] || 50), 2 * (s[1] || 50)), mat);
      case 'mesh': return new THREE.Mesh(meshGeometry(data.meshes[g.mesh]), mat);
      default: return new THREE.Group();
    }
  }

  // Bodies hold their geoms; every body is posed in the world from the frames.
  const bodies = [];
  const robotBody = new Array(nBodies).fill(false);
  const geomBody = new Array(nBodies).fill(false);
  data.geoms.forEach(function (g) {
    geomBody[g.body] = true;
    if (g.robot) robotBody[g.body] = true;
  });
  for (let b = 0; b < nBodies; b++) {
    const group = new THREE.Group();
    group.name = data.bodies[b];
    bodies.push(group);
    (robotBody[b] ? layers.robot : b === 0 ? layers.terrain : layers.obstacles).add(group);
  }
  data.geoms.forEach(function (g) {
    const o = geomObject(g);
    o.position.set(g.pos[0], g.pos[1], g.pos[2]);
    o.quaternion.set(g.quat[1], g.quat[2], g.quat[3], g.quat[0]);
    o.name = g.name;
    bodies[g.body].add(o);
  });
  const sites = {};
  (data.sites || []).forEach(function (s) { sites[s.name] = s; });
  function siteWorld(name) {
    const s = sites[name];
    if (!s) return null;
    bodies[s.body].updateMatrixWorld(true);
    return bodies[s.body].localToWorld(new THREE.Vector3(s.pos[0], s.pos[1], s.pos[2]));
  }

  // ---- Footsteps, swing paths, goal, map, tree -------------------------------------------------
  const foot = data.scenario.foot || { length: 0.25, width: 0.13 };
  const footColour = { L: 0x1f77b4, R: 0xe8700c };
  let pickable = [];
  function footstep(f, kind, index, layer) {
    // Plans: translucent with an outline in the foot's colour (an invocation's plan: green);
    // landings: opaque with a dark outline.
    const plan = kind !== 'landed (simulator)', replan = kind.indexOf('invocation') === 0;
    const g = new THREE.Group();
    const fill = new THREE.Mesh(new THREE.PlaneBufferGeometry(foot.length, foot.width),
      new THREE.MeshBasicMaterial({
        color: footColour[f.foot] || 0x888888, transparent: true,
        opacity: replan ? 0.2 : plan ? 0.35 : 0.75, depthWrite: false, side: THREE.DoubleSide
      }));
    fill.userData = { kind: kind, index: index, footstep: f };
    pickable.push(fill);
    g.add(fill);
    const hl = foot.length / 2, hw = foot.width / 2;
    const outline = new THREE.BufferGeometry().setFromPoints([
      new THREE.Vector3(-hl, -hw, 0), new THREE.Vector3(hl, -hw, 0), new THREE.Vector3(hl, hw, 0),
      new THREE.Vector3(-hl, hw, 0), new THREE.Vector3(-hl, -hw, 0), new THREE.Vector3(hl, 0, 0)]);
    g.add(new THREE.Line(outline, new THREE.LineBasicMaterial({
      color: replan ? 0x2ca02c : plan ? footColour[f.foot] : 0x202020
    })));
    // Above the map's 8 mm: plans, then an invocation's plan, then the landings.
    g.position.set(f.x, f.y, f.z + (replan ? 0.014 : plan ? 0.012 : 0.016));
    g.rotation.z = f.theta;
    layer.add(g);
  }
  const steps = data.footsteps || {};
  (steps.planned || []).forEach(function (f, i) { footstep(f, 'planned', i, layers.planned); });
  (steps.landed_true || []).forEach(function (f, i) { footstep(f, 'landed (simulator)', i, layers.landed); });

  function polyline(points, colourHex, layer) {
    const v = points.filter(function (p) { return p.every(isFinite); })
      .map(function (p) { return new THREE.Vector3(p[0], p[1], p[2]); });
    if (v.length < 2) return null;
    const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(v),
      new THREE.LineBasicMaterial({ color: colourHex }));
    layer.add(line);
    return line;
  }
  (data.swings || []).forEach(function (path) { polyline(path, 0x7a7a8c, layers.swings); });

  if (data.scenario.goal) {
    const goal = data.scenario.goal;
    const ring = new THREE.Mesh(new THREE.RingBufferGeometry(goal.radius - 0.02, goal.radius, 64),
      new THREE.MeshBasicMaterial({ color: 0xc0308c, side: THREE.DoubleSide }));
    ring.position.set(goal.x, goal.y, 0.004 + highestNear(goal.x, goal.y));
    layers.goal.add(ring);
  }
  function highestNear(x, y) {  // the goal ring sits on the start's level unless the map says
    return data.footsteps && data.footsteps.planned && data.footsteps.planned.length
      ? data.footsteps.planned[data.footsteps.planned.length - 1].z : 0;
  }

  function heightColour(z, lo, hi) {  // light blue (low) to green, yellow and red (high)
    const stops = [[0.55, 0.80, 1.0], [0.30, 0.75, 0.75], [0.45, 0.80, 0.35],
      [0.98, 0.85, 0.20], [0.90, 0.30, 0.20]];
    const u = Math.min(1, Math.max(0, (z - lo) / Math.max(1e-6, hi - lo))) * (stops.length - 1);
    const i = Math.min(stops.length - 2, Math.floor(u)), w = u - i;
    return stops[i].map(function (c, k) { return c + w * (stops[i + 1][k] - c); });
  }
  // The on-line elevation map: one square per known cell, at its height, coloured from the 2 %
  // quantile of the known heights up (a few wall tops do not flatten the scale).
  function mapMesh(h, nx, ny, origin, r) {
    const known = Array.prototype.filter.call(h, isFinite).sort(function (a, b) { return a - b; });
    const lo = known.length ? known[Math.floor(0.02 * (known.length - 1))] : 0;
    // At most 0.5 m of colour scale: the walkable levels stay apart, walls are all red.
    const hi = Math.min(lo + 0.5, known.length ? known[Math.floor(0.98 * (known.length - 1))] : 1);
    const pos = [], col = [];
    for (let iy = 0; iy < ny; iy++) {
      for (let ix = 0; ix < nx; ix++) {
        const z = h[iy * nx + ix];
        if (!isFinite(z)) continue;
        const x0 = origin[0] + ix * r, y0 = origin[1] + iy * r, zz = z + 0.008;
        pos.push(x0, y0, zz, x0 + r, y0, zz, x0 + r, y0 + r, zz, x0, y0, zz, x0 + r, y0 + r, zz, x0, y0 + r, zz);
        const c = heightColour(z, lo, hi);
        for (let k = 0; k < 6; k++) col.push(c[0], c[1], c[2]);
      }
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
    g.setAttribute('color', new THREE.Float32BufferAttribute(col, 3));
    return new THREE.Mesh(g, new THREE.MeshBasicMaterial({
      vertexColors: THREE.VertexColors, transparent: true, opacity: 0.8, side: THREE.DoubleSide
    }));
  }
  function clearGroup(group) {  // removes and frees the children (three r111 has no clear())
    while (group.children.length) {
      const c = group.children[group.children.length - 1];
      group.remove(c);
      c.traverse(function (o) {
        if (o.geometry) o.geometry.dispose();
        if (o.material) o.material.dispose();
      });
    }
    pickable = pickable.filter(function (o) { return o.parent && o.parent.parent; });
  }
  const replans = data.replans && data.replans.invocations ? data.replans.invocations : [];
  let replanShown = -2;  // the invocation whose map and plan are drawn (-1: none yet)
  let replanHeights = null, replanApplied = -1;
  function showReplan(t) {  // the map M_z^j and the plan of the last invocation launched by t
    let k = -1;
    while (k + 1 < replans.length && replans[k + 1].t <= t + 1e-9) k++;
    if (k === replanShown) return;
    replanShown = k;
    clearGroup(layers.map);
    clearGroup(layers.replan);
    if (k < 0) return;
    const m = data.replans, nx = m.cells[0], ny = m.cells[1];
    if (!replanHeights || k < replanApplied) {
      replanHeights = new Float32Array(nx * ny).fill(NaN);
      replanApplied = -1;
    }
    for (let i = replanApplied + 1; i <= k; i++) {  // the changes of invocations up to k, in order
      const r = replans[i];
      r.map_cells.forEach(function (c, n) { replanHeights[c] = r.map_heights[n]; });
      r.map_unknown_cells.forEach(function (c) { replanHeights[c] = NaN; });
      r.map_hole_cells.forEach(function (c) { replanHeights[c] = -Infinity; });
    }
    replanApplied = k;
    layers.map.add(mapMesh(replanHeights, nx, ny, m.origin, m.resolution));
    replans[k].plan.forEach(function (f, i) {
      footstep({ x: f[0], y: f[1], z: f[2], theta: f[3], foot: f[4] },
        'invocation ' + (k + 1) + ' plan', i, layers.replan);
    });
  }
  if (!replans.length && data.map) {  // a run without replans.json: the final map only
    const m = data.map;
    layers.map.add(mapMesh(f32(m.heights), m.cells[0], m.cells[1], m.origin, m.resolution));
  }
  if (data.tree && data.tree.support && data.tree.parent) {
    const v = data.tree.support, p = data.tree.parent, seg = [];
    for (let i = 0; i < p.length; i++) {
      if (p[i] < 0 || p[i] >= v.length) continue;
      seg.push(v[i][0], v[i][1], v[i][2] + 0.01, v[p[i]][0], v[p[i]][1], v[p[i]][2] + 0.01);
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(seg, 3));
    layers.tree.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0x3d7a3d })));
  }

  // ---- Time series: CoM, ZMP, moving box, forces ----------------------------------------------
  function trail(name) {
    const s = series[name];
    if (!s) return [];
    const out = [];
    for (let k = 0; k + 2 < s.length; k += 3) out.push([s[k], s[k + 1], s[k + 2]]);
    return out;
  }
  // The CoM's ground track: the CoM path dropped onto the ZMP reference's ground level.
  const zmpTrail = trail('zmp_ref');
  polyline(trail('com').map(function (p, k) {
    return [p[0], p[1], (zmpTrail[k] ? zmpTrail[k][2] : 0) + 0.01];
  }), 0x202020, layers.com);
  polyline(zmpTrail.map(function (p) { return [p[0], p[1], p[2] + 0.01]; }), 0x2ca02c, layers.zmp);
  function marker(radius, hex, layer) {
    const m = new THREE.Mesh(new THREE.SphereBufferGeometry(radius, 16, 10),
      new THREE.MeshBasicMaterial({ color: hex }));
    layer.add(m);
    return m;
  }
  const comMarker = marker(0.03, 0x111111, layers.com);
  const comGround = marker(0.015, 0x111111, layers.com);
  const zmpRefMarker = marker(0.018, 0x2ca02c, layers.zmp);
  const zmpMeasuredMarker = marker(0.018, 0xd62728, layers.zmp);
  const bs = data.box_size || [0.05, 0.05, 0.05];
  const boxLine = new THREE.LineSegments(
    new THREE.EdgesGeometry(new THREE.BoxBufferGeometry(bs[0], bs[1], bs[2])),
    new THREE.LineBasicMaterial({ color: 0x9467bd }));
  layers.box.add(boxLine);
  const arrows = [0, 1].map(function (i) {
    const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.3,
      i === 0 ? 0x1f77b4 : 0xe8700c, 0.05, 0.03);
    layers.forces.add(a);
    return a;
  });
  const forceScale = 1 / 1000;  // arrow length per newton [m/N]: 1 m per kN

  // ---- Legend, layer switches -----------------------------------------------------------------
  const hidden = {};
  String(hash.hide || (data.kind === 'plan' ? '' : 'tree')).split(',').forEach(function (k) {
    if (k) hidden[k] = true;
  });
  const layerBox = document.getElementById('layers');
  Object.keys(layerNames).forEach(function (k) {
    const lazy = (k === 'map' || k === 'replan') && replans.length;
    const timed = ['com', 'zmp', 'box', 'forces'].indexOf(k) >= 0;
    if (timed && !Object.keys(series).length) {  // a plan: no CoM, ZMP, box or forces
      layers[k].visible = false;
      return;
    }
    if (!layers[k].children.length && !lazy) return;
    const label = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = !hidden[k];
    box.dataset.layer = k;
    layers[k].visible = box.checked;
    box.addEventListener('change', function () { layers[k].visible = box.checked; draw(); });
    label.appendChild(box);
    label.appendChild(document.createTextNode(' ' + layerNames[k]));
    layerBox.appendChild(label);
  });
  document.getElementById('legend').innerHTML =
    '<span style="background:#1f77b4"></span>left <span style="background:#e8700c"></span>right' +
    '<br><span style="background:#111"></span>CoM (and its ground track) <span style="background:#2ca02c"></span>ZMP ref' +
    ' <span style="background:#d62728"></span>ZMP measured <span style="background:#9467bd">' +
    '</span>box<br>forces: arrows at each sole\'s centre of pressure, 1 m per kN';

  // ---- Time -----------------------------------------------------------------------------------
  function frameIndex(t) {  // the last frame at or before t
    let lo = 0, hi = frameCount - 1;
    if (frameCount === 0 || t <= times[0]) return 0;
    if (t >= times[hi]) return hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
  }
  const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
  function poseBodies(t) {
    const k = frameIndex(t);
    const k1 = Math.min(frameCount - 1, k + 1);
    const span = times[k1] - times[k];
    const w = span > 0 ? Math.min(1, Math.max(0, (t - times[k]) / span)) : 0;
    for (let b = 0; b < nBodies; b++) {
      const o = (k * nBodies + b) * 7, o1 = (k1 * nBodies + b) * 7;
      bodies[b].position.set(
        poses[o] + w * (poses[o1] - poses[o]), poses[o + 1] + w * (poses[o1 + 1] - poses[o + 1]),
        poses[o + 2] + w * (poses[o1 + 2] - poses[o + 2]));
      qa.set(poses[o + 4], poses[o + 5], poses[o + 6], poses[o + 3]);
      qb.set(poses[o1 + 4], poses[o1 + 5], poses[o1 + 6], poses[o1 + 3]);
      bodies[b].quaternion.copy(qa.slerp(qb, w));
    }
    return k;
  }
  function at(name, k, n) {
    const s = series[name];
    if (!s || (k + 1) * n > s.length) return null;
    const v = Array.prototype.slice.call(s, k * n, (k + 1) * n);
    return v.every(isFinite) ? v : null;
  }
  function place(obj, v, dz) {
    obj.visible = !!v;
    if (v) obj.position.set(v[0], v[1], v[2] + (dz || 0));
  }
  function updateSeries(k) {
    const c = at('com', k, 3);
    place(comMarker, c);
    const zr = at('zmp_ref', k, 3);
    place(zmpRefMarker, zr, 0.01);
    place(comGround, c && zr ? [c[0], c[1], zr[2]] : null, 0.01);
    place(zmpMeasuredMarker, at('zmp_measured', k, 3), 0.01);
    const b = at('box', k, 4);
    boxLine.visible = !!b;
    if (b) {
      boxLine.position.set(b[0], b[1], b[2] + bs[2] / 2);
      boxLine.rotation.set(0, 0, b[3]);
    }
    ['left', 'right'].forEach(function (side, i) {
      const f = at('force_' + side, k, 3), p = at('cop_' + side, k, 3);
      const a = arrows[i];
      if (!f || !p) { a.visible = false; return; }
      const v = new THREE.Vector3(f[0], f[1], f[2]);
      const n = v.length();
      if (n < 1) { a.visible = false; return; }
      a.visible = true;
      a.position.set(p[0], p[1], p[2]);
      a.setDirection(v.divideScalar(n));
      a.setLength(n * forceScale, Math.min(0.06, 0.3 * n * forceScale), 0.03);
    });
  }

  // ---- Camera ---------------------------------------------------------------------------------
  const cameraMode = document.getElementById('camera');
  let followOffset = new THREE.Vector3(-1.9, -2.6, 1.5);
  function pelvis() { return siteWorld('pelvis') || bodies[Math.min(1, nBodies - 1)].position.clone(); }
  function initialCamera() {
    poseBodies(tStart);
    const target = vec3(hash.target) || pelvis();
    if (data.kind === 'plan') {  // the whole scenario from above, a little tilted
      const bb = data.scenario.bounds;
      target.set((bb[0] + bb[2]) / 2, (bb[1] + bb[3]) / 2, 0);
      followOffset = new THREE.Vector3(0, -0.8 * (bb[3] - bb[1]), 1.1 * Math.max(bb[2] - bb[0], bb[3] - bb[1]));
      cameraMode.value = 'orbit';
    }
    const eye = vec3(hash.eye);
    if (eye) cameraMode.value = 'orbit';
    controls.target.copy(target);
    camera.position.copy(eye || target.clone().add(followOffset));
    controls.update();
  }

  // ---- Timeline -------------------------------------------------------------------------------
  const timeline = document.getElementById('timeline');
  const eventColour = { liftoff: '#9aa3ad', touchdown: '#4c5560', replan: '#2ca02c', stop: '#d4a000',
    fall: '#d62728', goal: '#c0308c' };
  function timeToX(t, w) { return 10 + (w - 20) * (tEnd > tStart ? (t - tStart) / (tEnd - tStart) : 0); }
  function drawTimeline(t) {
    const w = timeline.clientWidth || 800;
    if (timeline.width !== w) timeline.width = w;
    const g = timeline.getContext('2d');
    g.clearRect(0, 0, w, timeline.height);
    g.fillStyle = '#dde3ea';
    g.fillRect(10, 24, w - 20, 8);
    (data.events || []).forEach(function (e) {
      const x = timeToX(e.t, w);
      g.fillStyle = eventColour[e.kind] || '#888';
      const tall = e.kind === 'touchdown' || e.kind === 'liftoff' ? 10 : 20;
      g.fillRect(x - 1, 28 - tall / 2, 2, tall);
    });
    const x = timeToX(t, w);
    g.fillStyle = '#111';
    g.fillRect(x - 1.5, 4, 3, 44);
    g.font = '11px sans-serif';
    g.fillText(tStart.toFixed(1) + ' s', 10, 52);
    g.fillText(tEnd.toFixed(1) + ' s', w - 48, 52);
  }
  let dragging = false;
  function scrub(ev) {
    const r = timeline.getBoundingClientRect();
    const u = Math.min(1, Math.max(0, (ev.clientX - r.left - 10) / Math.max(1, r.width - 20)));
    setTime(tStart + u * (tEnd - tStart));
  }
  timeline.addEventListener('mousedown', function (ev) { dragging = true; scrub(ev); });
  window.addEventListener('mousemove', function (ev) { if (dragging) scrub(ev); });
  window.addEventListener('mouseup', function () { dragging = false; });

  // ---- Picking --------------------------------------------------------------------------------
  const raycaster = new THREE.Raycaster();
  renderer.domElement.addEventListener('click', function (ev) {
    const r = renderer.domElement.getBoundingClientRect();
    const p = new THREE.Vector2(((ev.clientX - r.left) / r.width) * 2 - 1,
      -((ev.clientY - r.top) / r.height) * 2 + 1);
    raycaster.setFromCamera(p, camera);
    const hits = raycaster.intersectObjects(pickable.filter(function (o) {
      return o.parent && o.parent.parent && o.parent.parent.visible;
    }));
    if (!hits.length) return;
    const d = hits[0].object.userData;
    document.getElementById('info').textContent = d.kind + ' footstep ' + (d.index + 1) + '\n' +
      JSON.stringify(d.footstep, null, 1);
  });

  // ---- Loop -----------------------------------------------------------------------------------
  let time = tStart, playing = false, speed = 1, last = null;
  const playButton = document.getElementById('play');
  function setPlaying(p) {
    playing = p && frameCount > 1;
    playButton.innerHTML = playing ? '&#10074;&#10074;' : '&#9654;';
    last = null;
  }
  playButton.addEventListener('click', function () { setPlaying(!playing); });
  document.getElementById('speed').addEventListener('change', function (e) { speed = Number(e.target.value); });
  window.addEventListener('keydown', function (e) {
    if (e.code === 'Space') { setPlaying(!playing); e.preventDefault(); }
  });
  function resize() {
    const w = Number(hash.width) || view.clientWidth || 960;
    const h = Number(hash.height) || view.clientHeight || 600;
    renderer.setSize(w, h, !hash.width);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', function () { resize(); draw(); });

  function writeStatus(k) {
    status.dataset.time = time.toFixed(4);
    status.dataset.frame = String(k);
    scene.updateMatrixWorld(true);
    const p = pelvis().project(camera);
    const w = renderer.domElement.width, h = renderer.domElement.height;
    status.dataset.pelvisPx = [((p.x + 1) / 2 * w).toFixed(1), ((1 - p.y) / 2 * h).toFixed(1)].join(',');
    ['left_sole', 'right_sole'].forEach(function (n) {
      const s = siteWorld(n);
      if (s) status.dataset[n === 'left_sole' ? 'leftSole' : 'rightSole'] =
        [s.x.toFixed(5), s.y.toFixed(5), s.z.toFixed(5)].join(',');
    });
  }
  function draw() {
    const k = poseBodies(time);
    if (replans.length) showReplan(time);
    updateSeries(k);
    if (cameraMode.value === 'follow') {
      const target = pelvis();
      camera.position.add(target.clone().sub(controls.target));
      controls.target.copy(target);
    }
    controls.update();
    renderer.render(scene, camera);
    drawTimeline(time);
    document.getElementById('clock').textContent = time.toFixed(2) + ' s';
    writeStatus(k);
  }
  function setTime(t) {
    time = Math.min(tEnd, Math.max(tStart, t));
    draw();
  }
  function tick(now) {
    if (playing) {
      if (last !== null) time += speed * (now - last) / 1000;
      last = now;
      if (time >= tEnd) { time = tEnd; setPlaying(false); }
      draw();
    }
    requestAnimationFrame(tick);
  }
  controls.addEventListener('change', function () { if (!playing) renderer.render(scene, camera); });

  const builtMs = performance.now();
  resize();
  initialCamera();
  setTime(hash.t !== undefined ? Number(hash.t) : tStart);
  setPlaying(hash.play === '1');
  window.wosReplay = { setTime: setTime, data: data, scene: scene, camera: camera };
  // Timings [ms]: the page's start to drawn, and the script's parts (start, JSON parsed, scene
  // built, first frame drawn).
  status.dataset.readyMs = performance.now().toFixed(0);
  status.dataset.timingsMs = [startMs, parsedMs - startMs, builtMs - parsedMs,
    performance.now() - builtMs].map(function (v) { return v.toFixed(0); }).join(',');
  status.dataset.ready = '1';
  status.dataset.frames = String(frameCount);
  requestAnimationFrame(tick);
})();

// rsc-view's page: replays a plan (DESIGN.md "Plan file") in 3D from the data
// block that tools/view/src/view.cpp writes into the HTML. Bundled with three.js
// into one script by esbuild (tools/CMakeLists.txt), so the page needs no
// network. URL query parameters (for tests and links): t=SECONDS (start
// there, paused unless play=1), p=FRACTION (the same, as a fraction of the
// plan's duration), play=0|1, sweep=0|1, placements=0|1, speed=X. The page
// reports on <body>: data-rsc-ready (after its first frames), data-rsc-time,
// data-rsc-duration.
import {
  AmbientLight, BufferAttribute, BufferGeometry, Color, DirectionalLight, DoubleSide, EdgesGeometry,
  GridHelper, Group, HemisphereLight, LineBasicMaterial, LineSegments, Matrix4, Mesh,
  MeshLambertMaterial, MeshStandardMaterial, PCFSoftShadowMap, PerspectiveCamera, Quaternion, Scene,
  Vector3, WebGLRenderer, Box3,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { ConvexGeometry } from 'three/examples/jsm/geometries/ConvexGeometry.js';
import { mergeGeometries } from 'three/examples/jsm/utils/BufferGeometryUtils.js';

function decode(b64, Type) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}

// Positions are stored as uint16 over the mesh's bounding box.
function decodeMesh(m) {
  const q = decode(m.q, Uint16Array);
  const pos = new Float32Array(q.length);
  for (let i = 0; i < q.length; ++i) {
    const k = i % 3;
    pos[i] = m.min[k] + (q[i] / 65535) * (m.max[k] - m.min[k]);
  }
  const g = new BufferGeometry();
  g.setAttribute('position', new BufferAttribute(pos, 3));
  g.setIndex(new BufferAttribute(decode(m.i, m.i32 ? Uint32Array : Uint16Array), 1));
  g.computeVertexNormals();
  g.computeBoundingBox();
  return g;
}

function hullPoints(h) {
  const f = decode(h, Float32Array);
  const pts = [];
  for (let i = 0; i < f.length; i += 3) pts.push(new Vector3(f[i], f[i + 1], f[i + 2]));
  return pts;
}

function poseMatrix(p, out = new Matrix4()) {
  return out.compose(new Vector3(p[0], p[1], p[2]), new Quaternion(p[3], p[4], p[5], p[6]),
                     new Vector3(1, 1, 1));
}

function main() {
  const data = JSON.parse(document.getElementById('rsc-data').textContent);
  const params = new URLSearchParams(window.location.search);
  // The time line: a time and the joint values (dof each) per waypoint.
  const TL = { count: data.timeline.count, t: decode(data.timeline.t, Float32Array),
               q: decode(data.timeline.q, Float32Array) };
  const ui = {
    play: document.getElementById('play'), slider: document.getElementById('time'),
    clock: document.getElementById('clock'), label: document.getElementById('step-label'),
    steps: document.getElementById('steps'), sweep: document.getElementById('sweep'),
    placements: document.getElementById('placements'), speed: document.getElementById('speed'),
    view: document.getElementById('view'),
  };
  document.getElementById('title').textContent =
      `${data.scene} — ${data.steps.length} steps, ${data.status}`;

  const renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = PCFSoftShadowMap;
  ui.view.appendChild(renderer.domElement);

  const scene = new Scene();
  scene.background = new Color('#eef0f4');
  const geoms = data.meshes.map(decodeMesh);
  const bounds = new Box3();

  function bodyMesh(meshIndex, colour, opts = {}) {
    const mat = new MeshStandardMaterial({ color: new Color(colour), flatShading: true,
                                           roughness: 0.8, metalness: 0.0, side: DoubleSide });
    const m = new Mesh(geoms[meshIndex], mat);
    m.castShadow = true;
    m.receiveShadow = true;
    m.matrixAutoUpdate = false;
    if (opts.edges !== false) {
      const e = new LineSegments(new EdgesGeometry(geoms[meshIndex], 25),
                                 new LineBasicMaterial({ color: new Color(colour).multiplyScalar(0.45) }));
      e.matrixAutoUpdate = false;
      m.add(e);
    }
    return m;
  }

  for (const s of data.statics) {
    const m = bodyMesh(s.mesh, s.colour);
    poseMatrix(s.pose, m.matrix);
    scene.add(m);
    m.updateMatrixWorld(true);
    bounds.expandByObject(m);
  }
  const movables = data.movables.map((o) => {
    const m = bodyMesh(o.mesh, o.colour);
    poseMatrix(o.pose, m.matrix);
    scene.add(m);
    m.updateMatrixWorld(true);
    bounds.expandByObject(m);
    return m;
  });
  const links = data.robot.links.map((l) => {
    if (l.mesh < 0) return null;
    const m = bodyMesh(l.mesh, l.colour);
    scene.add(m);
    return m;
  });

  // Placements: a ghost of each Manipulate step's object at its final pose;
  // every goal pose in its goal object's gold (data.goals, in goal order).
  const placementGroup = new Group();
  scene.add(placementGroup);
  function ghost(meshIndex, colour, pose) {
    const mat = new MeshLambertMaterial({ color: new Color(colour), transparent: true, opacity: 0.18,
                                          depthWrite: false });
    const m = new Mesh(geoms[meshIndex], mat);
    m.matrixAutoUpdate = false;
    poseMatrix(pose, m.matrix);
    const e = new LineSegments(new EdgesGeometry(geoms[meshIndex], 25),
                               new LineBasicMaterial({ color: new Color(colour), transparent: true,
                                                       opacity: 0.6 }));
    e.matrixAutoUpdate = false;
    m.add(e);
    placementGroup.add(m);
    return m;
  }
  const stepGhost = data.steps.map((s) => (s.op === 'manipulate'
      ? ghost(data.movables[s.object].mesh, data.movables[s.object].colour, s.final) : null));
  for (const g of data.goals ?? []) ghost(data.movables[g.object].mesh, data.movables[g.object].colour, g.pose);

  // Forward kinematics, as RobotModel::forwardKinematics: joints in index
  // order (every parent before its child), X_WC = X_WP * X_PJ * motion(value).
  const K = data.robot;
  const dof = K.dof;
  const nl = K.links.length;
  const base = poseMatrix(K.base);
  const joints = K.joints.map((j) => ({
    type: j.type, parent: j.parent, child: j.child, q: j.q, value: j.value,
    mult: j.mult ?? 1, offset: j.offset ?? 0,
    origin: poseMatrix(j.origin), axis: new Vector3(j.axis[0], j.axis[1], j.axis[2]).normalize(),
  }));
  const motion = new Matrix4();
  function forwardKinematics(q, out) {
    out[K.root].copy(base);
    for (const j of joints) {
      // Off the chain: the joint's held value; a mimic of a planning joint follows it.
      const v = j.q >= 0 ? j.mult * q[j.q] + j.offset : j.value;
      if (j.type === 'revolute') motion.makeRotationAxis(j.axis, v);
      else if (j.type === 'prismatic') motion.makeTranslation(j.axis.x * v, j.axis.y * v, j.axis.z * v);
      else motion.identity();
      out[j.child].multiplyMatrices(out[j.parent], j.origin).multiply(motion);
    }
    return out;
  }
  const newPoses = () => K.links.map(() => new Matrix4());
  function waypoint(w, out) {
    for (let i = 0; i < dof; ++i) out[i] = TL.q[w * dof + i];
    return out;
  }

  // Lights and camera: Z up, framing the static scene and the robot's reach.
  {
    const q = new Float64Array(dof), X = newPoses(), p = new Vector3();
    for (let w = 0; w < TL.count; w += Math.max(1, Math.floor(TL.count / 60))) {
      forwardKinematics(waypoint(w, q), X);
      for (let l = 0; l < nl; ++l) bounds.expandByPoint(p.setFromMatrixPosition(X[l]));
    }
  }
  const centre = bounds.getCenter(new Vector3());
  const size = bounds.getSize(new Vector3()).length() || 1;
  scene.add(new HemisphereLight('#ffffff', '#8a8070', 1.6));
  scene.add(new AmbientLight('#ffffff', 0.4));
  const sun = new DirectionalLight('#ffffff', 2.2);
  sun.position.copy(centre).add(new Vector3(-0.35 * size, -0.5 * size, 1.2 * size));
  sun.target.position.copy(centre);
  sun.castShadow = true;
  sun.shadow.mapSize.set(2048, 2048);
  const sc = sun.shadow.camera;
  sc.left = sc.bottom = -0.8 * size;
  sc.right = sc.top = 0.8 * size;
  sc.near = 0.01;
  sc.far = 4 * size;
  sun.shadow.bias = -0.0002;
  sun.shadow.normalBias = 0.002 * size;
  scene.add(sun, sun.target);
  const grid = new GridHelper(Math.ceil(size * 2), Math.ceil(size * 2) * 4, '#b8bcc4', '#d6d9de');
  grid.rotation.x = Math.PI / 2;
  grid.position.set(centre.x, centre.y, bounds.min.z - 1e-3);
  scene.add(grid);

  const camera = new PerspectiveCamera(40, 1, 0.01 * size, 50 * size);
  camera.up.set(0, 0, 1);
  // The key frames look the same way (defaultViewDirection in geometry/render.h).
  camera.position.copy(centre).add(new Vector3(0.55, -1.0, 0.85).multiplyScalar(0.75 * size));
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();

  // --- the time line -------------------------------------------------------
  const duration = data.duration;
  const linkMatrix = newPoses();
  const qNow = new Float64Array(dof);

  // Joint values at time t: linear between waypoints (DESIGN.md "Plan file").
  function configurationAt(t, out) {
    let lo = 0, hi = TL.count - 1;
    if (t <= TL.t[0]) return waypoint(0, out);
    if (t >= TL.t[hi]) return waypoint(hi, out);
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (TL.t[mid] <= t) lo = mid; else hi = mid;
    }
    const span = TL.t[lo + 1] - TL.t[lo];
    const a = span > 0 ? (t - TL.t[lo]) / span : 0;
    for (let i = 0; i < dof; ++i) out[i] = (1 - a) * TL.q[lo * dof + i] + a * TL.q[(lo + 1) * dof + i];
    return out;
  }
  function stepAt(t) {
    for (let k = 0; k < data.steps.length; ++k) if (t < data.steps[k].t1) return k;
    return data.steps.length - 1;
  }

  let time = 0, playing = true, currentStep = -1;
  const eePosition = new Vector3();
  function setTime(t) {
    time = Math.min(Math.max(t, 0), duration);
    forwardKinematics(configurationAt(time, qNow), linkMatrix);
    for (let l = 0; l < nl; ++l) if (links[l]) links[l].matrix.copy(linkMatrix[l]);
    const eeMatrix = linkMatrix[K.ee];
    // Objects: initial pose, carried during their Manipulate step, then placed.
    data.movables.forEach((o, m) => poseMatrix(o.pose, movables[m].matrix));
    for (const s of data.steps) {
      if (s.op !== 'manipulate') continue;
      if (time >= s.t1) poseMatrix(s.final, movables[s.object].matrix);
      else if (time >= s.t0) movables[s.object].matrix.multiplyMatrices(eeMatrix, poseMatrix(s.X_EO));
    }
    // For tests: the configuration shown and the end effector's position.
    document.body.dataset.rscQ = Array.from(qNow, (v) => v.toFixed(6)).join(',');
    eePosition.setFromMatrixPosition(eeMatrix);
    document.body.dataset.rscEe = eePosition.toArray().map((v) => v.toFixed(6)).join(',');
    const k = stepAt(time);
    if (k !== currentStep) showStep(k);
    ui.slider.value = String(time);
    ui.clock.textContent = `${time.toFixed(2)} / ${duration.toFixed(2)} s`;
    document.body.dataset.rscTime = time.toFixed(3);
  }

  // --- swept volume of the current step -----------------------------------
  // Convex hulls of each link's hull at consecutive configurations along the
  // path (and of the held object's): a display approximation of the planner's C_V (paper Sec.
  // VII-A), which additionally grows each hull by its arc-deviation bound.
  const sweepCache = new Map();
  let sweepMesh = null;
  const linkHulls = data.robot.links.map((l) => (l.hull ? hullPoints(l.hull) : null));
  const objectHulls = data.movables.map((o) => hullPoints(o.hull));
  function buildSweep(k) {
    const s = data.steps[k];
    const parts = [];
    const X_EO = s.op === 'manipulate' ? poseMatrix(s.X_EO) : null;
    const qa = new Float64Array(dof), qb = new Float64Array(dof), qs = new Float64Array(dof);
    let A = newPoses(), B = newPoses();
    const pa = new Vector3(), pb = new Vector3();
    // Each segment is cut so that no link origin moves more than 3 cm
    // between two hull ends (at most 16 pieces per segment, 400 per step).
    const pieces = [];
    for (let w = s.w0; w < s.w1; ++w) {
      forwardKinematics(waypoint(w, qa), A);
      forwardKinematics(waypoint(w + 1, qb), B);
      let dp = 0;
      for (let l = 0; l < nl; ++l) {
        dp = Math.max(dp, pa.setFromMatrixPosition(A[l]).distanceTo(pb.setFromMatrixPosition(B[l])));
      }
      pieces.push(Math.min(16, Math.max(1, Math.ceil(dp / 0.03))));
    }
    const total = pieces.reduce((a, b) => a + b, 0);
    const scale = total > 400 ? 400 / total : 1;
    for (let w = s.w0; w < s.w1; ++w) {
      waypoint(w, qa);
      waypoint(w + 1, qb);
      forwardKinematics(qa, A);
      const n = Math.max(1, Math.round(pieces[w - s.w0] * scale));
      for (let i = 1; i <= n; ++i) {
        for (let d = 0; d < dof; ++d) qs[d] = qa[d] + (qb[d] - qa[d]) * (i / n);
        forwardKinematics(qs, B);
        const bodies = [];
        for (let l = 0; l < nl; ++l) if (linkHulls[l]) bodies.push([linkHulls[l], A[l], B[l]]);
        if (X_EO) {
          bodies.push([objectHulls[s.object], A[K.ee].clone().multiply(X_EO), B[K.ee].clone().multiply(X_EO)]);
        }
        for (const [pts, ma, mb] of bodies) {
          const cloud = [];
          for (const p of pts) {
            cloud.push(p.clone().applyMatrix4(ma));
            cloud.push(p.clone().applyMatrix4(mb));
          }
          parts.push(new ConvexGeometry(cloud));
        }
        [A, B] = [B, A];
      }
    }
    const colour = s.op === 'manipulate' ? data.movables[s.object].colour : '#3fa7d6';
    const geom = parts.length ? mergeGeometries(parts, false) : new BufferGeometry();
    parts.forEach((p) => p.dispose());
    const mesh = new Mesh(geom, new MeshLambertMaterial({
      color: new Color(colour), transparent: true, opacity: 0.22, depthWrite: false, side: DoubleSide }));
    mesh.renderOrder = 2;
    return mesh;
  }
  function updateSweep() {
    if (sweepMesh) scene.remove(sweepMesh);
    sweepMesh = null;
    if (!ui.sweep.checked || currentStep < 0) return;
    if (!sweepCache.has(currentStep)) sweepCache.set(currentStep, buildSweep(currentStep));
    sweepMesh = sweepCache.get(currentStep);
    scene.add(sweepMesh);
  }

  // --- step list and labels ------------------------------------------------
  const items = data.steps.map((s, k) => {
    const li = document.createElement('li');
    const sw = document.createElement('span');
    sw.className = 'swatch';
    sw.style.background = s.op === 'manipulate' ? data.movables[s.object].colour : 'transparent';
    li.appendChild(sw);
    li.appendChild(document.createTextNode(s.label));
    li.addEventListener('click', () => { playing = false; updatePlay(); setTime(s.t0 + 1e-6); });
    ui.steps.appendChild(li);
    return li;
  });
  function showStep(k) {
    if (currentStep >= 0) items[currentStep].classList.remove('current');
    currentStep = k;
    if (k < 0) return;
    items[k].classList.add('current');
    ui.label.textContent = `Step ${k + 1}/${data.steps.length}: ${data.steps[k].label}`;
    // The placement the robot is working towards: this step's, or the next one's.
    const target = stepGhost[k] ? k : (k + 1 < stepGhost.length && stepGhost[k + 1] ? k + 1 : -1);
    stepGhost.forEach((g, j) => {
      if (!g) return;
      const on = j === target;
      g.material.opacity = on ? 0.45 : 0.14;
      g.children[0].material.opacity = on ? 1.0 : 0.45;
    });
    updateSweep();
  }

  // --- controls and the animation loop ---------------------------------------
  ui.slider.max = String(duration);
  ui.slider.step = String(Math.max(0.001, duration / 2000));
  function updatePlay() { ui.play.textContent = playing ? 'Pause' : 'Play'; }
  ui.play.addEventListener('click', () => {
    if (!playing && time >= duration) setTime(0);
    playing = !playing;
    updatePlay();
  });
  ui.slider.addEventListener('input', () => { playing = false; updatePlay(); setTime(parseFloat(ui.slider.value)); });
  ui.sweep.addEventListener('change', updateSweep);
  ui.placements.addEventListener('change', () => { placementGroup.visible = ui.placements.checked; });
  window.addEventListener('keydown', (e) => {
    if (e.target && e.target.tagName === 'INPUT' && e.target.type !== 'range') return;
    if (e.code === 'Space') { e.preventDefault(); ui.play.click(); }
    if (e.code === 'ArrowRight' || e.code === 'ArrowLeft') {
      const k = Math.min(Math.max(currentStep + (e.code === 'ArrowRight' ? 1 : -1), 0), data.steps.length - 1);
      playing = false; updatePlay(); setTime(data.steps[k].t0 + 1e-6);
    }
  });

  if (params.has('sweep')) ui.sweep.checked = params.get('sweep') === '1';
  if (params.has('placements')) ui.placements.checked = params.get('placements') !== '0';
  placementGroup.visible = ui.placements.checked;
  if (params.has('speed')) ui.speed.value = params.get('speed');
  document.body.dataset.rscDuration = duration.toFixed(3);
  if (params.has('t') || params.has('p')) {
    playing = params.get('play') === '1';
    setTime(params.has('t') ? parseFloat(params.get('t')) || 0
                            : (parseFloat(params.get('p')) || 0) * duration);
  } else {
    playing = params.get('play') !== '0';
    setTime(0);
  }
  updatePlay();

  function resize() {
    const w = ui.view.clientWidth, h = ui.view.clientHeight;
    renderer.setSize(w, h, false);
    renderer.domElement.style.width = w + 'px';
    renderer.domElement.style.height = h + 'px';
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', resize);
  resize();

  let last = performance.now();
  let frames = 0;
  function frame(now) {
    // A frame's timestamp is when the frame began, which can be earlier than
    // the performance.now() taken before it was requested: never step back.
    const dt = Math.min(0.1, Math.max(0, (now - last) / 1000));
    last = now;
    if (playing) {
      setTime(time + dt * parseFloat(ui.speed.value || '1'));
      if (time >= duration) { playing = false; updatePlay(); }
    }
    controls.update();
    renderer.render(scene, camera);
    if (++frames === 2) document.body.dataset.rscReady = '1';
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);
}

try {
  main();
} catch (e) {
  // Reported by the page's error hook (the HTML's first script), then shown.
  if (window.rscReportError) window.rscReportError(String(e && e.stack || e));
  else throw e;
}

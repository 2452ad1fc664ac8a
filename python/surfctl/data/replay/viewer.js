// surfctl replay viewer: draws one run from the JSON block #surfctl-replay-data with three.js
// (inlined before this script as the global THREE). Every pose was computed in Python from
// the C++ model (python/surfctl/replay.py); this file only places and animates what it is given.
(function () {
  "use strict";
  const data = JSON.parse(document.getElementById("surfctl-replay-data").textContent);
  const F = data.frames;
  const nFrames = F.time.length;
  const nLinks = data.scene.links.length;
  const $ = (id) => document.getElementById(id);

  // ------------------------------------------------------------------ renderer, camera
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(window.innerWidth, window.innerHeight);
  renderer.setClearColor(0xf4f5f7, 1);
  $("view").appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(40, window.innerWidth / window.innerHeight, 0.01, 100);
  camera.up.set(0, 0, 1);  // the world's z is up, as in the scenario files
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 0.75));
  const sun = new THREE.DirectionalLight(0xffffff, 0.55);
  sun.position.set(2, -3, 4);
  scene.add(sun);

  const mat = (color, extra) => new THREE.MeshPhongMaterial(Object.assign({ color: color, shininess: 30 }, extra || {}));
  const vec = (a) => new THREE.Vector3(a[0], a[1], a[2]);

  function indexedGeometry(positions, indices, colors) {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(positions, 3));
    if (colors) g.setAttribute("color", new THREE.Float32BufferAttribute(colors, 3));
    g.setIndex(indices);
    g.computeVertexNormals();
    return g;
  }

  // ------------------------------------------------------------------ the static scene
  const S = data.scene;
  const framed = [];  // what the first view must show
  if (S.surface) {
    const colors = [];
    for (const inRegion of S.surface.region_mask) {
      if (inRegion) colors.push(0.93, 0.55, 0.18); else colors.push(0.72, 0.74, 0.78);
    }
    const g = indexedGeometry(S.surface.positions, S.surface.indices, colors);
    // Slightly see-through: the tip centre and its reference run just under the surface when pressing.
    const surfaceMesh = new THREE.Mesh(g, mat(0xffffff, { vertexColors: true, side: THREE.DoubleSide,
                                                          transparent: true, opacity: 0.82 }));
    scene.add(surfaceMesh);
    framed.push(surfaceMesh);
    if (S.belt_outer) {
      const b = indexedGeometry(S.belt_outer.positions, S.surface.indices, null);
      scene.add(new THREE.Mesh(b, mat(0x2e9d5b, { transparent: true, opacity: 0.12, depthWrite: false,
                                                  side: THREE.DoubleSide })));
    }
  }
  for (const o of S.obstacles) {
    const m = new THREE.Mesh(new THREE.SphereGeometry(1, 32, 20), mat(0xc0392b, { transparent: true, opacity: 0.85 }));
    const R = o.rotation;
    const basis = new THREE.Matrix4().set(R[0][0], R[0][1], R[0][2], 0, R[1][0], R[1][1], R[1][2], 0,
                                          R[2][0], R[2][1], R[2][2], 0, 0, 0, 0, 1);
    m.quaternion.setFromRotationMatrix(basis);
    m.scale.set(o.semi_axes[0], o.semi_axes[1], o.semi_axes[2]);
    m.position.copy(vec(o.center));
    scene.add(m);
    framed.push(m);
  }

  function shapeMesh(shape, material) {
    let g;
    if (shape.type === "sphere") g = new THREE.SphereGeometry(shape.size[0], 24, 16);
    else if (shape.type === "box") g = new THREE.BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
    else if (shape.type === "cylinder") {
      g = new THREE.CylinderGeometry(shape.size[0], shape.size[0], shape.size[1], 28);
      g.rotateX(Math.PI / 2);  // three.js cylinders run along y, URDF ones along z
    } else g = indexedGeometry(shape.positions, shape.indices, null);
    const m = new THREE.Mesh(g, material);
    const T = new THREE.Matrix4();
    T.fromArray(shape.pose);  // column-major 4x4, the shape in its link frame
    T.decompose(m.position, m.quaternion, m.scale);
    return m;
  }

  const linkGroups = [];
  const sphereMaterial = mat(0x3b6fd1, { transparent: true, opacity: 0.45, depthWrite: false });
  const optionalSpheres = [];
  S.links.forEach((link, i) => {
    const group = new THREE.Group();
    const material = mat(i % 2 ? 0xdfe3ea : 0x9aa3b0);
    for (const shape of link.shapes) group.add(shapeMesh(shape, material));
    for (const s of link.spheres) {
      const m = new THREE.Mesh(new THREE.SphereGeometry(s.radius, 16, 12), sphereMaterial);
      m.position.copy(vec(s.center));
      group.add(m);
      // A link drawn by its shapes shows its body spheres only on request; one without
      // drawable geometry is drawn by them.
      if (link.shapes.length) { m.visible = false; optionalSpheres.push(m); }
    }
    scene.add(group);
    linkGroups.push(group);
  });
  $("spheres").addEventListener("change", (e) => {
    for (const m of optionalSpheres) m.visible = e.target.checked;
    render();
  });

  const tip = new THREE.Mesh(new THREE.SphereGeometry(Math.max(S.tip_radius, 0.004), 16, 12), mat(0x111111));
  scene.add(tip);
  const targetMark = new THREE.Mesh(new THREE.SphereGeometry(Math.max(S.tip_radius, 0.004) * 1.6, 16, 12),
                                    mat(0x6c3483, { transparent: true, opacity: 0.6 }));
  scene.add(targetMark);

  function polyline(points, material) {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(points.flat(), 3));
    const line = new THREE.Line(g, material);
    scene.add(line);
    return line;
  }
  const reference = polyline(data.reference, new THREE.LineDashedMaterial({ color: 0x6c3483, dashSize: 0.01,
                                                                            gapSize: 0.006 }));
  reference.computeLineDistances();
  const trail = polyline(F.tool, new THREE.LineBasicMaterial({ color: 0x1f77b4 }));
  const arrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, 0xd35400);
  for (const part of [arrow.line, arrow.cone]) {  // drawn over the tool that it runs along
    part.material.depthTest = false;
    part.renderOrder = 10;
  }
  scene.add(arrow);

  // ------------------------------------------------------------------ camera framing and controls
  F.links[0].forEach((v, j) => {  // the arm as in the first frame
    const g = linkGroups[Math.floor(j / 7)], c = j % 7;
    if (c < 3) g.position.setComponent(c, v); else g.quaternion[["x", "y", "z", "w"][c - 3]] = v;
  });
  scene.updateMatrixWorld(true);
  const box = new THREE.Box3();
  for (const o of framed.concat(linkGroups, [trail])) box.expandByObject(o);
  const center = box.getCenter(new THREE.Vector3());
  const radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 0.1);
  const az = -0.6, el = 0.45;  // from the +x, -y side and above: the usual view of a reaching arm
  camera.position.copy(center).add(new THREE.Vector3(Math.cos(el) * Math.cos(az), Math.cos(el) * Math.sin(az),
                                                     Math.sin(el)).multiplyScalar(radius * 1.9));
  camera.near = radius / 100;
  camera.far = radius * 20;
  camera.updateProjectionMatrix();
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(center);
  controls.update();
  controls.addEventListener("change", () => render());

  // ------------------------------------------------------------------ time
  const duration = F.time[nFrames - 1];
  const slider = $("slider");
  slider.max = String(nFrames - 1);
  let t = 0, frame = 0, playing = true, last = null;

  function frameAt(time) {  // the last frame at or before `time`
    let lo = 0, hi = nFrames - 1;
    if (time >= F.time[hi]) return hi;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (F.time[mid] <= time) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  function show(k) {
    frame = k;
    const L = F.links[k];
    for (let i = 0; i < nLinks; ++i) {
      const o = 7 * i;
      linkGroups[i].position.set(L[o], L[o + 1], L[o + 2]);
      linkGroups[i].quaternion.set(L[o + 3], L[o + 4], L[o + 5], L[o + 6]);
    }
    tip.position.copy(vec(F.tool[k]));
    targetMark.position.copy(vec(F.target[k]));
    trail.geometry.setDrawRange(0, k + 1);
    const f = vec(F.force[k]);
    const magnitude = f.length();
    arrow.visible = magnitude > 1e-3;
    if (arrow.visible) {
      const length = magnitude * S.force_scale;
      // The force the tool applies to the surface, drawn ending at the tip so that it stays outside.
      const direction = f.clone().normalize();
      arrow.position.copy(tip.position).addScaledVector(direction, -length);
      arrow.setDirection(direction);
      arrow.setLength(length, Math.min(0.3 * length, 0.03), Math.min(0.15 * length, 0.015));
    }
    const phase = data.phase_names[String(F.phase[k])] || String(F.phase[k]);
    const mode = F.mode[k] === 1 ? "B (belt)" : "A (approach)";
    $("time").textContent = F.time[k].toFixed(2) + " s / " + duration.toFixed(2) + " s";
    $("phase").textContent = phase;
    $("mode").textContent = mode;
    $("force").textContent = magnitude.toFixed(2) + " N (normal " + F.normal_force[k].toFixed(2) + " N)";
    slider.value = String(k);
    document.body.dataset.frame = String(k);
  }

  function render() { renderer.render(scene, camera); }

  function setPlaying(on) {
    playing = on;
    $("play").textContent = on ? "pause" : "play";
    last = null;
    if (on) requestAnimationFrame(tick);
  }

  function tick(now) {
    if (!playing) return;
    if (last !== null) {
      t += (now - last) / 1000 * Number($("speed").value);
      if (t > duration) t = 0;  // loop
    }
    last = now;
    const k = frameAt(t);
    if (k !== frame) show(k);
    render();
    requestAnimationFrame(tick);
  }

  function seek(time) {
    t = Math.min(Math.max(time, 0), duration);
    show(frameAt(t));
    render();
  }

  $("play").addEventListener("click", () => setPlaying(!playing));
  slider.addEventListener("input", () => { setPlaying(false); t = F.time[Number(slider.value)]; show(Number(slider.value)); render(); });
  window.addEventListener("resize", () => {
    camera.aspect = window.innerWidth / window.innerHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
    render();
  });

  function hashTime() {  // "#t=SECONDS": open paused at that time
    const m = /(?:^#|&)t=([0-9.eE+-]+)/.exec(window.location.hash);
    return m && isFinite(Number(m[1])) ? Number(m[1]) : null;
  }
  window.addEventListener("hashchange", () => {
    const h = hashTime();
    if (h !== null) { setPlaying(false); seek(h); }
  });

  $("title").textContent = data.title;
  $("scale").textContent = (100 * S.force_scale).toPrecision(3) + " cm per N";
  const start = hashTime();
  seek(start === null ? 0 : start);
  setPlaying(start === null);
  document.body.dataset.replayReady = "1";
})();

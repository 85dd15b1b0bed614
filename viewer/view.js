// skelgraph view: the page's script. It runs as an inline module in the HTML file that
// `skelgraph view` writes; three.js travels base64-encoded in the same file and is imported
// from blob: URLs, so the page needs no network and no server.

const $ = (id) => document.getElementById(id);
const data = JSON.parse($('sg-data').textContent);

// Colours (sRGB). The test of the page looks for EDGE and PATH in a screenshot.
const COLOURS = {
  background: 0x0f131a,
  node: 0x4f8cff,
  gate: 0xffa53d,
  edge: 0xd9dee7,
  path: 0xff3d8b,
  polyhedra: 0x8f7bff,
};
// Height ramp for the map points: blue, teal, green, yellow, red (same as `skelgraph render`).
const RAMP = [[49, 54, 149], [54, 144, 192], [102, 189, 99], [250, 200, 60], [215, 48, 39]];

function rampColour(t) {
  const n = RAMP.length - 1;
  const x = Math.min(Math.max(t, 0), 1) * n;
  const i = Math.min(Math.floor(x), n - 1);
  const f = x - i;
  return RAMP[i].map((a, k) => a + (RAMP[i + 1][k] - a) * f);
}

function bytesFromBase64(text) {
  const binary = atob(text.trim());
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

// three.js r171+ is two files: three.module.min.js imports ./three.core.min.js. Both are
// turned into blob: URLs; the module's import specifier is pointed at the core's URL.
async function importThree() {
  const decoder = new TextDecoder();
  let source = decoder.decode(bytesFromBase64($('sg-three-module').textContent));
  const coreText = $('sg-three-core').textContent.trim();
  const coreName = data.three.core_name;
  if (coreText && coreName) {
    const coreUrl = URL.createObjectURL(
        new Blob([bytesFromBase64(coreText)], {type: 'text/javascript'}));
    for (const quote of ['"', "'"]) {
      source = source.split(quote + './' + coreName + quote).join(JSON.stringify(coreUrl));
    }
  }
  const url = URL.createObjectURL(new Blob([source], {type: 'text/javascript'}));
  return import(url);
}

// Quantized xyz (uint16, little-endian) -> Float32Array relative to `center`.
function dequantize(q, center) {
  const raw = bytesFromBase64(q.data);
  const view = new DataView(raw.buffer);
  const n = raw.length / 6;
  const out = new Float32Array(n * 3);
  for (let i = 0; i < n; ++i) {
    for (let k = 0; k < 3; ++k) {
      out[3 * i + k] = q.origin[k] + view.getUint16(6 * i + 2 * k, true) * q.step[k] - center[k];
    }
  }
  return out;
}

function uint32FromBase64(text) {
  const raw = bytesFromBase64(text);
  const view = new DataView(raw.buffer);
  const out = new Uint32Array(raw.length / 4);
  for (let i = 0; i < out.length; ++i) out[i] = view.getUint32(4 * i, true);
  return out;
}

function fmt(x, digits = 2) {
  return Number(x).toLocaleString('en-US', {minimumFractionDigits: digits, maximumFractionDigits: digits});
}
function fmtInt(x) { return Number(x).toLocaleString('en-US'); }
function hex(c) { return '#' + c.toString(16).padStart(6, '0'); }

// ---------------------------------------------------------------- orbit controls (z up)

class Orbit {
  constructor(THREE, camera, dom, onChange) {
    this.THREE = THREE;
    this.camera = camera;
    this.dom = dom;
    this.onChange = onChange;
    this.target = new THREE.Vector3();
    this.radius = 10;
    this.azimuth = 0;  // around +z, from +x
    this.polar = 1;    // from +z
    this.pointers = new Map();
    this.mode = null;
    dom.addEventListener('pointerdown', (e) => this.down(e));
    dom.addEventListener('pointermove', (e) => this.move(e));
    dom.addEventListener('pointerup', (e) => this.up(e));
    dom.addEventListener('pointercancel', (e) => this.up(e));
    dom.addEventListener('wheel', (e) => this.wheel(e), {passive: false});
    dom.addEventListener('contextmenu', (e) => e.preventDefault());
  }
  set(target, radius, azimuth, polar) {
    this.target.copy(target);
    this.radius = radius;
    this.azimuth = azimuth;
    this.polar = polar;
    this.update();
  }
  update() {
    this.polar = Math.min(Math.max(this.polar, 1e-3), Math.PI - 1e-3);
    const s = Math.sin(this.polar);
    const offset = new this.THREE.Vector3(
        s * Math.cos(this.azimuth), s * Math.sin(this.azimuth), Math.cos(this.polar));
    this.camera.position.copy(this.target).addScaledVector(offset, this.radius);
    this.camera.lookAt(this.target);
    this.onChange();
  }
  down(e) {
    this.dom.setPointerCapture(e.pointerId);
    this.pointers.set(e.pointerId, {x: e.clientX, y: e.clientY});
    if (this.pointers.size === 2) {
      this.mode = 'pinch';
      this.pinch = this.spread();
    } else {
      this.mode = (e.button === 2 || e.button === 1 || e.shiftKey) ? 'pan' : 'rotate';
    }
  }
  spread() {
    const [a, b] = [...this.pointers.values()];
    return {d: Math.hypot(a.x - b.x, a.y - b.y), x: (a.x + b.x) / 2, y: (a.y + b.y) / 2};
  }
  move(e) {
    const last = this.pointers.get(e.pointerId);
    if (!last) return;
    const dx = e.clientX - last.x;
    const dy = e.clientY - last.y;
    last.x = e.clientX;
    last.y = e.clientY;
    if (this.mode === 'pinch' && this.pointers.size === 2) {
      const now = this.spread();
      if (this.pinch.d > 0 && now.d > 0) this.radius *= this.pinch.d / now.d;
      this.panBy(now.x - this.pinch.x, now.y - this.pinch.y);
      this.pinch = now;
      this.update();
    } else if (this.mode === 'rotate') {
      this.azimuth -= dx * 0.006;
      this.polar -= dy * 0.006;
      this.update();
    } else if (this.mode === 'pan') {
      this.panBy(dx, dy);
      this.update();
    }
  }
  panBy(dx, dy) {
    const h = this.dom.clientHeight || 1;
    const perPixel = 2 * this.radius * Math.tan((this.camera.fov * Math.PI) / 360) / h;
    const right = new this.THREE.Vector3().setFromMatrixColumn(this.camera.matrix, 0);
    const up = new this.THREE.Vector3().setFromMatrixColumn(this.camera.matrix, 1);
    this.target.addScaledVector(right, -dx * perPixel).addScaledVector(up, dy * perPixel);
  }
  up(e) {
    this.pointers.delete(e.pointerId);
    this.mode = this.pointers.size === 1 ? 'rotate' : null;
  }
  wheel(e) {
    e.preventDefault();
    const scale = e.deltaMode === 1 ? 16 : 1;
    this.radius *= Math.exp(Math.max(-100, Math.min(100, e.deltaY * scale)) * 0.0015);
    this.update();
  }
}

// ---------------------------------------------------------------- scene

async function main() {
  const THREE = await importThree();
  const center = data.center;
  const canvas = $('sg-canvas');
  const renderer = new THREE.WebGLRenderer({canvas, antialias: true});
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(COLOURS.background);
  const lo = data.bounds.min.map((v, k) => v - center[k]);
  const hi = data.bounds.max.map((v, k) => v - center[k]);
  const diag = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
  const camera = new THREE.PerspectiveCamera(45, 1, diag / 2000, diag * 20);
  camera.up.set(0, 0, 1);
  scene.add(camera);
  // Lambert divides by pi: these give about 1.2 x the base colour facing the camera.
  scene.add(new THREE.AmbientLight(0xffffff, 1.6));
  const headlight = new THREE.DirectionalLight(0xffffff, 2.2);
  headlight.position.set(0.3, 0.6, 1);
  camera.add(headlight);

  const layers = {};

  // Map points, coloured by height.
  if (data.points && data.points.count > 0) {
    const positions = dequantize(data.points, center);
    const colours = new Float32Array(positions.length);
    const [z0, z1] = data.z_range;
    const span = z1 - z0 > 1e-9 ? z1 - z0 : 1;
    const lut = [];
    const c = new THREE.Color();
    for (let i = 0; i < 256; ++i) {
      const [r, g, b] = rampColour(i / 255);
      c.setRGB(r / 255, g / 255, b / 255, THREE.SRGBColorSpace);
      lut.push([c.r * 0.6, c.g * 0.6, c.b * 0.6]);  // dimmed: the graph stands out
    }
    for (let i = 0; i < positions.length / 3; ++i) {
      const t = (positions[3 * i + 2] + center[2] - z0) / span;
      const [r, g, b] = lut[Math.max(0, Math.min(255, Math.round(t * 255)))];
      colours[3 * i] = r;
      colours[3 * i + 1] = g;
      colours[3 * i + 2] = b;
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
    const material = new THREE.PointsMaterial({size: 2, sizeAttenuation: false, vertexColors: true});
    layers.points = new THREE.Points(geometry, material);
    scene.add(layers.points);
  }

  // Vertices and edges.
  const vp = data.vertices.positions;
  const kinds = data.vertices.kinds;
  const vertex = (i) => new THREE.Vector3(vp[3 * i] - center[0], vp[3 * i + 1] - center[1], vp[3 * i + 2] - center[2]);
  const edges = data.edges;
  const lengths = [];
  {
    const positions = new Float32Array(edges.length * 3);
    for (let e = 0; e < edges.length; ++e) {
      const p = vertex(edges[e]);
      positions.set([p.x, p.y, p.z], 3 * e);
      if (e % 2 === 1) lengths.push(p.distanceTo(vertex(edges[e - 1])));
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    layers.edges = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({color: COLOURS.edge}));
    scene.add(layers.edges);
  }
  lengths.sort((a, b) => a - b);
  const typical = lengths.length ? lengths[Math.floor(lengths.length / 2)] : diag / 50;
  const baseRadius = Math.min(Math.max(0.15 * typical, diag / 1500), diag / 50);

  const sphere = new THREE.SphereGeometry(1, 18, 12);
  function instanced(indices, colour, radius) {
    const mesh = new THREE.InstancedMesh(sphere, new THREE.MeshLambertMaterial({color: colour}), Math.max(indices.length, 1));
    mesh.count = indices.length;
    mesh.userData.radius = radius;
    mesh.userData.centres = indices.map(vertex);
    return mesh;
  }
  function placeSpheres(mesh, scale) {
    const m = new THREE.Matrix4();
    const r = mesh.userData.radius * scale;
    mesh.userData.centres.forEach((p, i) => {
      m.makeScale(r, r, r).setPosition(p);
      mesh.setMatrixAt(i, m);
    });
    mesh.instanceMatrix.needsUpdate = true;
    mesh.computeBoundingSphere();
  }
  const nodeIds = [];
  const gateIds = [];
  for (let i = 0; i < kinds.length; ++i) (kinds[i] === 'n' ? nodeIds : gateIds).push(i);
  layers.nodes = instanced(nodeIds, COLOURS.node, baseRadius);
  layers.gates = instanced(gateIds, COLOURS.gate, baseRadius * 0.75);
  scene.add(layers.nodes, layers.gates);

  // The planned path: a flat-coloured tube (cylinders and joint spheres) with end markers.
  let pathParts = null;
  if (data.path && data.path.waypoints.length >= 3) {
    const w = data.path.waypoints;
    const pts = [];
    for (let i = 0; i < w.length; i += 3) pts.push(new THREE.Vector3(w[i] - center[0], w[i + 1] - center[1], w[i + 2] - center[2]));
    const material = new THREE.MeshBasicMaterial({color: COLOURS.path});
    const segments = Math.max(pts.length - 1, 1);
    const tube = new THREE.InstancedMesh(new THREE.CylinderGeometry(1, 1, 1, 14, 1, true), material, segments);
    const joints = new THREE.InstancedMesh(sphere, material, pts.length);
    const ends = new THREE.InstancedMesh(sphere, material, 2);
    layers.path = new THREE.Group();
    layers.path.add(tube, joints, ends);
    scene.add(layers.path);
    pathParts = {pts, tube, joints, ends};
  }
  function placePath(scale) {
    if (!pathParts) return;
    const {pts, tube, joints, ends} = pathParts;
    const r = baseRadius * 0.55 * scale;
    const m = new THREE.Matrix4();
    const q = new THREE.Quaternion();
    const yAxis = new THREE.Vector3(0, 1, 0);
    tube.count = 0;
    for (let i = 0; i + 1 < pts.length; ++i) {
      const d = new THREE.Vector3().subVectors(pts[i + 1], pts[i]);
      const len = d.length();
      if (len <= 0) continue;
      q.setFromUnitVectors(yAxis, d.clone().divideScalar(len));
      m.compose(pts[i].clone().addScaledVector(d, 0.5), q, new THREE.Vector3(r, len, r));
      tube.setMatrixAt(tube.count++, m);
    }
    pts.forEach((p, i) => joints.setMatrixAt(i, m.makeScale(r, r, r).setPosition(p)));
    [pts[0], pts[pts.length - 1]].forEach((p, i) => ends.setMatrixAt(i, m.makeScale(2.4 * r, 2.4 * r, 2.4 * r).setPosition(p)));
    for (const mesh of [tube, joints, ends]) {
      mesh.instanceMatrix.needsUpdate = true;
      mesh.computeBoundingSphere();
    }
  }

  // Polyhedra as wireframes.
  if (data.polyhedra && data.polyhedra.count > 0) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(dequantize(data.polyhedra.vertices, center), 3));
    geometry.setIndex(new THREE.BufferAttribute(uint32FromBase64(data.polyhedra.edges), 1));
    layers.polyhedra = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({
      color: COLOURS.polyhedra, transparent: true, opacity: 0.35, depthWrite: false}));
    layers.polyhedra.visible = data.polyhedra.visible !== false;
    scene.add(layers.polyhedra);
  }

  // Rendering on demand.
  let queued = false;
  const render = () => { queued = false; renderer.render(scene, camera); };
  const requestRender = () => { if (!queued) { queued = true; requestAnimationFrame(render); } };
  const panel = $('sg-panel');
  function resize() {
    const w = window.innerWidth;
    const h = window.innerHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    // Centre the scene in the part of the window the panel leaves free.
    const shift = panel.classList.contains('collapsed') || w < 700 ? 0 : (panel.offsetWidth + 12) / 2;
    camera.setViewOffset(w, h, -shift, 0, w, h);
    camera.updateProjectionMatrix();
    requestRender();
  }
  const controls = new Orbit(THREE, camera, canvas, requestRender);

  // Standard views framing the content's bounding sphere.
  const target = new THREE.Vector3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
  // Camera distance that frames the content: its bounding sphere for the 3D view, its x-y
  // (top) or x-z (side) rectangle for the others.
  function fitRadius(which) {
    const t = Math.tan((camera.fov * Math.PI) / 360);
    const free = panel.classList.contains('collapsed') || window.innerWidth < 700 ? 0 : panel.offsetWidth + 24;
    const aspect = Math.max(window.innerWidth - free, 200) / window.innerHeight;
    const ex = hi[0] - lo[0], ey = hi[1] - lo[1], ez = hi[2] - lo[2];
    if (which === 'top') return 1.06 * Math.max(ey / 2, ex / 2 / aspect) / t + ez / 2;
    if (which === 'side') return 1.1 * Math.max(ez / 2, ex / 2 / aspect) / t + ey / 2;
    return 1.2 * (diag / 2) / (t * Math.min(aspect, 1));  // perspective: near corners loom
  }
  const views = {
    '3d': () => controls.set(target, fitRadius('3d'), -Math.PI / 2 - 0.5, 0.75),
    top: () => controls.set(target, fitRadius('top'), -Math.PI / 2, 1e-3),
    side: () => controls.set(target, fitRadius('side'), -Math.PI / 2, Math.PI / 2),
  };
  $('sg-view-3d').onclick = views['3d'];
  $('sg-view-top').onclick = views.top;
  $('sg-view-side').onclick = views.side;

  // ------------------------------------------------------------ panel

  $('sg-map').textContent = data.map || '';
  const ul = $('sg-layers');
  function addLayer(key, label, swatchClass, colour, count, checked = true) {
    if (!layers[key]) return;
    const li = document.createElement('li');
    const lab = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = checked;
    box.dataset.layer = key;
    layers[key].visible = checked;
    box.onchange = () => { layers[key].visible = box.checked; requestRender(); };
    const swatch = document.createElement('span');
    swatch.className = 'swatch ' + swatchClass;
    if (colour === null) {
      swatch.style.background = 'linear-gradient(90deg,' + RAMP.map((c) => 'rgb(' + c.join(',') + ')').join(',') + ')';
    } else {
      swatch.style.background = hex(colour);
      swatch.style.borderColor = hex(colour);
    }
    const name = document.createElement('span');
    name.textContent = label;
    lab.append(box, swatch, name);
    const c = document.createElement('span');
    c.className = 'count';
    c.textContent = count;
    li.append(lab, c);
    ul.append(li);
  }
  const counts = data.counts;
  addLayer('points', 'points', '', null,
      counts.shown_points < counts.map_points ? fmtInt(counts.shown_points) + ' / ' + fmtInt(counts.map_points) : fmtInt(counts.map_points));
  addLayer('nodes', 'nodes', 'dot', COLOURS.node, fmtInt(counts.nodes));
  addLayer('gates', 'gates', 'dot', COLOURS.gate, fmtInt(counts.gates));
  addLayer('edges', 'edges', 'line', COLOURS.edge, fmtInt(counts.edges));
  if (data.path) addLayer('path', 'path', 'thick', COLOURS.path, fmt(data.path.length_m) + ' m');
  if (data.polyhedra) addLayer('polyhedra', 'polyhedra', 'wire', COLOURS.polyhedra, fmtInt(data.polyhedra.count), layers.polyhedra.visible);
  if (layers.points) {
    $('sg-ramp').querySelector('i').style.background = 'linear-gradient(90deg,' + RAMP.map((c) => 'rgb(' + c.join(',') + ')').join(',') + ')';
    $('sg-ramp-lo').textContent = 'z ' + fmt(data.z_range[0], 1);
    $('sg-ramp-hi').textContent = fmt(data.z_range[1], 1) + ' m';
  } else {
    $('sg-ramp').hidden = true;
  }

  function table(id, rows) {
    const t = $(id);
    for (const [name, value, sub] of rows) {
      const tr = document.createElement('tr');
      if (sub) tr.className = 'sub';
      const a = document.createElement('td');
      const b = document.createElement('td');
      a.textContent = name;
      b.textContent = value;
      tr.append(a, b);
      t.append(tr);
    }
  }
  const countRows = [
    ['vertices', fmtInt(counts.vertices)],
    ['nodes', fmtInt(counts.nodes)],
    ['gates', fmtInt(counts.gates)],
    ['edges', fmtInt(counts.edges)],
    ['components', fmtInt(counts.components)],
    ['complete', data.complete ? 'yes' : 'no (stopped early)'],
  ];
  if (data.path) countRows.push(['path', fmt(data.path.length_m) + ' m, ' + data.path.waypoints.length / 3 + ' waypoints']);
  table('sg-counts', countRows);
  if (data.timings_s.length) {
    table('sg-timings', data.timings_s.map(([name, s]) => {
      const dot = name.indexOf('.');
      return [dot >= 0 ? name.slice(dot + 1) : name, fmt(s, 3) + ' s', dot >= 0];
    }));
  } else {
    table('sg-timings', [['not recorded', '']]);
  }
  $('sg-version').textContent = 'skelgraph ' + data.version + ' \u00b7 three.js ' + data.three.version +
      (counts.shown_points < counts.map_points ? ' \u00b7 ' + fmtInt(counts.shown_points) + ' of ' + fmtInt(counts.map_points) + ' map points shown' : '');

  // Start-up options in the URL's fragment, e.g. view.html#view=top&show=polyhedra&hide=points
  const options = new URLSearchParams(location.hash.slice(1));

  // Height slice: clipping planes on everything.
  const zLo = data.bounds.min[2];
  const zHi = data.bounds.max[2];
  const pad = Math.max((zHi - zLo) * 0.01, 0.01);
  const below = new THREE.Plane(new THREE.Vector3(0, 0, 1), 0);
  const above = new THREE.Plane(new THREE.Vector3(0, 0, -1), 0);
  renderer.clippingPlanes = [below, above];
  const zmin = $('sg-zmin');
  const zmax = $('sg-zmax');
  for (const input of [zmin, zmax]) {
    input.min = (zLo - pad).toFixed(2);
    input.max = (zHi + pad).toFixed(2);
    input.step = Math.max((zHi - zLo) / 200, 0.01).toFixed(2);
  }
  zmin.value = zmin.min;
  zmax.value = zmax.max;
  // The band the page opens on: the one `skelgraph view` chose (under a building's ceiling,
  // whose slab of points would hide the graph from above), or #slice=all / #slice=LO,HI.
  let band = data.slice ? [data.slice.min, data.slice.max] : [null, null];
  const sliceOption = options.get('slice');
  if (sliceOption === 'all') {
    band = [null, null];
  } else if (sliceOption) {
    const parts = sliceOption.split(',').map(Number);
    if (parts.length === 2 && parts.every(Number.isFinite)) band = parts;
  }
  if (band[0] !== null) zmin.value = band[0];
  if (band[1] !== null) zmax.value = band[1];
  $('sg-slice-note').hidden = !(data.slice && !sliceOption);
  function slice(changed) {
    let a = Number(zmin.value);
    let b = Number(zmax.value);
    if (a > b) {
      if (changed === zmin) zmax.value = b = a;
      else zmin.value = a = b;
    }
    below.constant = -(a - center[2]);
    above.constant = b - center[2];
    $('sg-zmin-v').textContent = fmt(a) + ' m';
    $('sg-zmax-v').textContent = fmt(b) + ' m';
    requestRender();
  }
  zmin.oninput = () => slice(zmin);
  zmax.oninput = () => slice(zmax);
  slice(null);

  const psize = $('sg-psize');
  const vsize = $('sg-vsize');
  function sizes() {
    if (layers.points) layers.points.material.size = Number(psize.value);
    placeSpheres(layers.nodes, Number(vsize.value));
    placeSpheres(layers.gates, Number(vsize.value));
    placePath(Number(vsize.value));
    $('sg-psize-v').textContent = psize.value + ' px';
    $('sg-vsize-v').textContent = '\u00d7' + vsize.value;
    requestRender();
  }
  psize.oninput = sizes;
  vsize.oninput = sizes;
  sizes();

  $('sg-collapse').onclick = () => {
    panel.classList.toggle('collapsed');
    $('sg-collapse').innerHTML = panel.classList.contains('collapsed') ? '+' : '&#x2212;';
    resize();
  };
  window.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLInputElement && e.target.type !== 'checkbox') return;
    if (e.key === 't') views.top();
    else if (e.key === 's') views.side();
    else if (e.key === 'r') views['3d']();
    else if (e.key === 'h') $('sg-collapse').click();
  });
  window.addEventListener('resize', resize);

  for (const [key, visible] of [['show', true], ['hide', false]]) {
    for (const name of (options.get(key) || '').split(',')) {
      const box = document.querySelector('#sg-layers input[data-layer="' + name + '"]');
      if (box && box.checked !== visible) box.click();
    }
  }

  resize();
  (views[options.get('view')] || views['3d'])();
  render();
  console.log('skelgraph view: ready (' + counts.vertices + ' vertices, ' + counts.edges + ' edges, ' +
      counts.shown_points + ' points' + (data.path ? ', path' : '') + ')');
}

main().catch((e) => console.error('skelgraph view failed:', e && e.stack ? e.stack : e));

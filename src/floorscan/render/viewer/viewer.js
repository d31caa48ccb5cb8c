// plan.html's viewer: the plan drawing (inline SVG) with pan, zoom, layers and levels; the numbers
// of a room or wall on click; a 3D view of the walls, extruded with their openings, over the
// thinned scan (three.js). With "#selfcheck" in the address it writes what it shows into
// <pre id="selfcheck"> as JSON, for the browser test.
(function () {
  'use strict';
  const errors = [];
  window.addEventListener('error', (e) => errors.push(String(e.message || e)));
  window.addEventListener('unhandledrejection', (e) => errors.push(String(e.reason)));

  const data = JSON.parse(document.getElementById('plan-data').textContent);
  const svg = document.querySelector('#svg-host svg');
  const host = document.getElementById('svg-host');
  const cm = data.units === 'cm';
  const len = (v) => (v === null || v === undefined || !isFinite(v)) ? '?'
      : (cm ? Math.round(v * 100) + ' cm' : v.toFixed(2) + ' m');
  const area = (v) => (isFinite(v) ? v.toFixed(2) : '?') + ' m\u00b2';
  const pct = (v) => (isFinite(v) ? Math.round(v * 100) : '?') + ' %';
  const levelOf = (index) => data.levels.find((l) => l.index === index);

  // ---- Pan and zoom: the SVG's viewBox follows the pointer and the wheel. ----
  const home = svg.viewBox.baseVal;
  const fitView = { x: home.x, y: home.y, w: home.width, h: home.height };
  let view = Object.assign({}, fitView);
  function setView(v) {
    view = v;
    svg.setAttribute('viewBox', `${v.x} ${v.y} ${v.w} ${v.h}`);
  }
  function toSvg(clientX, clientY) {
    const m = svg.getScreenCTM();
    if (!m) return { x: 0, y: 0 };
    const p = new DOMPoint(clientX, clientY).matrixTransform(m.inverse());
    return { x: p.x, y: p.y };
  }
  host.addEventListener('wheel', (e) => {
    e.preventDefault();
    const k = Math.exp(e.deltaY * 0.0015);
    const p = toSvg(e.clientX, e.clientY);
    setView({ x: p.x - (p.x - view.x) * k, y: p.y - (p.y - view.y) * k, w: view.w * k, h: view.h * k });
  }, { passive: false });
  let drag = null;
  host.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY, view: Object.assign({}, view), moved: false };
    host.setPointerCapture(e.pointerId);
  });
  host.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const m = svg.getScreenCTM();
    if (!m) return;
    const dx = (e.clientX - drag.x) / m.a, dy = (e.clientY - drag.y) / m.d;
    if (Math.abs(e.clientX - drag.x) + Math.abs(e.clientY - drag.y) > 3) {
      drag.moved = true;
      host.classList.add('dragging');
    }
    if (drag.moved) setView({ x: drag.view.x - dx, y: drag.view.y - dy, w: view.w, h: view.h });
  });
  host.addEventListener('pointerup', (e) => {
    const clicked = drag && !drag.moved;
    drag = null;
    host.classList.remove('dragging');
    if (clicked) {
      const under = document.elementFromPoint(e.clientX, e.clientY);
      if (under) select(under);
    }
  });
  document.getElementById('fit').addEventListener('click', () => setView(Object.assign({}, fitView)));

  // ---- Selection: a room's or a wall's numbers. ----
  const info = document.getElementById('selection');
  function show(title, rows) {
    info.innerHTML = '';
    const h = document.createElement('h2');
    h.textContent = title;
    const dl = document.createElement('dl');
    for (const [k, v] of rows) {
      const dt = document.createElement('dt');
      dt.textContent = k;
      const dd = document.createElement('dd');
      dd.textContent = v;
      dl.append(dt, dd);
    }
    info.append(h, dl);
  }
  function mark(elements) {
    for (const el of svg.querySelectorAll('.selected')) el.classList.remove('selected');
    for (const el of elements) el.classList.add('selected');
    for (const tr of document.querySelectorAll('#rooms-list tr.selected')) tr.classList.remove('selected');
  }
  function showRoom(level, index) {
    const r = level.rooms[index];
    if (!r) return;
    const g = svg.querySelector(`g.level[data-level="${level.index}"]`);
    mark(g ? g.querySelectorAll(`[data-room="${index}"]`) : []);
    const row = document.querySelector(`#rooms-list tr[data-level="${level.index}"][data-room="${index}"]`);
    if (row) row.classList.add('selected');
    const ceiling = r.ceiling_max_m - r.ceiling_min_m > 0.05
      ? `${len(r.ceiling_height_m)} (${len(r.ceiling_min_m)} to ${len(r.ceiling_max_m)})` : len(r.ceiling_height_m);
    show(r.name || r.id, [['Level', level.name], ['Area', area(r.area_m2)],
      ['Width × length', `${len(r.width_m)} × ${len(r.length_m)}`], ['Perimeter', len(r.perimeter_m)],
      ['Ceiling height', ceiling], ['Corners', String(r.polygon.length)]]);
  }
  function showWall(level, index) {
    const w = level.walls[index];
    if (!w) return;
    const g = svg.querySelector(`g.level[data-level="${level.index}"]`);
    mark(g ? g.querySelectorAll(`[data-wall="${index}"]`) : []);
    const openings = level.openings.filter((o) => o.wall === w.id)
      .map((o) => `${o.type} ${len(o.width_m)}`).join(', ') || 'none';
    show(`Wall ${w.id}`, [['Level', level.name], ['Length', len(w.length_m)],
      ['Thickness', w.thickness_m === null ? `not measured (drawn ${len(data.default_wall_thickness_m)})` : len(w.thickness_m)],
      ['Height', len(w.height_m)], ['Seen in the scan', pct(w.observed_fraction)], ['Openings', openings]]);
  }
  function select(el) {
    const item = el.closest('[data-room], [data-wall]');
    const g = el.closest('g.level');
    if (!item || !g) return;
    const level = levelOf(Number(g.dataset.level));
    if (!level) return;
    if (item.dataset.room !== undefined) showRoom(level, Number(item.dataset.room));
    else showWall(level, Number(item.dataset.wall));
  }

  // ---- The rooms list. ----
  const tbody = document.querySelector('#rooms-list tbody');
  for (const level of data.levels) {
    level.rooms.forEach((r, i) => {
      const tr = document.createElement('tr');
      tr.dataset.level = level.index;
      tr.dataset.room = i;
      for (const v of [level.name, r.name || r.id, area(r.area_m2), `${len(r.width_m)} × ${len(r.length_m)}`, len(r.ceiling_height_m)]) {
        const td = document.createElement('td');
        td.textContent = v;
        tr.append(td);
      }
      tr.addEventListener('click', () => showRoom(level, i));
      tbody.append(tr);
    });
  }

  // ---- Layers and levels. ----
  const layerState = { dimensions: true, labels: true, rooms: true, underlay: false, observed: false, points: true };
  function applyLayers() {
    for (const name of ['dimensions', 'labels', 'rooms', 'underlay', 'observed']) {
      for (const g of svg.querySelectorAll(`g[data-layer="${name}"]`)) g.style.display = layerState[name] ? '' : 'none';
    }
    for (const g of svg.querySelectorAll('g[data-layer="walls"]')) g.style.display = layerState.observed ? 'none' : '';
    model.recolour(layerState.observed);
    model.showPoints(layerState.points);
    model.render();
  }
  for (const box of document.querySelectorAll('#layers input')) {
    box.addEventListener('change', () => { layerState[box.dataset.toggle] = box.checked; applyLayers(); });
  }
  const levelBoxes = document.getElementById('levels');
  for (const level of data.levels) {
    const label = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = true;
    box.dataset.level = level.index;
    box.addEventListener('change', () => {
      const g = svg.querySelector(`g.level[data-level="${level.index}"]`);
      if (g) g.style.display = box.checked ? '' : 'none';
      model.showLevel(level.index, box.checked);
      model.render();
    });
    label.append(box, ' ' + level.name);
    levelBoxes.append(label);
  }

  // ---- 3D: walls extruded with their openings, over the thinned scan. ----
  const model = build3d();
  applyLayers();

  function wallPieces(level, w) {
    // Solid pieces along the wall (s from its start): full height between openings, the sill
    // below and the lintel above each opening.
    const dx = w.end[0] - w.start[0], dy = w.end[1] - w.start[1];
    const length = Math.hypot(dx, dy);
    const height = w.height_m > 0 ? w.height_m : Math.max(2.0, level.ceiling_z - level.floor_z);
    const gaps = level.openings.filter((o) => o.wall === w.id).map((o) => {
      const s = ((o.center[0] - w.start[0]) * dx + (o.center[1] - w.start[1]) * dy) / length;
      return { s0: Math.max(0, s - o.width_m / 2), s1: Math.min(length, s + o.width_m / 2),
        bottom: Math.max(0, o.bottom_m), top: Math.min(height, o.top_m > 0 ? o.top_m : height) };
    }).sort((a, b) => a.s0 - b.s0);
    const pieces = [];
    let cursor = 0;
    for (const g of gaps) {
      if (g.s0 > cursor) pieces.push({ s0: cursor, s1: g.s0, z0: 0, z1: height });
      if (g.bottom > 0.01) pieces.push({ s0: g.s0, s1: g.s1, z0: 0, z1: g.bottom });
      if (g.top < height - 0.01) pieces.push({ s0: g.s0, s1: g.s1, z0: g.top, z1: height });
      cursor = Math.max(cursor, g.s1);
    }
    if (cursor < length) pieces.push({ s0: cursor, s1: length, z0: 0, z1: height });
    return { pieces, length, angle: Math.atan2(dy, dx) };
  }

  function decodePoints(p) {
    if (!p || !p.count) return new Float32Array(0);
    const bytes = Uint8Array.from(atob(p.data), (c) => c.charCodeAt(0));
    const dv = new DataView(bytes.buffer);
    const out = new Float32Array(p.count * 3);
    for (let i = 0; i < p.count * 3; ++i) out[i] = dv.getInt16(2 * i, true) * p.scale + p.offset[i % 3];
    return out;
  }

  function observedColour(f) {
    const lo = [0.80, 0.16, 0.12], mid = [0.93, 0.60, 0.10], hi = [0.13, 0.55, 0.28];
    const t = Math.min(1, Math.max(0, isFinite(f) ? f : 0));
    const [a, b, u] = t < 0.5 ? [lo, mid, t / 0.5] : [mid, hi, (t - 0.5) / 0.5];
    return new THREE.Color(a[0] + (b[0] - a[0]) * u, a[1] + (b[1] - a[1]) * u, a[2] + (b[2] - a[2]) * u);
  }

  function build3d() {
    const canvas = document.getElementById('model-canvas');
    let renderer = null;
    try {
      renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    } catch (e) {
      document.getElementById('model-hint').textContent = 'No WebGL in this browser: ' + e.message;
    }
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xeef0f3);
    // The 3D view is turned like the drawing of the first level, so both read the same way.
    const turn = new THREE.Group();
    turn.rotation.z = (data.levels.length ? data.levels[0].drawing_rotation_deg : 0) * Math.PI / 180;
    scene.add(turn);
    scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    const sun = new THREE.DirectionalLight(0xffffff, 0.6);
    sun.position.set(3, -5, 8);
    scene.add(sun);
    const levelGroups = new Map();
    const wallMeshes = [];
    const box = new THREE.Box3();
    for (const level of data.levels) {
      const group = new THREE.Group();
      level.walls.forEach((w) => {
        const { pieces, angle } = wallPieces(level, w);
        const t = w.thickness_m > 0 ? w.thickness_m : data.default_wall_thickness_m;
        for (const p of pieces) {
          if (p.s1 - p.s0 < 1e-3 || p.z1 - p.z0 < 1e-3) continue;
          const material = new THREE.MeshLambertMaterial({ color: 0xc9ccd1 });
          const mesh = new THREE.Mesh(new THREE.BoxGeometry(p.s1 - p.s0, t, p.z1 - p.z0), material);
          const s = (p.s0 + p.s1) / 2;
          mesh.position.set(w.start[0] + Math.cos(angle) * s, w.start[1] + Math.sin(angle) * s,
            level.floor_z + (p.z0 + p.z1) / 2);
          mesh.rotation.z = angle;
          mesh.userData = { observed: w.observed_fraction };
          group.add(mesh);
          wallMeshes.push(mesh);
          box.expandByObject(mesh);
        }
      });
      turn.add(group);
      levelGroups.set(level.index, group);
    }
    const positions = decodePoints(data.points);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    // Points coloured by height, slate at the floor to amber at the top.
    let zlo = Infinity, zhi = -Infinity;
    for (let i = 2; i < positions.length; i += 3) { zlo = Math.min(zlo, positions[i]); zhi = Math.max(zhi, positions[i]); }
    const colours = new Float32Array(positions.length);
    for (let i = 0; i < positions.length; i += 3) {
      const t = zhi > zlo ? (positions[i + 2] - zlo) / (zhi - zlo) : 0;
      colours[i] = 0.23 + 0.6 * t; colours[i + 1] = 0.29 + 0.3 * t; colours[i + 2] = 0.37 - 0.05 * t;
    }
    geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
    const vertexColors = THREE.VertexColors !== undefined ? THREE.VertexColors : true;
    const points = new THREE.Points(geometry, new THREE.PointsMaterial({ size: 0.03, vertexColors }));
    turn.add(points);
    if (positions.length) {
      geometry.computeBoundingBox();
      box.union(geometry.boundingBox);
    }
    if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, 0), new THREE.Vector3(1, 1, 2));
    turn.updateMatrixWorld(true);
    const bounds = box.clone().applyMatrix4(turn.matrixWorld);
    const centre = bounds.getCenter(new THREE.Vector3());
    const size = bounds.getSize(new THREE.Vector3()).length();
    const camera = new THREE.PerspectiveCamera(45, 1, size / 100, size * 10);
    camera.up.set(0, 0, 1);
    camera.position.set(centre.x - 0.2 * size, centre.y - 0.9 * size, centre.z + 0.8 * size);
    let controls = null;
    if (renderer) {
      controls = new THREE.OrbitControls(camera, canvas);
      controls.target.copy(centre);
      controls.update();
      controls.addEventListener('change', () => render());
    }
    function render() {
      if (!renderer) return;
      const w = canvas.clientWidth, h = canvas.clientHeight;
      if (w > 0 && h > 0 && (canvas.width !== w || canvas.height !== h)) {
        renderer.setSize(w, h, false);
        camera.aspect = w / h;
        camera.updateProjectionMatrix();
      }
      renderer.render(scene, camera);
    }
    window.addEventListener('resize', render);
    return {
      renderer, canvas, wallMeshes, points,
      render,
      recolour(observed) {
        for (const m of wallMeshes) m.material.color = observed ? observedColour(m.userData.observed) : new THREE.Color(0xc9ccd1);
      },
      showPoints(on) { points.visible = on; },
      showLevel(index, on) { const g = levelGroups.get(index); if (g) g.visible = on; },
    };
  }

  // ---- Self-check for the browser test. ----
  if (location.hash === '#selfcheck') {
    requestAnimationFrame(() => {
      model.render();
      const result = {
        errors,
        levels: data.levels.length,
        rooms: data.levels.reduce((n, l) => n + l.rooms.length, 0),
        rooms_listed: document.querySelectorAll('#rooms-list tr[data-room]').length,
        levels_listed: document.querySelectorAll('#levels input').length,
        svg_levels: svg.querySelectorAll('g.level').length,
        svg_rooms: svg.querySelectorAll('g.level [data-room]').length,
        svg_walls: svg.querySelectorAll('g.layer.walls [data-wall]').length,
        svg_width: svg.getBoundingClientRect().width,
        svg_height: svg.getBoundingClientRect().height,
        walls_3d: model.wallMeshes.length,
        points_3d: model.points.geometry.getAttribute('position').count,
        webgl: !!model.renderer,
        canvas_width: model.canvas.width,
        canvas_height: model.canvas.height,
        canvas_nonblank: 0,
      };
      if (model.renderer) {
        const gl = model.renderer.getContext();
        const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
        const px = new Uint8Array(w * h * 4);
        gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
        // Pixels that differ from the background: walls and points were drawn.
        for (let i = 0; i < px.length; i += 4) {
          if (Math.abs(px[i] - 0xee) + Math.abs(px[i + 1] - 0xf0) + Math.abs(px[i + 2] - 0xf3) > 24) result.canvas_nonblank++;
        }
      }
      const pre = document.createElement('pre');
      pre.id = 'selfcheck';
      pre.hidden = true;
      pre.textContent = JSON.stringify(result);
      document.body.append(pre);
    });
  }
})();

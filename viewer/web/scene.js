// The 3-D replay: the world's bodies (boxes from `world_geometry`) placed at each tick's
// `world_pose` (world frame, z up, metres), drawn with three.js on demand.

import {
  AmbientLight, Box3, BoxGeometry, Color, DirectionalLight, GridHelper, Group, HemisphereLight, Mesh,
  MeshStandardMaterial, PerspectiveCamera, Scene, Vector3, WebGLRenderer,
} from 'three';
import {OrbitControls} from 'three/addons/controls/OrbitControls.js';
import {TraceModel} from './trace.js';

export class SceneView {
  constructor(root, model) {
    this.root = root;
    this.model = model;
    this.caption = root.querySelector('#scene-caption');
    this.message = root.querySelector('#scene-message');
    this.renderer = null;
    this.built = null;     // the world_geometry event whose bodies are in the scene
    this.bodies = new Map();
    this.tick = 0;
    this.fitted = false;
  }

  ensureRenderer() {
    if (this.renderer) return true;
    try {
      this.renderer = new WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
    } catch (err) {
      this.showMessage('This browser cannot draw WebGL: ' + err.message);
      return false;
    }
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.root.prepend(this.renderer.domElement);
    this.scene = new Scene();
    this.scene.background = new Color('#e9edf2');
    this.camera = new PerspectiveCamera(40, 1, 0.01, 100);
    this.camera.up.set(0, 0, 1);
    this.scene.add(new HemisphereLight('#ffffff', '#8d939c', 1.6));
    this.scene.add(new AmbientLight('#ffffff', 0.4));
    const sun = new DirectionalLight('#ffffff', 1.8);
    sun.position.set(1.5, -2, 3);
    this.scene.add(sun);
    const grid = new GridHelper(2, 20, '#9aa3ad', '#c5ccd4');
    grid.rotation.x = Math.PI / 2;   // GridHelper lies in x-z; the world's floor is x-y
    this.scene.add(grid);
    this.world = new Group();
    this.scene.add(this.world);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.draw());
    new ResizeObserver(() => this.resize()).observe(this.root);
    this.resize();
    return true;
  }

  showMessage(text) {
    this.message.textContent = text;
    this.message.hidden = !text;
  }

  setTick(tick) {
    this.tick = tick;
    this.update();
  }

  update() {
    const m = this.model;
    const geometry = TraceModel.lastAt(m.geometries, this.tick);
    if (!geometry) {
      this.showMessage(m.geometries.length ? '' :
        'No world geometry in this trace: record one with `lida run AGENT.yaml --trace-world --trace FILE`.');
      this.setCaption();
      if (this.renderer) this.draw();
      return;
    }
    if (!this.ensureRenderer()) return;
    this.showMessage('');
    if (this.built !== geometry) this.build(geometry);
    const pose = TraceModel.lastAt(m.poses, this.tick);
    // A pose from before this geometry (an earlier trial) does not apply to it.
    if (pose && pose.index > geometry.index) {
      for (const [name, p] of Object.entries(pose.bodies)) {
        const g = this.bodies.get(name);
        if (!g || p.length < 7) continue;
        g.position.set(p[0], p[1], p[2]);
        g.quaternion.set(p[4], p[5], p[6], p[3]);
      }
    }
    if (!this.fitted) this.fit();
    this.setCaption();
    this.draw();
  }

  build(geometry) {
    for (const g of this.bodies.values()) {
      g.traverse((o) => { if (o.isMesh) { o.geometry.dispose(); o.material.dispose(); } });
      this.world.remove(g);
    }
    this.bodies.clear();
    for (const body of geometry.data.bodies || []) {
      const g = new Group();
      g.name = body.name;
      const material = new MeshStandardMaterial({color: body.color || '#888888', roughness: 0.65, metalness: 0.1});
      for (const box of body.boxes || []) {
        const [sx, sy, sz] = box.size;
        const mesh = new Mesh(new BoxGeometry(sx, sy, sz), material.clone());
        if (box.p) mesh.position.set(box.p[0], box.p[1], box.p[2]);
        if (box.q) mesh.quaternion.set(box.q[1], box.q[2], box.q[3], box.q[0]);
        g.add(mesh);
      }
      material.dispose();
      this.world.add(g);
      this.bodies.set(body.name, g);
    }
    this.built = geometry;
  }

  // Frames the arm and the object: looks across the line from the arm's base to the object,
  // from above, at a distance that holds everything but the table.
  fit() {
    const bounds = new Box3();
    let base = null, object = null;
    for (const body of this.built.data.bodies || []) {
      const g = this.bodies.get(body.name);
      if (!g) continue;
      if (body.kind !== 'table') bounds.expandByObject(g);
      if (body.kind === 'object') object = g.position.clone();
      if (body.kind === 'base' || (!base && body.kind === 'link')) base = g.position.clone();
    }
    if (bounds.isEmpty()) return;
    const centre = bounds.getCenter(new Vector3());
    const radius = Math.max(0.05, bounds.getSize(new Vector3()).length() / 2);
    let across = new Vector3(1, -1, 0);
    if (base && object) {
      const d = object.clone().sub(base);
      d.z = 0;
      if (d.lengthSq() > 1e-8) across = new Vector3(d.y, -d.x, 0).normalize().add(d.normalize().multiplyScalar(-0.35));
    }
    const dir = across.normalize().add(new Vector3(0, 0, 0.55)).normalize();
    const distance = radius / Math.sin((this.camera.fov * Math.PI) / 360) * 1.05;
    this.camera.position.copy(centre).addScaledVector(dir, distance);
    this.controls.target.copy(centre);
    this.controls.update();
    this.fitted = true;
  }

  setCaption() {
    const m = this.model;
    const dt = m.tickSeconds();
    const lines = [`${m.agent || 'agent'} · tick ${this.tick}` + (dt ? ` · t = ${(this.tick * dt).toFixed(2)} s` : '')];
    const truth = TraceModel.lastAt(m.truth, this.tick);
    const est = TraceModel.lastAt(m.estimates, this.tick);
    const parts = [];
    if (est && est.plan) parts.push(`plan: ${est.plan}`);
    if (truth && typeof truth.data['tip.z'] === 'number') parts.push(`tip z = ${truth.data['tip.z'].toFixed(3)} m`);
    if (truth && typeof truth.data['object.z'] === 'number') parts.push(`object z = ${truth.data['object.z'].toFixed(3)} m`);
    if (parts.length) lines.push(parts.join(' · '));
    this.caption.textContent = lines.join('\n');
  }

  resize() {
    if (!this.renderer) return;
    const w = Math.max(1, this.root.clientWidth), h = Math.max(1, this.root.clientHeight);
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.draw();
  }

  draw() {
    if (this.renderer) this.renderer.render(this.scene, this.camera);
  }
}

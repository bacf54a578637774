// The 3D view of a scene (Eyrie's JSON from /v1/jobs/{id}/scene): obstacles, the robot's
// collision bodies posed per frame, the tool path, start and goal, the closest-approach marker
// and the colliding pair of a failed plan. Z is up; lengths are mm.
import * as T from './three.min.js';

const COLORS = {
  obstacle: 0x8d99ae, robot: 0x4f7cac, hit: 0xe63946, path: 0xf4a261, planned: 0x2a9d8f,
  start: 0x2a9d8f, goal: 0xe76f51, marker: 0xd62aa4,
};

const Y = new T.Vector3(0, 1, 0);

function material(color, opacity = 1) {
  return new T.MeshStandardMaterial({ color, roughness: 0.6, metalness: 0.05, transparent: opacity < 1, opacity });
}

function setPose(object, p) {
  object.position.set(p[0], p[1], p[2]);
  object.quaternion.set(p[3], p[4], p[5], p[6]);
}

function meshGeometry(vertices, triangles) {
  const g = new T.BufferGeometry();
  const flat = [];
  for (const t of triangles) for (const i of t) flat.push(...vertices[i]);
  g.setAttribute('position', new T.Float32BufferAttribute(flat, 3));
  g.computeVertexNormals();
  return g;
}

/** A capsule from `a` to `b` of `radius` (three's capsule runs along y, centred). */
function capsule(a, b, radius, mat) {
  const va = new T.Vector3(...a);
  const vb = new T.Vector3(...b);
  const length = va.distanceTo(vb);
  const mesh = new T.Mesh(new T.CapsuleGeometry(radius, length, 6, 16), mat);
  mesh.position.copy(va).add(vb).multiplyScalar(0.5);
  if (length > 0) mesh.quaternion.setFromUnitVectors(Y, vb.clone().sub(va).normalize());
  return mesh;
}

/** A robot body (`BodyShape`) as a mesh in its own frame. */
function bodyMesh(shape, mat) {
  switch (shape.kind) {
    case 'ball': return new T.Mesh(new T.SphereGeometry(shape.radius, 24, 16), mat);
    case 'capsule': return capsule(shape.a, shape.b, shape.radius, mat);
    case 'cuboid': {
      const [x, y, z] = shape.half_extents;
      return new T.Mesh(new T.BoxGeometry(2 * x, 2 * y, 2 * z), mat);
    }
    case 'cylinder':
      return new T.Mesh(new T.CylinderGeometry(shape.radius, shape.radius, 2 * shape.half_height, 24), mat);
    case 'mesh': return new T.Mesh(meshGeometry(shape.vertices, shape.triangles), mat);
    default: return new T.Group();
  }
}

/** An obstacle (`SceneObstacle`) as a mesh in the world. */
function obstacleMesh(o, mat) {
  const s = o.obstacle;
  const kind = s.shape || 'sphere';
  let mesh;
  if (kind === 'sphere') {
    mesh = new T.Mesh(new T.SphereGeometry(s.radius, 32, 20), mat);
    mesh.position.set(...s.center);
    return mesh;
  }
  if (kind === 'box') mesh = new T.Mesh(new T.BoxGeometry(...s.size), mat);
  else if (kind === 'cylinder') {
    mesh = new T.Mesh(new T.CylinderGeometry(s.radius, s.radius, s.length, 32).rotateX(Math.PI / 2), mat);
  } else if (kind === 'capsule') {
    mesh = new T.Mesh(new T.CapsuleGeometry(s.radius, s.length, 8, 24).rotateX(Math.PI / 2), mat);
  } else if (kind === 'convex' && o.hull) mesh = new T.Mesh(meshGeometry(o.hull.vertices, o.hull.triangles), mat);
  else if (kind === 'mesh') mesh = new T.Mesh(meshGeometry(s.vertices, s.triangles), mat);
  else mesh = new T.Group();
  const pose = s.pose || {};
  const [x, y, z] = pose.position || [0, 0, 0];
  const [qx, qy, qz, qw] = pose.quaternion || [0, 0, 0, 1];
  setPose(mesh, [x, y, z, qx, qy, qz, qw]);
  return mesh;
}

function line(points, color, dashed = false) {
  const g = new T.BufferGeometry();
  g.setAttribute('position', new T.Float32BufferAttribute(points.flat(), 3));
  const mat = dashed
    ? new T.LineDashedMaterial({ color, dashSize: 20, gapSize: 12 })
    : new T.LineBasicMaterial({ color });
  const l = new T.Line(g, mat);
  if (dashed) l.computeLineDistances();
  return l;
}

function dot(p, radius, color) {
  const m = new T.Mesh(new T.SphereGeometry(radius, 16, 12), new T.MeshBasicMaterial({ color }));
  m.position.set(...p);
  return m;
}

/** The 3D view of `scene` drawn on `canvas`. */
export class SceneView {
  constructor(canvas, scene) {
    this.canvas = canvas;
    this.data = scene;
    this.renderer = new T.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.scene = new T.Scene();
    this.scene.background = new T.Color(0xf7f7f2);
    this.camera = new T.PerspectiveCamera(40, 1, 1, 1e6);
    this.camera.up.set(0, 0, 1);
    this.controls = new T.OrbitControls(this.camera, canvas);
    this.controls.addEventListener('change', () => this.render());
    this.scene.add(new T.AmbientLight(0xffffff, 0.7));
    const sun = new T.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, -2, 3);
    this.scene.add(sun);
    this.highlighted = [];
    this.markers = {};
    this.links = [];
    this.build();
    this.resize();
    window.addEventListener('resize', () => this.resize());
  }

  build() {
    const d = this.data;
    const hit = new Set(d.failure && d.failure.pair ? d.failure.pair : []);
    this.obstacles = d.obstacles.map((o) => {
      const isHit = hit.has(o.name);
      const mesh = obstacleMesh(o, material(isHit ? COLORS.hit : COLORS.obstacle, isHit ? 0.8 : 0.55));
      mesh.name = o.name;
      if (isHit) this.highlighted.push(o.name);
      this.scene.add(mesh);
      return mesh;
    });
    if (d.robot) {
      for (const link of d.robot.links) {
        const group = new T.Group();
        group.name = link.name;
        const isHit = hit.has(link.name);
        const mat = material(isHit ? COLORS.hit : COLORS.robot, 0.9);
        for (const body of link.bodies) {
          const frame = new T.Group();
          setPose(frame, body.pose);
          frame.add(bodyMesh(body.shape, mat));
          group.add(frame);
        }
        if (isHit) this.highlighted.push(link.name);
        this.links.push(group);
        this.scene.add(group);
      }
    }
    if (d.tool_path.length > 1) this.scene.add(line(d.tool_path, COLORS.path));
    if (d.path.length > 1) this.scene.add(line(d.path, COLORS.planned, true));
    const size = this.extent().getSize(new T.Vector3()).length();
    const r = Math.max(size / 120, 4);
    this.scene.add(dot(d.start_point, r, COLORS.start), dot(d.goal_point, r, COLORS.goal));
    const mark = d.clearance || (d.failure && d.failure.contact);
    if (mark) {
      const marker = new T.Group();
      marker.name = 'closest-approach';
      marker.add(line([mark.point, mark.other_point], COLORS.marker));
      marker.add(dot(mark.point, r * 1.2, COLORS.marker), dot(mark.other_point, r * 1.2, COLORS.marker));
      this.scene.add(marker);
      this.markers.clearance = marker;
    }
    const grid = new T.GridHelper(Math.max(size, 500), 10, 0xb0b0a8, 0xd8d8d0);
    grid.rotateX(Math.PI / 2);
    const axes = new T.AxesHelper(Math.max(size / 8, 50));
    grid.userData.helper = true;
    axes.userData.helper = true;
    this.scene.add(grid, axes);
    this.frameAll('iso');
  }

  /** The box around everything drawn. */
  extent() {
    const box = new T.Box3();
    for (const o of this.scene.children) if (!o.userData.helper && (o.isMesh || o.isGroup || o.isLine)) box.expandByObject(o);
    if (box.isEmpty()) box.set(new T.Vector3(-500, -500, 0), new T.Vector3(500, 500, 1000));
    return box;
  }

  /** Looks at everything from `view`: `iso`, or along `x`, `y`, `z` (from above). */
  frameAll(view) {
    const sphere = this.extent().getBoundingSphere(new T.Sphere());
    const dirs = { iso: [1, -1.2, 0.9], x: [1, 0, 0], y: [0, -1, 0], z: [0, 0, 1] };
    const dir = new T.Vector3(...(dirs[view] || dirs.iso)).normalize();
    const distance = sphere.radius / Math.sin((this.camera.fov * Math.PI) / 360) * 1.05;
    this.camera.up.set(...(view === 'z' ? [0, 1, 0] : [0, 0, 1]));
    this.camera.position.copy(sphere.center).addScaledVector(dir, distance);
    this.camera.near = distance / 100;
    this.camera.far = distance * 10;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(sphere.center);
    this.controls.update();
    this.render();
  }

  /** Poses the robot's links as in `frame` (a `SceneFrame`). */
  pose(frame) {
    if (!frame) return;
    frame.links.forEach((p, k) => this.links[k] && setPose(this.links[k], p));
    this.render();
  }

  resize() {
    const { clientWidth: w, clientHeight: h } = this.canvas;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / Math.max(h, 1);
    this.camera.updateProjectionMatrix();
    this.render();
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }
}

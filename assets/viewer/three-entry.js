// The parts of three.js the viewer uses, bundled and minified into vendor/three.min.js by
// scripts/viewer-vendor.sh (esbuild drops the rest).
export {
  WebGLRenderer, Scene, PerspectiveCamera, Color, Vector3, Quaternion, Group, Mesh,
  MeshStandardMaterial, MeshBasicMaterial, LineBasicMaterial, LineDashedMaterial, Line, BufferGeometry,
  Float32BufferAttribute, SphereGeometry, BoxGeometry, CylinderGeometry, CapsuleGeometry,
  AmbientLight, DirectionalLight, GridHelper, AxesHelper, Box3, Sphere,
} from 'three';
export { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

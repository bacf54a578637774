// One job's page: reads /v1/jobs/{id}/scene (with the token when the server has one) and draws
// it: the 3D view with play, pause and a time slider at real speed, the joint charts, the
// convergence curve, the closest approach and, for a failed plan, the error and its pair.
import { el, getJson, withToken } from './api.js';
import { convergenceChart, jointChart } from './charts.js';
import { SceneView } from './scene3d.js';

const QUANTITIES = ['position', 'velocity', 'acceleration', 'jerk'];
const mm = (v) => `${v.toFixed(1)} mm`;

function jobId() {
  const parts = window.location.pathname.split('/');
  return parts[parts.indexOf('jobs') + 1];
}

function fact(list, term, value) {
  list.append(el('dt', {}, term), el('dd', {}, value));
}

class Player {
  constructor(scene, view) {
    this.scene = scene;
    this.view = view;
    this.frames = scene.frames.length ? scene.frames : scene.failure && scene.failure.frame ? [scene.failure.frame] : [];
    this.times = this.frames.map((f) => f.time);
    this.slider = document.getElementById('time');
    this.clock = document.getElementById('clock');
    this.button = document.getElementById('play');
    this.slider.max = String(Math.max(this.frames.length - 1, 0));
    this.slider.addEventListener('input', () => this.show(Number(this.slider.value)));
    this.button.addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    this.button.disabled = this.frames.length < 2;
    this.slider.disabled = this.frames.length < 2;
    this.playing = false;
    this.show(0);
  }

  /** Shows frame `k`: robot pose, clock, chart cursors. */
  show(k) {
    this.index = Math.max(0, Math.min(k, this.frames.length - 1));
    this.slider.value = String(this.index);
    const frame = this.frames[this.index];
    if (!frame) return;
    this.view.pose(frame);
    this.clock.textContent = `${frame.time.toFixed(3)} s`;
    if (this.scene.joints) {
      for (const q of QUANTITIES) {
        jointChart(document.getElementById(`chart-${q}`), this.scene.joints, q, this.times, this.index);
      }
    }
  }

  play() {
    if (this.index >= this.frames.length - 1) this.show(0);
    this.playing = true;
    this.button.textContent = 'Pause';
    const t0 = performance.now() / 1000 - this.times[this.index];
    const step = () => {
      if (!this.playing) return;
      const t = performance.now() / 1000 - t0;
      let k = this.index;
      while (k + 1 < this.times.length && this.times[k + 1] <= t) k++;
      if (k !== this.index) this.show(k);
      if (k >= this.frames.length - 1) this.pause();
      else requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }

  pause() {
    this.playing = false;
    this.button.textContent = 'Play';
  }
}

function describe(scene) {
  const facts = document.getElementById('facts');
  fact(facts, 'Mode', scene.mode);
  fact(facts, 'Obstacles', String(scene.obstacles.length));
  if (scene.robot) fact(facts, 'Robot', `${scene.robot.name}, ${scene.robot.links.length} links`);
  if (scene.trajectory_samples) {
    const last = scene.frames[scene.frames.length - 1];
    fact(facts, 'Trajectory', `${last.time.toFixed(3)} s, ${scene.trajectory_samples} samples (${scene.frames.length} drawn)`);
  }
  if (scene.joints) {
    const p = scene.joints.peaks;
    const worst = (peaks, limits) => Math.max(...peaks.map((v, j) => (limits && limits[j] ? v / limits[j] : 0)));
    fact(facts, 'Peak speed', `${(100 * worst(p.velocity, scene.joints.max_velocity)).toFixed(0)} % of the limit`);
    fact(facts, 'Peak acceleration', `${(100 * worst(p.acceleration, scene.joints.max_acceleration)).toFixed(0)} % of the limit`);
    const legend = document.getElementById('legend');
    scene.joints.names.forEach((name, j) => {
      const item = el('li', {}, name);
      item.prepend(el('span', { class: `swatch c${j % 12}` }));
      legend.append(item);
    });
  }
  const c = scene.clearance;
  const info = document.getElementById('clearance-info');
  if (c) {
    const when = c.time != null ? ` at ${c.time.toFixed(3)} s` : '';
    info.textContent = `Closest approach: ${mm(c.distance)} beyond the ${mm(c.clearance)} clearance${when}, ${c.pair[0]} to ${c.pair[1]}`;
    info.dataset.pair = c.pair.join(' ');
  }
}

function showFailure(scene) {
  const f = scene.failure;
  if (!f) return;
  const box = document.getElementById('error-box');
  box.append(el('strong', {}, f.error.code), el('p', {}, f.error.message));
  if (f.pair) {
    const pair = el('p', { id: 'failure-pair' }, `Colliding pair: ${f.pair[0]} and ${f.pair[1]}`);
    pair.dataset.pair = f.pair.join(' ');
    box.append(pair);
  }
  if (f.endpoint) box.append(el('p', {}, `Shown at the ${f.endpoint}.`));
  box.hidden = false;
}

async function main() {
  const id = jobId();
  document.getElementById('title').textContent = `job ${id}`;
  let scene;
  try {
    scene = await withToken(() => getJson(`/v1/jobs/${id}/scene`));
  } catch (e) {
    const box = document.getElementById('load-error');
    box.textContent = e.message;
    box.hidden = false;
    return;
  }
  const status = document.getElementById('status');
  status.textContent = scene.status;
  status.classList.add(scene.status);
  document.getElementById('main').hidden = false;
  const view = new SceneView(document.getElementById('scene'), scene);
  for (const button of document.querySelectorAll('#views button')) {
    button.addEventListener('click', () => view.frameAll(button.dataset.view));
  }
  describe(scene);
  showFailure(scene);
  const player = new Player(scene, view);
  if (scene.clearance && scene.clearance.frame != null) {
    const go = document.getElementById('to-closest');
    go.hidden = false;
    go.addEventListener('click', () => player.show(scene.clearance.frame));
  }
  for (const q of QUANTITIES) document.getElementById(`chart-${q}`).parentElement.hidden = !scene.joints;
  document.getElementById('chart-convergence').parentElement.hidden = !scene.convergence.length;
  document.getElementById('charts').hidden = !scene.joints && !scene.convergence.length;
  convergenceChart(document.getElementById('chart-convergence'), scene.convergence);
  window.eyrieViewer = { scene, view, player, highlighted: view.highlighted, markers: view.markers };
  document.body.dataset.ready = 'true';
}

main();

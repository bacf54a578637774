// The index page: the newest jobs from /v1/jobs, each with its status, a link to its page and
// its figures (read with the token, shown as blob: images).
import { el, getBlobUrl, getJson, withToken } from './api.js';

const FIGURES = ['convergence.svg', 'path.svg', 'joints.svg'];

function took(job) {
  if (job.finished_at_ms == null || job.started_at_ms == null) return '';
  return `${((job.finished_at_ms - job.started_at_ms) / 1000).toFixed(2)} s`;
}

async function showFigure(job, figure) {
  const box = document.getElementById('figure');
  const caption = document.getElementById('figure-caption');
  try {
    document.getElementById('figure-img').src = await withToken(() => getBlobUrl(`/v1/jobs/${job.id}/plots/${figure}`));
    caption.textContent = `${figure} of ${job.id}`;
  } catch (e) {
    caption.textContent = `${figure}: ${e.message}`;
  }
  box.hidden = false;
}

function row(job) {
  const tr = el('tr', { 'data-job': job.id });
  const link = el('a', { href: `/v1/jobs/${job.id}/view` }, job.id.slice(0, 8));
  tr.append(el('td'), el('td', {}, job.kind), el('td'), el('td', {}, new Date(job.created_at_ms).toLocaleString()),
    el('td', {}, took(job)), el('td'), el('td', {}, job.error ? `${job.error.code}: ${job.error.message}` : ''));
  tr.children[0].append(link);
  tr.children[2].append(el('span', { class: `badge ${job.status}` }, job.status));
  if (job.status === 'succeeded' && job.kind !== 'mbm') {
    const figures = job.kind === 'plan' ? FIGURES : FIGURES.slice(0, 1);
    for (const figure of figures) {
      const button = el('button', { type: 'button', class: 'link' }, figure.replace('.svg', ''));
      button.addEventListener('click', () => showFigure(job, figure));
      tr.children[5].append(button);
    }
  }
  return tr;
}

async function main() {
  try {
    const page = await withToken(() => getJson('/v1/jobs?limit=50'));
    const body = document.querySelector('#jobs tbody');
    body.replaceChildren(...page.items.map(row));
    document.getElementById('jobs-empty').hidden = page.items.length > 0;
    document.getElementById('jobs-main').hidden = false;
  } catch (e) {
    const box = document.getElementById('load-error');
    box.textContent = e.message;
    box.hidden = false;
  }
}

main();

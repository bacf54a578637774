// Live 2D charts of the scene's joint series (each value as a share of its limit, the limits at
// ±1) and of the convergence curve, with a cursor at the current frame.

const PALETTE = ['#1d3557', '#e63946', '#2a9d8f', '#f4a261', '#6a4c93', '#8ab17d', '#bc6c25', '#457b9d',
  '#d62aa4', '#264653', '#e9c46a', '#606c38'];

function setup(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const w = canvas.clientWidth || canvas.width;
  const h = canvas.clientHeight || canvas.height;
  canvas.width = Math.round(w * ratio);
  canvas.height = Math.round(h * ratio);
  const ctx = canvas.getContext('2d');
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  ctx.clearRect(0, 0, w, h);
  ctx.font = '11px system-ui, sans-serif';
  return { ctx, w, h };
}

function axes(ctx, w, h, left, yTicks) {
  ctx.strokeStyle = '#999';
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.moveTo(left, 6);
  ctx.lineTo(left, h - 16);
  ctx.lineTo(w - 6, h - 16);
  ctx.stroke();
  ctx.fillStyle = '#555';
  for (const [y, label] of yTicks) ctx.fillText(label, 2, y + 4);
}

/** One quantity of `joints` (`position`, `velocity`, `acceleration`, `jerk`) as shares of the limit. */
export function share(joints, quantity, frame, j) {
  const v = joints[quantity][frame][j];
  if (quantity === 'position') {
    const { min, max } = joints.position_limits[j];
    const half = (max - min) / 2;
    return half > 0 ? (v - (min + max) / 2) / half : 0;
  }
  const limits = { velocity: joints.max_velocity, acceleration: joints.max_acceleration, jerk: joints.max_jerk };
  const peaks = { velocity: joints.peaks.velocity, acceleration: joints.peaks.acceleration, jerk: joints.peaks.jerk };
  const limit = (limits[quantity] && limits[quantity][j]) || peaks[quantity][j] || 1;
  return v / limit;
}

/** Draws `quantity` of `joints` at the frames' `times` on `canvas`, cursor at `cursor` (index). */
export function jointChart(canvas, joints, quantity, times, cursor) {
  const { ctx, w, h } = setup(canvas);
  const left = 34;
  const t1 = times[times.length - 1] || 1;
  const x = (t) => left + ((w - left - 8) * t) / t1;
  let top = 1;
  for (let j = 0; j < joints.names.length; j++) {
    for (let i = 0; i < times.length; i++) top = Math.max(top, Math.abs(share(joints, quantity, i, j)));
  }
  top = Math.min(top, 5) * 1.05;
  const y = (v) => 6 + ((h - 22) * (top - v)) / (2 * top);
  axes(ctx, w, h, left, [[y(1), '+1'], [y(0), ' 0'], [y(-1), '−1']]);
  ctx.setLineDash([4, 3]);
  ctx.strokeStyle = '#c00';
  for (const v of [1, -1]) {
    ctx.beginPath();
    ctx.moveTo(left, y(v));
    ctx.lineTo(w - 6, y(v));
    ctx.stroke();
  }
  ctx.setLineDash([]);
  joints.names.forEach((_, j) => {
    ctx.strokeStyle = PALETTE[j % PALETTE.length];
    ctx.lineWidth = 1.3;
    ctx.beginPath();
    for (let i = 0; i < times.length; i++) {
      const px = x(times[i]);
      const py = y(Math.max(-top, Math.min(top, share(joints, quantity, i, j))));
      if (i === 0) ctx.moveTo(px, py);
      else ctx.lineTo(px, py);
    }
    ctx.stroke();
  });
  if (quantity === 'jerk' && !joints.max_jerk) {
    ctx.fillStyle = '#555';
    ctx.fillText('no jerk limit: share of the peak', left + 6, 16);
  }
  if (cursor != null && times.length) {
    ctx.strokeStyle = '#000';
    ctx.beginPath();
    ctx.moveTo(x(times[cursor]), 6);
    ctx.lineTo(x(times[cursor]), h - 16);
    ctx.stroke();
  }
  ctx.fillStyle = '#555';
  ctx.fillText('0 s', left, h - 3);
  ctx.fillText(`${t1.toFixed(2)} s`, w - 44, h - 3);
}

/** Draws the convergence curve `values` (mm per iteration) on `canvas`. */
export function convergenceChart(canvas, values) {
  const { ctx, w, h } = setup(canvas);
  const finite = values.filter((v) => Number.isFinite(v));
  if (!finite.length) {
    ctx.fillStyle = '#555';
    ctx.fillText('no iterations', 40, h / 2);
    return;
  }
  const lo = Math.min(...finite);
  const hi = Math.max(...finite);
  const span = hi - lo || 1;
  const left = 52;
  const x = (i) => left + ((w - left - 8) * i) / Math.max(values.length - 1, 1);
  const y = (v) => 6 + ((h - 22) * (hi - v)) / span;
  axes(ctx, w, h, left, [[y(hi), hi.toFixed(1)], [y(lo), lo.toFixed(1)]]);
  ctx.strokeStyle = PALETTE[0];
  ctx.lineWidth = 1.5;
  ctx.beginPath();
  let started = false;
  values.forEach((v, i) => {
    if (!Number.isFinite(v)) return;
    if (started) ctx.lineTo(x(i), y(v));
    else ctx.moveTo(x(i), y(v));
    started = true;
  });
  ctx.stroke();
  ctx.fillStyle = '#555';
  ctx.fillText('1', left, h - 3);
  ctx.fillText(`${values.length}`, w - 30, h - 3);
}

/** The colour of joint `j` in every chart. */
export function jointColor(j) {
  return PALETTE[j % PALETTE.length];
}

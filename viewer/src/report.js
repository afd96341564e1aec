// The panel block for one model: what the file holds, and the report that `tritex texture
// --report` measured (DESIGN.md section 4) when one was given or dropped beside the file.

const escape = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

const fmt = (v, digits = 3) => {
  if (v === null || v === undefined) return '–';
  if (typeof v !== 'number') return escape(v);
  if (Number.isInteger(v)) return v.toLocaleString('en-US');
  return Math.abs(v) >= 1000 ? v.toFixed(0) : Number(v.toPrecision(digits)).toString();
};

function rows(title, entries) {
  const body = entries.filter(([, v]) => v !== undefined)
    .map(([k, v]) => `<tr><td>${escape(k)}</td><td>${fmt(v)}</td></tr>`).join('');
  return body ? `<tr><th colspan="2">${title}</th></tr>${body}` : '';
}

export function renderModelInfo(model, side) {
  const s = model.summary;
  const r = model.report;
  const div = document.createElement('div');
  div.className = 'model';
  div.dataset.name = model.name;
  let html = `<h2>${side ? `${side}: ` : ''}${escape(model.name)}</h2><table>`;
  html += rows('file', [
    ['triangles', s.triangles],
    ['vertices', s.vertices],
    ['patches', s.patches === null ? 'no _PATCH_ID' : s.patches],
    ['atlas', s.texture ? `${s.texture[0]}×${s.texture[1]}` : 'none'],
  ]);
  if (r) {
    const tm = r.texture_mesh || {};
    const seams = r.seams || {};
    const dist = r.distortion || {};
    const cov = r.coverage || {};
    html += rows('patches', [
      ['texture triangles', tm.triangles],
      ['edge length cv', tm.edge_length_cv],
      ['min angle p1 (°)', tm.min_angle_deg_p1],
      ['faces without patch', cov.faces_without_patch],
    ]);
    html += rows('seams', [
      ['colour error mean', seams.color_error_mean],
      ['colour error max', seams.color_error_max],
      ['uv mismatch max (px)', seams.uv_mismatch_px_max],
    ]);
    html += rows('distortion', [
      ['conformal p50', dist.conformal_p50],
      ['conformal p95', dist.conformal_p95],
      ['area ratio p95', dist.area_ratio_p95],
      ['flipped faces', dist.flipped_faces],
    ]);
    const timings = Object.entries(r.timings_s || {}).map(([k, v]) => [`${k} (s)`, v]);
    html += rows('timings', timings);
    if (r.peak_rss_mb !== undefined) html += rows('memory', [['peak RSS (MB)', r.peak_rss_mb]]);
  } else {
    html += '<tr><th colspan="2">no report (pass --report or drop FILE.report.json)</th></tr>';
  }
  div.innerHTML = `${html}</table>`;
  div.classList.add(r ? 'has-report' : 'no-report');
  return div;
}

// Per-corner geometry for the viewer's shader: the triangles unwelded, each corner carrying
// its barycentric corner (for wireframe lines drawn in the fragment shader) and, per triangle,
// which of its three edges are patch boundaries (the neighbour across the edge has another
// `_PATCH_ID`). Edge i of a triangle is opposite corner i, where barycentric coordinate i is 0.

import * as THREE from 'three';

/**
 * @param {THREE.BufferGeometry} source  indexed or not; position, normal, uv, optional _patch_id
 * @returns {{geometry: THREE.BufferGeometry, triangles: number, boundaryEdges: number,
 *            hasPatchId: boolean, patchIds: Set<number>}}
 */
export function buildGeometry(source) {
  const pos = source.attributes.position;
  const index = source.index ? source.index.array : null;
  const nTri = (index ? index.length : pos.count) / 3;
  const corner = (t, k) => (index ? index[3 * t + k] : 3 * t + k);
  const patchAttr = source.attributes._patch_id || source.attributes._PATCH_ID || null;

  // Weld vertices by exact position: patches own their vertices, so a boundary vertex is
  // duplicated with one copy per patch at the same float32 position.
  const weld = new Int32Array(pos.count);
  const keys = new Map();
  for (let v = 0; v < pos.count; v += 1) {
    const key = `${pos.getX(v)},${pos.getY(v)},${pos.getZ(v)}`;
    let id = keys.get(key);
    if (id === undefined) { id = keys.size; keys.set(key, id); }
    weld[v] = id;
  }
  const nWeld = keys.size;
  const patchOf = new Float32Array(nTri);
  const patchIds = new Set();
  for (let t = 0; t < nTri; t += 1) {
    patchOf[t] = patchAttr ? Math.round(patchAttr.getX(corner(t, 0))) : 0;
    patchIds.add(patchOf[t]);
  }
  // Undirected welded edge -> first triangle's patch, or NaN once two patches meet there.
  const edgeKey = (a, b) => (a < b ? a * nWeld + b : b * nWeld + a);
  const edgePatch = new Map();
  for (let t = 0; t < nTri; t += 1) {
    for (let k = 0; k < 3; k += 1) {
      const key = edgeKey(weld[corner(t, (k + 1) % 3)], weld[corner(t, (k + 2) % 3)]);
      const seen = edgePatch.get(key);
      if (seen === undefined) edgePatch.set(key, patchOf[t]);
      else if (seen !== patchOf[t]) edgePatch.set(key, NaN);
    }
  }

  const out = new THREE.BufferGeometry();
  const n = 3 * nTri;
  const attrs = {
    position: [pos, new Float32Array(3 * n)],
    normal: [source.attributes.normal, new Float32Array(3 * n)],
    uv: [source.attributes.uv, new Float32Array(2 * n)],
  };
  const bary = new Float32Array(3 * n);
  const mask = new Float32Array(3 * n);
  const patch = new Float32Array(n);
  let boundaryEdges = 0;
  for (let t = 0; t < nTri; t += 1) {
    const m = [0, 0, 0];
    for (let k = 0; k < 3; k += 1) {
      const key = edgeKey(weld[corner(t, (k + 1) % 3)], weld[corner(t, (k + 2) % 3)]);
      if (Number.isNaN(edgePatch.get(key))) { m[k] = 1; boundaryEdges += 1; }
    }
    for (let k = 0; k < 3; k += 1) {
      const c = 3 * t + k;
      const v = corner(t, k);
      for (const [attr, arr] of Object.values(attrs)) {
        if (!attr) continue;
        for (let j = 0; j < attr.itemSize; j += 1) arr[attr.itemSize * c + j] = attr.getComponent(v, j);
      }
      bary[3 * c + k] = 1;
      mask.set(m, 3 * c);
      patch[c] = patchOf[t];
    }
  }
  out.setAttribute('position', new THREE.BufferAttribute(attrs.position[1], 3));
  if (attrs.normal[0]) out.setAttribute('normal', new THREE.BufferAttribute(attrs.normal[1], 3));
  else out.computeVertexNormals();
  out.setAttribute('uv', new THREE.BufferAttribute(attrs.uv[1], 2));
  out.setAttribute('bary', new THREE.BufferAttribute(bary, 3));
  out.setAttribute('boundaryMask', new THREE.BufferAttribute(mask, 3));
  out.setAttribute('patchId', new THREE.BufferAttribute(patch, 1));
  out.computeBoundingSphere();
  // Each boundary edge was counted from both sides.
  return { geometry: out, triangles: nTri, boundaryEdges: boundaryEdges / 2,
    hasPatchId: Boolean(patchAttr), patchIds };
}

// The viewer's one material: Lambert lighting from a head light plus a sky term, over the
// atlas (or a light grey), flat patch colours, a mip-level overlay, and antialiased lines for
// the wireframe and the patch boundaries computed from barycentric derivatives.

// Mip level 0, 1, 2, ... as colours (the last one for that level and coarser).
export const MIP_COLOURS = ['#3060ff', '#30c0ff', '#30e070', '#e0e030', '#ff9030', '#ff3030', '#c040ff'];

const mipRamp = MIP_COLOURS.map((hex) => {
  const n = parseInt(hex.slice(1), 16);
  return `vec3(${[(n >> 16) & 255, (n >> 8) & 255, n & 255].map((c) => ((c / 255) ** 2.2).toFixed(4)).join(', ')})`;
});

export const vertexShader = /* glsl */ `
attribute vec3 bary;
attribute vec3 boundaryMask;
attribute float patchId;
varying vec2 vUv;
varying vec3 vNormal;
varying vec3 vBary;
varying vec3 vMask;
varying float vPatch;
void main() {
  vUv = uv;
  vNormal = normalize(normalMatrix * normal);
  vBary = bary;
  vMask = boundaryMask;
  vPatch = patchId;
  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
}
`;

export const fragmentShader = /* glsl */ `
uniform sampler2D map;
uniform vec2 texSize;
uniform float hasMap;
uniform float useTexture;
uniform float showBoundaries;
uniform float showWireframe;
uniform float flatPatches;
uniform float mipViz;
varying vec2 vUv;
varying vec3 vNormal;
varying vec3 vBary;
varying vec3 vMask;
varying float vPatch;

vec3 srgbToLinear(vec3 c) { return pow(c, vec3(2.2)); }

// A stable, well-spread colour per patch id (golden-ratio hue steps).
vec3 patchColour(float id) {
  float h = fract(id * 0.6180339887 + 0.13);
  vec3 rgb = clamp(abs(mod(h * 6.0 + vec3(0.0, 4.0, 2.0), 6.0) - 3.0) - 1.0, 0.0, 1.0);
  float s = 0.45 + 0.4 * fract(id * 0.3819660113);
  float v = 0.7 + 0.3 * fract(id * 0.7548776662);
  return srgbToLinear(v * mix(vec3(1.0), rgb, s));
}

vec3 mipColour(float level) {
  vec3 ramp[${mipRamp.length}] = vec3[](${mipRamp.join(', ')});
  int i = int(clamp(floor(level), 0.0, ${mipRamp.length - 1}.0));
  return ramp[i];
}

void main() {
  vec3 base = vec3(0.6);
  if (useTexture > 0.5 && hasMap > 0.5) base = texture2D(map, vUv).rgb;
  if (flatPatches > 0.5) base = patchColour(floor(vPatch + 0.5));
  if (mipViz > 0.5) {
    // The level a trilinear fetch uses: log2 of the texel footprint of one screen pixel.
    vec2 px = vUv * texSize;
    vec2 dx = dFdx(px);
    vec2 dy = dFdy(px);
    float level = max(0.0, 0.5 * log2(max(dot(dx, dx), dot(dy, dy))));
    base = mix(base, mipColour(level), 0.7);
  }
  vec3 n = normalize(vNormal);
  if (!gl_FrontFacing) n = -n;
  vec3 light = normalize(vec3(0.35, 0.55, 1.0));
  float diffuse = max(dot(n, light), 0.0);
  float sky = 0.5 + 0.5 * n.y;
  vec3 colour = base * (0.18 + 0.14 * sky + 0.78 * diffuse);

  vec3 pixels = vBary / max(fwidth(vBary), vec3(1e-6));
  if (showWireframe > 0.5) {
    float d = min(min(pixels.x, pixels.y), pixels.z);
    colour = mix(colour, vec3(0.02), (1.0 - smoothstep(0.4, 1.2, d)) * 0.85);
  }
  if (showBoundaries > 0.5) {
    vec3 e = mix(vec3(1e6), pixels, vMask);
    float d = min(min(e.x, e.y), e.z);
    colour = mix(colour, vec3(1.0, 0.05, 0.3), 1.0 - smoothstep(0.5, 1.3, d));
  }
  gl_FragColor = vec4(colour, 1.0);
  #include <colorspace_fragment>
}
`;

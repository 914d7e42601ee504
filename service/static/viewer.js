// geom viewer: two operands (GeoJSON or SVG path data; paste, upload or draw), an operation, a
// fill rule and a flattening tolerance for curved operands; A, B and
// the result drawn in SVG. A and B are drawn as the kernel reads them under the fill rule
// (their union with nothing, POST /v1/union_all), so what is filled is what the operation
// sees; the rings as given are drawn dashed on top.
"use strict";

const SIZE = 600; // the SVG's user units
const PAD = 24;
const SVG_NS = "http://www.w3.org/2000/svg";

const EXAMPLE_A = {
  type: "Polygon",
  coordinates: [
    [[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]],
    [[1, 1], [1, 3], [3, 3], [3, 1], [1, 1]],
  ],
};
const EXAMPLE_B = {
  type: "Polygon",
  coordinates: [[[2, -1], [6, -1], [6, 5], [2, 5], [2, -1]]],
};

const $ = (id) => document.getElementById(id);
const state = {
  view: null, // {minX, minY, scale, offsetX, offsetY}
  result: null, // the last result Feature
  drawing: null, // {operand, points: [[x, y], ...]}
  runId: 0,
};

// ------------------------------------------------------------------ GeoJSON

/** Every polygon (a list of rings, each a list of [x, y]) of a polygonal GeoJSON object. */
function polygonsOf(obj, out = []) {
  if (obj === null || typeof obj !== "object") return out;
  switch (obj.type) {
    case "Polygon":
      out.push(obj.coordinates || []);
      break;
    case "MultiPolygon":
      for (const polygon of obj.coordinates || []) out.push(polygon);
      break;
    case "GeometryCollection":
      for (const geometry of obj.geometries || []) polygonsOf(geometry, out);
      break;
    case "Feature":
      polygonsOf(obj.geometry, out);
      break;
    case "FeatureCollection":
      for (const feature of obj.features || []) polygonsOf(feature, out);
      break;
    default:
      break;
  }
  return out;
}

/** Where the first position that is not two or three finite numbers is, as an Error
 * ("B: coordinates[0][1][1]: expected a number, got "x""), or null when every one is.
 * Drawing such a position would put NaN into an SVG path. */
function positionError(name, obj) {
  const label = name.toUpperCase();
  const walk = (node, path, depth) => {
    if (node === null || typeof node !== "object") return null;
    const kinds = { Polygon: 2, MultiPolygon: 3 };
    if (node.type in kinds) {
      return checkArrays(node.coordinates, [...path, "coordinates"], kinds[node.type]);
    }
    const members = { GeometryCollection: "geometries", FeatureCollection: "features" };
    if (node.type in members && Array.isArray(node[members[node.type]])) {
      const key = members[node.type];
      for (const [i, part] of node[key].entries()) {
        const found = walk(part, [...path, key, i], depth + 1);
        if (found) return found;
      }
    }
    if (node.type === "Feature") return walk(node.geometry, [...path, "geometry"], depth + 1);
    return null;
  };
  // nesting: 2 (Polygon: rings of positions) or 3 (MultiPolygon: polygons of rings)
  const checkArrays = (node, path, nesting) => {
    if (!Array.isArray(node)) return `${where(path)}: expected an array, got ${typeName(node)}`;
    if (nesting === 0) return checkPosition(node, path);
    for (const [i, item] of node.entries()) {
      const found = checkArrays(item, [...path, i], nesting - 1);
      if (found) return found;
    }
    return null;
  };
  const checkPosition = (position, path) => {
    if (position.length < 2 || position.length > 3) {
      return `${where(path)}: a position has 2 or 3 numbers, got ${position.length}`;
    }
    for (const [i, value] of position.entries()) {
      if (typeof value !== "number" || !Number.isFinite(value)) {
        return `${where([...path, i])}: expected a number, got ${JSON.stringify(value)}`;
      }
    }
    return null;
  };
  const where = (path) =>
    path.map((part, i) => (typeof part === "number" ? `[${part}]` : i ? `.${part}` : part)).join("");
  const typeName = (value) => (value === null ? "null" : Array.isArray(value) ? "array" : typeof value);
  const found = walk(obj, [], 0);
  return found ? new Error(`${label}: ${found}`) : null;
}

/** Vertices of the rings as given, a repeated closing vertex not counted. */
function vertexCount(polygons) {
  let count = 0;
  for (const polygon of polygons) {
    for (const ring of polygon) {
      const n = ring.length;
      const closed = n > 1 && ring[0][0] === ring[n - 1][0] && ring[0][1] === ring[n - 1][1];
      count += closed ? n - 1 : n;
    }
  }
  return count;
}

/** The operand's text: null when empty; a Path operand ({type: "Path", d}) when it is SVG
 * path data or a Path JSON object; GeoJSON otherwise; an Error when it does not parse, a
 * position is not numbers, or path data holds what no path can (NaN, a stray word). */
function readOperand(name) {
  const text = $(`${name}-input`).value.trim();
  if (!text) return null;
  if (!/^[[{]/.test(text)) return pathOperand(name, { type: "Path", d: text });
  let obj;
  try {
    obj = JSON.parse(text);
  } catch (error) {
    return new Error(`${name.toUpperCase()} is not valid JSON: ${error.message}`);
  }
  if (obj !== null && obj.type === "Path") return pathOperand(name, obj);
  return positionError(name, obj) || obj;
}

const PATH_TOKEN = /\s*,?\s*(?:([MmZzLlHhVvCcSsQqTtAa])|([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?))/y;

/** Where path data holds something that is neither a command letter nor a finite number,
 * as a message ("path data at offset 7 ('x'): ..."), or null. Only the service reads the
 * grammar (its 422 says where); this check keeps NaN and Infinity out of the drawing. */
function pathTokenError(d) {
  let offset = 0;
  while (offset < d.length) {
    if (/^[\s,]*$/.test(d.slice(offset))) return null;
    PATH_TOKEN.lastIndex = offset;
    const match = PATH_TOKEN.exec(d);
    const start = offset + d.slice(offset).search(/[^\s,]/);
    if (!match || (match[2] !== undefined && !Number.isFinite(Number(match[2])))) {
      const what = JSON.stringify(d.slice(start, start + 8)).slice(1, -1);
      return `path data at offset ${start} ('${what}'): expected a command letter or a finite number`;
    }
    offset = PATH_TOKEN.lastIndex;
  }
  return null;
}

/** A Path operand checked for drawing: its path data (the ``d``, or the ``segments`` joined
 * into one) in ``drawn``; an Error saying where when a part is not a command or a number. */
function pathOperand(name, obj) {
  const label = name.toUpperCase();
  let d = obj.d;
  if (typeof d !== "string") {
    if (!Array.isArray(obj.segments)) return new Error(`${label}: a Path has "d" (path data) or "segments"`);
    const parts = [];
    for (const [i, segment] of obj.segments.entries()) {
      const ok =
        Array.isArray(segment) &&
        typeof segment[0] === "string" &&
        segment.slice(1).every((value) => typeof value === "number" && Number.isFinite(value));
      if (!ok) return new Error(`${label}: segments[${i}]: expected [command, number, ...], got ${JSON.stringify(segment)}`);
      parts.push(segment.join(" "));
    }
    d = parts.join(" ");
  }
  const found = pathTokenError(d);
  if (found) return new Error(`${label}: ${found}`);
  return { operand: obj, drawn: d };
}

const isPath = (operand) => operand !== null && !(operand instanceof Error) && "drawn" in operand;

function writeOperand(name, obj) {
  $(`${name}-input`).value = obj === null ? "" : JSON.stringify(obj);
}

// ------------------------------------------------------------------ view

function boundsOf(polygonLists) {
  let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
  for (const polygons of polygonLists) {
    for (const polygon of polygons) {
      for (const ring of polygon) {
        for (const p of ring) {
          const x = Number(p[0]), y = Number(p[1]);
          if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
          if (x < minX) minX = x;
          if (x > maxX) maxX = x;
          if (y < minY) minY = y;
          if (y > maxY) maxY = y;
        }
      }
    }
  }
  if (minX > maxX) return { minX: 0, minY: 0, maxX: 10, maxY: 10 };
  if (minX === maxX) { minX -= 0.5; maxX += 0.5; }
  if (minY === maxY) { minY -= 0.5; maxY += 0.5; }
  return { minX, minY, maxX, maxY };
}

/** Whether bounds look like longitude/latitude (as mapshaper guesses): within
 * [-180, 180] x [-90, 90]. */
function isGeographic(bounds) {
  return bounds.minX >= -180 && bounds.maxX <= 180 && bounds.minY >= -90 && bounds.maxY <= 90;
}

/** The view of the bounds: y up, and for longitude/latitude x shrunk by the cosine of the
 * latitude of the view's centre, so that a degree of longitude there is as long as it is
 * on the ground (a country at 46°N is not drawn 1.44 times too wide). */
function fit(bounds) {
  const aspect = isGeographic(bounds)
    ? Math.cos((((bounds.minY + bounds.maxY) / 2) * Math.PI) / 180)
    : 1;
  const width = (bounds.maxX - bounds.minX) * aspect, height = bounds.maxY - bounds.minY;
  const scale = (SIZE - 2 * PAD) / Math.max(width, height);
  return {
    minX: bounds.minX,
    minY: bounds.minY,
    scale, // screen units per unit of y
    scaleX: scale * aspect, // screen units per unit of x
    aspect,
    offsetX: (SIZE - width * scale) / 2,
    offsetY: (SIZE - height * scale) / 2,
  };
}

const toScreen = (v, p) => [
  (p[0] - v.minX) * v.scaleX + v.offsetX,
  SIZE - ((p[1] - v.minY) * v.scale + v.offsetY), // y up
];
const toData = (v, q) => [
  (q[0] - v.offsetX) / v.scaleX + v.minX,
  (SIZE - q[1] - v.offsetY) / v.scale + v.minY,
];

/** SVG path data: one subpath per ring, so that holes show through under evenodd.
 * Operands are checked first (readOperand); a position that is not finite is left out
 * all the same, so that no path ever holds NaN. */
function pathData(polygons, view) {
  const parts = [];
  for (const polygon of polygons) {
    for (const ring of polygon) {
      const screen = ring.map((p) => toScreen(view, p)).filter((q) => q.every(Number.isFinite));
      if (screen.length === 0) continue;
      const points = screen.map((q) => q.map((c) => c.toFixed(2)).join(" "));
      parts.push(`M${points.join("L")}Z`);
    }
  }
  return parts.join("");
}

function niceStep(span) {
  const raw = span / 8;
  const power = 10 ** Math.floor(Math.log10(raw));
  for (const m of [1, 2, 5, 10]) if (m * power >= raw) return m * power;
  return 10 * power;
}

function drawGrid(view) {
  const grid = $("grid");
  grid.replaceChildren();
  const [x0, y0] = toData(view, [0, SIZE]);
  const [x1, y1] = toData(view, [SIZE, 0]);
  const step = niceStep(Math.max(x1 - x0, y1 - y0));
  const label = (value) => String(Number(value.toPrecision(6)));
  for (let x = Math.ceil(x0 / step) * step; x <= x1; x += step) {
    const [sx] = toScreen(view, [x, 0]);
    grid.append(svg("line", { x1: sx, y1: 0, x2: sx, y2: SIZE }));
    grid.append(svg("text", { x: sx + 2, y: SIZE - 3 }, label(x)));
  }
  for (let y = Math.ceil(y0 / step) * step; y <= y1; y += step) {
    const [, sy] = toScreen(view, [0, y]);
    grid.append(svg("line", { x1: 0, y1: sy, x2: SIZE, y2: sy }));
    grid.append(svg("text", { x: 3, y: sy - 2 }, label(y)));
  }
}

function svg(tag, attributes, text) {
  const element = document.createElementNS(SVG_NS, tag);
  for (const [key, value] of Object.entries(attributes)) element.setAttribute(key, value);
  if (text !== undefined) element.textContent = text;
  return element;
}

/** The bounds of path data in data units, as a polygon for boundsOf (none when it draws
 * nothing): the browser's own box of the curves, measured on the operand's rings element. */
function pathPolygons(element, d) {
  element.removeAttribute("transform");
  element.setAttribute("d", d);
  if (element.getTotalLength() === 0) return [];
  const box = element.getBBox();
  const [x0, y0, x1, y1] = [box.x, box.y, box.x + box.width, box.y + box.height];
  if (![x0, y0, x1, y1].every(Number.isFinite)) return [];
  return [[[[x0, y0], [x1, y0], [x1, y1], [x0, y1]]]];
}

/** The SVG transform that takes data units to the view (toScreen as a matrix), or null
 * when a number of it is not finite. */
function viewTransform(v) {
  const matrix = [v.scaleX, 0, 0, -v.scale, v.offsetX - v.minX * v.scaleX, SIZE - v.offsetY + v.minY * v.scale];
  return matrix.every(Number.isFinite) ? `matrix(${matrix.join(" ")})` : null;
}

/** Redraw the rings as given (and refit the view unless drawing). A curved operand is its
 * own path data, drawn through the view's transform, so its curves stay curves. */
function drawInputs({ refit = true } = {}) {
  const a = readOperand("a"), b = readOperand("b");
  const shapes = { a, b };
  const polygons = {}, bounds = {};
  for (const name of ["a", "b"]) {
    const operand = shapes[name];
    polygons[name] = operand instanceof Error || operand === null || isPath(operand) ? [] : polygonsOf(operand);
    bounds[name] = isPath(operand) ? pathPolygons($(`${name}-rings`), operand.drawn) : polygons[name];
  }
  const resultPolygons = state.result ? polygonsOf(state.result) : [];
  if (refit || state.view === null) {
    state.view = fit(boundsOf([bounds.a, bounds.b, resultPolygons]));
  }
  drawGrid(state.view);
  for (const name of ["a", "b"]) {
    const operand = shapes[name], rings = $(`${name}-rings`);
    const transform = isPath(operand) ? viewTransform(state.view) : null;
    if (transform) {
      rings.setAttribute("d", operand.drawn);
      rings.setAttribute("transform", transform);
    } else {
      rings.removeAttribute("transform");
      rings.setAttribute("d", pathData(polygons[name], state.view));
    }
    rings.classList.toggle("curved", transform !== null);
    $(`${name}-vertices`).textContent =
      operand instanceof Error || operand === null || isPath(operand) ? "–" : vertexCount(polygons[name]);
  }
  const bad = [a, b].find((operand) => operand instanceof Error);
  if (bad) setStatus("error", bad.message);
  return { a, b };
}

// ------------------------------------------------------------------ running

function formatNumber(value) {
  if (typeof value !== "number") return "–";
  if (Number.isInteger(value)) return String(value);
  return String(Number(value.toPrecision(10)));
}

function describeError(detail) {
  if (!Array.isArray(detail)) return String(detail);
  return detail.map((item) => `${item.msg}${item.loc ? ` (at ${item.loc.join(".")})` : ""}`).join("\n");
}

async function post(path, body) {
  const response = await fetch(path, {
    method: "POST",
    headers: { "Content-Type": "application/json", Accept: "application/geo+json" },
    body: JSON.stringify(body),
  });
  const payload = await response.json();
  if (!response.ok) {
    throw new Error(`${response.status}: ${describeError(payload.detail)}`);
  }
  return payload;
}

function setStatus(stateName, text) {
  const status = $("status");
  status.dataset.state = stateName;
  status.textContent = text;
}

/** The answer's curves (properties.path, with a curved operand) as an outline through the
 * view's transform, so they stay curves; nothing when the answer has none. */
function drawResultCurves(result, view) {
  const element = $("result-curves");
  const d = result && typeof result.properties.path === "string" ? result.properties.path : "";
  const transform = d && pathTokenError(d) === null ? viewTransform(view) : null;
  if (transform) {
    element.setAttribute("d", d);
    element.setAttribute("transform", transform);
  } else {
    element.setAttribute("d", "");
    element.removeAttribute("transform");
  }
}

function clearRegions() {
  for (const id of ["a-path", "b-path", "result-path", "result-curves"]) $(id).setAttribute("d", "");
  for (const id of ["a-area", "b-area", "result-area", "result-vertices"]) $(id).textContent = "–";
}

/** What the service is sent for an operand: a Path operand as it was given. */
const sent = (operand) => (isPath(operand) ? operand.operand : operand);

/** An operand's region as the kernel reads it: GeoJSON's union with nothing under the fill
 * rule; a Path's union with itself (union_all takes no Path), flattened at the tolerance. */
function regionOf(operand, fillRule, tolerance) {
  if (isPath(operand)) {
    const path = operand.operand;
    return post("/v1/boolean", { op: "union", a: path, b: path, fill_rule: fillRule, tolerance });
  }
  return post("/v1/union_all", { shapes: [operand], fill_rule: fillRule });
}

/** The tolerance box: null when empty (the service's default), else a positive number or
 * an Error. */
function readTolerance() {
  const text = $("tolerance").value.trim();
  if (!text) return null;
  const value = Number(text);
  if (!Number.isFinite(value) || value <= 0) {
    return new Error(`tolerance: expected a positive number, got ${JSON.stringify(text)}`);
  }
  return value;
}

async function run() {
  const runId = ++state.runId;
  const { a, b } = drawInputs({ refit: false });
  for (const operand of [a, b]) {
    if (operand instanceof Error) {
      state.result = null;
      clearRegions();
      $("download").disabled = true;
      setStatus("error", operand.message);
      return;
    }
  }
  if (a === null || b === null) {
    setStatus("error", "Give both A and B (paste, upload or draw them).");
    return;
  }
  const tolerance = readTolerance();
  if (tolerance instanceof Error) {
    setStatus("error", tolerance.message);
    return;
  }
  const op = $("op").value;
  const fillRule = $("fill-rule").value || null;
  setStatus("running", `${op}…`);
  $("run").disabled = true;
  const started = performance.now();
  try {
    const [result, regionA, regionB] = (
      await Promise.allSettled([
        // with a curved operand the answer comes back as curves too (properties.path)
        post("/v1/boolean", {
          op,
          a: sent(a),
          b: sent(b),
          fill_rule: fillRule,
          tolerance,
          ...(isPath(a) || isPath(b) ? { keep_curves: true } : {}),
        }),
        regionOf(a, fillRule, tolerance),
        regionOf(b, fillRule, tolerance),
      ])
    ).map((outcome) => {
      // the operation's own error names the operand ("body.b..."): it is the one to show
      if (outcome.status === "rejected") throw outcome.reason;
      return outcome.value;
    });
    if (runId !== state.runId) return; // a newer run started meanwhile
    state.result = result;
    drawInputs({ refit: state.drawing === null });
    const view = state.view;
    $("a-path").setAttribute("d", pathData(polygonsOf(regionA), view));
    $("b-path").setAttribute("d", pathData(polygonsOf(regionB), view));
    $("result-path").setAttribute("d", pathData(polygonsOf(result), view));
    drawResultCurves(result, view);
    $("a-area").textContent = formatNumber(regionA.properties.area);
    $("b-area").textContent = formatNumber(regionB.properties.area);
    // a curved operand's vertices are those of its flattening at the tolerance
    if (isPath(a)) $("a-vertices").textContent = String(regionA.properties.vertices);
    if (isPath(b)) $("b-vertices").textContent = String(regionB.properties.vertices);
    $("result-area").textContent = formatNumber(result.properties.area);
    $("result-vertices").textContent = String(result.properties.vertices);
    $("download").disabled = false;
    const polygons = polygonsOf(result);
    const holes = polygons.reduce((n, polygon) => n + Math.max(0, polygon.length - 1), 0);
    const warnings = result.properties.warnings ? `\n${result.properties.warnings.join("\n")}` : "";
    const ms = Math.round(performance.now() - started);
    setStatus(
      "done",
      `${result.properties.op}: ${polygons.length} polygon${polygons.length === 1 ? "" : "s"}, ` +
        `${holes} hole${holes === 1 ? "" : "s"}, grid unit ${result.properties.grid_unit.toPrecision(3)}` +
        ` (${ms} ms)${warnings}`,
    );
  } catch (error) {
    if (runId !== state.runId) return;
    state.result = null;
    clearRegions();
    $("download").disabled = true;
    setStatus("error", error.message);
  } finally {
    if (runId === state.runId) $("run").disabled = false;
  }
}

function download() {
  if (!state.result) return;
  const blob = new Blob([JSON.stringify(state.result)], { type: "application/geo+json" });
  const link = document.createElement("a");
  link.href = URL.createObjectURL(blob);
  link.download = `geom-${state.result.properties.op}.geojson`;
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(link.href), 1000);
}

// ------------------------------------------------------------------ upload

/** Elements whose contents are not drawn where they stand (they are referenced). */
const UNDRAWN = "defs, clipPath, mask, symbol, marker, pattern";

/** An SVG element's outline as path data (the CLI's reading of the same elements). */
function elementPathData(element) {
  const number = (key) => Number(element.getAttribute(key) || 0);
  const tag = element.localName;
  if (tag === "path") return element.getAttribute("d") || "";
  if (tag === "circle" || tag === "ellipse") {
    const [cx, cy] = [number("cx"), number("cy")];
    const [rx, ry] = tag === "circle" ? [number("r"), number("r")] : [number("rx"), number("ry")];
    if (!(rx > 0 && ry > 0)) return "";
    const arc = `A${rx} ${ry} 0 1 0`;
    return `M${cx + rx} ${cy}${arc} ${cx - rx} ${cy}${arc} ${cx + rx} ${cy}Z`;
  }
  if (tag === "rect") {
    const [x, y, w, h] = [number("x"), number("y"), number("width"), number("height")];
    if (!(w > 0 && h > 0)) return "";
    // SVG's rounded corners: a missing radius takes the other's, both at most half a side
    let [rx, ry] = [element.getAttribute("rx"), element.getAttribute("ry")].map((v) => (v === null ? null : Number(v)));
    if (rx === null) rx = ry ?? 0;
    if (ry === null) ry = rx;
    [rx, ry] = [Math.min(rx, w / 2), Math.min(ry, h / 2)];
    if (!(rx > 0 && ry > 0)) return `M${x} ${y}H${x + w}V${y + h}H${x}Z`;
    const a = `A${rx} ${ry} 0 0 1`;
    return (
      `M${x + rx} ${y}H${x + w - rx}${a} ${x + w} ${y + ry}V${y + h - ry}${a} ${x + w - rx} ${y + h}` +
      `H${x + rx}${a} ${x} ${y + h - ry}V${y + ry}${a} ${x + rx} ${y}Z`
    );
  }
  const points = (element.getAttribute("points") || "").trim().split(/[\s,]+/).filter(Boolean);
  if (points.length < 6) return "";
  const pairs = [];
  for (let i = 0; i + 1 < points.length; i += 2) pairs.push(`${points[i]} ${points[i + 1]}`);
  return `M${pairs.join("L")}Z`;
}

/** An SVG file's filled elements (path, rect, circle, ellipse, polygon) as one Path
 * operand: their path data joined, under their fill-rule; an Error when the file does not
 * parse, fills nothing, mixes fill rules, or transforms an element (a transform is never
 * applied silently: the shape would be misplaced). */
function svgFileOperand(fileName, text) {
  const doc = new DOMParser().parseFromString(text, "image/svg+xml");
  if (doc.getElementsByTagName("parsererror").length > 0 || doc.documentElement.localName !== "svg") {
    return new Error(`${fileName} is not an SVG document that parses`);
  }
  const parts = [];
  const rules = new Set();
  for (const element of doc.querySelectorAll("path, rect, circle, ellipse, polygon")) {
    if (element.closest(UNDRAWN)) continue;
    const transformed = element.closest("[transform]");
    if (transformed) {
      return new Error(`${fileName}: <${element.localName}> is under a transform, which the viewer does not apply`);
    }
    const d = elementPathData(element).trim();
    if (!d) continue;
    parts.push(d);
    const style = /fill-rule\s*:\s*(evenodd|nonzero)/.exec(element.getAttribute("style") || "");
    const inherited = element.closest("[fill-rule]");
    rules.add(style ? style[1] : inherited ? inherited.getAttribute("fill-rule") : "nonzero");
  }
  if (parts.length === 0) return new Error(`${fileName}: no path, rect, circle, ellipse or polygon to fill`);
  if (rules.size > 1) return new Error(`${fileName}: its elements mix the fill rules ${[...rules].join(" and ")}`);
  const [rule] = rules;
  const operand = { type: "Path", d: parts.join(" ") };
  if (rule === "evenodd") operand.fill_rule = "evenodd";
  return operand;
}

function upload(name, input) {
  const file = input.files && input.files[0];
  if (!file) return;
  const reader = new FileReader();
  reader.onload = () => {
    const text = String(reader.result);
    if (/\.svg$/i.test(file.name) || /^\s*(<\?xml|<svg)/.test(text)) {
      const operand = svgFileOperand(file.name, text);
      input.value = "";
      if (operand instanceof Error) {
        setStatus("error", operand.message);
        return;
      }
      writeOperand(name, operand);
    } else {
      $(`${name}-input`).value = text;
    }
    input.value = "";
    state.result = null;
    drawInputs();
    run();
  };
  reader.onerror = () => setStatus("error", `cannot read ${file.name}`);
  reader.readAsText(file);
}

// ------------------------------------------------------------------ drawing

function svgPoint(event) {
  const canvas = $("canvas");
  const point = canvas.createSVGPoint();
  point.x = event.clientX;
  point.y = event.clientY;
  const local = point.matrixTransform(canvas.getScreenCTM().inverse());
  return [local.x, local.y];
}

function startDrawing(name) {
  if (state.drawing && state.drawing.operand === name) {
    stopDrawing();
    return;
  }
  if (isPath(readOperand(name))) {
    // drawn rings are polygons: they would replace the path data, which is not dropped unasked
    setStatus("error", `${name.toUpperCase()} holds path data: Clear it to draw ${name.toUpperCase()}.`);
    return;
  }
  if (state.view === null) drawInputs();
  state.drawing = { operand: name, points: [] };
  $("canvas").classList.add("drawing");
  $("drawing-help").hidden = false;
  $("drawing-operand").textContent = name.toUpperCase();
  for (const other of ["a", "b"]) $(`${other}-draw`).classList.toggle("active", other === name);
  renderDrawing();
}

function stopDrawing() {
  state.drawing = null;
  $("canvas").classList.remove("drawing");
  $("drawing-help").hidden = true;
  for (const name of ["a", "b"]) $(`${name}-draw`).classList.remove("active");
  $("drawing").replaceChildren();
}

function renderDrawing() {
  const layer = $("drawing");
  layer.replaceChildren();
  if (!state.drawing) return;
  const screen = state.drawing.points.map((p) => toScreen(state.view, p));
  if (screen.length > 1) {
    layer.append(svg("polyline", { points: screen.map((q) => q.join(",")).join(" ") }));
  }
  screen.forEach((q, i) => {
    layer.append(svg("circle", { cx: q[0], cy: q[1], r: i === 0 ? 5 : 3, class: i === 0 ? "first" : "" }));
  });
}

function addPoint(event) {
  if (!state.drawing) return;
  const q = svgPoint(event);
  const points = state.drawing.points;
  if (points.length >= 3) {
    const first = toScreen(state.view, points[0]);
    if (Math.hypot(first[0] - q[0], first[1] - q[1]) <= 8) {
      closeRing();
      return;
    }
  }
  const p = toData(state.view, q);
  const last = points[points.length - 1];
  if (last) {
    const l = toScreen(state.view, last);
    if (Math.hypot(l[0] - q[0], l[1] - q[1]) < 2) return; // the second click of a double-click
  }
  points.push(p);
  renderDrawing();
}

/** Add the drawn ring to its operand: a new polygon, or a hole of the last one; then
 * run, unless ``andRun`` is false. */
function closeRing({ andRun = true } = {}) {
  const drawing = state.drawing;
  if (!drawing) return;
  if (drawing.points.length < 3) {
    setStatus("error", "A ring needs at least 3 vertices.");
    return;
  }
  const digits = Math.max(0, Math.ceil(-Math.log10(1 / Math.max(state.view.scale, state.view.scaleX))) + 1);
  const ring = drawing.points.map((p) => p.map((c) => Number(c.toFixed(digits))));
  ring.push(ring[0]);
  const current = readOperand(drawing.operand);
  const polygons = current instanceof Error || current === null ? [] : polygonsOf(current);
  if ($("draw-hole").checked && polygons.length > 0) {
    polygons[polygons.length - 1] = [...polygons[polygons.length - 1], ring];
  } else {
    polygons.push([ring]);
  }
  writeOperand(drawing.operand, { type: "MultiPolygon", coordinates: polygons });
  drawing.points = [];
  renderDrawing();
  drawInputs({ refit: false });
  if (andRun) run();
}

// ------------------------------------------------------------------ wiring

function init() {
  writeOperand("a", EXAMPLE_A);
  writeOperand("b", EXAMPLE_B);
  $("controls").addEventListener("submit", (event) => {
    event.preventDefault();
    // Run ends drawing: a ring in progress is closed (if it has 3 vertices) first
    if (state.drawing) {
      if (state.drawing.points.length >= 3) closeRing({ andRun: false });
      stopDrawing();
    }
    run();
  });
  $("download").addEventListener("click", download);
  for (const name of ["a", "b"]) {
    $(`${name}-input`).addEventListener("change", () => {
      state.result = null;
      drawInputs();
    });
    $(`${name}-file`).addEventListener("change", (event) => upload(name, event.target));
    $(`${name}-draw`).addEventListener("click", () => startDrawing(name));
    $(`${name}-clear`).addEventListener("click", () => {
      writeOperand(name, null);
      state.result = null;
      clearRegions();
      drawInputs();
    });
  }
  for (const id of ["op", "fill-rule", "tolerance"]) $(id).addEventListener("change", run);
  for (const name of ["a", "b", "result"]) {
    $(`show-${name}`).addEventListener("change", (event) => {
      const hidden = !event.target.checked;
      $(`${name}-path`).classList.toggle("hidden", hidden);
      $(name === "result" ? "result-curves" : `${name}-rings`).classList.toggle("hidden", hidden);
    });
  }
  const canvas = $("canvas");
  canvas.addEventListener("click", addPoint);
  canvas.addEventListener("dblclick", (event) => {
    event.preventDefault();
    if (state.drawing) closeRing();
  });
  canvas.addEventListener("mousemove", (event) => {
    if (!state.view) return;
    const [x, y] = toData(state.view, svgPoint(event));
    $("cursor").textContent = `x ${formatNumber(Number(x.toPrecision(5)))}, y ${formatNumber(Number(y.toPrecision(5)))}`;
  });
  $("draw-done").addEventListener("click", () => closeRing());
  document.addEventListener("keydown", (event) => {
    if (!state.drawing) return;
    if (event.key === "Escape") stopDrawing();
    else if (event.key === "Enter" && event.target.tagName !== "TEXTAREA") {
      // Enter finishes: the ring is closed and drawing ends (a click on the first vertex
      // or a double-click closes a ring and keeps drawing)
      event.preventDefault();
      const closing = state.drawing.points.length >= 3;
      if (closing) closeRing({ andRun: false });
      stopDrawing();
      if (closing) run();
    }
  });
  drawInputs();
  run();
}

document.addEventListener("DOMContentLoaded", init);

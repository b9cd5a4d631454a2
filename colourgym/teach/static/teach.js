// The teaching station's page: live view, regions, the robot's guess, Add, Train, Undo,
// Active mode, plots. Talks to the server's JSON API; a WebSocket brings frames and state.
"use strict";

const token = new URLSearchParams(location.search).get("token");
const $ = (id) => document.getElementById(id);
const view = $("view");
const ctx = view.getContext("2d");

const teach = {
  frame: null,        // {frame, width, height, regions, info} of the frame shown
  bitmap: null,       // its image
  latest: null,       // the newest frame received (meta and bitmap), when the view is frozen
  selection: null,    // {frame, region} or {frame, box}
  selectedAt: 0,      // when the selection was made (ms), for the answer time
  state: null,        // the server's state
  drag: null,
};
window.teach = teach;

function withToken(url) {
  return token ? url + (url.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(token) : url;
}

async function api(path, body, raw) {
  const headers = {};
  if (token) headers["Authorization"] = "Bearer " + token;
  const opts = { method: body === undefined ? "GET" : "POST", headers };
  if (raw) {
    headers["Content-Type"] = "application/octet-stream";
    opts.body = raw;
  } else if (body !== undefined) {
    headers["Content-Type"] = "application/json";
    opts.body = JSON.stringify(body);
  }
  const resp = await fetch(path, opts);
  let data = null;
  try { data = await resp.json(); } catch (e) { data = { error: resp.statusText }; }
  if (!resp.ok) {
    const err = new Error(data.error || resp.statusText);
    err.status = resp.status;
    err.suggestions = data.suggestions || [];
    throw err;
  }
  return data;
}

function say(text, error) {
  const m = $("message");
  m.textContent = text;
  m.className = error ? "error" : "";
}

function fail(err) {
  say(err.message, true);
  const box = $("suggest");
  box.replaceChildren();
  for (const s of err.suggestions || []) {
    const b = document.createElement("button");
    b.textContent = s;
    b.onclick = () => { $("name").value = s; box.replaceChildren(); };
    box.append(b);
  }
}

// -- drawing ------------------------------------------------------------------------------

function scale() { return view.width / (teach.frame ? teach.frame.width : view.width); }

function path(outline) {
  ctx.beginPath();
  outline.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
  ctx.closePath();
}

function draw() {
  const f = teach.frame;
  if (!f || !teach.bitmap) return;
  if (view.width !== f.width || view.height !== f.height) {
    view.width = f.width;
    view.height = f.height;
  }
  ctx.drawImage(teach.bitmap, 0, 0);
  ctx.lineWidth = 1;
  for (const r of f.regions) {
    ctx.strokeStyle = "rgba(255,255,255,0.8)";
    path(r.outline);
    ctx.stroke();
  }
  const ask = teach.state && teach.state.ask;
  if (ask && ask.frame === f.frame) {
    ctx.save();
    ctx.lineWidth = 3;
    ctx.strokeStyle = "#ff2d95";
    ctx.setLineDash([5, 3]);
    const [x, y, w, h] = ask.bbox;
    ctx.strokeRect(x - 4, y - 4, w + 8, h + 8);
    ctx.restore();
  }
  const s = teach.selection;
  if (s && s.frame === f.frame) {
    ctx.lineWidth = 2;
    ctx.strokeStyle = "#ffd400";
    if (s.box) {
      ctx.strokeRect(...s.box);
    } else {
      const r = f.regions.find((q) => q.id === s.region);
      if (r) { path(r.outline); ctx.stroke(); }
    }
  }
  if (teach.drag && teach.drag.box) {
    ctx.lineWidth = 1;
    ctx.strokeStyle = "#ffd400";
    ctx.setLineDash([4, 2]);
    ctx.strokeRect(...teach.drag.box);
    ctx.setLineDash([]);
  }
  view.dataset.frame = String(f.frame);
}

function showFrame(meta, bitmap) {
  teach.frame = meta;
  teach.bitmap = bitmap;
  const info = meta.info || {};
  $("frameinfo").textContent = `frame ${meta.frame}` +
    (info.regime ? ` · ${info.scenario} · ${info.regime} · scene ${info.scene_seed}` : "") +
    (info.sun ? ` · sun ${info.sun[0].toFixed(1)}° up, ${info.sun[1].toFixed(0)}° from the heading` : "");
  $("frameinfo").dataset.sun = info.sun ? info.sun.join(",") : "";
  draw();
}

// -- the plots ----------------------------------------------------------------------------

function dot(c, x, y, rgb) {
  c.beginPath();
  c.arc(x, y, 5, 0, 2 * Math.PI);
  c.fillStyle = `rgb(${rgb.map(Math.round).join(",")})`;
  c.fill();
  c.strokeStyle = "#0008";
  c.stroke();
}

function plotRGB(answers) {
  const cv = $("rgbplot"), c = cv.getContext("2d");
  c.clearRect(0, 0, cv.width, cv.height);
  // An isometric view of the RGB cube: black at the bottom, white at the top.
  const S = 95, ox = cv.width / 2, oy = cv.height - 25;
  const P = (r, g, b) => [ox + (r - g) * 0.866 * S, oy - ((r + g) * 0.5 + b) * S];
  c.strokeStyle = "#c5cad3";
  c.lineWidth = 1;
  const corners = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, 0, 1], [0, 1, 1], [1, 1, 1]];
  for (const a of corners) for (const b of corners) {
    const d = a.reduce((s, v, i) => s + Math.abs(v - b[i]), 0);
    if (d === 1 && a < b) {
      c.beginPath(); c.moveTo(...P(...a)); c.lineTo(...P(...b)); c.stroke();
    }
  }
  c.fillStyle = "#6b7280";
  c.fillText("R", ...P(1.08, 0, 0)); c.fillText("G", ...P(0, 1.1, 0)); c.fillText("B", ...P(0, 0, 1.08));
  for (const a of answers) dot(c, ...P(...a.rgb.map((v) => v / 255)), a.rgb);
}

function plotLab(answers) {
  const cv = $("labplot"), c = cv.getContext("2d");
  c.clearRect(0, 0, cv.width, cv.height);
  // Scaled to the answers (at least +-40), so a few dull colours still spread out.
  const far = Math.max(40, ...answers.filter((a) => a.lab).map((a) => 1.1 * Math.max(Math.abs(a.lab[1]), Math.abs(a.lab[2]))));
  const ox = cv.width / 2, oy = cv.height / 2, S = (cv.height / 2 - 12) / far;
  c.strokeStyle = "#c5cad3";
  c.beginPath(); c.moveTo(10, oy); c.lineTo(cv.width - 10, oy); c.moveTo(ox, 8); c.lineTo(ox, cv.height - 8); c.stroke();
  c.fillStyle = "#6b7280";
  c.fillText("a*", cv.width - 22, oy - 4); c.fillText("b*", ox + 4, 16);
  c.fillText(`±${Math.round(far)}`, 8, cv.height - 8);
  for (const a of answers) if (a.lab) dot(c, ox + a.lab[1] * S, oy - a.lab[2] * S, a.rgb);
}

// -- the state ----------------------------------------------------------------------------

function showState(st) {
  const old = teach.state;
  teach.state = st;
  $("source").textContent = st.source + (st.sun ? ` · ${st.sun}` : "") +
    (st.sees_sun ? " · the model sees the sun" : "");
  $("folder").textContent = st.folder.split("/").pop();
  $("folder").title = st.folder;
  $("count").textContent = String(st.answers.length);
  $("count").dataset.n = String(st.answers.length);
  const words = $("words");
  if (!old || old.words.join() !== st.words.join()) {
    words.replaceChildren(...st.words.map((w) => Object.assign(document.createElement("option"), { value: w })));
  }
  const sel = $("strategy");
  if (!sel.options.length) {
    for (const s of st.strategies) sel.append(new Option(s, s));
    sel.value = st.strategy || "margin";
    $("active").checked = !!st.strategy;
  }
  const t = st.trained;
  const tr = $("trained");
  if (t) {
    const acc = t.validation_accuracy == null ? "n/a (too few samples)" : `${(100 * t.validation_accuracy).toFixed(0)}%`;
    tr.textContent = `${t.learner}: K = ${t.k ?? "n/a"}, validation accuracy ${acc}, ` +
      `${t.n_samples} samples (${t.n_answers} answers)`;
    tr.dataset.k = String(t.k ?? "");
  } else {
    tr.textContent = st.has_model ? "the model file's learner (not retrained)" : "not trained yet";
    tr.dataset.k = "";
  }
  const rows = st.answers.slice(-12).reverse().map((a) => {
    const tr = document.createElement("tr");
    tr.dataset.id = String(a.id);
    const sw = `<span class="swatch" style="background:rgb(${a.rgb.map(Math.round).join(",")})"></span>`;
    const guess = a.guess ? `${a.guess} (${(100 * a.confidence).toFixed(0)}%)` : "—";
    const secs = a.seconds == null ? "" : a.seconds.toFixed(1);
    tr.innerHTML = `<td>${a.id}</td><td>${sw}</td><td></td><td></td><td>${secs}${a.asked ? " ?" : ""}</td>`;
    tr.children[2].textContent = a.label;
    tr.children[3].textContent = guess;
    return tr;
  });
  $("answers").tBodies[0].replaceChildren(...rows);
  plotRGB(st.answers);
  plotLab(st.answers);
  const ask = st.ask;
  const box = $("ask");
  if (ask) {
    box.hidden = false;
    box.textContent = `The robot asks: what is the highlighted region called? (${ask.strategy})`;
    if (!(teach.selection && teach.selection.region === ask.region && teach.selection.frame === ask.frame)) {
      if (teach.frame && ask.frame === teach.frame.frame) select({ frame: ask.frame, region: ask.region });
      else showAsked(ask);
    }
  } else {
    box.hidden = true;
  }
  $("next").disabled = !!st.live;
  draw();
}

// A question about a frame the page no longer shows (a live source moved on): show that frame.
async function showAsked(ask) {
  const key = `${ask.frame}:${ask.region}`;
  if (teach.showing === key) return;
  teach.showing = key;
  try {
    const headers = token ? { Authorization: "Bearer " + token } : {};
    const [meta, blob] = await Promise.all([
      api(`api/regions/${ask.frame}`),
      fetch(`api/frame/${ask.frame}.jpg`, { headers }).then((r) => r.blob()),
    ]);
    const bitmap = await createImageBitmap(blob);
    if (teach.frame && teach.state && teach.state.live) teach.latest = [teach.frame, teach.bitmap];
    showFrame(meta, bitmap);
    select({ frame: ask.frame, region: ask.region });
  } catch (err) { fail(err); }
  teach.showing = null;
}

// -- selecting, naming --------------------------------------------------------------------

async function select(sel) {
  teach.selection = sel;
  $("guess").dataset.for = "";
  teach.selectedAt = performance.now();
  draw();
  if (teach.state && teach.state.live) $("live").hidden = false;
  try {
    const g = await api("api/guess", sel);
    const el = $("guess");
    el.textContent = g.guess ? `${g.guess} (${(100 * g.confidence).toFixed(0)}%)` : "no model yet: teach and Train";
    el.dataset.name = g.guess || "";
    el.dataset.for = `${sel.frame}:${sel.region || sel.box.join(",")}`;
  } catch (err) { fail(err); }
}

function inside(outline, x, y) {
  let c = false;
  for (let i = 0, j = outline.length - 1; i < outline.length; j = i++) {
    const [xi, yi] = outline[i], [xj, yj] = outline[j];
    if ((yi > y) !== (yj > y) && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) c = !c;
  }
  return c;
}

function regionAt(x, y) {
  const f = teach.frame;
  const hits = f.regions.filter((r) => {
    const [bx, by, bw, bh] = r.bbox;
    return x >= bx && y >= by && x < bx + bw && y < by + bh;
  });
  hits.sort((a, b) => (inside(b.outline, x, y) - inside(a.outline, x, y)) ||
    (a.bbox[2] * a.bbox[3] - b.bbox[2] * b.bbox[3]));
  return hits[0];
}

function pixel(ev) {
  const r = view.getBoundingClientRect();
  return [(ev.clientX - r.left) * (view.width / r.width), (ev.clientY - r.top) * (view.height / r.height)];
}

view.addEventListener("mousedown", (ev) => {
  if (!teach.frame) return;
  teach.drag = { start: pixel(ev), frame: teach.frame.frame };
});
view.addEventListener("mousemove", (ev) => {
  const d = teach.drag;
  if (!d) return;
  const [x, y] = pixel(ev);
  d.box = [Math.min(x, d.start[0]), Math.min(y, d.start[1]), Math.abs(x - d.start[0]), Math.abs(y - d.start[1])];
  draw();
});
view.addEventListener("mouseup", (ev) => {
  const d = teach.drag;
  teach.drag = null;
  if (!d || !teach.frame) return;
  const [x, y] = pixel(ev);
  if (Math.abs(x - d.start[0]) < 4 && Math.abs(y - d.start[1]) < 4) {
    const r = regionAt(x, y);
    if (r) select({ frame: d.frame, region: r.id });
    else say("no region there: drag to draw one");
    return;
  }
  const box = [Math.min(x, d.start[0]), Math.min(y, d.start[1]), Math.abs(x - d.start[0]), Math.abs(y - d.start[1])]
    .map(Math.round);
  select({ frame: d.frame, box });
});

async function add() {
  const sel = teach.selection;
  if (!sel) { say("select a region first (click an object, or drag a box)", true); return; }
  const name = $("name").value;
  const seconds = (performance.now() - teach.selectedAt) / 1000;
  try {
    const r = await api("api/answers", { ...sel, name, seconds });
    say(`added #${r.answer.id}: ${r.answer.label}` + (r.asked ? ` (asked; ${r.answer.seconds.toFixed(1)} s)` : ""));
    $("suggest").replaceChildren();
    $("name").value = "";
    teach.selection = null;
    $("guess").textContent = "select a region";
    $("guess").dataset.name = "";
    resume();
    if ($("active").checked) ask();
  } catch (err) { fail(err); }
}

async function ask() {
  try { await api("api/ask", { strategy: $("strategy").value }); } catch (err) { fail(err); }
}

function resume() {
  $("live").hidden = true;
  if (teach.latest) { showFrame(...teach.latest); teach.latest = null; }
}

$("add").onclick = add;
$("name").addEventListener("keydown", (ev) => { if (ev.key === "Enter") add(); });
$("train").onclick = async () => {
  say("training…");
  try {
    const r = await api("api/train", {});
    const t = r.trained;
    say(`trained: K = ${t.k ?? "n/a"}, validation accuracy ` +
      (t.validation_accuracy == null ? "n/a" : `${(100 * t.validation_accuracy).toFixed(0)}%`));
    if (teach.selection) select(teach.selection);
  } catch (err) { fail(err); }
};
$("undo").onclick = async () => {
  const a = teach.state && teach.state.answers;
  try {
    const r = await api("api/undo", { last: a && a.length ? a[a.length - 1].id : null });
    say(`undid #${r.undone.id} (${r.undone.label}); Train again to forget it`);
  } catch (err) { fail(err); }
};
$("next").onclick = async () => {
  teach.selection = null;
  try { await api("api/next", {}); } catch (err) { fail(err); }
};
$("find").onclick = async () => {
  if (!teach.frame) return;
  try {
    const r = await api("api/find", { frame: teach.frame.frame });
    teach.frame.regions = r.regions;
    say(`${r.regions.length} regions found`);
    draw();
  } catch (err) { fail(err); }
};
$("live").onclick = () => { teach.selection = null; resume(); };
$("active").onchange = async () => {
  if ($("active").checked) { ask(); return; }
  try { await api("api/ask", { stop: true }); } catch (err) { fail(err); }
};
$("askbtn").onclick = ask;
$("save-model").href = withToken("api/session/model");
$("save-answers").href = withToken("api/session/answers.zip");
for (const [id, url] of [["load-model", "api/session/model"], ["load-answers", "api/session/answers"]]) {
  $(id).onchange = async (ev) => {
    const file = ev.target.files[0];
    if (!file) return;
    try {
      const r = await api(url, undefined, file);
      say(r.added !== undefined ? `loaded ${r.added} answers` : `loaded ${file.name}: Train to use it`);
    } catch (err) { fail(err); }
    ev.target.value = "";
  };
}

// -- the WebSocket ------------------------------------------------------------------------

function connect() {
  const proto = location.protocol === "https:" ? "wss" : "ws";
  const base = location.pathname.replace(/[^/]*$/, "");
  const ws = new WebSocket(withToken(`${proto}://${location.host}${base}ws`));
  ws.binaryType = "blob";
  let pending = null;
  ws.onopen = () => { $("conn").textContent = "live"; $("conn").className = "pill ok"; };
  ws.onclose = () => {
    $("conn").textContent = "reconnecting"; $("conn").className = "pill";
    setTimeout(connect, 1000);
  };
  ws.onmessage = async (ev) => {
    if (typeof ev.data === "string") {
      const msg = JSON.parse(ev.data);
      if (msg.type === "frame") pending = msg;
      else if (msg.type === "state") showState(msg);
      return;
    }
    const meta = pending;
    pending = null;
    if (!meta) return;
    const bitmap = await createImageBitmap(ev.data);
    const frozen = (teach.selection || teach.drag) && teach.state && teach.state.live;
    if (frozen) { teach.latest = [meta, bitmap]; return; }
    showFrame(meta, bitmap);
    if ($("active").checked && teach.state && !teach.state.live &&
        !(teach.state.ask && teach.state.ask.frame === meta.frame)) ask();
  };
}
connect();

// crane-sim screens: the draft configuration lives here (doc, the TOML document); every check and run goes to the server.
"use strict";
let doc = null, catalogue = null, screens = [], axles = [], currentRun = null, activeScreen = null, series = null, zoom = null;
const $ = (id) => document.getElementById(id);
const esc = (s) => String(s ?? "").replace(/[&<>"']/g, (c) => ({"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;"}[c]));

async function api(path, data) {
  const opts = data === undefined ? {} : {method: "POST", headers: {"Content-Type": "application/json"}, body: JSON.stringify(data)};
  const r = await fetch(path, opts);
  const out = await r.json().catch(() => ({error: `error: ${r.status} ${r.statusText}`}));
  if (!r.ok) { const e = new Error(out.error || r.statusText); e.data = out; throw e; }
  return out;
}
function status(text) { $("status").textContent = text; }
function show(name) {
  document.querySelectorAll(".screen").forEach((s) => s.classList.toggle("active", s.id === `screen-${name}`));
  document.querySelectorAll("#nav button").forEach((b) => b.classList.toggle("active", b.dataset.screen === name));
  if (name === "manager") loadRuns();
}
const numberOr = (v) => (/^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$/.test(v) ? Number(v) : v);
function saveDraft() { sessionStorage.setItem("crane-sim-doc", JSON.stringify(doc)); }

// ---------------------------------------------------------------- main screen
function fillSelect(sel, items, value) {
  sel.innerHTML = items.map((i) => `<option value="${esc(i.code)}">${esc(i.code)}</option>`).join("");
  sel.value = value;
}
function describe() {
  const find = (list, code) => list.find((e) => e.code === code);
  $("carrier-desc").textContent = find(catalogue.carriers, doc.carrier)?.description || "";
  $("dolly-desc").textContent = doc.dolly && doc.dolly !== "none" ? find(catalogue.dollies, doc.dolly)?.description || "" : "no dolly";
  $("boom-desc").textContent = find(catalogue.booms, doc.boom || "none")?.description || "";
}
async function setDoc(newDoc) {
  doc = newDoc; saveDraft();
  fillSelect($("carrier"), catalogue.carriers, doc.carrier);
  fillSelect($("dolly"), [...catalogue.dollies, {code: "none"}], doc.dolly || "none");
  fillSelect($("boom"), catalogue.booms, doc.boom || "none");
  $("config-name").textContent = doc.name || "";
  describe(); roadToForm(); await refreshScreens();
}
async function refreshScreens() {
  status("building the vehicle ..."); $("run").disabled = true;
  try {
    const out = await api("/api/screens", {doc});
    screens = out.screens; axles = out.axles;
    showProblems(out.problems); renderScreens(); drawSchematic();
    status(out.screens.length ? `${doc.name}: ${axles.length} axles, ${out.screens.reduce((n, s) => n + s.fields.length, 0)} parameters` : "");
  } catch (e) { $("config-problems").textContent = e.message; status(""); }
  $("run").disabled = false;
}
function showProblems(problems) {
  const keys = Object.keys(problems || {});
  $("config-problems").textContent = keys.length ? keys.map((k) => problems[k]).join("; ") : "";
  document.querySelectorAll("[data-msg]").forEach((m) => { m.textContent = problems?.[m.dataset.msg] || ""; });
  $("road-msg").textContent = keys.filter((k) => k.startsWith("road")).map((k) => problems[k]).join("; ");
}
function drawSchematic() {
  if (!axles.length) { $("schematic").innerHTML = ""; return; }
  const xmax = Math.max(...axles.map((a) => a.x_m)) + 4, s = 860 / xmax, X = (x) => 20 + (x + 2) * s;
  const parts = {};
  axles.forEach((a) => { (parts[a.group] ||= []).push(a.x_m); });
  const colour = {carrier: "#4a6fa5", dolly: "#a5784a", truck: "#4a6fa5", trailer: "#a5784a"};
  let svg = `<svg viewBox="0 0 900 150" width="900" height="150" role="img" aria-label="axle layout">`;
  const spans = Object.entries(parts).map(([g, xs]) => [g, Math.min(...xs), Math.max(...xs)]);
  if (doc.boom && doc.boom !== "none" && spans.length > 1)
    svg += `<line x1="${X(spans[0][1]) + 10}" y1="40" x2="${X(spans[spans.length - 1][2])}" y2="60" stroke="#333" stroke-width="6"/>`;
  spans.forEach(([g, a, b]) => { svg += `<rect x="${X(a) - 25}" y="70" width="${X(b) - X(a) + 50}" height="30" fill="${colour[g] || "#777"}"/>`
    + `<text x="${X(a) - 20}" y="90" fill="white" font-size="12">${esc(g)}</text>`; });
  axles.forEach((a) => { svg += `<circle cx="${X(a.x_m)}" cy="115" r="13" fill="#222"/><text x="${X(a.x_m) - 4}" y="145" font-size="11">${a.index}</text>`; });
  $("schematic").innerHTML = svg + `<text x="20" y="20" font-size="12">${esc(doc.carrier)} / ${esc(doc.dolly || "none")} / ${esc(doc.boom || "none")}, axle positions to scale</text></svg>`;
}

// ---------------------------------------------------------------- input screens
function renderScreens() {
  const tabs = $("screen-tabs");
  if (!screens.find((s) => s.id === activeScreen)) activeScreen = screens[0]?.id;
  tabs.innerHTML = screens.map((s) => `<button data-tab="${esc(s.id)}" class="${s.id === activeScreen ? "active" : ""}">${esc(s.title)}</button>`).join("");
  tabs.querySelectorAll("button").forEach((b) => b.onclick = () => { activeScreen = b.dataset.tab; renderScreens(); });
  const s = screens.find((x) => x.id === activeScreen);
  if (!s) { $("screen-body").innerHTML = ""; return; }
  $("screen-body").innerHTML = `<table class="data params"><tr><th>parameter</th><th>physical meaning</th><th>unit</th><th>value (configuration)</th><th>new value</th></tr>`
    + s.fields.map((f) => `<tr><td><code>${esc(f.name)}</code></td><td>${esc(f.description)}<br><small>${esc(f.allowed)}</small></td>`
      + `<td>${esc(f.unit)}</td><td>${f.value.toPrecision(6)}</td><td><input data-param="${esc(f.name)}" value="${esc(f.typed ?? "")}">`
      + `<div class="msg" data-param-msg="${esc(f.name)}"></div></td></tr>`).join("") + "</table>";
  $("screen-body").querySelectorAll("input[data-param]").forEach((inp) => inp.onchange = () => checkParam(inp));
}
async function checkParam(inp) {
  const name = inp.dataset.param, text = inp.value.trim(), msg = document.querySelector(`[data-param-msg="${CSS.escape(name)}"]`);
  doc.parameters = doc.parameters || {};
  if (!text) { delete doc.parameters[name]; msg.textContent = ""; inp.classList.remove("bad"); saveDraft(); return; }
  const value = numberOr(text);
  const out = await api("/api/check", {doc, name, value});
  if (out.ok) { doc.parameters[name] = value; msg.textContent = ""; inp.classList.remove("bad"); saveDraft(); status(`${name} = ${out.si} (SI)`); }
  else { delete doc.parameters[name]; msg.textContent = out.message; inp.classList.add("bad"); }
}

// ---------------------------------------------------------------- road and run
function roadToForm() {
  const r = doc.road ?? "average";
  let type = "random";
  if (typeof r === "string") {
    if (["good", "average", "poor"].includes(r)) $("roughness").value = r;
    else if (r.startsWith("iso:")) { type = "iso8608"; $("iso-class").value = r.slice(4, 5); }
    else if (r.startsWith("sine:")) { type = "sine"; const [f, a, st] = r.slice(5).split(","); $("sine-f").value = f; $("sine-a").value = a; $("sine-stop").value = st || ""; }
  } else if (r && typeof r === "object") {
    type = r.type;
    if (type === "random") $("roughness").value = r.roughness;
    if (type === "iso8608") $("iso-class").value = r.class;
    if (type === "sine") { $("sine-f").value = r.frequency_hz; $("sine-a").value = r.amplitude_m; $("sine-stop").value = r.stop_s ?? ""; }
    if (type === "profile") { $("road-file-name").textContent = r.file; $("road-spacing").value = r.spacing_m ?? ""; }
  }
  $("road-type").value = type; $("road-kind").value = type; roadVisibility();
  for (const k of ["duration", "speed", "start_time", "seed"]) $(k).value = doc[k] ?? "";
}
function roadVisibility() {
  const t = $("road-type").value;
  document.querySelectorAll("label.road").forEach((l) => { l.hidden = !l.classList.contains(t); });
}
function formToRoad() {
  const t = $("road-type").value;
  if (t === "random") doc.road = $("roughness").value;
  else if (t === "iso8608") doc.road = {type: "iso8608", class: $("iso-class").value};
  else if (t === "sine") {
    doc.road = {type: "sine", frequency_hz: numberOr($("sine-f").value), amplitude_m: numberOr($("sine-a").value)};
    if ($("sine-stop").value.trim()) doc.road.stop_s = numberOr($("sine-stop").value);
  } else if (t === "profile") {
    const file = doc.road?.file || $("road-file-name").dataset.file;
    doc.road = {type: "profile", file: file || ""};
    if ($("road-spacing").value.trim()) doc.road.spacing_m = numberOr($("road-spacing").value);
  }
  for (const k of ["duration", "speed", "start_time", "seed"]) {
    const v = $(k).value.trim();
    if (v) doc[k] = k === "seed" ? numberOr(v) : numberOr(v); else delete doc[k];
  }
  saveDraft();
}
async function roadChanged() { formToRoad(); roadVisibility(); $("road-kind").value = $("road-type").value; await refreshScreens(); }
async function uploadRoad() {
  const f = $("road-upload").files[0];
  if (!f) return;
  const form = new FormData(); form.append("file", f);
  const r = await fetch("/api/road-file", {method: "POST", body: form});
  const out = await r.json();
  if (!r.ok) { $("road-msg").textContent = out.error; return; }
  $("road-file-name").textContent = `${out.name}: ${out.samples} samples (${out.kind})`; $("road-file-name").dataset.file = out.file;
  doc.road = {type: "profile", file: out.file}; await roadChanged();
}
async function startRun() {
  formToRoad(); $("run-error").textContent = "";
  try {
    const job = await api("/api/run", {doc});
    $("progress-box").hidden = false; pollJob(job.id);
  } catch (e) { $("run-error").textContent = e.message; showProblems(e.data?.problems); }
}
async function pollJob(id) {
  const job = await api(`/api/jobs/${id}`);
  $("progress").value = job.fraction; $("progress-text").textContent = `${job.name}: ${job.phase} ${Math.round(100 * job.fraction)} %`;
  listJobs();
  if (job.state === "done") { $("progress-text").textContent = `${job.name}: done in ${job.wall_s.toFixed(1)} s`; openSummary(job.run); return; }
  if (job.state === "failed") { $("run-error").textContent = job.error; $("progress-text").textContent = `${job.name}: failed`; return; }
  setTimeout(() => pollJob(id), 400);
}
async function listJobs() {
  const jobs = await api("/api/jobs");
  $("job-list").innerHTML = jobs.map((j) => `<li>${esc(j.name)}: ${esc(j.state)} ${j.state === "running" ? Math.round(100 * j.fraction) + " %" : ""}`
    + (j.error ? ` <span class="msg">${esc(j.error)}</span>` : "") + (j.run && j.state === "done" ? ` <a href="#" data-run="${esc(j.run)}">summary</a>` : "") + "</li>").join("");
  $("job-list").querySelectorAll("a[data-run]").forEach((a) => a.onclick = (ev) => { ev.preventDefault(); openSummary(a.dataset.run); });
}

// ---------------------------------------------------------------- summary window
async function openSummary(ref) {
  let out;
  try { out = await api(`/api/run-summary?run=${encodeURIComponent(ref)}`); }
  catch (e) { $("summary-title").textContent = e.message; show("summary"); return; }
  currentRun = ref; const s = out.summary;
  $("summary-title").textContent = `${s.name}: ${s.carrier} / ${s.dolly} / ${s.boom}, road ${s.road ?? ""}, ${s.speed_m_s ?? ""} m/s`;
  const rows = s.axles.map((a) => `<tr><td>${a.index}</td><td>${esc(a.suspension || a.name)}</td><td>${(a.static_N / 1e3).toFixed(2)}</td>`
    + `<td>${(a.mean_N / 1e3).toFixed(2)}</td><td>${(a.std_N / 1e3).toFixed(3)}</td><td>${a.dlc.toFixed(4)}</td></tr>`).join("");
  $("axle-table").innerHTML = `<tr><th>axle</th><th>suspension</th><th>static (kN)</th><th>average (kN)</th><th>std (kN)</th><th>DLC</th></tr>${rows}`;
  const unsaved = ref.startsWith(".unsaved/");
  $("store").hidden = $("discard").hidden = $("store-name").parentElement.hidden = !unsaved;
  $("store-name").value = unsaved ? s.name : ""; $("store-msg").textContent = unsaved ? "not stored yet" : `stored run ${ref}`;
  const f = (name) => `<a href="/files/${ref}/${name}?download=1">${name}</a>`;
  $("downloads").innerHTML = [`<a href="/download/${ref}.zip">run directory (zip)</a>`, ...out.files.filter((n) => /\.(csv|parquet|json|toml)$/.test(n)).map(f),
    `<a href="/report/${ref}" target="_blank">HTML report</a>`].join(" · ");
  $("figure-choice").innerHTML = catalogue.figures.map((n) => `<label><input type="checkbox" data-fig="${n}" ${["forces", "load", "dlc"].includes(n) ? "checked" : ""}> ${n}</label>`).join("");
  $("figures").innerHTML = out.figures.map((n) => `<img src="/files/${ref}/figures/${n}?v=${Date.now()}" alt="${n}">`).join("");
  $("summary-body").hidden = false; show("summary");
  series = await api(`/api/series?run=${encodeURIComponent(ref)}`); zoom = null;
  $("history-axles").innerHTML = series.axles.map((a, i) => `<label><input type="checkbox" data-hist="${i}" ${i < 3 ? "checked" : ""}> ${esc(a)}</label>`).join("");
  $("history-axles").querySelectorAll("input").forEach((c) => c.onchange = drawHistory);
  drawHistory();
}
function drawHistory() {
  const cv = $("history"), g = cv.getContext("2d"), W = cv.width, H = cv.height, L = 60, B = 30;
  g.clearRect(0, 0, W, H);
  if (!series) return;
  const on = [...document.querySelectorAll("[data-hist]")].filter((c) => c.checked).map((c) => +c.dataset.hist);
  const t = series.t, [t0, t1] = zoom || [t[0], t[t.length - 1]];
  const idx = t.map((v, i) => i).filter((i) => t[i] >= t0 && t[i] <= t1);
  let lo = Infinity, hi = -Infinity;
  on.forEach((k) => idx.forEach((i) => { const v = series.forces_kN[k][i]; lo = Math.min(lo, v); hi = Math.max(hi, v); }));
  if (!isFinite(lo)) return;
  if (hi === lo) { hi += 1; lo -= 1; }
  const X = (v) => L + (v - t0) / (t1 - t0) * (W - L - 10), Y = (v) => H - B - (v - lo) / (hi - lo) * (H - B - 10);
  g.strokeStyle = "#999"; g.strokeRect(L, 10, W - L - 10, H - B - 10); g.fillStyle = "#000"; g.font = "11px sans-serif";
  g.fillText(`${t0.toFixed(2)} s`, L, H - 10); g.fillText(`${t1.toFixed(2)} s`, W - 60, H - 10);
  g.fillText(`${hi.toFixed(1)} kN`, 2, 18); g.fillText(`${lo.toFixed(1)} kN`, 2, H - B);
  const colours = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"];
  on.forEach((k, j) => { g.strokeStyle = colours[k % colours.length]; g.beginPath();
    idx.forEach((i, n) => { const x = X(t[i]), y = Y(series.forces_kN[k][i]); n ? g.lineTo(x, y) : g.moveTo(x, y); }); g.stroke();
    g.fillStyle = g.strokeStyle; g.fillText(series.axles[k], L + 8 + 90 * j, 24); });
  cv.dataset.view = JSON.stringify([t0, t1]);
}
function historyZoom() {
  const cv = $("history"); let x0 = null;
  const tOf = (ev) => { const r = cv.getBoundingClientRect(), [t0, t1] = JSON.parse(cv.dataset.view || "[0,1]");
    return t0 + (ev.clientX - r.left - 60) / (r.width - 70) * (t1 - t0); };
  cv.onmousedown = (ev) => { x0 = tOf(ev); };
  cv.onmouseup = (ev) => { if (x0 === null) return; const x1 = tOf(ev); if (Math.abs(x1 - x0) > 1e-3) zoom = [Math.min(x0, x1), Math.max(x0, x1)]; x0 = null; drawHistory(); };
  cv.ondblclick = () => { zoom = null; drawHistory(); };
}
async function makeFigures() {
  const what = [...document.querySelectorAll("[data-fig]")].filter((c) => c.checked).map((c) => c.dataset.fig);
  $("figure-msg").textContent = "drawing ...";
  try {
    const out = await api("/api/figures", {run: currentRun, what, axles: $("figure-axles").value.trim() || null});
    $("figures").innerHTML = out.figures.map((n) => `<img src="/files/${currentRun}/figures/${n}?v=${Date.now()}" alt="${n}" data-figure="${n}">`).join("");
    $("figure-msg").textContent = `${out.figures.length} figures`;
  } catch (e) { $("figure-msg").textContent = e.message; }
}
async function storeRun() {
  try { const out = await api("/api/store", {run: currentRun, name: $("store-name").value.trim()});
    $("store-msg").textContent = `stored as ${out.name}`; await openSummary(out.name); }
  catch (e) { $("store-msg").textContent = e.message; }
}
async function discardRun() {
  if (!confirm("Do not store this run? Its results are deleted.")) return;
  await api("/api/delete", {run: currentRun, confirm: currentRun});
  currentRun = null; $("summary-body").hidden = true; $("summary-title").textContent = "run discarded"; show("main");
}

// ---------------------------------------------------------------- data manager
async function loadRuns() {
  const out = await api("/api/runs");
  const n = Math.max(0, ...out.runs.map((r) => r.axles?.length || 0));
  $("run-table").innerHTML = `<tr><th>select</th><th>run</th><th>legend label</th><th>model</th><th>axles</th><th></th></tr>` + out.runs.map((r) =>
    `<tr><td><input type="checkbox" data-select="${esc(r.name)}"></td><td>${esc(r.name)}</td><td><input data-label="${esc(r.name)}" value="${esc(r.name)}"></td>`
    + `<td>${esc(r.carrier)} / ${esc(r.dolly)} / ${esc(r.boom)}</td><td>${esc(axleLayout(r.axles || []))}</td>`
    + `<td><a href="#" data-open="${esc(r.name)}">summary</a></td></tr>`).join("");
  $("run-table").querySelectorAll("a[data-open]").forEach((a) => a.onclick = (ev) => { ev.preventDefault(); openSummary(a.dataset.open); });
  const widest = out.runs.reduce((a, r) => ((r.axles || []).length > (a.axles || []).length ? r : a), {axles: []});
  $("compare-axle-choice").innerHTML = "Axles: " + widest.axles.map((a) => `<label><input type="checkbox" data-axle="${a.index}"> ${a.index} (${esc(a.group)})</label>`).join(" ");
  $("compare-axle-choice").querySelectorAll("input").forEach((c) => c.onchange = () => {
    $("compare-axles").value = [...document.querySelectorAll("[data-axle]")].filter((x) => x.checked).map((x) => x.dataset.axle).join(","); });
  $("compare-choice").innerHTML = "Plots: " + catalogue.compare_figures.map((f) => `<label><input type="checkbox" data-cfig="${f}" checked> ${f}</label>`).join(" ");
  $("manager-msg").textContent = `${out.runs.length} stored runs${n ? `, up to ${n} axles` : ""}`;
}
function axleLayout(list) {  // "4 carrier + 3 dolly"
  const parts = [];
  list.forEach((a) => { const last = parts[parts.length - 1]; if (last && last[0] === a.group) last[1]++; else parts.push([a.group, 1]); });
  return parts.map(([g, n]) => `${n} ${g}`).join(" + ");
}
const selectedRuns = () => [...document.querySelectorAll("[data-select]")].filter((c) => c.checked).map((c) => c.dataset.select);
async function compareRuns() {
  const runs = selectedRuns(), labels = runs.map((r) => document.querySelector(`[data-label="${CSS.escape(r)}"]`).value.trim());
  const what = [...document.querySelectorAll("[data-cfig]")].filter((c) => c.checked).map((c) => c.dataset.cfig);
  $("manager-msg").textContent = "comparing ..."; $("compare-figures").innerHTML = ""; $("compare-table").textContent = "";
  try {
    const out = await api("/api/compare", {runs, labels, what, axles: $("compare-axles").value.trim() || null, title: $("user-title").value.trim() || null});
    $("compare-table").textContent = out.table + out.notes.map((n) => `note: ${n}\n`).join("");
    $("compare-figures").innerHTML = out.figures.map((u) => `<img src="${u}" alt="comparison" data-compare-figure>`).join("");
    $("manager-msg").textContent = `compared ${runs.length} runs`;
  } catch (e) { $("manager-msg").textContent = e.message; }
}
async function deleteRuns() {
  const runs = selectedRuns();
  if (!runs.length) { $("manager-msg").textContent = "select the runs to clear first"; return; }
  if (!confirm(`Delete ${runs.length} stored run(s): ${runs.join(", ")}? Their run directories are removed.`)) return;
  for (const r of runs) await api("/api/delete", {run: r, confirm: r});
  await loadRuns(); $("manager-msg").textContent = `deleted ${runs.join(", ")}`;
}

// ---------------------------------------------------------------- help and start-up
function renderHelp() {
  $("code-table").innerHTML = catalogue.codes.map(([c, d]) => `<tr><td><code>${esc(c)}</code></td><td>${esc(d)}</td></tr>`).join("");
  const part = (e) => `<tr><td><code>${esc(e.code)}</code></td><td>${esc(e.description)}</td><td>${e.groups.map((g) => `${esc(g.kind)} ${g.axles.join("-")}`).join(", ")}</td><td><small>${esc(e.source)}</small></td></tr>`;
  $("help-carriers").innerHTML = catalogue.carriers.map(part).join("");
  $("help-dollies").innerHTML = catalogue.dollies.map(part).join("");
  $("help-booms").innerHTML = catalogue.booms.map((b) => `<tr><td><code>${esc(b.code)}</code></td><td>${esc(b.description)}</td></tr>`).join("");
}
async function init() {
  catalogue = await api("/api/catalogue");
  $("preset").innerHTML = catalogue.presets.map((p) => `<option value="${esc(p.name)}" title="${esc(p.description)}">${esc(p.name)}</option>`).join("");
  $("road-kind").innerHTML = $("road-type").innerHTML; $("road-kind").onchange = () => { $("road-type").value = $("road-kind").value; roadChanged(); };
  renderHelp();
  document.querySelectorAll("#nav button").forEach((b) => b.onclick = () => show(b.dataset.screen));
  $("load-preset").onclick = async () => setDoc((await api(`/api/preset/${encodeURIComponent($("preset").value)}`)).doc);
  for (const role of ["carrier", "dolly", "boom"]) $(role).onchange = async () => setDoc((await api("/api/choose", {doc, role, code: $(role).value})).doc);
  $("load-toml").onchange = async () => {
    const f = $("load-toml").files[0]; if (!f) return;
    try { await setDoc((await api("/api/config/parse", {text: await f.text()})).doc); } catch (e) { $("config-problems").textContent = e.message; }
  };
  $("save-toml").onclick = async () => {
    formToRoad();
    try {
      const out = await api("/api/config/toml", {doc});
      $("toml-view").textContent = out.toml; $("toml-view").hidden = false;
      const a = document.createElement("a"); a.href = URL.createObjectURL(new Blob([out.toml], {type: "application/toml"}));
      a.download = `${doc.name || "crane"}.toml`; a.click();
    } catch (e) { $("config-problems").textContent = e.message; }
  };
  ["road-type", "roughness", "iso-class", "sine-f", "sine-a", "sine-stop", "road-spacing", "duration", "speed", "start_time", "seed"]
    .forEach((id) => $(id).onchange = roadChanged);
  $("road-upload").onchange = uploadRoad;
  $("run").onclick = startRun; $("make-figures").onclick = makeFigures; $("store").onclick = storeRun; $("discard").onclick = discardRun;
  $("compare").onclick = compareRuns; $("delete").onclick = deleteRuns; historyZoom();
  const saved = sessionStorage.getItem("crane-sim-doc");
  await setDoc(saved ? JSON.parse(saved) : (await api(`/api/preset/${encodeURIComponent(catalogue.presets[0].name)}`)).doc);
  listJobs();
  document.body.dataset.ready = "1";
}
init();

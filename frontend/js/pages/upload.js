// Upload: forecasts, buoy spectra, hydrodynamic datasets and lift records, as multipart
// forms with upload progress; the API's validation errors appear next to their field.
import { canWrite, currentUser, formFieldChoices, hasEndpoint, upload } from "../api.js";
import { el, fmt, fmtTime, note, spinner } from "../ui.js";

const FORMS = [
  { id: "forecast", title: "Forecast", path: "/sea-states", hidden: { kind: "forecast" },
    formats: ["forecast-json", "forecast-csv", "ww3-nc", "swan-spec", "octopus"], multiple: false,
    accept: ".json,.csv,.nc,.zip,.spec,.spc,.sp2,.sp1,.oct,.gz",
    help: "Liftcast forecast JSON or CSV (docs/formats.md), WAVEWATCH III point spectra (NetCDF), SWAN spectral ASCII or Octopus spectra.",
    optionsHint: '{} — several stations or locations: {"station": "name"} (WW3), {"location": 0} (SWAN), {"site": 0} (Octopus)' },
  { id: "buoy", title: "Buoy spectra", path: "/sea-states", hidden: { kind: "buoy" },
    formats: ["ndbc", "datawell-spt"], multiple: true, accept: ".txt,.spt,.zip,.data_spec,.swden,.swdir,.swdir2,.swr1,.swr2",
    help: "NDBC spectral files (.data_spec or .swden with .swdir/.swdir2/.swr1/.swr2) or Datawell SPT files; several files or one zip.",
    optionsHint: '{"method": "mem"} (NDBC) or {"method": "cos2s"} (SPT)' },
  { id: "hydro", title: "Hydrodynamic dataset", path: "/hydro-datasets", hidden: {},
    formats: ["capytaine-nc", "wamit", "liftcast-npz"], multiple: true, accept: ".nc,.npz,.zip,.1,.3,.hst,.out",
    help: "Capytaine NetCDF, WAMIT output (.1, .3, .hst as several files or a zip) or a Liftcast .npz.",
    optionsHint: '{} — WAMIT: {"ulen": 1, "rho": 1025, "water_depth": 76, "iperout": 1}' },
  { id: "record", title: "Lift record", path: "/records", hidden: {}, formats: null, multiple: true, accept: ".zip,.json,.csv",
    help: "A measured lift stage: one zip holding record.json, its time-series CSVs and the wave spectrum (docs/formats.md, \"Lift records\")." },
];

// Which control an API error belongs to: "body.name" → name; errors about the file's
// contents (a JSON path, a column, a line) belong to the file input.
export function controlFor(field, names) {
  const f = String(field || "").replace(/^body\./, "");
  const head = f.split(/[.[]/)[0];
  if (names.includes(f)) return f;
  if (names.includes(head)) return head;
  if (head === "file" || head === "upload") return "files";
  return "files";
}

function row(label, name, control, hint) {
  return [
    el("label", { class: "lbl", for: control.id }, label),
    el("div", { class: "ctl" }, control, hint ? el("span", { class: "note" }, hint) : null,
      el("div", { class: "field-error", "data-for": name, role: "alert" })),
  ];
}

function buildForm(spec, formats, enabled, available) {
  const id = (n) => `${spec.id}-${n}`;
  const children = [];
  const nameInput = el("input", { type: "text", name: "name", id: id("name"), autocomplete: "off",
    placeholder: spec.id === "record" ? "default: the record's name" : "a unique name" });
  children.push(...row("name", "name", nameInput));
  if (formats) {
    const sel = el("select", { name: "format", id: id("format") }, formats.map((f) => el("option", { value: f }, f)));
    children.push(...row("format", "format", sel));
  }
  const files = el("input", { type: "file", name: "files", id: id("files"), multiple: spec.multiple, accept: spec.accept });
  children.push(...row(spec.multiple ? "file(s)" : "file", "files", files, spec.help));
  if (spec.id === "record") {
    const sm = el("input", { type: "text", name: "stage_model", id: id("stage_model"), placeholder: "default: the one record.json names" });
    children.push(...row("stage model", "stage_model", sm));
  } else {
    const opts = el("textarea", { name: "options", id: id("options"), rows: 1, spellcheck: "false" }, "{}");
    children.push(...row("reader options (JSON)", "options", opts, spec.optionsHint));
  }
  const submit = el("button", { type: "submit", class: "primary", id: id("submit") }, `Upload ${spec.title.toLowerCase()}`);
  const progress = el("progress", { max: 1, value: 0, hidden: true, id: id("progress") });
  const pct = el("span", { class: "muted", id: id("pct") });
  const result = el("div", { class: "result", id: id("result"), "aria-live": "polite" });
  children.push(el("div", { class: "actions" }, submit, progress, pct),
    el("div", { class: "field-error form-error", "data-for": "_form", role: "alert", style: "grid-column: 1 / -1" }),
    el("div", { style: "grid-column: 1 / -1" }, result));
  const fs = el("fieldset", { disabled: !enabled || !available, style: "border:0;padding:0;margin:0;display:contents" }, children);
  const form = el("form", { class: "upload", id: `form-${spec.id}`, novalidate: true, autocomplete: "off" }, fs);
  const names = ["name", "format", "files", "options", "stage_model", "kind"];

  const clearErrors = () => {
    for (const d of form.querySelectorAll(".field-error")) d.textContent = "";
    for (const c of form.querySelectorAll("[aria-invalid]")) c.removeAttribute("aria-invalid");
  };
  const showError = (e) => {
    const errs = e.errors && e.errors.length ? e.errors : [];
    for (const fe of errs) {
      const target = controlFor(fe.field, names.filter((n) => form.elements[n]));
      const box = form.querySelector(`.field-error[data-for="${target}"]`) || form.querySelector('.field-error[data-for="_form"]');
      const where = String(fe.field || "").replace(/^body\./, "");
      const text = where && where !== target ? `${where}: ${fe.message}` : fe.message;
      box.textContent = box.textContent ? `${box.textContent}\n${text}` : text;
      const ctl = form.elements[target];
      if (ctl && ctl.setAttribute) ctl.setAttribute("aria-invalid", "true");
    }
    // 401/403/409/413 carry no field: the message goes under the form.
    if (!errs.length) form.querySelector('.field-error[data-for="_form"]').textContent = `${e.status ? `HTTP ${e.status}: ` : ""}${e.message}`;
  };

  form.addEventListener("submit", async (ev) => {
    ev.preventDefault();
    clearErrors();
    result.replaceChildren();
    const fd = new FormData();
    for (const [k, v] of Object.entries(spec.hidden)) fd.append(k, v);
    const nm = nameInput.value.trim();
    if (nm) fd.append("name", nm);
    if (form.elements.format) fd.append("format", form.elements.format.value);
    for (const f of files.files) fd.append("files", f, f.name);
    if (form.elements.options) fd.append("options", form.elements.options.value.trim() || "{}");
    if (form.elements.stage_model && form.elements.stage_model.value.trim()) fd.append("stage_model", form.elements.stage_model.value.trim());
    submit.disabled = true;
    progress.hidden = false; progress.value = 0; pct.textContent = "uploading…";
    try {
      const out = await upload(spec.path, fd, { onProgress: (x) => {
        progress.value = x;
        pct.textContent = x < 1 ? `uploading ${Math.round(100 * x)} %` : "processing on the server…";
      } });
      pct.textContent = "";
      result.replaceChildren(...success(spec, out));
      form.reset();
    } catch (e) {
      pct.textContent = "";
      showError(e);
    } finally {
      submit.disabled = false;
      progress.hidden = true;
    }
  });
  const heading = el("h2", {}, spec.title);
  const notes = [];
  if (!available) notes.push(note(`Not available on this server yet (no POST /api/v1${spec.path}).`, "warn"));
  return el("article", { class: "card upload-card", id: `card-${spec.id}` }, heading, ...notes, form);
}

function success(spec, out) {
  const s = out.summary || {};
  if (spec.id === "forecast" || spec.id === "buoy") {
    const text = `Stored ${out.kind || spec.id} "${out.name}": ${s.n_steps ?? "?"} steps, ${fmtTime(s.start_utc)} → ${fmtTime(s.end_utc)}, Hs ${fmt(s.hs_min_m, 3)}–${fmt(s.hs_max_m, 3)} m.`;
    const action = spec.id === "forecast"
      ? el("button", { type: "button", class: "primary show-gonogo", id: "show-gonogo", onclick: () => { location.hash = `#/operations?forecast=${encodeURIComponent(out.name)}`; } }, "Show go/no-go")
      : el("a", { href: `#/seastate?buoy=${encodeURIComponent(out.name)}`, class: "show-seastate" }, "Compare with the forecast");
    return [el("p", { class: "ok" }, text), action];
  }
  if (spec.id === "hydro") {
    const checks = (out.checks || []).map((c) => el("li", {}, typeof c === "string" ? c : `${c.severity || c.level || ""} ${c.message || JSON.stringify(c)}`));
    return [el("p", { class: "ok" }, `Stored hydrodynamic dataset "${out.name}" (${out.format}).`),
      el("dl", { class: "kv" }, Object.entries(s).slice(0, 12).flatMap(([k, v]) => [el("dt", {}, k), el("dd", {}, typeof v === "object" ? JSON.stringify(v) : String(v))])),
      checks.length ? el("ul", {}, checks) : null].filter(Boolean);
  }
  const findings = (out.findings || []).map((f) => el("li", {}, `${f.severity}: ${f.channel ? f.channel + ": " : ""}${f.message}`));
  return [el("p", { class: "ok" }, `Stored lift record "${out.name}" (id ${out.id}, stage ${out.stage || "?"}).`),
    el("a", { href: `#/comparison?record=${encodeURIComponent(out.id)}` }, "Compare with the model"),
    findings.length ? el("ul", {}, findings) : null].filter(Boolean);
}

export async function render(main) {
  main.append(el("h1", {}, "Upload"));
  const me = currentUser();
  const enabled = canWrite();
  if (!me.signedIn) {
    main.append(el("p", { class: "note warn", id: "signin-note" }, "Sign in to upload: enter an engineer's API key at the top right. The forms stay disabled until then."));
  } else if (!enabled) {
    main.append(el("p", { class: "note warn", id: "signin-note" }, `Signed in as ${me.name} with role ${me.role}: uploading needs an engineer or admin key.`));
  }
  const [seaFormats, hydroFormats, recordsOk] = await Promise.all([
    formFieldChoices("post", "/sea-states", "format"), formFieldChoices("post", "/hydro-datasets", "format"), hasEndpoint("post", "/records")]);
  const grid = el("div", { class: "upload-grid" });
  main.append(grid);
  for (const spec of FORMS) {
    let formats = spec.formats;
    if (formats && spec.path === "/sea-states" && seaFormats) {
      const others = spec.id === "forecast" ? ["ndbc", "datawell-spt"] : ["forecast-json", "forecast-csv", "ww3-nc", "swan-spec", "octopus"];
      // Keep the server's formats (new ones included), the family of this form first.
      formats = [...formats.filter((f) => seaFormats.includes(f)), ...seaFormats.filter((f) => !formats.includes(f) && !others.includes(f))];
    }
    if (formats && spec.path === "/hydro-datasets" && hydroFormats) formats = hydroFormats;
    const available = spec.id === "record" ? recordsOk : true;
    grid.append(buildForm(spec, formats, enabled, available));
  }
  if (!grid.children.length) grid.append(spinner());
}

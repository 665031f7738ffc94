// The omniwheel report page: the checks, the wheel in 3D and the charts, drawn from
// the JSON blocks the page carries (report.json, compare.json or the sweep's rows).
// window.omniwheel.ready resolves once everything is drawn; a test reads the state
// it keeps there (the picked part, the view's toggles, each chart's data).
(function () {
  "use strict";
  const block = (id) => {
    const el = document.getElementById(id);
    return el ? JSON.parse(el.textContent) : null;
  };
  const page = block("omniwheel-page");
  const data = block("omniwheel-data");
  const geometry = block("omniwheel-geometry");
  const ow = (window.omniwheel = { page, data, charts: {}, timing: {}, state: { picked: null, exploded: false, section: false,
    measuring: false, measure: { points: [], distance_mm: null, radius_mm: null }, hidden: [] } });
  const mark = (what) => { ow.timing[what] = Math.round(performance.now()); };
  mark("start");
  const $ = (tag, attrs, ...kids) => {
    const el = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === "class") el.className = v;
      else if (k.startsWith("on")) el.addEventListener(k.slice(2), v);
      else el.setAttribute(k, v);
    }
    for (const kid of kids) el.append(kid);
    return el;
  };
  // `digits` significant digits (a count stays whole); units as they are printed, not as ASCII
  const fmt = (v, digits = 4) =>
    typeof v !== "number" ? String(v ?? "") : Number.isInteger(v) && Math.abs(v) < 1e6 ? String(v)
      : Math.abs(v) >= 1e5 || (v !== 0 && Math.abs(v) < 1e-3) ? v.toExponential(digits - 1) : String(+v.toPrecision(digits));
  const UNITS = { um: "µm", um2: "µm²", mm2: "mm²", mm3: "mm³", "m/s2": "m/s²", "rad/s2": "rad/s²", deg: "°",
    "kg m2": "kg m²", "g mm2": "g mm²" };
  const unit = (u) => UNITS[u] ?? u ?? "";
  const main = document.getElementById("main");
  const section = (id, title, ...kids) => {
    const s = $("section", { id }, $("h2", {}, title), ...kids);
    main.append(s);
    return s;
  };

  // ---- the verdict and the checks --------------------------------------------------
  function header() {
    const head = document.getElementById("head");
    head.append($("h1", {}, page.title));
    if (page.subtitle) head.append($("p", { class: "sub" }, page.subtitle));
    provenance(head);
    const checks = (data && data.checks) || [];
    if (!checks.length && data && data.runs && typeof data.passed === "boolean") {
      head.append($("p", { id: "verdict", class: data.passed ? "pass" : "fail" },
        data.passed ? "every run within the paper's bounds" : "a run misses the paper's bounds: " +
          data.runs.filter((r) => !r.within_bounds).map((r) => r.name).join(", ")));
    }
    if (checks.length) {
      const failed = checks.filter((c) => !c.passed);
      const left = (data && data.not_evaluated) || [];
      const also = left.length ? `; ${left.length} not evaluated: ${left.map((c) => c.checks).join("; ")}` : "";
      head.append($("p", { id: "verdict", class: failed.length ? "fail" : left.length ? "partial" : "pass" },
        (failed.length ? `${failed.length} check(s) fail: ${failed.map((c) => c.name).join(", ")}` : "all checks pass") + also));
    }
  }

  // what the page was made from: its spec (hash and text), omniwheel's release, the files beside it
  function provenance(head) {
    const p = page.provenance || {};
    const version = data && data.versions && data.versions.omniwheel;
    const facts = [];
    if (p.spec_sha256) facts.push($("span", { id: "spec-hash", title: p.spec_sha256 }, `spec ${p.spec_sha256.slice(0, 12)}`));
    if (version) facts.push($("span", { id: "omniwheel-version" }, `omniwheel ${version}`));
    if (p.written_utc) facts.push($("span", { id: "written" }, `written ${p.written_utc}`));
    if (facts.length) head.append($("p", { class: "sub", id: "provenance" }, ...facts.flatMap((f, i) => (i ? [" · ", f] : [f]))));
    if (p.files && p.files.length) {
      head.append($("p", { class: "sub", id: "beside" }, "Beside this page: ",
        ...p.files.flatMap(([href, label], i) => [i ? " · " : "", $("a", { href }, label)])));
    }
    if (p.spec_toml) {
      head.append($("details", { id: "spec" }, $("summary", {}, "The spec it was built from (TOML)"),
        $("pre", {}, p.spec_toml)));
      // the spec saved beside the command that builds it again
      const save = $("a", { id: "save-spec", download: p.spec_file, href: "data:application/toml;charset=utf-8," + encodeURIComponent(p.spec_toml) }, `save it as ${p.spec_file}`);
      head.append($("p", { class: "sub", id: "rebuild" }, "To build it again: ", save, ", then run ", $("code", { id: "command" }, p.command), "."));
    }
  }

  // how far a value stands inside its limit (negative: outside): a share of the limit, or in the
  // check's unit where the limit is nought
  function margin(c) {
    const m = /^\s*(<=|>=|<|>|=)\s*(-?[\d.eE+-]+)\s*$/.exec(c.limit || "");
    if (!m || typeof c.value !== "number") return null;
    const limit = Number(m[2]);
    let d = m[1].startsWith(">") ? c.value - limit : m[1].startsWith("<") ? limit - c.value : -Math.abs(c.value - limit);
    if (Math.abs(d) <= 1e-9 * Math.max(1, Math.abs(limit))) d = 0; // at the limit, to the last bits of a float
    return limit !== 0 ? { share: d / Math.abs(limit), text: `${fmt(100 * d / Math.abs(limit), 3)} %` }
      : { share: d, text: `${fmt(d, 3)} ${unit(c.unit)}`.trim() };
  }

  function checksTable() {
    const checks = (data && data.checks) || [];
    if (!checks.length) return;
    const rows = [...checks].sort((a, b) => (a.passed === b.passed ? 0 : a.passed ? 1 : -1));
    const body = $("tbody");
    for (const c of rows) {
      const verdict = c.limit == null ? "" : c.passed ? "pass" : "FAIL";
      const tr = $("tr", { class: c.limit == null ? "info" : c.passed ? "pass" : "fail", "data-check": c.name },
        $("td", {}, c.name), $("td", { class: "num", title: String(c.value) }, fmt(c.value, 4)), $("td", {}, unit(c.unit)),
        $("td", {}, c.limit || ""), marginCell(c), $("td", { class: "verdict" }, verdict), $("td", { class: "note" }, c.note));
      tr.addEventListener("click", () => viewerApi && viewerApi.showCheck(c));
      keyboard(tr);
      body.append(tr);
    }
    for (const c of (data && data.not_evaluated) || []) {
      body.append($("tr", { class: "skipped", "data-not-evaluated": c.checks }, $("td", {}, c.checks), $("td", {}), $("td", {}),
        $("td", {}), $("td", {}), $("td", { class: "verdict" }, "not evaluated"), $("td", { class: "note" }, c.why)));
    }
    section("checks", "Checks (failing first, then those not evaluated)",
      $("table", {}, $("thead", {}, $("tr", {}, ...["check", "value", "unit", "limit", "margin", "", "what it is"]
        .map((h) => $("th", {}, h)))), body));
  }

  function marginCell(c) {
    const m = margin(c);
    return $("td", { class: m ? `num margin ${m.share < 0 ? "outside" : ""}` : "", title: m ? "how far inside its limit" : "" },
      m ? m.text : "");
  }

  // a clickable row is reached by Tab and taken by Enter or Space, as a button is
  function keyboard(tr) {
    tr.tabIndex = 0;
    tr.addEventListener("keydown", (e) => {
      if (e.key === "Enter" || e.key === " ") { e.preventDefault(); tr.click(); }
    });
  }

  // whether a check's note names a body ("roller_01 / bracket_01"), as a whole word
  const names = (note, body) => new RegExp(`\\b${body}\\b`).test(note);

  function partsTable() {
    const parts = (data && data.parts) || [];
    if (!parts.length) return;
    const body = $("tbody", {}, ...parts.map((p) => {
      const tr = $("tr", { "data-part": p.name }, $("td", {}, p.part_number), $("td", {}, p.title), $("td", {}, p.material),
        $("td", { class: "num" }, String(p.quantity)),
        $("td", { class: "num" }, p.mass_g == null ? "bought, not modelled" : fmt(p.mass_g, 4)),
        $("td", { class: "num" }, p.mass_g == null ? "" : fmt(p.mass_g * p.quantity, 4)));
      tr.addEventListener("click", () => viewerApi && viewerApi.showPartKind(p.name));
      keyboard(tr);
      return tr;
    }));
    section("parts", "Parts (a click shows them in the wheel)", $("table", {}, $("thead", {}, $("tr", {},
      ...["part number", "part", "material", "per wheel", "mass each [g]", "mass [g]"].map((h) => $("th", {}, h)))), body));
  }

  function softwareRenderer() {
    const gl = document.createElement("canvas").getContext("webgl2");
    if (!gl) return true;
    const ext = gl.getExtension("WEBGL_debug_renderer_info");
    const name = ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
    const lose = gl.getExtension("WEBGL_lose_context");
    if (lose) lose.loseContext();
    return /swiftshader|llvmpipe|software/i.test(String(name));
  }

  // ---- the wheel in 3D ---------------------------------------------------------------
  let viewerApi = null;

  function viewer(sec) {
    const { THREE, OrbitControls, GLTFLoader, RoomEnvironment } = window.OW;
    const info = data.viewer;
    const canvas = $("canvas", { id: "wheel3d", role: "img", tabindex: "0",
      "aria-label": "The wheel in 3D: drag to orbit, scroll to zoom, right-drag to pan; click a part to name it" });
    const panel = $("div", { id: "part-panel" }, $("p", { class: "hint" }, "Click a part to see what it is and the checks about it."));
    const button = (id, label, on, why) => why ? $("button", { id, type: "button", disabled: "", title: why, "aria-pressed": "false" }, label)
      : $("button", { id, type: "button", onclick: on, ...(id === "reset-view" ? {} : { "aria-pressed": "false" }) }, label);
    const explodes = Object.values(info.placements).some((p) => p.exploded_mm.some((v) => v !== 0));
    const bar = $("div", { class: "toolbar" },
      button("toggle-exploded", "Exploded view", () => api.setExploded(!ow.state.exploded),
        explodes ? null : "no proved assembly sequence to explode along"),
      button("toggle-section", "Section (mid-plane)", () => api.setSection(!ow.state.section)),
      button("toggle-least", "Least clearance", () => api.setLeast(!ow.state.least),
        info.least_clearance ? null : "no plates: no running clearance"),
      button("toggle-measure", "Measure", () => api.setMeasure(!ow.state.measuring)),
      button("reset-view", "Reset view", () => api.resetView()));
    // standard views: along the wheel's axis, edge-on (the floor's view of the contact), and the default
    const views = $("div", { class: "toolbar", id: "views", role: "group", "aria-label": "standard views" },
      $("span", { class: "hint" }, "View: "),
      ...[["axis", "Along the axis"], ["edge", "Edge-on"], ["iso", "Oblique"]].map(([v, label]) =>
        $("button", { id: `view-${v}`, type: "button", onclick: () => api.view(v) }, label)));
    // the section plane: its height along the axis, or turned to hold a roller's axis and the wheel's
    const rollerBodies = [...new Set(Object.values(info.placements).map((p) => p.body).filter((b) => /^roller_\d+$/.test(b)))].sort();
    const halfWidth = 30; // till the wheel is loaded: then its own extent along the axis
    const plane = $("div", { class: "toolbar", id: "section-plane", role: "group", "aria-label": "the section plane" },
      $("label", {}, "Cut at z = ", $("input", { id: "section-z", type: "range", min: String(-halfWidth), max: String(halfWidth), step: "0.5",
        value: String(info.section_z_mm), oninput: (e) => api.setSectionPlane({ z_mm: Number(e.target.value) }) }),
        $("output", { id: "section-z-value" }, `${fmt(info.section_z_mm, 3)} mm`)),
      $("label", {}, " or through the axis of ", $("select", { id: "section-roller",
        onchange: (e) => api.setSectionPlane(e.target.value ? { roller: e.target.value } : { z_mm: info.section_z_mm }) },
        $("option", { value: "" }, "no roller (across the axis)"), ...rollerBodies.map((b) => $("option", { value: b }, b)))));
    // every part of the view by its part list row: shown or hidden, or shown alone
    const kinds = [...new Set(Object.values(info.placements).map((p) => p.part))].sort();
    const tree = $("details", { id: "part-tree" }, $("summary", {}, "Parts in the view: hide or show alone"),
      $("p", {}, $("button", { id: "show-all", type: "button", onclick: () => api.showAll() }, "Show every part")),
      $("ul", {}, ...kinds.map((k) => $("li", { "data-part": k },
        $("label", {}, $("input", { type: "checkbox", checked: "", id: `shown-${k}`,
          onchange: (e) => api.setShown(k, e.target.checked) }), ` ${k} `),
        $("button", { type: "button", id: `alone-${k}`, onclick: () => api.isolate(k) }, "alone")))));
    const box = $("div", { class: "viewer" }, canvas, panel);
    const hint = $("p", { class: "hint" }, "Drag to orbit, scroll to zoom, right-drag to pan; click a part to name it, click again for the part under it. " +
      "Display meshes are decimated; " +
      "the STL and STEP files are exact.");
    sec.append(bar, views, plane, box, hint, tree);
    const undo = () => { for (const el of [bar, views, plane, box, hint, tree]) el.remove(); };

    // a software renderer (a machine without a GPU, a headless browser) draws without multisampling, the
    // environment map and PBR shading: together they cost it seconds (omniwheel bench --page)
    const software = softwareRenderer();
    ow.state.renderer = software ? "software" : "gpu";
    let renderer;
    try {
      renderer = new THREE.WebGLRenderer({ canvas, antialias: !software, preserveDrawingBuffer: true });
    } catch (err) {
      undo();
      throw err;
    }
    renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    renderer.outputColorSpace = THREE.SRGBColorSpace;
    renderer.toneMapping = THREE.ACESFilmicToneMapping;
    renderer.localClippingEnabled = true;
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xf4f5f7);
    mark("renderer");
    if (!software) scene.environment = new THREE.PMREMGenerator(renderer).fromScene(new RoomEnvironment(), 0.04).texture;
    mark("environment");
    scene.add(new THREE.HemisphereLight(0xffffff, 0x8890a0, 0.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.2);
    sun.position.set(0.5, 1, 0.8);
    scene.add(sun);
    const camera = new THREE.PerspectiveCamera(35, 1, 0.001, 10);
    const controls = new OrbitControls(camera, canvas);
    controls.enableDamping = false;

    // the section plane: wheel frame z = section_z (mm) is glTF y = z / 1000; what is above is cut away
    const cut = new THREE.Plane(new THREE.Vector3(0, -1, 0), info.section_z_mm / 1000 + 1e-6);
    const nodes = {}; // placement name -> { obj, home, exploded, materials }
    let wheel = null;
    let holder = null; // the GLB's node in the wheel frame, millimetres: where the markers go
    let least = null;
    let caps = null;
    const picked = new Set();

    function resize() {
      const w = canvas.clientWidth, h = canvas.clientHeight;
      if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
        renderer.setSize(w, h, false);
        camera.aspect = w / h;
        camera.updateProjectionMatrix();
      }
    }
    function render() {
      resize();
      renderer.render(scene, camera);
    }
    controls.addEventListener("change", render);
    window.addEventListener("resize", render);

    // the parts a failing check names are tinted red from the start; a pick tints blue over that
    const failingBodies = new Set(Object.values(info.placements).map((p) => p.body).filter((b) =>
      (data.checks || []).some((c) => c.limit != null && !c.passed && names(c.note, b))));
    ow.state.failing = [...failingBodies].sort();
    function tint(name, on) {
      const n = nodes[name];
      if (!n) return;
      const failing = failingBodies.has(info.placements[name].body);
      for (const m of n.materials) m.emissive.setHex(on ? 0x2266ff : failing ? 0xb3001b : 0x000000);
    }
    function highlight(names) {
      for (const n of picked) tint(n, false);
      picked.clear();
      for (const n of names) { tint(n, true); picked.add(n); }
      ow.state.highlighted = [...picked].sort();
      render();
    }
    function bodyPlacements(body) {
      return Object.keys(info.placements).filter((p) => info.placements[p].body === body);
    }
    function showPart(name) {
      const pl = info.placements[name];
      const part = (data.parts || []).find((p) => p.name === pl.part) || { name: pl.part, checks: [] };
      const checks = (data.checks || []).filter((c) => part.checks.includes(c.name) || names(c.note, pl.body));
      panel.replaceChildren(
        $("h3", {}, part.title || part.name),
        $("dl", {},
          $("dt", {}, "placed part"), $("dd", { id: "panel-placement" }, name),
          $("dt", {}, "part number"), $("dd", { id: "panel-part-number" }, part.part_number || "—"),
          $("dt", {}, "part"), $("dd", {}, part.name),
          $("dt", {}, "material"), $("dd", { id: "panel-material" }, part.material || "—"),
          $("dt", {}, "mass"), $("dd", { id: "panel-mass" }, part.mass_g != null ? `${fmt(part.mass_g, 3)} g each, ${part.quantity} per wheel` : "—")),
        $("h4", {}, `checks about it (${checks.length})`),
        $("ul", { id: "panel-checks" }, ...checks.map((c) => $("li", { class: c.passed ? "pass" : "fail" },
          `${c.name}: ${fmt(c.value, 5)} ${c.unit} ${c.limit ? "(" + c.limit + ")" : ""}`))));
      ow.state.picked = { placement: name, part: part.name, part_number: part.part_number, checks: checks.map((c) => c.name) };
      highlight(bodyPlacements(pl.body));
    }
    // a row of the parts list: the panel of its first placement, every placement of the part tinted
    function showPartKind(partName) {
      const all = Object.keys(info.placements).filter((p) => info.placements[p].part === partName);
      if (!all.length) return;
      showPart(all[0]);
      highlight(all);
    }

    // clicking: a press and a release close together, so that orbiting does not pick; clicking the
    // same spot again takes the next part along the ray (the roller under its cover, then what is behind)
    let down = null, lastPick = null;
    canvas.addEventListener("pointerdown", (e) => { down = [e.clientX, e.clientY]; });
    canvas.addEventListener("pointerup", (e) => {
      if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
      const r = canvas.getBoundingClientRect();
      const ray = new THREE.Raycaster();
      ray.setFromCamera(new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1), camera);
      const hits = ray.intersectObjects(Object.values(nodes).filter((n) => n.obj.visible).map((n) => n.obj), false)
        .filter((h) => !ow.state.section || cut.distanceToPoint(h.point) >= 0);
      if (ow.state.measuring) {
        if (hits.length) measurePoint(hits[0].point);
        return;
      }
      const along = [...new Set(hits.map((h) => h.object.name))];
      const again = lastPick && Math.hypot(e.clientX - lastPick.x, e.clientY - lastPick.y) <= 4;
      const k = again ? (lastPick.k + 1) % Math.max(along.length, 1) : 0;
      lastPick = { x: e.clientX, y: e.clientY, k };
      if (along.length) showPart(along[k]);
    });

    // measuring: each click a point on the surface under it, in the wheel's frame (mm); two, their distance
    let ruler = null;
    function measurePoint(world) {
      const p = holder.worldToLocal(world.clone());
      const m = ow.state.measure;
      const points = m.points.length === 3 ? [] : m.points;
      points.push(p.toArray());
      const v = points.map((q) => new THREE.Vector3(...q));
      const distance = points.length >= 2 ? v[0].distanceTo(v[1]) : null;
      // three points: the circle through them (an edge's or a bore's radius): abc / 4 area
      let radius = null;
      if (points.length === 3) {
        const a = v[1].distanceTo(v[2]), b = v[0].distanceTo(v[2]), c = distance;
        const area = new THREE.Vector3().subVectors(v[1], v[0]).cross(new THREE.Vector3().subVectors(v[2], v[0])).length() / 2;
        radius = area > 1e-9 ? (a * b * c) / (4 * area) : null;
      }
      ow.state.measure = { points, distance_mm: distance, radius_mm: radius };
      if (ruler) holder.remove(ruler);
      ruler = new THREE.Group();
      const mat = new THREE.MeshBasicMaterial({ color: 0x0b7a3e, depthTest: false, toneMapped: false });
      for (const q of points) {
        const dot = new THREE.Mesh(new THREE.SphereGeometry(2, 12, 8), mat);
        dot.position.set(...q);
        dot.renderOrder = 12;
        ruler.add(dot);
      }
      if (points.length >= 2) {
        const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(points.map((q) => new THREE.Vector3(...q))),
          new THREE.LineBasicMaterial({ color: 0x0b7a3e, depthTest: false, toneMapped: false }));
        line.renderOrder = 12;
        ruler.add(line);
      }
      holder.add(ruler);
      const at = (q) => q.map((v) => fmt(v, 4)).join(", ");
      panel.replaceChildren($("h3", {}, "Measure"), $("p", { class: "hint" },
        "Click two points on the parts for their distance, a third for the radius of the circle through all three (an edge's); a fourth starts again."),
        $("dl", {}, ...points.flatMap((q, i) => [$("dt", {}, `point ${i + 1} (mm, wheel frame)`), $("dd", { id: `measure-point-${i + 1}` }, at(q))]),
          ...(distance != null ? [$("dt", {}, "distance 1–2"), $("dd", { id: "measure-distance" }, `${fmt(distance, 5)} mm`)] : []),
          ...(radius != null ? [$("dt", {}, "radius through 1, 2, 3"), $("dd", { id: "measure-radius" }, `${fmt(radius, 5)} mm`)] : [])));
      render();
    }

    // the camera's direction from the wheel's centre for a standard view (glTF: y is the wheel's axis)
    const STANDARD = { axis: [0, 1, 1e-3], edge: [1, 0, 0] };
    function frame(view) {
      const box = new THREE.Box3().setFromObject(wheel);
      const c = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3()).length();
      // the least clearance drawn nearer the middle of the view than the rim it is on
      if (view !== "section" && !STANDARD[view] && least && least.visible) c.lerp(least.children[0].getWorldPosition(new THREE.Vector3()), 0.4);
      controls.target.copy(c);
      // from above for the section; else from the side the least clearance is on, looking down on it
      const lc = info.least_clearance && info.least_clearance.points_mm;
      const side = lc ? new THREE.Vector3(lc.part[0], 0, -lc.part[1]).normalize() : new THREE.Vector3(0.6, 0, 0.8);
      const dir = STANDARD[view] ? new THREE.Vector3(...STANDARD[view]) : view === "section" ? new THREE.Vector3(0.05, 1, 0.25)
        : side.add(new THREE.Vector3(0, 0.8, 0));
      const whole = STANDARD[view] || view === "section"; // the whole wheel, about its own centre
      ow.state.standardView = STANDARD[view] ? view : null;
      // a standard view or the section from far enough that the wheel's bounding sphere fits the
      // picture both ways (a wide, low canvas: its height; a phone's: its width)
      resize();
      const half = (camera.fov * Math.PI) / 360, across = Math.atan(Math.tan(half) * camera.aspect);
      const fit = (size / 2) / Math.sin(Math.min(half, across));
      camera.position.copy(c).add(dir.normalize().multiplyScalar(whole ? fit
        : size * (ow.state.exploded ? 1.15 : 0.9)));
      camera.near = size / 100;
      camera.far = size * 20;
      controls.minDistance = size / 20; // zoom stops at a twentieth of the wheel and at five times it
      controls.maxDistance = size * 5;
      ow.state.zoomLimits = [controls.minDistance, controls.maxDistance];
      camera.updateProjectionMatrix();
      controls.update();
      render();
    }

    // the least running clearance: both parts tinted, a marker on each nearest point, a line and its label
    function leastMarker() {
      const lc = info.least_clearance;
      if (!lc || !lc.points_mm) return null;
      const g = new THREE.Group();
      const a = new THREE.Vector3(...lc.points_mm.roller), b = new THREE.Vector3(...lc.points_mm.part);
      const red = new THREE.MeshBasicMaterial({ color: 0xd0021b, depthTest: false, toneMapped: false });
      for (const p of [a, b]) {
        const s = new THREE.Mesh(new THREE.SphereGeometry(0.9, 16, 12), red);
        s.position.copy(p);
        s.renderOrder = 10;
        g.add(s);
      }
      // the gap is half a millimetre: the line runs on either side of it, 12 mm out, so that it can be seen
      const d = b.clone().sub(a).normalize();
      const line = new THREE.BufferGeometry().setFromPoints([a.clone().addScaledVector(d, -12), a, b, b.clone().addScaledVector(d, 12)]);
      const l = new THREE.Line(line, new THREE.LineBasicMaterial({ color: 0xd0021b, depthTest: false, toneMapped: false }));
      l.renderOrder = 10;
      g.add(l);
      const c = document.createElement("canvas");
      c.width = 512; c.height = 96;
      const x = c.getContext("2d");
      x.fillStyle = "rgba(255,255,255,0.9)"; x.fillRect(0, 0, 512, 96);
      x.fillStyle = "#d0021b"; x.font = "bold 40px sans-serif";
      x.fillText(`${lc.distance_mm.toFixed(3)} mm`, 16, 46);
      x.fillStyle = "#333"; x.font = "28px sans-serif"; x.fillText(`${lc.roller} / ${lc.part}`, 16, 84);
      const label = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(c), depthTest: false, toneMapped: false }));
      label.scale.set(64, 12, 1);
      label.position.copy(b.clone().addScaledVector(d, 12)).add(new THREE.Vector3(0, 0, 12));
      label.renderOrder = 11;
      g.add(label);
      return g;
    }

    // every failing interference pair: a red dot where the check found them to meet
    function interferenceMarkers() {
      const pairs = info.interference || [];
      if (!pairs.length) return null;
      const g = new THREE.Group();
      const red = new THREE.MeshBasicMaterial({ color: 0xd0021b, depthTest: false, toneMapped: false, transparent: true, opacity: 0.8 });
      for (const p of pairs) {
        const s = new THREE.Mesh(new THREE.SphereGeometry(2.5, 16, 12), red);
        s.position.set(...p.point_mm);
        s.renderOrder = 10;
        s.userData.pair = `${p.a} / ${p.b}`;
        g.add(s);
      }
      return g;
    }

    // the section's cut faces: the mid-plane's loops of every part, filled, where the plane cuts
    function sectionCaps() {
      if (!geometry || !geometry.section) return null;
      const g = new THREE.Group();
      for (const item of geometry.section) {
        const mat = new THREE.MeshBasicMaterial({ color: item.colour, side: THREE.DoubleSide });
        for (const poly of item.shapes) {
          const shape = new THREE.Shape(poly.outer.map(([x, y]) => new THREE.Vector2(x, y)));
          for (const hole of poly.holes) shape.holes.push(new THREE.Shape(hole.map(([x, y]) => new THREE.Vector2(x, y))));
          const m = new THREE.Mesh(new THREE.ShapeGeometry(shape), mat);
          m.position.z = info.section_z_mm;
          m.userData.placement = item.placement;
          g.add(m);
        }
      }
      g.visible = false;
      return g;
    }

    // the section's filled faces are the mid-plane's: shown only while the plane is there
    const atMid = () => { const p = ow.state.sectionPlane;
      return !p || (!p.roller && Math.abs(p.point_mm[2] - info.section_z_mm) < 1e-9); };
    const pressed = (id, on) => {
      const b = document.getElementById(id);
      b.classList.toggle("on", !!on);
      b.setAttribute("aria-pressed", on ? "true" : "false");
    };
    let animation = null;
    const api = {
      setExploded(on) {
        ow.state.exploded = on;
        pressed("toggle-exploded", on);
        const t0 = performance.now(), ms = 900;
        const from = Object.fromEntries(Object.entries(nodes).map(([k, n]) => [k, n.obj.position.clone()]));
        cancelAnimationFrame(animation);
        const step = (now) => {
          const u = Math.min(1, (now - t0) / ms), e = u * u * (3 - 2 * u);
          for (const [k, n] of Object.entries(nodes)) n.obj.position.lerpVectors(from[k], on ? n.exploded : n.home, e);
          if (caps) caps.visible = ow.state.section && !on && atMid();
          if (least) least.visible = ow.state.least && !on;
          render();
          if (u < 1) animation = requestAnimationFrame(step);
          else { ow.state.settled = true; frame(ow.state.section ? "section" : "iso"); }
        };
        ow.state.settled = false;
        animation = requestAnimationFrame(step);
      },
      setSection(on) {
        ow.state.section = on;
        pressed("toggle-section", on);
        for (const n of Object.values(nodes)) for (const m of n.materials) { m.clippingPlanes = on ? [cut] : []; m.needsUpdate = true; }
        if (caps) caps.visible = on && !ow.state.exploded && atMid();
        frame(on ? "section" : "iso");
      },
      // the plane the section cuts along: at a height z (mm, the wheel's frame; the section's caps are
      // the mid-plane's, shown there only), or through a roller's axis and the wheel's axis
      setSectionPlane(where) {
        holder.updateMatrixWorld(true);
        let normal, point;
        if (where.roller) {
          const name = Object.keys(nodes).find((n) => info.placements[n].body === where.roller && info.placements[n].part.startsWith("roller_") && !info.placements[n].part.endsWith("_cover"));
          const obj = nodes[name].obj; // its own z is the roller's axis: two of its points into the wheel's frame
          const at = (z) => holder.worldToLocal(obj.localToWorld(new THREE.Vector3(0, 0, z)));
          point = at(0);
          const axis = at(1).sub(point).normalize();
          normal = axis.clone().cross(new THREE.Vector3(0, 0, 1)).normalize();
          if (normal.dot(point) > 0) normal.negate(); // the wheel's centre kept: the roller cut open towards it
        } else {
          normal = new THREE.Vector3(0, 0, -1);
          point = new THREE.Vector3(0, 0, where.z_mm);
          document.getElementById("section-z-value").textContent = `${fmt(where.z_mm, 3)} mm`;
          document.getElementById("section-roller").value = "";
        }
        // into the view's frame: what lies on the normal's side is kept
        const worldPoint = holder.localToWorld(point.clone());
        const worldNormal = normal.clone().transformDirection(holder.matrixWorld);
        cut.setFromNormalAndCoplanarPoint(worldNormal, worldPoint).translate(worldNormal.clone().multiplyScalar(1e-6));
        ow.state.sectionPlane = { normal: normal.toArray(), point_mm: point.toArray(), roller: where.roller || null };
        if (!ow.state.section) api.setSection(true);
        if (caps) caps.visible = atMid() && !ow.state.exploded;
        if (where.roller) { // look square onto the cut roller, from the side cut away
          const size = new THREE.Box3().setFromObject(wheel).getSize(new THREE.Vector3()).length();
          controls.target.copy(worldPoint);
          camera.position.copy(worldPoint).addScaledVector(worldNormal, -0.45 * size)
            .add(new THREE.Vector3(0, 0.12 * size, 0));
          controls.update();
        }
        render();
      },
      setLeast(on) {
        ow.state.least = on && !!least;
        pressed("toggle-least", ow.state.least);
        if (least) least.visible = ow.state.least && !ow.state.exploded;
        const lc = info.least_clearance;
        if (lc) highlight(on ? [...bodyPlacements(lc.roller), ...bodyPlacements(lc.part)] : []);
        render();
      },
      resetView() { frame(ow.state.section ? "section" : "iso"); },
      view(v) { frame(v === "iso" ? (ow.state.section ? "section" : "iso") : v); },
      // the view on the failing pair that overlaps most: its point at the centre, both parts tinted
      frameWorst() {
        const pairs = info.interference || [];
        if (!pairs.length) return;
        const worst = pairs.reduce((a, b) => (b.overlap_mm3 > a.overlap_mm3 ? b : a));
        const at = holder.localToWorld(new THREE.Vector3(...worst.point_mm));
        const size = new THREE.Box3().setFromObject(wheel).getSize(new THREE.Vector3()).length();
        const out = at.clone().normalize().add(new THREE.Vector3(0, 0.8, 0)).normalize();
        controls.target.copy(at);
        camera.position.copy(at).addScaledVector(out, 0.4 * size);
        controls.update();
        highlight([...bodyPlacements(worst.a), ...bodyPlacements(worst.b)]);
        ow.state.framed = { pair: [worst.a, worst.b], point_mm: worst.point_mm };
      },
      // where a point of the wheel's frame (mm) shows on the page (CSS pixels), for a test
      screenOf(point) {
        const p = holder.localToWorld(new THREE.Vector3(...point)).project(camera);
        const r = canvas.getBoundingClientRect();
        return [r.left + ((p.x + 1) / 2) * r.width, r.top + ((1 - p.y) / 2) * r.height];
      },
      setMeasure(on) {
        ow.state.measuring = on;
        ow.state.measure = { points: [], distance_mm: null, radius_mm: null };
        pressed("toggle-measure", on);
        if (ruler) { holder.remove(ruler); ruler = null; }
        panel.replaceChildren($("p", { class: "hint" }, on ? "Click two points on the parts to measure between them."
          : "Click a part to see what it is and the checks about it."));
        render();
      },
      setShown(part, on) {
        for (const [name, n] of Object.entries(nodes)) if (info.placements[name].part === part) n.obj.visible = on;
        const box = document.getElementById(`shown-${part}`);
        if (box) box.checked = on;
        ow.state.hidden = [...new Set(Object.entries(nodes).filter(([, n]) => !n.obj.visible)
          .map(([name]) => info.placements[name].part))].sort();
        render();
      },
      isolate(part) { for (const k of kinds) api.setShown(k, k === part); },
      showAll() { for (const k of kinds) api.setShown(k, true); },
      // the placed parts the view draws now
      shown() { return Object.entries(nodes).filter(([, n]) => n.obj.visible).map(([name]) => name).sort(); },
      cameraDirection() { return camera.position.clone().sub(controls.target).normalize().toArray(); },
      showCheck(c) {
        const named = Object.keys(info.placements).filter((p) => names(c.note, info.placements[p].body));
        if (named.length) highlight(named);
      },
      // where a placed part shows on the page (CSS pixels, from the page's top left), for a test to click it
      screenPoint(name) {
        const n = nodes[name];
        n.obj.geometry.computeBoundingSphere();
        const p = n.obj.geometry.boundingSphere.center.clone().applyMatrix4(n.obj.matrixWorld).project(camera);
        const r = canvas.getBoundingClientRect();
        return [r.left + ((p.x + 1) / 2) * r.width, r.top + ((1 - p.y) / 2) * r.height, p.z];
      },
      // a placed part's position in the wheel frame (mm), as the view has it now
      position(name) { return nodes[name].obj.position.toArray(); },
      cameraDistance() { return camera.position.distanceTo(controls.target); },
      capsShown() { return !!caps && caps.visible && caps.children.length; },
      showPart,
      showPartKind,
    };
    viewerApi = api;
    ow.viewer = api;

    const bytes = Uint8Array.from(atob(document.getElementById("omniwheel-glb").textContent.trim()), (ch) => ch.charCodeAt(0));
    return new Promise((resolve, reject) => {
      mark("glb decoded");
      new GLTFLoader().parse(bytes.buffer, "", (gltf) => {
        mark("glb parsed");
        wheel = gltf.scene;
        scene.add(wheel);
        wheel.updateMatrixWorld(true);
        wheel.traverse((o) => {
          if (!o.isMesh || !info.placements[o.name]) return;
          // a software renderer draws Lambert's shading (a far shorter shader) lit by the lamps alone
          o.material = software ? new THREE.MeshLambertMaterial({ color: o.material.color, name: o.material.name })
            : o.material.clone();
          o.material.side = THREE.DoubleSide;
          const off = info.placements[o.name].exploded_mm;
          nodes[o.name] = { obj: o, home: o.position.clone(), exploded: o.position.clone().add(new THREE.Vector3(...off)),
            materials: [o.material] };
        });
        holder = wheel.getObjectByName("wheel") || wheel;
        least = leastMarker();
        if (least) holder.add(least);
        const clashes = interferenceMarkers();
        if (clashes) holder.add(clashes);
        ow.state.interferenceMarks = clashes ? clashes.children.length : 0;
        caps = sectionCaps();
        if (caps) holder.add(caps);
        const extent = new THREE.Box3().setFromObject(wheel); // glTF y is the wheel's axis, in metres
        const slider = document.getElementById("section-z");
        slider.min = String(Math.floor(extent.min.y * 2000) / 2);
        slider.max = String(Math.ceil(extent.max.y * 2000) / 2);
        ow.state.parts = Object.keys(nodes).length;
        for (const name of Object.keys(nodes)) tint(name, false);
        frame("iso");
        api.setLeast(true);
        if (clashes) api.frameWorst();
        mark("wheel drawn");
        const still = document.getElementById("still");
        if (still) still.hidden = true;
        ow.state.view = "3d";
        resolve();
      }, reject);
    });
  }

  // ---- the charts ------------------------------------------------------------------------
  const chartConfig = { view: { stroke: null }, axis: { grid: true, gridOpacity: 0.4, labelFontSize: 11, titleFontSize: 12 },
    legend: { orient: "bottom" } };
  function chart(id, title, note, spec) {
    const el = $("div", { class: "chart", id: `chart-${id}` });
    section(`section-${id}`, title, el, note ? $("p", { class: "hint" }, note) : "");
    const full = { $schema: "https://vega.github.io/schema/vega-lite/v6.json", width: "container", height: 260,
      config: chartConfig, ...spec };
    return window.OW.vegaEmbed(el, full, { renderer: "svg", actions: false, tooltip: true }).then((r) => {
      ow.charts[id] = { view: r.view, rows: countRows(full) };
      keepToData(r.view, full);
      mark(`chart ${id}`);
    });
  }
  // a zoomed or panned scale stays within the data's own extent: zooming out stops at all of it
  function keepToData(view, spec) {
    const signals = Object.keys(view.getState({ signals: (name) => /^zoom_/.test(name), data: () => false }).signals || {});
    for (const name of signals) {
      const field = name.slice("zoom_".length);
      const values = [spec.data, ...(spec.layer || []).map((l) => l.data)].filter((d) => d && d.values)
        .flatMap((d) => d.values.map((v) => v[field])).filter((v) => typeof v === "number" && Number.isFinite(v));
      if (!values.length) continue;
      const lo = Math.min(...values), hi = Math.max(...values);
      view.addSignalListener(name, (_, d) => {
        if (!Array.isArray(d) || (d[0] >= lo && d[1] <= hi)) return;
        const width = Math.min(d[1] - d[0], hi - lo);
        const start = Math.min(Math.max(d[0], lo), hi - width);
        view.signal(name, [start, start + width]).runAsync();
      });
    }
  }
  function countRows(spec) {
    if (spec.data && spec.data.values) return spec.data.values.length;
    return (spec.layer || []).reduce((n, l) => n + (l.data && l.data.values ? l.data.values.length : 0), 0);
  }
  // pan by dragging, zoom by shift and scroll: a plain scroll over a chart scrolls the page
  const zoomable = { name: "zoom", select: { type: "interval", zoom: "wheel![event.shiftKey]" }, bind: "scales" };
  const q = (field, title, extra) => ({ field, type: "quantitative", title, ...(extra || {}) });
  // a revolution's envelopes (the least and the most in each bin), one band per series, zoomable
  const bandSpec = (values, xTitle, lo, hi, unit, series) => ({
    data: { values }, params: [zoomable], mark: { type: "area", opacity: 0.35, line: { strokeWidth: 1 } },
    encoding: { x: q("psi", xTitle, { scale: { domain: [0, 360] } }), y: q(lo, unit, { stack: null }), y2: { field: hi },
      color: { field: series, type: "nominal", title: null },
      tooltip: [{ field: series }, q("psi", "deg"), q(lo, "least"), q(hi, "most")] },
  });

  function reportCharts() {
    const s = data.series;
    if (!s) return [];
    const out = [];
    const names = { exact: "exact, fillets", mesh: "exported mesh", sharp: "sharp edges (reference)" };
    const ripple = data.checks.find((c) => c.name === "ripple");
    const band = [];
    for (const k of Object.keys(names)) s.height.psi_deg.forEach((p, i) => band.push({ psi: p, series: names[k], lo: s.height[k].lo_um[i], hi: s.height[k].hi_um[i] }));
    out.push(chart("height", "Wheel-centre height over a revolution",
      "The least and the most height in each half degree (every dip kept); drag to pan, shift and scroll to zoom.", {
        ...bandSpec(band, "floor direction in the wheel frame [deg]", "lo", "hi", "height − R [µm]", "series"),
        title: ripple ? `ripple ${fmt(ripple.value, 4)} µm, ${data.transitions.length} transitions` : undefined,
      }));
    const z = s.height_zoom, zrows = [];
    for (const k of Object.keys(names)) z.psi_deg.forEach((p, i) => zrows.push({ psi: p, series: names[k], h: z[k][i] }));
    out.push(chart("height-zoom", `Height at the transition from roller ${z.rollers[0]} to roller ${z.rollers[1]}`,
      "Every sample within 1.5° of the first transition.", {
        data: { values: zrows }, params: [zoomable], mark: { type: "line", strokeWidth: 1.5 },
        encoding: { x: q("psi", "floor direction [deg]", { scale: { zero: false } }), y: q("h", "height − R [µm]", { scale: { zero: false } }),
          color: { field: "series", type: "nominal", title: null }, strokeDash: { field: "series", type: "nominal", title: null },
          tooltip: [q("psi", "deg"), q("h", "µm"), { field: "series" }] },
      }));
    const c = s.contact;
    let stretch = 0; // one line per stretch on one roller (roller 0 has two: the revolution starts on it)
    out.push(chart("contact", "Contact trace", "Where along which roller the floor touches (from the roller's middle).", {
      data: { values: c.psi_deg.map((p, i) => ({ psi: p, x: c.x_mm[i], roller: c.roller[i], kind: c.kind[i],
        stretch: (stretch += i > 0 && c.roller[i] !== c.roller[i - 1] ? 1 : 0) })) },
      params: [zoomable], mark: { type: "line", strokeWidth: 1.8 },
      encoding: { x: q("psi", "floor direction in the wheel frame [deg]", { scale: { domain: [0, 360] } }), y: q("x", "contact along the roller [mm]"),
        detail: { field: "stretch", type: "nominal" }, color: { field: "kind", type: "nominal", title: "roller" },
        tooltip: [q("psi", "deg"), q("x", "mm"), { field: "roller", title: "roller" }, { field: "kind" }] },
    }));
    const sp = s.spectrum;
    // each line drawn 2 px wide, and hovered over 12 px: an invisible bar under the pointer that far off
    const lineTip = [q("order", "order per revolution"), q("f", "Hz"), q("a", "µm")];
    out.push(chart("spectrum", "Spectrum of the wheel-centre height", `At ${sp.speed_rpm} rpm; hover a line for its order.`, {
      data: { values: sp.order.map((o, i) => ({ order: o, f: sp.frequency_hz[i], a: sp.amplitude_um[i] })) },
      encoding: { x: q("f", "frequency [Hz]"), y: q("a", "amplitude [µm]") },
      layer: [{ params: [zoomable], mark: { type: "bar", width: 2 } },
        { mark: { type: "bar", width: 12, opacity: 0 }, encoding: { tooltip: lineTip } }],
    }));
    const t = s.tolerance;
    if (t) {
      const rules = [["p50", t.percentiles_um.p50], ["p95", t.percentiles_um.p95], ["p99", t.percentiles_um.p99],
        ["limit on p99", t.limit_p99_um], ["nominal", t.nominal_um]].map(([k, v]) => ({ what: `${k} = ${fmt(v, 3)} µm`, v }));
      out.push(chart("tolerance", "Ripple over the tolerances", `${t.samples} wheels drawn, seed ${t.seed}.`, {
        layer: [
          { data: { values: t.counts.map((n, i) => ({ lo: t.bin_edges_um[i], hi: t.bin_edges_um[i + 1], n })) },
            mark: { type: "rect", color: "#8a8f98", stroke: "#fff", strokeWidth: 0.5 },
            encoding: { x: q("lo", "peak-to-peak ripple [µm]"), x2: { field: "hi" }, y: q("n", "samples"), y2: { datum: 0 },
              tooltip: [q("lo", "from µm"), q("hi", "to µm"), q("n", "samples")] } },
          { data: { values: rules }, mark: { type: "rule", strokeWidth: 2 },
            encoding: { x: q("v"), color: { field: "what", type: "nominal", title: null } } },
          { data: { values: rules }, mark: { type: "rule", strokeWidth: 12, opacity: 0 },
            encoding: { x: q("v"), tooltip: [{ field: "what" }] } },
        ],
      }));
    }
    return out;
  }

  function compareCharts() {
    if (!data.types) return [];
    const rows = data.types;
    const body = $("tbody", {}, ...rows.map((r) => $("tr", {}, ...["type", "rollers", "vertical_ripple_um", "lateral_excursion_mm",
      "roll_moment_N_m", "transitions_per_rev", "isotropy_ratio", "mass_kg"].map((k) => $("td", { class: typeof r[k] === "number" ? "num" : "" }, fmt(r[k], 4))))));
    section("types", "The wheel types", $("table", {}, $("thead", {}, $("tr", {}, ...["type", "rollers", "ripple [µm]",
      "lateral excursion [mm]", "roll moment [N m]", "transitions / rev", "isotropy", "mass [kg]"].map((h) => $("th", {}, h)))), body));
    const bar = (id, title, field, unit) => chart(id, title, null, {
      data: { values: rows.map((r) => ({ type: r.type, v: r[field] })) }, mark: { type: "bar" }, height: 180,
      encoding: { y: { field: "type", type: "nominal", title: null, sort: null }, x: q("v", unit), tooltip: [{ field: "type" }, q("v", unit)] },
    });
    const traces = [];
    for (const r of rows) if (r.trace) r.trace.psi_deg.forEach((p, i) => traces.push({ type: r.type, psi: p,
      hlo: r.trace.height_lo_um[i], hhi: r.trace.height_hi_um[i], llo: r.trace.lateral_lo_mm[i], lhi: r.trace.lateral_hi_mm[i] }));
    const band = (id, title, note, lo, hi, unit) => chart(id, title, note, bandSpec(traces, "wheel angle [deg]", lo, hi, unit, "type"));
    const out = traces.length ? [
      band("type-height", "Wheel-centre height over a revolution, by type", "The least and the most in each half degree.", "hlo", "hhi", "height − R [µm]"),
      band("type-lateral-trace", "Where the contact is across the wheel, by type", "The contact's offset from the mid-plane.", "llo", "lhi", "lateral offset [mm]"),
    ] : [];
    return [...out, bar("type-ripple", "Vertical ripple by wheel type", "vertical_ripple_um", "ripple [µm]"),
      bar("type-lateral", "Lateral excursion of the contact", "lateral_excursion_mm", "lateral excursion [mm]"),
      bar("type-roll", "Roll moment", "roll_moment_N_m", "roll moment [N m]")];
  }

  function sweepCharts() {
    if (!data.rows) return [];
    const keys = data.keys, rows = data.rows;
    const f = (k) => k.replaceAll(".", "_");
    const status = (r) => (r.passed ? "passes" : r.status === "checked" ? `fails: ${r.active || "a check"}` : `${r.status}: ${r.active || ""}`);
    const values = rows.map((r) => ({ ...Object.fromEntries(keys.map((k) => [f(k), r[k]])), design: r.design, status: status(r),
      passed: r.passed ? 1 : 0, front: r.front ? "on the front" : "behind it",
      ripple: r["check.ripple"], mass: r["check.wheel_mass"], gap: r["check.rim_gap"] }));
    const out = [];
    if (keys.length >= 2) {
      out.push(chart("feasibility", "Feasibility", `Each cell: the share of its designs that pass${keys.length > 2 ? `, over ${keys.slice(2).join(", ")}` : ""}; hover for the counts.`, {
        data: { values }, mark: { type: "rect", stroke: "#333", strokeWidth: 0.3 }, height: 320,
        config: { ...chartConfig, axis: { ...chartConfig.axis, grid: false } }, // no lines across the cells
        encoding: { x: { field: f(keys[0]), type: "ordinal", title: keys[0] }, y: { field: f(keys[1]), type: "ordinal", title: keys[1], sort: "descending" },
          color: { aggregate: "mean", field: "passed", type: "quantitative", title: "share passing", scale: { scheme: "redyellowgreen", domain: [0, 1] } },
          tooltip: [{ field: f(keys[0]), type: "ordinal", title: keys[0] }, { field: f(keys[1]), type: "ordinal", title: keys[1] },
            { aggregate: "mean", field: "passed", type: "quantitative", title: "share passing", format: ".2f" }, { aggregate: "count", type: "quantitative", title: "designs" }] },
      }));
    } else {
      out.push(chart("feasibility", "Feasibility", null, {
        data: { values }, mark: { type: "point", filled: true, size: 80 }, height: 160,
        encoding: { x: q(f(keys[0]), keys[0], { scale: { zero: false } }), y: { field: "status", type: "nominal", title: null },
          color: { field: "passed", type: "nominal", legend: null, scale: { domain: [0, 1], range: ["#d1495b", "#2e933c"] } },
          tooltip: [{ field: "design" }, q(f(keys[0]), keys[0]), { field: "status" }] },
      }));
    }
    const stops = values.filter((v) => !v.passed);
    if (stops.length) {
      out.push(chart("stops", "What stops the designs that fail", "The first failing check of each.", {
        data: { values: stops }, mark: { type: "bar", color: "#e8833a" }, height: Math.max(80, 24 * new Set(stops.map((s) => s.status)).size),
        encoding: { y: { field: "status", type: "nominal", title: null, sort: "-x" }, x: { aggregate: "count", type: "quantitative", title: "designs" },
          tooltip: [{ field: "status" }, { aggregate: "count", type: "quantitative", title: "designs" }] },
      }));
    }
    const pass = values.filter((v) => v.passed && v.ripple != null && v.mass != null);
    if (pass.length) {
      out.push(chart("pareto", "Designs that pass: ripple against mass", "Ringed: the Pareto front over ripple, mass and rim gap (none is better in all three).", {
        data: { values: pass }, params: [zoomable],
        mark: { type: "point", filled: true, size: 70, stroke: "#d0021b" },
        encoding: { x: q("mass", "wheel mass [kg]", { scale: { zero: false } }), y: q("ripple", "ripple [µm]", { scale: { zero: false } }),
          color: q("gap", "rim gap [mm]", { scale: { scheme: "viridis" } }),
          strokeWidth: { field: "front", type: "ordinal", sort: ["on the front", "behind it"], title: null, scale: { domain: ["on the front", "behind it"], range: [2, 0] } },
          tooltip: [{ field: "design" }].concat(keys.map((k) => ({ field: f(k), title: k })), [q("ripple", "µm"), q("mass", "kg"), q("gap", "rim gap mm"), { field: "front" }]) },
      }));
    }
    const cols = ["design", ...keys, "status", "active", "reason"];
    const body = $("tbody", {}, ...rows.slice(0, data.table_rows).map((r) => $("tr", { class: r.passed ? "pass" : "fail" },
      ...cols.map((k) => $("td", { class: typeof r[k] === "number" ? "num" : "" }, k === "status" && r.passed ? "passes" : fmt(r[k], 6))))));
    section("designs", `The designs${rows.length > data.table_rows ? ` (the first ${data.table_rows}; all in sweep.csv)` : ""}`,
      $("table", {}, $("thead", {}, $("tr", {}, ...cols.map((h) => $("th", {}, h)))), body));
    return out;
  }

  function simulationCharts() {
    if (!data.runs || !data.runs.length || !data.runs[0].path_mm) return [];
    const cols = [["name", "run"], ["position_error_mm", "true − planned [mm]"], ["odometry_error_mm", "odometry − true [mm]"],
      ["heading_error_deg", "heading true − planned [deg]"], ["odometry_heading_error_deg", "odometry heading − true [deg]"],
      ["within_bounds", "within the bounds"]];
    const rows = [...data.runs].sort((a, b) => (a.within_bounds === b.within_bounds ? 0 : a.within_bounds ? 1 : -1));
    section("runs", "The runs (any outside the paper's bounds first)", $("table", {}, $("thead", {}, $("tr", {}, ...cols.map(([, h]) => $("th", {}, h)))),
      $("tbody", {}, ...rows.map((r) => $("tr", { class: r.within_bounds ? "pass" : "fail" },
        ...cols.map(([k]) => $("td", { class: typeof r[k] === "number" ? "num" : "" }, k === "within_bounds" ? (r[k] ? "yes" : "NO") : fmt(r[k], 4))))))));
    const out = [];
    const titles = { validation: "Straight runs, heading held (the paper's Fig. 25)", curve: "Curved runs (Fig. 28)", rotation: "Rotation in place" };
    for (const e of ["validation", "curve", "rotation"]) {
      const runs = data.runs.filter((r) => r.experiment === e);
      if (!runs.length) continue;
      const values = [];
      for (const r of runs) for (const which of ["planned", "true", "odometry"])
        r.path_mm[which].forEach(([x, y], i) => values.push({ run: r.name, which, i, x, y }));
      out.push(chart(`paths-${e}`, titles[e], "Planned (dashed), true (the simulator) and by odometry (the encoders); drag to pan, shift and scroll to zoom.", {
        data: { values }, params: [zoomable], height: 420, mark: { type: "line", strokeWidth: 1.4 },
        encoding: { x: q("x", "x [mm]"), y: q("y", "y [mm]"), order: { field: "i" }, detail: { field: "run" },
          color: { field: "which", type: "nominal", title: null, scale: { domain: ["planned", "true", "odometry"], range: ["#9aa0a6", "#1f77b4", "#ff7f0e"] } },
          strokeDash: { field: "which", type: "nominal", title: null, scale: { domain: ["planned", "true", "odometry"], range: [[4, 3], [1, 0], [2, 2]] } },
          tooltip: [{ field: "run" }, { field: "which" }, q("x", "mm"), q("y", "mm")] },
      }));
    }
    const errors = [];
    for (const r of data.runs) {
      errors.push({ run: r.name, what: "true − planned", mm: r.position_error_mm, bound: r.paper_bounds.position_mm ?? null });
      errors.push({ run: r.name, what: "odometry − true", mm: r.odometry_error_mm, bound: r.paper_bounds.odometry_mm ?? null });
    }
    out.push(chart("run-errors", "Each run's end against the plan and the odometry against the truth",
      "The paper's bounds as ticks where it states them (60 mm and 30 mm).", {
        data: { values: errors }, height: 240,
        layer: [
          { mark: { type: "bar" }, encoding: { x: { field: "run", type: "nominal", title: null, sort: null }, xOffset: { field: "what" },
            y: q("mm", "error [mm]"), color: { field: "what", type: "nominal", title: null }, tooltip: [{ field: "run" }, { field: "what" }, q("mm", "mm"), q("bound", "bound mm")] } },
          { mark: { type: "tick", color: "#d0021b", thickness: 2 }, transform: [{ filter: "datum.bound != null" }],
            encoding: { x: { field: "run", type: "nominal", sort: null }, xOffset: { field: "what" }, y: q("bound") } },
        ],
      }));
    return out;
  }

  function pictures() {
    if (!page.pictures || !page.pictures.length) return;
    const src = (id) => "data:image/png;base64," + document.getElementById(id).textContent.trim();
    section("pictures", "Pictures", ...page.pictures.map(([id, alt]) => $("figure", {}, $("img", { src: src(id), alt }), $("figcaption", {}, alt))));
  }

  // the wheel's section first, holding the still picture; the 3D view is drawn into it last, after the
  // text, tables and charts, and where the browser gives no WebGL the still picture stays
  function wheelSection() {
    const still = document.getElementById("still");
    const hasGlb = !!document.getElementById("omniwheel-glb");
    const draws = hasGlb && data && data.viewer;
    if (!draws && !still) return null;
    const sec = section("viewer", "The wheel", ...(still ? [still] : []));
    ow.state.view = still ? "still" : "none";
    return draws ? sec : null;
  }
  function noWebGL(sec, why) {
    ow.state.view = document.getElementById("still") ? "still" : "none";
    ow.state.noWebGL = why;
    sec.append($("p", { class: "hint", id: "no-webgl" }, `No 3D view: ${why}. ` +
      (ow.state.view === "still" ? "The picture above is the wheel cut at its mid-plane." : "")));
  }
  function webgl() {
    try {
      const c = document.createElement("canvas");
      return !!(c.getContext("webgl2") || c.getContext("webgl"));
    } catch (err) {
      return false;
    }
  }

  header();
  const tasks = [];
  const sec = wheelSection();
  checksTable();
  partsTable();
  tasks.push(...reportCharts(), ...compareCharts(), ...sweepCharts(), ...simulationCharts());
  pictures();
  if (sec) {
    const later = new Promise((resolve) => requestAnimationFrame(() => setTimeout(resolve, 0)));
    tasks.push(later.then(() => {
      mark("first paint");
      if (!webgl()) return noWebGL(sec, "this browser gives the page no WebGL");
      return Promise.resolve().then(() => viewer(sec)).catch((err) => noWebGL(sec, `WebGL failed (${err && err.message ? err.message : err})`));
    }));
  }
  ow.ready = Promise.all(tasks).then(() => { document.body.dataset.ready = "yes"; },
    (err) => { document.body.dataset.ready = "failed"; console.error(err); throw err; });
})();

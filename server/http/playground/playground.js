// Sylva playground: builds a scene request (schema/scene.schema.json) from the controls,
// renders it with POST /v1/render on change and shows the frame, the timings and the
// service's errors; a second tab runs POST /v1/benchmark and plots FPS against tree count.
'use strict';

(() => {
  const $ = (id) => document.getElementById(id);
  const TOKEN_KEY = 'sylva.token';
  const DEBOUNCE_MS = 300;

  // The source paper's FPS table (used when a report carries no `paper` object).
  const PAPER = {
    counts: [1, 10, 50, 100, 250, 500, 1000],
    gtx_980_ti: [1880, 1050, 280, 160, 57, 35, 17],
    gtx_950m: [320, 230, 90, 40, 26, 12, 6],
  };

  // ---- small helpers ------------------------------------------------------------------
  const num = (id) => {
    const el = $(id);
    const v = el.value.trim();
    if (v === '') return undefined;
    const n = Number(v);
    return Number.isFinite(n) ? n : undefined;
  };
  const round = (x, digits) => {
    const p = 10 ** digits;
    return Math.round(x * p) / p;
  };
  const setIf = (obj, key, value) => {
    if (value !== undefined) obj[key] = value;
  };
  const incr = (name) => {
    document.body.dataset[name] = String(Number(document.body.dataset[name] || 0) + 1);
  };
  const token = () => $('token').value.trim();
  const authHeaders = () => (token() ? { Authorization: 'Bearer ' + token() } : {});

  // ---- the request ----------------------------------------------------------------------
  // The planting square's side when no area is given (as the service computes it).
  const forestSide = (trees, spacing) => 1.6 * spacing * Math.sqrt(Math.max(1, trees));

  function orbitCamera(scene) {
    const trees = scene.forest.trees ?? 12;
    const spacing = scene.forest.spacing ?? 5;
    const fov = scene.camera.fov_deg ?? 45;
    const width = scene.image.width ?? 1280;
    const height = scene.image.height ?? 720;
    const aspect = width > 0 && height > 0 ? width / height : 16 / 9;
    const halfDiagonal = Math.max(1, (forestSide(trees, spacing) * Math.SQRT2) / 2);
    const hfov = 2 * Math.atan(Math.tan((fov * Math.PI) / 360) * aspect);
    const autoDistance = halfDiagonal / Math.tan(hfov / 2) + 0.3 * halfDiagonal;
    const distance = num('orbit-distance') ?? Math.round(autoDistance);
    const angle = ((num('orbit-angle') ?? 225) * Math.PI) / 180;
    const h = num('orbit-height') ?? 12;
    const targetY = 4;
    // Horizontal distance so that the eye is `distance` from the target.
    const horizontal = Math.sqrt(Math.max(1, distance * distance - (h - targetY) * (h - targetY)));
    return {
      position: [round(horizontal * Math.cos(angle), 3), round(h, 3), round(horizontal * Math.sin(angle), 3)],
      target: [0, targetY, 0],
    };
  }

  function buildScene() {
    const scene = {};
    setIf(scene, 'seed', num('seed'));
    setIf(scene, 'time', num('time'));
    Object.assign(scene, { forest: {}, wind: {}, camera: {}, image: {}, quality: {}, output: {} });

    setIf(scene.forest, 'trees', num('trees'));
    setIf(scene.forest, 'spacing', num('spacing'));
    const species = [];
    for (const name of ['oak', 'birch', 'spruce']) {
      const w = num('w-' + name);
      if (w === undefined || w > 0) species.push(w === undefined || w === 1 ? { name } : { name, weight: w });
    }
    if (species.length) scene.forest.species = species;  // none: the default mix

    const dir = ((num('wind-dir') ?? 0) * Math.PI) / 180;
    scene.wind.direction = [round(Math.cos(dir), 4), round(Math.sin(dir), 4)];
    setIf(scene.wind, 'strength', num('wind-strength'));
    setIf(scene.wind, 'gustiness', num('wind-gust'));

    setIf(scene.image, 'width', num('width'));
    setIf(scene.image, 'height', num('height'));
    const msaa = Number($('msaa').value);
    if (msaa !== 1) scene.image.msaa = msaa;

    setIf(scene.camera, 'fov_deg', num('fov'));
    if ($('camera-mode').value === 'orbit') Object.assign(scene.camera, orbitCamera(scene));

    const tess = num('tess');
    if (tess !== undefined) scene.quality.tessellation = { max_level: tess };
    scene.quality.foliage = $('foliage').value;
    scene.quality.shadows = { enabled: $('shadows').checked };
    setIf(scene.quality.shadows, 'softness', num('shadow-softness'));
    scene.quality.ambient_occlusion = $('occlusion').checked;

    // The land and the sky, each only when it is not the default.
    const relief = num('relief');
    if (relief !== undefined && relief > 0) {
      scene.terrain = { relief_m: relief };
      setIf(scene.terrain, 'scale_m', num('relief-scale'));
    }
    const ground = {};
    if (!$('floor').checked) ground.floor = false;
    const undergrowth = num('undergrowth');
    if (undergrowth !== undefined) ground.undergrowth = { density: undergrowth };
    if (Object.keys(ground).length) scene.ground = ground;
    const light = {};
    if ($('sky').value !== 'physical') light.sky = $('sky').value;
    setIf(light, 'visibility_km', num('visibility'));
    if (Object.keys(light).length) scene.light = light;

    if ($('ground-truth').checked) {
      scene.quality.preset = 'ground_truth';
      delete scene.quality.foliage;  // the preset draws the leaf-cloud mesh
    }
    const channel = $('channel').value;
    if (channel !== 'colour') {
      // A ground-truth channel: the tar bundle with that channel's mask.
      scene.output.format = 'tar';
      scene.output.masks = [channel];
      return scene;
    }
    const format = $('format').value;
    scene.output.format = format;
    if (format === 'gif') {
      setIf(scene.output, 'frames', num('frames'));
      setIf(scene.output, 'fps', num('fps'));
    }
    if (format === 'jpeg' || format === 'webp') setIf(scene.output, 'quality', num('quality'));
    for (const k of Object.keys(scene)) {
      if (typeof scene[k] === 'object' && Object.keys(scene[k]).length === 0) delete scene[k];
    }
    return scene;
  }

  let requestEdited = false;

  function syncControls() {
    $('wind-dir-out').textContent = $('wind-dir').value;
    $('wind-gust-out').textContent = $('wind-gust').value;
    $('orbit-angle-out').textContent = $('orbit-angle').value;
    const orbit = $('camera-mode').value === 'orbit';
    for (const id of ['orbit-angle', 'orbit-height', 'orbit-distance']) $(id).disabled = !orbit;
    const channel = $('channel').value !== 'colour';
    $('format').disabled = channel;
    const gif = !channel && $('format').value === 'gif';
    for (const id of ['frames', 'fps']) $(id).disabled = !gif;
    const lossy = $('format').value === 'jpeg' || $('format').value === 'webp';
    $('quality').disabled = !lossy;
  }

  function writeRequest() {
    $('request').value = JSON.stringify(buildScene(), null, 2);
    requestEdited = false;
    writeCurl();
  }

  function requestBody() {
    const text = $('request').value;
    try {
      return JSON.stringify(JSON.parse(text));  // compact
    } catch {
      return text;  // sent as typed: the service says what is wrong with it
    }
  }

  function shellQuote(s) {
    return "'" + s.replace(/'/g, "'\\''") + "'";
  }

  function curlLine() {
    let format = 'png';
    try {
      format = JSON.parse($('request').value)?.output?.format ?? 'png';
    } catch {
      /* keep png */
    }
    const parts = ['curl -s -X POST', "-H 'Content-Type: application/json'"];
    if (token()) parts.push('-H ' + shellQuote('Authorization: Bearer ' + token()));
    parts.push('-d ' + shellQuote(requestBody()));
    const ext = { gif: 'gif', jpeg: 'jpg', webp: 'webp' }[format] ?? 'png';
    parts.push(shellQuote(location.origin + '/v1/render'), '-o forest.' + ext);
    return parts.join(' ');
  }

  function writeCurl() {
    $('curl').textContent = curlLine();
  }

  async function copyCurl() {
    const line = curlLine();
    $('curl').textContent = line;
    try {
      await navigator.clipboard.writeText(line);
      $('copy-status').textContent = 'copied';
    } catch {
      // No clipboard permission (or not a secure context): select the line instead.
      const range = document.createRange();
      range.selectNodeContents($('curl'));
      const sel = getSelection();
      sel.removeAllRanges();
      sel.addRange(range);
      $('copy-status').textContent = document.execCommand('copy') ? 'copied' : 'selected: press Ctrl+C';
    }
  }

  // ---- rendering ------------------------------------------------------------------------
  let timer = 0;
  let inflight = null;  // AbortController of the render in flight
  let frameUrl = '';

  function schedule() {
    clearTimeout(timer);
    timer = setTimeout(render, DEBOUNCE_MS);
  }

  function setStatus(text, state) {
    const s = $('status');
    s.textContent = text;
    s.dataset.state = state;
  }

  // The control behind a field the service names, to mark it.
  const FIELD_CONTROLS = {
    '/seed': 'seed', '/time': 'time', '/forest/trees': 'trees', '/forest/spacing': 'spacing',
    '/wind/strength': 'wind-strength', '/wind/gustiness': 'wind-gust', '/camera/fov_deg': 'fov',
    '/camera/position': 'orbit-height', '/image/width': 'width', '/image/height': 'height', '/image/msaa': 'msaa',
    '/quality/tessellation/max_level': 'tess', '/quality/foliage': 'foliage',
    '/quality/shadows/enabled': 'shadows', '/quality/shadows/softness': 'shadow-softness', '/quality/ambient_occlusion': 'occlusion', '/output/format': 'format', '/output/quality': 'quality', '/output/masks': 'channel', '/quality/preset': 'ground-truth',
    '/output/frames': 'frames', '/output/fps': 'fps', '/terrain/relief_m': 'relief', '/terrain/scale_m': 'relief-scale',
    '/ground/floor': 'floor', '/ground/undergrowth/density': 'undergrowth', '/light/sky': 'sky', '/light/visibility_km': 'visibility',
  };

  function markField(field) {
    for (const el of document.querySelectorAll('#controls .refused')) el.classList.remove('refused');
    let id = FIELD_CONTROLS[field || ''];
    const m = /^\/forest\/species\/(\d+)/.exec(field || '');
    if (m) id = 'w-' + (['oak', 'birch', 'spruce'].filter((n) => (num('w-' + n) ?? 1) > 0)[Number(m[1])] ?? 'oak');
    if (id && $(id)) $(id).classList.add('refused');
  }

  function showError(el, err) {
    el.replaceChildren();
    const code = document.createElement('span');
    code.className = 'code';
    code.textContent = err.code || 'error';
    const msg = document.createElement('span');
    msg.className = 'message';
    msg.textContent = err.message || '';
    el.append(code, ' ', msg);
    if (err.field) {
      const field = document.createElement('span');
      field.className = 'field';
      field.textContent = 'field ' + err.field;
      el.append(' ', field);
    }
    if (err.hint) {
      const hint = document.createElement('div');
      hint.className = 'hint';
      hint.textContent = err.hint;
      el.append(hint);
    }
    el.dataset.field = err.field || '';
    el.hidden = false;
    if (el.id === 'error') markField(err.field);
  }

  function clearError(el) {
    el.hidden = true;
    el.replaceChildren();
    el.dataset.field = '';
    if (el.id === 'error') markField(null);
  }

  // The service's error body, or a stand-in when the answer is not one.
  async function readError(res) {
    const err = { code: 'http_' + res.status, message: res.statusText || 'HTTP ' + res.status, field: null };
    try {
      const j = await res.json();
      if (j && j.error) Object.assign(err, j.error);
    } catch {
      /* not JSON */
    }
    if (res.status === 401) err.hint = 'Paste the service\'s API token in the field at the top right.';
    if (res.status === 503 && res.headers.get('Retry-After')) err.hint = 'Retry after ' + res.headers.get('Retry-After') + ' s.';
    return err;
  }

  function parseServerTiming(header) {
    const out = [];
    for (const part of (header || '').split(',')) {
      const [name, ...params] = part.trim().split(';');
      if (!name) continue;
      let dur = NaN;
      for (const p of params) {
        const [k, v] = p.trim().split('=');
        if (k === 'dur') dur = Number(v);
      }
      out.push({ name, dur });
    }
    return out;
  }

  function showTiming(entries) {
    const box = $('timing');
    box.replaceChildren();
    const total = entries.reduce((a, e) => a + (Number.isFinite(e.dur) ? e.dur : 0), 0);
    for (const e of entries) {
      const row = document.createElement('div');
      row.className = 'timing-row';
      row.dataset.name = e.name;
      const label = document.createElement('span');
      label.className = 'name';
      label.textContent = e.name;
      const bar = document.createElement('span');
      bar.className = 'bar';
      const fill = document.createElement('span');
      fill.style.width = total > 0 && Number.isFinite(e.dur) ? (100 * e.dur) / total + '%' : '0';
      bar.append(fill);
      const value = document.createElement('span');
      value.className = 'dur';
      value.textContent = Number.isFinite(e.dur) ? e.dur.toFixed(2) + ' ms' : '–';
      row.append(label, bar, value);
      box.append(row);
    }
    if (entries.length) {
      const row = document.createElement('div');
      row.className = 'timing-row total';
      row.innerHTML = '<span class="name">total</span><span class="bar"></span>';
      const value = document.createElement('span');
      value.className = 'dur';
      value.textContent = total.toFixed(2) + ' ms';
      row.append(value);
      box.append(row);
    }
  }

  // The first view's mask of `channel` from a tar bundle, as a picture: class by a palette,
  // tree id and species by hashed colours, Z on a log scale, the normal as it is.
  async function channelPicture(tarBlob, channel) {
    const tar = new Uint8Array(await tarBlob.arrayBuffer());
    const text = (a, b) => String.fromCharCode(...tar.subarray(a, b)).replace(/\0.*$/, '');
    let png = null;
    for (let at = 0; at + 512 <= tar.length && tar[at] !== 0;) {
      const name = text(at, at + 100), size = parseInt(text(at + 124, at + 136), 8);
      if (name === '000000.' + channel + '.png') png = tar.subarray(at + 512, at + 512 + size);
      at += 512 + Math.ceil(size / 512) * 512;
    }
    if (!png) throw new Error('the bundle has no ' + channel + ' mask');
    if (channel === 'normal') return new Blob([png], { type: 'image/png' });
    // The masks are unfiltered grey PNGs (8 or 16 bits): inflate the IDAT chunks, read the samples.
    const view = new DataView(png.buffer, png.byteOffset, png.byteLength);
    const w = view.getUint32(16), h = view.getUint32(20), bits = png[24];
    const idat = [];
    for (let at = 8; at < png.length;) {
      const len = view.getUint32(at), type = String.fromCharCode(...png.subarray(at + 4, at + 8));
      if (type === 'IDAT') idat.push(png.subarray(at + 8, at + 8 + len));
      at += 12 + len;
    }
    const raw = new Uint8Array(await new Response(new Blob(idat).stream().pipeThrough(new DecompressionStream('deflate'))).arrayBuffer());
    const bytes = bits / 8, row = w * bytes + 1;
    const canvas = document.createElement('canvas');
    canvas.width = w;
    canvas.height = h;
    const ctx = canvas.getContext('2d');
    const out = ctx.createImageData(w, h);
    const palette = [[120, 170, 230], [96, 120, 64], [120, 72, 40], [230, 160, 60], [60, 190, 70], [200, 230, 90]];
    const hashed = (v) => (v === 0 ? [0, 0, 0] : [(v * 97) % 200 + 55, (v * 57) % 200 + 55, (v * 151) % 200 + 55]);
    for (let y = 0; y < h; ++y)
      for (let x = 0; x < w; ++x) {
        const at = y * row + 1 + x * bytes;
        const v = bytes === 2 ? (raw[at] << 8) | raw[at + 1] : raw[at];
        let c;
        if (channel === 'class') c = palette[v] ?? [255, 0, 255];
        else if (channel === 'Z') {
          const g = v === 65535 ? 0 : 255 - Math.min(255, Math.log2(1 + v / 100) * 32);
          c = [g, g, g];
        } else c = hashed(v);
        out.data.set([c[0], c[1], c[2], 255], (y * w + x) * 4);
      }
    ctx.putImageData(out, 0, 0);
    return await new Promise((resolve) => canvas.toBlob(resolve, 'image/png'));
  }

  async function render() {
    clearTimeout(timer);
    if (inflight) inflight.abort();  // a newer request replaces the stale one
    const controller = new AbortController();
    inflight = controller;
    const body = requestBody();
    let format = 'png';
    try {
      format = JSON.parse(body)?.output?.format ?? 'png';
    } catch {
      /* malformed: the service answers */
    }
    incr('requests');
    setStatus('rendering…', 'busy');
    const t0 = performance.now();
    let answered = false;
    try {
      const res = await fetch('/v1/render', {
        method: 'POST',
        headers: {
          'Content-Type': 'application/json',
          Accept: ({ gif: 'image/gif', jpeg: 'image/jpeg', webp: 'image/webp', tar: 'application/x-tar' }[format] ?? 'image/png') + ', application/json;q=0.1',
          ...authHeaders(),
        },
        body,
        signal: controller.signal,
      });
      answered = true;
      if (!res.ok) {
        const err = await readError(res);
        if (controller.signal.aborted) return;
        showError($('error'), err);
        $('frame').classList.add('stale');
        incr('errors');
        setStatus('refused: HTTP ' + res.status, 'error');
        return;
      }
      let blob = await res.blob();
      if (controller.signal.aborted) return;
      if (format === 'tar') blob = await channelPicture(blob, JSON.parse(body)?.output?.masks?.[0] ?? 'class');
      if (controller.signal.aborted) return;
      const url = URL.createObjectURL(blob);
      const img = $('frame');
      await new Promise((resolve) => {
        img.onload = resolve;
        img.onerror = resolve;
        img.src = url;
      });
      if (frameUrl) URL.revokeObjectURL(frameUrl);
      frameUrl = url;
      img.classList.remove('stale');
      img.dataset.type = blob.type;
      clearError($('error'));
      const ms = performance.now() - t0;
      $('fps-value').textContent = res.headers.get('X-Sylva-FPS') ?? '–';
      $('frame-ms').textContent = res.headers.get('X-Sylva-Frame-Ms') ?? '–';
      $('device').textContent = res.headers.get('X-Sylva-Device') ?? '–';
      const triangles = Number(res.headers.get('X-Sylva-Triangles'));
      $('triangles').textContent = res.headers.has('X-Sylva-Triangles') && Number.isFinite(triangles) ? triangles.toLocaleString('en') : '–';
      $('draw-calls').textContent = res.headers.get('X-Sylva-Draw-Calls') ?? '–';
      showTiming(parseServerTiming(res.headers.get('Server-Timing')));
      $('frame-info').textContent =
        `${img.naturalWidth}×${img.naturalHeight} ${blob.type}, ${(blob.size / 1024).toFixed(1)} KiB, ${ms.toFixed(0)} ms round trip`;
      incr('renders');
      setStatus('rendered in ' + ms.toFixed(0) + ' ms', 'done');
    } catch (e) {
      if (e.name === 'AbortError') return;
      showError($('error'), { code: answered ? 'page_error' : 'network', message: String(e.message || e), field: null });
      incr('errors');
      setStatus(answered ? 'the answer could not be shown' : 'no answer from the service', 'error');
    } finally {
      if (inflight === controller) inflight = null;
    }
  }

  function onControl() {
    syncControls();
    writeRequest();
    if ($('auto-render').checked) schedule();
  }

  // ---- benchmark ------------------------------------------------------------------------
  let benchController = null;

  async function runBenchmark() {
    const errBox = $('bench-error');
    clearError(errBox);
    let body = $('bench-request').value;
    try {
      body = JSON.stringify(JSON.parse(body));
    } catch {
      /* the service says what is wrong */
    }
    benchController = new AbortController();
    $('bench-run').disabled = true;
    $('bench-cancel').disabled = false;
    const s = $('bench-status');
    s.textContent = 'running… (rows run one after another; each waits its turn in the render queue)';
    s.dataset.state = 'busy';
    const t0 = performance.now();
    let answered = false;
    try {
      const res = await fetch('/v1/benchmark', {
        method: 'POST',
        headers: { 'Content-Type': 'application/json', Accept: 'application/json', ...authHeaders() },
        body,
        signal: benchController.signal,
      });
      answered = true;
      if (!res.ok) {
        showError(errBox, await readError(res));
        s.textContent = 'refused: HTTP ' + res.status;
        s.dataset.state = 'error';
        return;
      }
      const report = await res.json();
      drawBenchmark(report);
      s.textContent = `done in ${((performance.now() - t0) / 1000).toFixed(1)} s on ${report.device ?? 'the device'}`;
      s.dataset.state = 'done';
    } catch (e) {
      if (e.name === 'AbortError') {
        s.textContent = 'cancelled (the service finishes the run)';
        s.dataset.state = 'idle';
      } else {
        showError(errBox, { code: answered ? 'page_error' : 'network', message: String(e.message || e), field: null });
        s.textContent = answered ? 'the report could not be shown' : 'no answer from the service';
        s.dataset.state = 'error';
      }
    } finally {
      $('bench-run').disabled = false;
      $('bench-cancel').disabled = true;
      benchController = null;
    }
  }

  const SVG = 'http://www.w3.org/2000/svg';
  function svgEl(name, attrs, text) {
    const el = document.createElementNS(SVG, name);
    for (const [k, v] of Object.entries(attrs || {})) el.setAttribute(k, String(v));
    if (text !== undefined) el.textContent = text;
    return el;
  }

  function drawBenchmark(report) {
    const paper = report.paper && report.paper.counts ? report.paper : PAPER;
    const rows = (report.variants?.[0]?.rows ?? []).filter((r) => r.reached && r.fps > 0);
    const series = [
      {
        name: 'Sylva: ' + (report.device ?? 'this device'),
        cls: 'sylva',
        points: rows.map((r) => [r.trees, r.fps]),
      },
      { name: 'paper: GTX 980 Ti', cls: 'gtx980', points: paper.counts.map((c, i) => [c, paper.gtx_980_ti[i]]) },
      { name: 'paper: GTX 950M', cls: 'gtx950', points: paper.counts.map((c, i) => [c, paper.gtx_950m[i]]) },
    ];
    const all = series.flatMap((s) => s.points).filter(([x, y]) => x > 0 && y > 0);
    const xs = all.map((p) => p[0]);
    const ys = all.map((p) => p[1]);
    const x0 = Math.floor(Math.log10(Math.min(...xs, 1)));
    const x1 = Math.ceil(Math.log10(Math.max(...xs, 1000)));
    const y0 = Math.floor(Math.log10(Math.min(...ys)));
    const y1 = Math.max(y0 + 1, Math.ceil(Math.log10(Math.max(...ys))));

    const W = 760, H = 420, L = 64, R = 240, T = 24, B = 48;
    const px = (x) => L + ((Math.log10(x) - x0) / (x1 - x0)) * (W - L - R);
    const py = (y) => H - B - ((Math.log10(y) - y0) / (y1 - y0)) * (H - T - B);
    const svg = svgEl('svg', { viewBox: `0 0 ${W} ${H}`, width: W, height: H, role: 'img', 'aria-label': 'FPS against tree count, log-log' });
    svg.append(svgEl('rect', { x: L, y: T, width: W - L - R, height: H - T - B, class: 'plot' }));
    for (let e = x0; e <= x1; e++) {
      const x = px(10 ** e);
      svg.append(svgEl('line', { x1: x, y1: T, x2: x, y2: H - B, class: 'grid' }));
      svg.append(svgEl('text', { x, y: H - B + 16, 'text-anchor': 'middle', class: 'tick' }, String(10 ** e)));
    }
    for (let e = y0; e <= y1; e++) {
      const y = py(10 ** e);
      svg.append(svgEl('line', { x1: L, y1: y, x2: W - R, y2: y, class: 'grid' }));
      svg.append(svgEl('text', { x: L - 6, y: y + 4, 'text-anchor': 'end', class: 'tick' }, String(10 ** e)));
    }
    svg.append(svgEl('text', { x: (L + W - R) / 2, y: H - 10, 'text-anchor': 'middle', class: 'axis' }, 'trees'));
    svg.append(svgEl('text', { x: 16, y: (T + H - B) / 2, 'text-anchor': 'middle', class: 'axis',
      transform: `rotate(-90 16 ${(T + H - B) / 2})` }, 'frames per second'));
    series.forEach((s, i) => {
      const pts = s.points.filter(([x, y]) => x > 0 && y > 0).sort((a, b) => a[0] - b[0]);
      const g = svgEl('g', { class: 'series ' + s.cls, 'data-series': s.cls, 'data-points': pts.length });
      if (pts.length > 1) g.append(svgEl('polyline', { points: pts.map(([x, y]) => `${px(x)},${py(y)}`).join(' ') }));
      for (const [x, y] of pts) {
        const c = svgEl('circle', { cx: px(x), cy: py(y), r: 3.5 });
        c.append(svgEl('title', {}, `${s.name}: ${x} trees, ${y.toFixed(1)} FPS`));
        g.append(c);
      }
      svg.append(g);
      const ly = T + 14 + i * 20;
      const lg = svgEl('g', { class: 'series ' + s.cls });
      lg.append(svgEl('line', { x1: W - R + 12, y1: ly - 4, x2: W - R + 32, y2: ly - 4 }));
      lg.append(svgEl('circle', { cx: W - R + 22, cy: ly - 4, r: 3.5 }));
      lg.append(svgEl('text', { x: W - R + 38, y: ly, class: 'legend' }, s.name.length > 32 ? s.name.slice(0, 31) + '…' : s.name));
      svg.append(lg);
    });
    $('bench-chart').replaceChildren(svg);

    // The table: the measured rows beside the paper's numbers for the same counts.
    const table = $('bench-table');
    table.replaceChildren();
    const head = table.createTHead().insertRow();
    for (const h of ['trees', 'reached', 'FPS', 'frame ms (mean)', 'frame ms (p95)', 'device ms', 'draw calls', 'GTX 980 Ti', 'GTX 950M']) {
      const th = document.createElement('th');
      th.textContent = h;
      head.append(th);
    }
    const tbody = table.createTBody();
    for (const r of report.variants?.[0]?.rows ?? []) {
      const i = paper.counts.indexOf(r.trees);
      const fixed = (v, digits) => (typeof v === 'number' ? v.toFixed(digits) : '–');
      const cells = [r.trees, r.reached ? 'yes' : 'no', fixed(r.fps, 1), fixed(r.frame_ms?.mean, 2), fixed(r.frame_ms?.p95, 2),
        fixed(r.device_ms, 2), r.draw_calls ?? '–', i >= 0 ? paper.gtx_980_ti[i] : '–', i >= 0 ? paper.gtx_950m[i] : '–'];
      const tr = tbody.insertRow();
      for (const c of cells) tr.insertCell().textContent = String(c);
    }
  }

  // ---- tabs -----------------------------------------------------------------------------
  function showTab(name) {
    for (const t of ['render', 'bench']) {
      const on = t === name;
      $('tab-' + t).classList.toggle('active', on);
      $('tab-' + t).setAttribute('aria-selected', String(on));
      $('panel-' + t).hidden = !on;
    }
  }

  // ---- start ----------------------------------------------------------------------------
  function start() {
    $('token').value = localStorage.getItem(TOKEN_KEY) || '';
    $('token').addEventListener('input', () => {
      if (token()) localStorage.setItem(TOKEN_KEY, token());
      else localStorage.removeItem(TOKEN_KEY);
      writeCurl();
      if ($('auto-render').checked) schedule();
    });
    $('controls').addEventListener('input', (e) => {
      if (e.target.id !== 'auto-render') onControl();
    });
    $('controls').addEventListener('change', (e) => {
      if (e.target.tagName === 'SELECT') onControl();
    });
    $('render').addEventListener('click', render);
    $('request').addEventListener('input', () => {
      requestEdited = true;
      writeCurl();
      if ($('auto-render').checked) schedule();
    });
    $('reset-request').addEventListener('click', () => {
      writeRequest();
      schedule();
    });
    $('copy-curl').addEventListener('click', copyCurl);
    $('tab-render').addEventListener('click', () => showTab('render'));
    $('tab-bench').addEventListener('click', () => showTab('bench'));
    $('bench-run').addEventListener('click', runBenchmark);
    $('bench-cancel').addEventListener('click', () => benchController && benchController.abort());
    syncControls();
    writeRequest();
    render();
  }

  // Exposed for scripting the page (and for tests).
  window.sylvaPlayground = { buildScene, render, curlLine, isRequestEdited: () => requestEdited };

  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
  else start();
})();

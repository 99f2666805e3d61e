// Sylva playground. Its form is made from the scene schema (GET /openapi.json,
// components.schemas.Scene): a short curated section, the service's species (GET /v1/species)
// and every field of the schema under "All fields", so a new scene field appears here without
// page code. The form holds one scene; the page renders it with POST /v1/render on change and
// shows the frame (or, on asking, a ground-truth channel of its tar bundle), the Server-Timing phases and
// their total, the stand and the trees in view, downloads, and an A/B comparison; dragging the
// picture orbits the camera, the wheel dollies it. A second tab runs POST /v1/benchmark.
'use strict';

(() => {
  const $ = (id) => document.getElementById(id);
  const TOKEN_KEY = 'sylva.token';
  const DEBOUNCE_MS = 300;
  const WHEEL_SETTLE_MS = 250;
  const MASKS = ['id', 'class', 'species', 'normal', 'Z'];

  // The first picture: a stand of the default species mix at 450 stems a hectare (0.44 ha),
  // seen from its south-west edge at a walker's height looking in and up.
  const FIRST_SCENE = {
    seed: 7,
    forest: { trees: 200, density: 450 },
    camera: { position: [-26, 3, -44], target: [0, 11, 0], fov_deg: 60 },
    image: { width: 800, height: 450 },
  };
  // The curated section: the fields most scenes change, in this order (every field is also
  // under "All fields"; both are made from the schema).
  const CURATED = ['/seed', '/forest/trees', '/forest/density', '/forest/season', '/forest/clustering', '/forest/suppressed',
    '/time', '/wind/strength', '/camera/projection', '/camera/fov_deg', '/image/width', '/image/height', '/image/msaa',
    '/quality/foliage', '/light/sky', '/terrain/relief_m', '/output/format', '/output/frames'];
  // output.format's media types (Accept); a format not named here is asked for as */*.
  const MEDIA = { png: 'image/png', jpeg: 'image/jpeg', webp: 'image/webp', exr: 'image/x-exr', gif: 'image/gif',
    tar: 'application/x-tar', las: 'application/vnd.las', ply: 'application/x-ply', glb: 'model/gltf-binary' };
  const EXTENSION = { 'image/png': 'png', 'image/jpeg': 'jpg', 'image/webp': 'webp', 'image/x-exr': 'exr', 'image/gif': 'gif',
    'application/x-tar': 'tar', 'application/vnd.las': 'las', 'application/x-ply': 'ply', 'model/gltf-binary': 'glb',
    'application/json': 'json' };
  // The source paper's FPS table (used when a report carries no `paper` object).
  const PAPER = {
    counts: [1, 10, 50, 100, 250, 500, 1000],
    gtx_980_ti: [1880, 1050, 280, 160, 57, 35, 17],
    gtx_950m: [320, 230, 90, 40, 26, 12, 6],
  };

  // ---- small helpers ------------------------------------------------------------------
  const clone = (v) => (v === undefined ? undefined : JSON.parse(JSON.stringify(v)));
  const round = (x, digits) => Math.round(x * 10 ** digits) / 10 ** digits;
  const incr = (name) => {
    document.body.dataset[name] = String(Number(document.body.dataset[name] || 0) + 1);
  };
  const token = () => $('token').value.trim();
  const authHeaders = () => (token() ? { Authorization: 'Bearer ' + token() } : {});
  function el(tag, attrs, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (v === undefined || v === null || v === false) continue;
      if (k === 'class') e.className = v;
      else if (k === 'text') e.textContent = v;
      else if (k.startsWith('data-')) e.dataset[k.slice(5).replace(/-([a-z])/g, (_, c) => c.toUpperCase())] = v;
      else e.setAttribute(k, v === true ? '' : String(v));
    }
    for (const c of children) if (c !== undefined && c !== null) e.append(c);
    return e;
  }

  // ---- JSON pointers over the scene -----------------------------------------------------
  const split = (ptr) => (ptr === '' ? [] : ptr.slice(1).split('/'));
  function getAt(obj, ptr) {
    let o = obj;
    for (const k of split(ptr)) {
      if (o === null || typeof o !== 'object') return undefined;
      o = o[k];
    }
    return o;
  }
  function setAt(obj, ptr, value) {
    const keys = split(ptr);
    let o = obj;
    keys.forEach((k, i) => {
      if (i === keys.length - 1) {
        o[k] = value;
        return;
      }
      if (o[k] === null || typeof o[k] !== 'object') o[k] = /^\d+$/.test(keys[i + 1]) ? [] : {};
      o = o[k];
    });
  }
  // Removes the field; objects it leaves empty go too (array items stay: they are counted).
  function deleteAt(obj, ptr) {
    const keys = split(ptr);
    const chain = [obj];
    let o = obj;
    for (const k of keys.slice(0, -1)) {
      o = o?.[k];
      if (o === null || typeof o !== 'object') return;
      chain.push(o);
    }
    const last = keys[keys.length - 1];
    if (Array.isArray(o)) o.splice(Number(last), 1);
    else delete o[last];
    for (let i = chain.length - 1; i > 0; --i) {
      const c = chain[i];
      if (Array.isArray(c) || Array.isArray(chain[i - 1]) || Object.keys(c).length) break;
      delete chain[i - 1][keys[i - 1]];
    }
  }
  // Every leaf of a value as pointer → JSON text (for the A/B difference).
  function leaves(v, ptr = '', out = new Map()) {
    if (v !== null && typeof v === 'object' && !(Array.isArray(v) && v.every((x) => typeof x !== 'object'))) {
      for (const [k, x] of Object.entries(v)) leaves(x, ptr + '/' + k, out);
    } else out.set(ptr, JSON.stringify(v));
    return out;
  }

  // ---- the schema -----------------------------------------------------------------------
  let openapi = null;  // the OpenAPI document; the scene schema is its components.schemas.Scene
  let sceneSchema = null;
  let catalogue = null;  // GET /v1/species: [{name, common_name, latin, reference, default_height_m, ...}]

  // A schema node with its $ref followed (within the OpenAPI document); its own keywords win.
  function resolve(node) {
    let n = node || {};
    const seen = new Set();
    while (n.$ref && !seen.has(n.$ref)) {
      seen.add(n.$ref);
      const target = n.$ref.replace(/^#\//, '').split('/').reduce((o, k) => o?.[k.replace(/~1/g, '/').replace(/~0/g, '~')], openapi);
      const { $ref, ...own } = n;  // eslint-disable-line no-unused-vars
      n = { ...(target || {}), ...own };
    }
    return n;
  }
  function kindOf(s) {
    if (s.type === 'object' || s.properties) return 'object';
    if (s.type === 'array') {
      const items = resolve(s.items);
      if ((items.type === 'number' || items.type === 'integer') && s.minItems === s.maxItems && s.maxItems <= 4) return 'tuple';
      if (items.type === 'string' && items.enum) return 'enumset';
      return 'list';
    }
    if (s.enum) return 'enum';
    if (s.type === 'boolean') return 'boolean';
    if (s.type === 'number' || s.type === 'integer') return 'number';
    if (s.type === 'string') return (s.maxLength ?? 0) > 256 ? 'text' : 'string';
    return 'json';
  }
  // The schema of the field at a pointer (array indices allowed).
  function schemaAt(ptr) {
    let s = resolve(sceneSchema);
    for (const k of split(ptr)) s = resolve(s.type === 'array' ? s.items : (s.properties || {})[k]);
    return s;
  }
  const templateOf = (ptr) => ptr.replace(/\/\d+(?=\/|$)/g, '/[]');
  // Every field of the schema as a template pointer (array items as []): what the form must reach.
  function schemaTemplates() {
    const out = [];
    const walk = (s, t) => {
      s = resolve(s);
      if (t) out.push(t);
      const kind = kindOf(s);
      if (kind === 'object') for (const [k, p] of Object.entries(s.properties || {})) walk(p, t + '/' + k);
      else if (kind === 'list') {
        const items = resolve(s.items);
        if (kindOf(items) === 'object') for (const [k, p] of Object.entries(items.properties || {})) walk(p, t + '/[]/' + k);
      }
    };
    walk(sceneSchema, '');
    return out;
  }
  const fmtDefault = (d) => (d === undefined ? '' : typeof d === 'object' ? JSON.stringify(d) : String(d));
  const UNITS = [[/_deg$/, '°'], [/_m$/, 'm'], [/_km$/, 'km'], [/_mps$/, 'm/s'], [/_hz$/, 'Hz'], [/_px$/, 'px'], [/_mrad$/, 'mrad'],
    [/_mb$/, 'MiB'], [/_m2$/, 'm²']];

  // ---- the scene and the form -----------------------------------------------------------
  let scene = clone(FIRST_SCENE);
  let requestInvalid = false;  // the request box holds text that is not a JSON object

  function fieldTitle(ptr, s) {
    const parts = [ptr.slice(1).replace(/\//g, '.')];
    if (s.description) parts.push(s.description);
    const range = [s.minimum !== undefined ? 'min ' + s.minimum : '', s.maximum !== undefined ? 'max ' + s.maximum : ''].filter(Boolean);
    if (range.length) parts.push(range.join(', '));
    if (s.default !== undefined) parts.push('default ' + fmtDefault(s.default));
    return parts.join('\n');
  }
  function fieldLabel(key, s) {
    const unit = UNITS.find(([re]) => re.test(key));
    return el('span', { class: 'name' }, key, unit ? el('span', { class: 'unit', text: ' ' + unit[1] }) : null);
  }
  // A number input with the schema's range and step (integers step by 1).
  const numberInput = (s, attrs) =>
    el('input', { type: 'number', min: s.minimum, max: s.maximum, step: s.type === 'integer' ? 1 : 'any', ...attrs });

  // One field's control: the element that carries data-pointer (its JSON pointer in the
  // scene), data-schema (its template) and data-kind.
  function control(ptr, s, kind) {
    const common = { 'data-pointer': ptr, 'data-schema': templateOf(ptr), 'data-kind': kind, title: fieldTitle(ptr, s) };
    if (kind === 'number') return numberInput(s, { ...common, placeholder: fmtDefault(s.default) });
    if (kind === 'enum' || kind === 'boolean' || (kind === 'string' && templateOf(ptr) === '/forest/species/[]/name' && catalogue)) {
      const sel = el('select', common);
      sel.append(el('option', { value: '', text: s.default !== undefined ? `default (${fmtDefault(s.default)})` : '—' }));
      const values = kind === 'boolean' ? [true, false] : kind === 'enum' ? s.enum : catalogue.map((c) => c.name);
      for (const v of values) {
        const named = kind === 'string' ? catalogue.find((c) => c.name === v) : null;
        sel.append(el('option', { value: String(v), text: named ? `${v} — ${named.common_name}` : String(v) }));
      }
      return sel;
    }
    if (kind === 'tuple') {
      const items = resolve(s.items);
      const span = el('span', { class: 'tuple', ...common });
      for (let i = 0; i < s.maxItems; ++i)
        span.append(numberInput(items, { 'aria-label': ptr + '/' + i, 'data-index': i,
          placeholder: Array.isArray(s.default) ? String(s.default[i]) : '' }));
      return span;
    }
    if (kind === 'enumset') {
      const span = el('span', { class: 'enumset', ...common });
      for (const v of resolve(s.items).enum) span.append(el('label', {}, el('input', { type: 'checkbox', value: v }), v));
      return span;
    }
    if (kind === 'text' || kind === 'json') return el('textarea', { ...common, rows: 3, placeholder: fmtDefault(s.default) });
    return el('input', { ...common, type: 'text', placeholder: fmtDefault(s.default) });
  }

  // A field of the form: a row for a value, a group for an object, a list for an array.
  function field(ptr, key, s) {
    s = resolve(s);
    const kind = kindOf(s);
    if (kind === 'object') {
      const group = el('details', { class: 'group', 'data-pointer': ptr, 'data-schema': templateOf(ptr), 'data-kind': 'object',
        title: fieldTitle(ptr, s) });
      group.append(el('summary', {}, key, s.description ? el('span', { class: 'hint', text: ' ' + firstSentence(s.description) }) : null));
      for (const [k, p] of Object.entries(s.properties || {})) group.append(field(ptr + '/' + k, k, p));
      return group;
    }
    if (kind === 'list') return list(ptr, key, s);
    const row = el('label', { class: 'field' + (kind === 'text' || kind === 'json' ? ' text' : '') });
    row.append(fieldLabel(key, s), control(ptr, s, kind));
    row.title = fieldTitle(ptr, s);
    return row;
  }
  const firstSentence = (text) => {
    const m = /^(.{0,90}?[.:;])(\s|$)/.exec(text);
    return m ? m[1] : text.length > 90 ? text.slice(0, 88) + '…' : text;
  };

  // An array of objects or of tuples: its items (each a sub-form), add and remove.
  function list(ptr, key, s) {
    const items = resolve(s.items);
    const value = getAt(scene, ptr);
    const box = el('div', { class: 'list', 'data-pointer': ptr, 'data-schema': templateOf(ptr), 'data-kind': 'list',
      'data-count': Array.isArray(value) ? value.length : 0, title: fieldTitle(ptr, s) });
    const head = el('div', { class: 'list-head' }, el('span', { class: 'name', text: key }));
    if (!Array.isArray(value)) {
      head.append(el('span', { class: 'hint', text: Array.isArray(s.default) && s.default.length ? `default: ${summarise(s.default)}` : 'none' }));
      if (Array.isArray(s.default) && s.default.length)
        head.append(el('button', { type: 'button', class: 'small', 'data-action': 'from-default', 'data-list': ptr, text: 'start from the default' }));
    }
    if (!Array.isArray(value) || value.length < (s.maxItems ?? Infinity))
      head.append(el('button', { type: 'button', class: 'small', 'data-action': 'add', 'data-list': ptr, text: 'add' }));
    box.append(head);
    (Array.isArray(value) ? value : []).forEach((_, i) => {
      const itemPtr = ptr + '/' + i;
      const item = el('div', { class: 'item' },
        el('div', { class: 'item-head' }, `${key} #${i + 1}`,
          el('button', { type: 'button', class: 'small', 'data-action': 'remove', 'data-list': ptr, 'data-index': i, text: 'remove' })));
      if (kindOf(items) === 'object') for (const [k, p] of Object.entries(items.properties || {})) item.append(field(itemPtr + '/' + k, k, p));
      else item.append(field(itemPtr, `#${i + 1}`, items));
      box.append(item);
    });
    return box;
  }
  const summarise = (v) => v.map((x) => (x && typeof x === 'object' && x.name ? x.name : JSON.stringify(x))).join(', ');

  // A new item for a list: its required fields filled (a species not yet listed for a name).
  function newItem(ptr) {
    const items = resolve(schemaAt(ptr).items);
    const kind = kindOf(items);
    if (kind === 'tuple') return Array.isArray(items.default) ? clone(items.default) : Array(items.maxItems).fill(0);
    if (kind !== 'object') return clone(items.default) ?? null;
    const item = {};
    for (const k of items.required || []) {
      const p = resolve(items.properties[k]);
      if (p.default !== undefined) item[k] = clone(p.default);
      else if (templateOf(ptr) + '/[]/' + k === '/forest/species/[]/name' && catalogue) {
        const listed = new Set((getAt(scene, ptr) || []).map((x) => x.name));
        item[k] = (catalogue.find((c) => !listed.has(c.name)) || catalogue[0]).name;
      }
    }
    return item;
  }

  function listAction(button) {
    const ptr = button.dataset.list;
    const s = schemaAt(ptr);
    const action = button.dataset.action;
    let value = getAt(scene, ptr);
    if (action === 'from-default') value = clone(s.default);
    else if (action === 'add') {
      value = Array.isArray(value) ? value : [];
      value.push(newItem(ptr));
    } else if (action === 'remove') {
      value.splice(Number(button.dataset.index), 1);
    }
    if (Array.isArray(value) && value.length) setAt(scene, ptr, value);
    else deleteAt(scene, ptr);
    sceneChanged({ rebuild: true });
  }

  // The value a control holds (undefined: unset, the schema's default applies).
  function readControl(c) {
    const s = schemaAt(c.dataset.pointer);
    const kind = c.dataset.kind;
    const numeric = (text, t) => {
      if (text.trim() === '') return undefined;
      const n = Number(text);
      return Number.isFinite(n) ? (t === 'integer' ? Math.round(n) : n) : text;
    };
    if (kind === 'number') return numeric(c.value, s.type);
    if (kind === 'boolean') return c.value === '' ? undefined : c.value === 'true';
    if (kind === 'enum') return c.value === '' ? undefined : s.type === 'integer' || s.type === 'number' ? Number(c.value) : c.value;
    if (kind === 'tuple') {
      const items = resolve(s.items);
      const values = [...c.querySelectorAll('input')].map((i) => numeric(i.value, items.type));
      if (values.every((v) => v === undefined)) return undefined;
      return values.map((v, i) => (v !== undefined ? v : Array.isArray(s.default) ? s.default[i] : null));
    }
    if (kind === 'enumset') {
      const on = [...c.querySelectorAll('input:checked')].map((i) => i.value);
      return on.length ? on : undefined;
    }
    if (kind === 'json') {
      if (c.value.trim() === '') return undefined;
      try {
        return JSON.parse(c.value);
      } catch {
        return c.value;
      }
    }
    return c.value === '' ? undefined : c.value;
  }

  function writeControl(c, v) {
    const kind = c.dataset.kind;
    if (kind === 'tuple') c.querySelectorAll('input').forEach((i, k) => (i.value = Array.isArray(v) && v[k] !== null && v[k] !== undefined ? String(v[k]) : ''));
    else if (kind === 'enumset') c.querySelectorAll('input').forEach((i) => (i.checked = Array.isArray(v) && v.includes(i.value)));
    else if (kind === 'json') c.value = v === undefined ? '' : typeof v === 'string' ? v : JSON.stringify(v);
    else if (kind === 'object' || kind === 'list') return;
    else c.value = v === undefined || v === null ? '' : String(v);
  }

  // The form's values from the scene; lists whose length changed are rebuilt.
  function syncForm() {
    const lists = [...document.querySelectorAll('#controls [data-kind="list"]')];
    if (lists.some((l) => Number(l.dataset.count) !== (getAt(scene, l.dataset.pointer)?.length ?? 0))) return buildForm();
    const active = document.activeElement;
    for (const c of document.querySelectorAll('#controls [data-pointer]')) {
      const v = getAt(scene, c.dataset.pointer);
      c.closest('.field, details.group, .list')?.classList.toggle('set', v !== undefined);
      if (c === active || c.contains(active)) continue;
      writeControl(c, v);
    }
    syncSpecies();
  }

  function buildForm() {
    if (!sceneSchema) return;
    const open = new Set([...document.querySelectorAll('#controls details.group[open]')].map((d) => d.dataset.pointer));
    const all = $('schema-fields');
    all.replaceChildren();
    const root = resolve(sceneSchema);
    for (const [k, p] of Object.entries(root.properties || {})) all.append(field('/' + k, k, p));
    const curated = $('curated-fields');
    curated.replaceChildren();
    for (const ptr of CURATED) {
      const s = schemaAt(ptr);
      if (!s.type && !s.enum) continue;  // a field the schema no longer has
      const row = field(ptr, ptr.slice(1).replace(/\//g, '.'), s);
      row.querySelectorAll('[data-pointer]').forEach((c) => (c.dataset.curated = '1'));
      curated.append(row);
    }
    for (const d of document.querySelectorAll('#controls details.group')) if (open.has(d.dataset.pointer)) d.open = true;
    syncForm();
  }

  // ---- the species (GET /v1/species) ------------------------------------------------------
  async function loadSpecies() {
    try {
      const res = await fetch('/v1/species', { headers: authHeaders() });
      if (!res.ok) throw new Error(res.status === 401 ? 'the species list needs the API token (top right)' : 'HTTP ' + res.status);
      catalogue = (await res.json()).species;
    } catch (e) {
      catalogue = null;
      $('species-table').replaceChildren(el('tr', {}, el('td', { class: 'hint', text: String(e.message || e) })));
    }
  }
  const defaultMix = () => (schemaAt('/forest/species').default || []).map((x) => x.name);

  function buildSpecies() {
    const table = $('species-table');
    if (!catalogue) return;
    table.replaceChildren(el('tr', {}, el('th', {}), el('th', { text: 'species' }), el('th', { text: 'Latin' }),
      el('th', { text: 'height m', title: 'the heights a scene draws by default (the reference range: title)' }),
      el('th', { text: 'weight' })));
    for (const c of catalogue) {
      const title = `${c.common_name} (${c.latin}), ${c.crown} crown${c.deciduous ? ', deciduous' : ', evergreen'}: ${c.description}\n` +
        `reference height ${c.reference.height_m.join('–')} m, crown width ${c.reference.crown_width_m.join('–')} m; ` +
        `by default ${c.default_height_m.map((h) => h.toFixed(0)).join('–')} m (${(c.default_age_years || []).join('–')} years)`;
      table.append(el('tr', { title, 'data-species': c.name },
        el('td', {}, el('input', { type: 'checkbox', 'data-species': c.name, 'aria-label': c.name })),
        el('td', { text: c.common_name }), el('td', { class: 'latin', text: c.latin }),
        el('td', { class: 'height', text: c.reference.height_m.join('–') }),
        el('td', {}, el('input', { type: 'number', min: 0.001, max: 1000, step: 'any', placeholder: '1', 'data-weight': c.name,
          'aria-label': c.name + ' weight' }))));
    }
    syncSpecies();
  }

  function syncSpecies() {
    if (!catalogue) return;
    const listed = getAt(scene, '/forest/species');
    const names = Array.isArray(listed) ? listed.map((x) => x?.name) : defaultMix();
    $('species-box').classList.toggle('set', Array.isArray(listed));
    for (const box of document.querySelectorAll('#species-table input[data-species]')) box.checked = names.includes(box.dataset.species);
    const active = document.activeElement;
    for (const w of document.querySelectorAll('#species-table input[data-weight]')) {
      if (w === active) continue;
      const item = Array.isArray(listed) ? listed.find((x) => x?.name === w.dataset.weight) : undefined;
      w.value = item?.weight !== undefined ? String(item.weight) : '';
    }
  }

  // A tick or a weight: forest.species rewritten, the other fields of each item kept.
  function speciesChanged(target) {
    const listed = getAt(scene, '/forest/species');
    let items = Array.isArray(listed) ? clone(listed) : defaultMix().map((name) => ({ name }));
    const name = target.dataset.species || target.dataset.weight;
    let item = items.find((x) => x?.name === name);
    if (target.dataset.species) {
      if (target.checked && !item) items.push((item = { name }));
      if (!target.checked) items = items.filter((x) => x?.name !== name);
    } else {
      if (!item) items.push((item = { name }));
      const w = target.value.trim() === '' ? undefined : Number(target.value);
      if (w === undefined) delete item.weight;
      else item.weight = w;
    }
    const plainDefault = items.length === defaultMix().length && items.every((x, i) => Object.keys(x).length === 1 && x.name === defaultMix()[i]);
    if (!items.length || plainDefault) deleteAt(scene, '/forest/species');
    else setAt(scene, '/forest/species', items);
    sceneChanged();  // the form's species list is rebuilt when its length changed
  }

  // ---- the request --------------------------------------------------------------------------
  // What the page sends for the scene: with "ground truth" on (ticked by asking for a channel,
  // the boxes or the trees in view), and where the bundle can hold the scene (one picture, one
  // sample a pixel, output.format png or unset, no LiDAR), the tar bundle with every mask, so
  // each channel, the boxes and the metadata can be shown; else the scene as written. The
  // bundle's aux targets and five masks cost the frame about 2.5 times a plain picture's.
  function outgoing(withTruth = $('with-truth').checked) {
    const s = clone(scene);
    const out = s.output || {};
    const views = (Array.isArray(s.cameras) ? s.cameras.length : 1) * (out.frames ?? 1);
    const why = [];
    if (out.format !== undefined && out.format !== 'png') why.push(`output.format is ${out.format}`);
    if (views !== 1) why.push('more than one picture');
    if ((s.image?.msaa ?? 1) !== 1) why.push('image.msaa is not 1');
    if (s.lidar) why.push('the scene is a LiDAR scan');
    const truth = withTruth && !why.length;
    if (truth) s.output = { ...out, format: 'tar', masks: MASKS };
    return { scene: s, truth, why };
  }

  function writeRequest() {
    $('request').value = JSON.stringify(scene, null, 2);
    requestInvalid = false;
    writeNote();
    writeCurl();
  }
  function writeNote() {
    const o = outgoing();
    $('request-note').textContent = requestInvalid
      ? 'Not a JSON object: it is sent as typed, and the service says what is wrong.'
      : o.truth
        ? `Sent as the tar bundle ("output": {"format": "tar", "masks": [${MASKS.join(', ')}]}) for the ground truth; the curl line and the job file carry the scene as written.`
        : $('with-truth').checked ? `Sent as written: no ground truth for this scene (${o.why.join('; ')}).` : 'Sent as written.';
  }
  function requestBody() {
    if (requestInvalid) return $('request').value;
    return JSON.stringify(outgoing().scene);
  }
  const shellQuote = (s) => "'" + s.replace(/'/g, "'\\''") + "'";
  function curlLine() {
    const format = requestInvalid ? undefined : scene.output?.format;
    const parts = ['curl -s -X POST', "-H 'Content-Type: application/json'"];
    if (token()) parts.push('-H ' + shellQuote('Authorization: Bearer ' + token()));
    parts.push('-d ' + shellQuote(requestInvalid ? $('request').value : JSON.stringify(scene)));
    const animated = (scene.output?.frames ?? 1) > 1 || (scene.cameras?.length ?? 1) > 1;
    const ext = EXTENSION[MEDIA[format ?? (animated ? 'gif' : 'png')]] ?? 'out';
    parts.push(shellQuote(location.origin + '/v1/render'), '-o forest.' + ext);
    return parts.join(' ');
  }
  const writeCurl = () => ($('curl').textContent = curlLine());
  async function copyCurl() {
    const line = curlLine();
    $('curl').textContent = line;
    try {
      await navigator.clipboard.writeText(line);
      $('copy-status').textContent = 'copied';
    } catch {
      const range = document.createRange();
      range.selectNodeContents($('curl'));
      const sel = getSelection();
      sel.removeAllRanges();
      sel.addRange(range);
      $('copy-status').textContent = document.execCommand('copy') ? 'copied' : 'selected: press Ctrl+C';
    }
  }

  // The scene changed (a control, a gesture, a list): the form, the request, a new picture.
  function sceneChanged({ rebuild = false, fromRequest = false } = {}) {
    if (rebuild) buildForm();
    else syncForm();
    if (!fromRequest) writeRequest();
    else {
      writeNote();
      writeCurl();
    }
    updateDiff();
    if ($('auto-render').checked) schedule();
  }

  // ---- rendering ------------------------------------------------------------------------
  let timer = 0;
  let inflight = null;  // AbortController of the render in flight
  let current = null;  // the shown answer: {type, blob, members, picture, metadata, headers, truth}
  let urls = [];  // object URLs of the shown answer (revoked when the next replaces it)
  let view = 'colour';
  let pendingView = null;  // the view asked for while the answer that holds it is on its way
  let pictureA = null;  // {url, scene, total, info}
  let lastServerTiming = '';  // the shown answer's Server-Timing header

  function schedule() {
    clearTimeout(timer);
    timer = setTimeout(render, DEBOUNCE_MS);
  }
  function setStatus(text, state) {
    const s = $('status');
    s.textContent = text;
    s.dataset.state = state;
  }

  function markField(field) {
    for (const c of document.querySelectorAll('#controls .refused')) c.classList.remove('refused');
    if (!field) return;
    // The deepest control at the field or above it, curated and under "All fields" alike.
    let best = 0;
    const found = [];
    for (const c of document.querySelectorAll('#controls [data-pointer]')) {
      const p = c.dataset.pointer;
      if (field === p || field.startsWith(p + '/')) {
        if (p.length > best) found.length = 0;
        if (p.length >= best) {
          best = p.length;
          found.push(c);
        }
      }
    }
    if (/^\/forest\/species/.test(field)) found.push($('species-table'));
    for (const c of found) {
      c.classList.add('refused');
      for (let d = c.closest('details'); d; d = d.parentElement?.closest('details')) d.open = true;
    }
  }

  function showError(box, err) {
    box.replaceChildren(el('span', { class: 'code', text: err.code || 'error' }), ' ', el('span', { class: 'message', text: err.message || '' }));
    if (err.field) box.append(' ', el('span', { class: 'field', text: 'field ' + err.field }));
    if (err.hint) box.append(el('div', { class: 'hint', text: err.hint }));
    box.dataset.field = err.field || '';
    box.hidden = false;
    if (box.id === 'error') markField(err.field);
  }
  function clearError(box) {
    box.hidden = true;
    box.replaceChildren();
    box.dataset.field = '';
    if (box.id === 'error') markField(null);
  }
  async function readError(res) {
    const err = { code: 'http_' + res.status, message: res.statusText || 'HTTP ' + res.status, field: null };
    try {
      const j = await res.json();
      if (j && j.error) Object.assign(err, j.error);
    } catch {
      /* not JSON */
    }
    if (res.status === 401) err.hint = "Paste the service's API token in the field at the top right.";
    if (res.status === 503 && res.headers.get('Retry-After')) err.hint = 'Retry after ' + res.headers.get('Retry-After') + ' s.';
    return err;
  }

  function parseServerTiming(header) {
    const out = [];
    for (const part of (header || '').split(',')) {
      const [name, ...params] = part.trim().split(';');
      if (!name) continue;
      const e = { name, dur: NaN, desc: '' };
      for (const p of params) {
        const at = p.indexOf('=');
        const k = p.slice(0, at).trim(), v = p.slice(at + 1).trim();
        if (k === 'dur') e.dur = Number(v);
        if (k === 'desc') e.desc = v.replace(/^"|"$/g, '');
      }
      out.push(e);
    }
    return out;
  }

  // The phases of Server-Timing and its total: the page's one timing of the picture.
  function showTiming(entries) {
    const box = $('timing');
    box.replaceChildren();
    const total = entries.find((e) => e.name === 'total');
    const scale = total?.dur || entries.reduce((a, e) => a + (Number.isFinite(e.dur) ? e.dur : 0), 0);
    for (const e of entries) {
      const row = el('div', { class: 'timing-row' + (e.name === 'total' ? ' total' : ''), 'data-name': e.name, title: e.desc || null });
      const bar = el('span', { class: 'bar' });
      if (e.name !== 'total') bar.append(el('span', { style: `width:${scale > 0 && Number.isFinite(e.dur) ? (100 * e.dur) / scale : 0}%` }));
      row.append(el('span', { class: 'name', text: e.name + (e.desc ? ` (${e.desc})` : '') }), bar,
        el('span', { class: 'dur', text: Number.isFinite(e.dur) ? e.dur.toFixed(1) + ' ms' : '–' }));
      box.append(row);
    }
    $('timing-total').textContent = total && Number.isFinite(total.dur) ? `${total.dur.toFixed(0)} ms on the server` : '';
    $('timing-total').dataset.ms = total ? String(total.dur) : '';
  }

  // A tar's members by name.
  function untar(bytes) {
    const members = {};
    const text = (a, b) => new TextDecoder().decode(bytes.subarray(a, b)).replace(/\0.*$/s, '');
    for (let at = 0; at + 512 <= bytes.length && bytes[at] !== 0;) {
      const prefix = text(at + 345, at + 500);
      const name = (prefix ? prefix + '/' : '') + text(at, at + 100);
      const size = parseInt(text(at + 124, at + 136).trim(), 8) || 0;
      members[name] = bytes.subarray(at + 512, at + 512 + size);
      at += 512 + Math.ceil(size / 512) * 512;
    }
    return members;
  }

  // A mask of the bundle as a picture: class by a palette, tree id and species by hashed
  // colours, Z on a log scale, the normal as it is.
  const PALETTE = [[120, 170, 230], [96, 120, 64], [120, 72, 40], [230, 160, 60], [60, 190, 70], [200, 230, 90]];
  const hashed = (v) => (v === 0 ? [0, 0, 0] : [((v * 97) % 200) + 55, ((v * 57) % 200) + 55, ((v * 151) % 200) + 55]);
  async function maskPicture(png, channel) {
    if (channel === 'normal') return new Blob([png], { type: 'image/png' });
    // The masks are unfiltered grey PNGs (8 or 16 bits): inflate the IDAT chunks, read the samples.
    const dv = new DataView(png.buffer, png.byteOffset, png.byteLength);
    const w = dv.getUint32(16), h = dv.getUint32(20), bits = png[24];
    const idat = [];
    for (let at = 8; at < png.length;) {
      const len = dv.getUint32(at), type = String.fromCharCode(...png.subarray(at + 4, at + 8));
      if (type === 'IDAT') idat.push(png.subarray(at + 8, at + 8 + len));
      at += 12 + len;
    }
    const raw = new Uint8Array(await new Response(new Blob(idat).stream().pipeThrough(new DecompressionStream('deflate'))).arrayBuffer());
    const bytes = bits / 8, row = w * bytes + 1;
    const canvas = el('canvas', { width: w, height: h });
    const ctx = canvas.getContext('2d');
    const out = ctx.createImageData(w, h);
    for (let y = 0; y < h; ++y)
      for (let x = 0; x < w; ++x) {
        const at = y * row + 1 + x * bytes;
        const v = bytes === 2 ? (raw[at] << 8) | raw[at + 1] : raw[at];
        let c;
        if (channel === 'class') c = PALETTE[v] ?? [255, 0, 255];
        else if (channel === 'Z') {
          const g = v === 65535 ? 0 : 255 - Math.min(255, Math.log2(1 + v / 100) * 32);
          c = [g, g, g];
        } else c = hashed(v);
        out.data.set([c[0], c[1], c[2], 255], (y * w + x) * 4);
      }
    ctx.putImageData(out, 0, 0);
    return await new Promise((resolve) => canvas.toBlob(resolve, 'image/png'));
  }

  function objectUrl(blob) {
    const u = URL.createObjectURL(blob);
    urls.push(u);
    return u;
  }

  async function render() {
    clearTimeout(timer);
    if (inflight) inflight.abort();  // a newer request replaces the stale one
    const controller = new AbortController();
    inflight = controller;
    const body = requestBody();
    const sent = clone(scene);
    const o = requestInvalid ? { truth: false, scene: null } : outgoing();
    const format = o.scene?.output?.format;
    const animated = o.scene && ((o.scene.output?.frames ?? 1) > 1 || (o.scene.cameras?.length ?? 1) > 1);
    const accept = MEDIA[format ?? (animated ? 'gif' : o.scene?.lidar ? 'las' : 'png')] ?? '*/*';
    incr('requests');
    setStatus('rendering…', 'busy');
    let answered = false;
    try {
      const res = await fetch('/v1/render', {
        method: 'POST',
        headers: { 'Content-Type': 'application/json', Accept: accept + ', application/json;q=0.1', ...authHeaders() },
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
      const type = (res.headers.get('Content-Type') || '').split(';')[0].trim();
      const blob = await res.blob();
      if (controller.signal.aborted) return;
      const answer = { type, blob, headers: res.headers, truth: o.truth, members: null, picture: null, metadata: null, scene: sent };
      if (type === 'application/x-tar') {
        answer.members = untar(new Uint8Array(await blob.arrayBuffer()));
        const png = answer.members['000000.png'];
        if (png) answer.picture = new Blob([png], { type: 'image/png' });
        const meta = answer.members['000000.json'];
        if (meta) answer.metadata = JSON.parse(new TextDecoder().decode(meta));
      } else if (type.startsWith('image/') && type !== 'image/x-exr') answer.picture = blob;
      if (controller.signal.aborted) return;
      const old = urls;
      urls = [];
      current = answer;
      await showAnswer();
      for (const u of old) if (!pictureA || u !== pictureA.url) URL.revokeObjectURL(u);
      clearError($('error'));
      incr('renders');
      setStatus(answer.picture ? 'rendered' : `answered ${type}: no picture to show, download it below`, 'done');
    } catch (e) {
      if (e.name === 'AbortError') return;
      showError($('error'), { code: answered ? 'page_error' : 'network', message: String(e.message || e), field: null });
      incr('errors');
      setStatus(answered ? 'the answer could not be shown' : 'no answer from the service', 'error');
    } finally {
      if (inflight === controller) inflight = null;
    }
  }

  // The shown answer: the picture of the chosen view, its figures, boxes, downloads.
  async function showAnswer() {
    const a = current;
    const h = a.headers;
    // The views: colour and each mask, those of a bundle at hand, the others (when the scene
    // can have a bundle) a new request with the ground truth.
    const held = ['colour', ...MASKS.filter((m) => a.members?.['000000.' + m + '.png'])];
    const offered = held.length > 1 || outgoing(true).why.length ? held : ['colour', ...MASKS];
    if (pendingView && held.includes(pendingView)) view = pendingView;
    pendingView = null;
    if (!held.includes(view)) view = 'colour';
    const views = $('views');
    views.replaceChildren(...offered.map((v) => el('button', {
      type: 'button', 'data-view': v, 'aria-pressed': String(v === view), text: v,
      'data-held': held.includes(v) ? '1' : null, title: held.includes(v) ? null : 'renders again with the ground truth' })));
    await showView();
    $('fps-value').textContent = h.get('X-Sylva-FPS') ?? '–';
    $('frame-ms').textContent = h.get('X-Sylva-Frame-Ms') ?? '–';
    $('device').textContent = h.get('X-Sylva-Device') ?? '–';
    const triangles = Number(h.get('X-Sylva-Triangles'));
    $('triangles').textContent = h.has('X-Sylva-Triangles') && Number.isFinite(triangles) ? triangles.toLocaleString('en') : '–';
    $('draw-calls').textContent = h.get('X-Sylva-Draw-Calls') ?? '–';
    lastServerTiming = h.get('Server-Timing') || '';
    showTiming(parseServerTiming(lastServerTiming));
    showMetadata();
    showDownloads();
    updateDiff();
  }

  async function showView() {
    const a = current;
    if (!a) return;
    for (const b of document.querySelectorAll('#views button')) b.setAttribute('aria-pressed', String(b.dataset.view === view));
    const img = $('frame');
    let blob = a.picture;
    if (view !== 'colour' && a.members?.['000000.' + view + '.png']) blob = await maskPicture(a.members['000000.' + view + '.png'], view);
    if (!blob) {
      img.classList.add('stale');
      $('frame-info').textContent = `answered ${a.type}, ${(a.blob.size / 1048576).toFixed(2)} MiB: no picture (see the downloads)`;
      drawBoxes();
      return;
    }
    const url = objectUrl(blob);
    await new Promise((resolve) => {
      img.onload = resolve;
      img.onerror = resolve;
      img.src = url;
    });
    img.classList.remove('stale');
    img.dataset.type = blob.type;
    img.dataset.view = view;
    $('frame-info').textContent = `${img.naturalWidth}×${img.naturalHeight} ${view === 'colour' ? blob.type : view + ' mask'}, ` +
      `${(blob.size / 1024).toFixed(1)} KiB` + (a.type === 'application/x-tar' ? ' (from the tar bundle)' : '');
    drawBoxes();
  }

  // The trees' 2D boxes from the bundle's metadata, over the picture.
  function drawBoxes() {
    const canvas = $('boxes');
    const img = $('frame');
    const trees = current?.metadata?.trees || [];
    const on = $('show-boxes').checked && trees.length && img.naturalWidth;
    canvas.hidden = !on;
    if (!on) return;
    canvas.width = img.naturalWidth;
    canvas.height = img.naturalHeight;
    const ctx = canvas.getContext('2d');
    ctx.lineWidth = Math.max(1, img.naturalWidth / 640);
    ctx.font = `${Math.max(10, img.naturalWidth / 70)}px sans-serif`;
    let drawn = 0;
    for (const t of trees) {
      if (!t.box2d) continue;
      const [x0, y0, x1, y1] = t.box2d;
      const [r, g, b] = hashed(t.id);
      ctx.strokeStyle = ctx.fillStyle = `rgb(${r},${g},${b})`;
      ctx.strokeRect(x0 + 0.5, y0 + 0.5, x1 - x0, y1 - y0);
      ctx.fillText(String(t.id), x0 + 2, y0 + 12);
      ++drawn;
    }
    canvas.dataset.boxes = String(drawn);
  }

  function table(head, rows) {
    const t = el('table');
    t.append(el('tr', {}, ...head.map((x) => el('th', { text: x }))));
    for (const r of rows) t.append(el('tr', {}, ...r.map((x) => el('td', { text: String(x) }))));
    return t;
  }

  function showMetadata() {
    const a = current;
    const standBox = $('stand');
    standBox.replaceChildren();
    let stand = null;
    try {
      stand = JSON.parse(a.headers.get('X-Sylva-Stand') || 'null');
    } catch {
      stand = null;
    }
    if (stand) {
      standBox.dataset.stemsPerHa = String(stand.stems_per_ha);
      standBox.append(el('div', { text: `${stand.area_ha.toFixed(2)} ha, ${stand.stems_per_ha.toFixed(0)} stems/ha, ` +
        `leaf area ${stand.leaf_area_m2.toFixed(0)} m² (leaf area index ${stand.leaf_area_index.toFixed(1)})` }));
      standBox.append(table(['species', 'trees', 'suppressed', 'height m', 'leaf area m²'],
        stand.species.map((s) => [s.name, s.trees, s.suppressed, s.height_m.map((x) => x.toFixed(1)).join('–'), s.leaf_area_m2.toFixed(0)])));
    }
    const treesBox = $('trees-in-view');
    treesBox.replaceChildren();
    const m = a.metadata;
    $('metadata-json').textContent = m ? JSON.stringify(m, null, 1) : '';
    if (!m) {
      const why = outgoing(true).why;
      treesBox.append(el('div', { class: 'hint', text: why.length
        ? 'No per-tree metadata: the ground truth cannot be had for this scene (' + why.join('; ') + ').'
        : 'The trees in view and their boxes come with the ground truth: ' }));
      if (!why.length) treesBox.lastChild.append(el('button', { type: 'button', id: 'load-truth', class: 'small', text: 'render with it' }));
      return;
    }
    const seen = (m.trees || []).filter((t) => t.pixels > 0).sort((x, y) => y.pixels - x.pixels);
    treesBox.dataset.inView = String(seen.length);
    treesBox.append(el('div', { text: `${seen.length} of ${(m.trees || []).length} trees in view (largest first)` }));
    treesBox.append(table(['id', 'species', 'height m', 'dbh cm', 'crown width m', 'box x0 y0 x1 y1', 'pixels', 'hidden %'],
      seen.slice(0, 100).map((t) => [t.id, t.species, t.height_m?.toFixed(1) ?? '–', t.dbh_m !== undefined ? (100 * t.dbh_m).toFixed(0) : '–',
        t.crown_width_m?.toFixed(1) ?? '–', (t.box2d || []).join(' '), t.pixels,
        typeof t.occluded_fraction === 'number' ? (100 * t.occluded_fraction).toFixed(0) : '–'])));
  }

  // Downloads: the answer (and the bundle's members), the scene, and the scene as a job file.
  function showDownloads() {
    const a = current;
    const box = $('downloads');
    box.replaceChildren();
    const link = (text, blob, name, id) => box.append(el('a', { href: objectUrl(blob), download: name, id, text }));
    if (a.members) {
      const m = a.members;
      if (m['000000.png']) link('PNG', new Blob([m['000000.png']], { type: 'image/png' }), 'forest.png', 'dl-png');
      if (m['000000.exr']) link('EXR', new Blob([m['000000.exr']], { type: 'image/x-exr' }), 'forest.exr', 'dl-exr');
      link('tar bundle', a.blob, 'forest.tar', 'dl-tar');
      if (m['000000.json']) link('metadata JSON', new Blob([m['000000.json']], { type: 'application/json' }), 'forest.json', 'dl-json');
    } else {
      const ext = EXTENSION[a.type] ?? 'bin';
      link(ext.toUpperCase(), a.blob, 'forest.' + ext, 'dl-answer');
    }
    link('scene', new Blob([JSON.stringify(a.scene, null, 2) + '\n'], { type: 'application/json' }), 'scene.json', 'dl-scene');
    link('job file', new Blob([JSON.stringify({ scene: a.scene }, null, 2) + '\n'], { type: 'application/json' }), 'job.json', 'dl-job');
    box.append(el('span', { class: 'hint', text: 'job file: POST /v1/jobs, or sylva batch job.json' }));
  }

  // ---- A/B --------------------------------------------------------------------------------
  function keepA() {
    if (!current) return;
    const img = $('frame');
    pictureA = { url: img.src, scene: clone(current.scene), total: $('timing-total').textContent, info: $('frame-info').textContent, view };
    $('frame-a').src = pictureA.url;
    $('frame-a-info').textContent = `A: ${pictureA.info}${pictureA.total ? ', ' + pictureA.total : ''}`;
    $('figure-a').hidden = false;
    $('clear-a').hidden = false;
    updateDiff();
  }
  function clearA() {
    if (pictureA) URL.revokeObjectURL(pictureA.url);
    pictureA = null;
    $('figure-a').hidden = true;
    $('clear-a').hidden = true;
    updateDiff();
  }
  function updateDiff() {
    const box = $('ab-diff');
    if (!pictureA) {
      box.hidden = true;
      return;
    }
    const a = leaves(pictureA.scene), b = leaves(scene);
    const changed = [...new Set([...a.keys(), ...b.keys()])].filter((k) => a.get(k) !== b.get(k)).sort();
    box.replaceChildren(el('strong', { text: 'A → B: ' }));
    box.dataset.changed = changed.join(' ');
    if (!changed.length) box.append('the same scene');
    changed.forEach((k, i) => box.append(i ? ', ' : '', el('code', { text: k }), ` ${a.get(k) ?? 'unset'} → ${b.get(k) ?? 'unset'}`));
    box.hidden = false;
  }

  // ---- looking around: drag to orbit, wheel to dolly ----------------------------------------
  // The camera's eye and target: the scene's, else where the service framed it (the view's
  // metadata), else a view of the planting square from the south-west.
  function cameraNow() {
    const cam = scene.camera || {};
    if (Array.isArray(cam.position) && Array.isArray(cam.target)) return { position: [...cam.position], target: [...cam.target] };
    const m = current?.metadata?.camera;
    if (m?.position && m.opengl?.view) {
      const v = m.opengl.view;
      const f = [-v[2][0], -v[2][1], -v[2][2]];
      const d = Math.max(5, Math.hypot(m.position[0], m.position[2]));
      return { position: [...m.position], target: m.position.map((p, i) => p + f[i] * d) };
    }
    const trees = scene.forest?.trees ?? 12, spacing = scene.forest?.spacing ?? 5;
    const side = scene.forest?.density ? 100 * Math.sqrt(trees / scene.forest.density) : 1.6 * spacing * Math.sqrt(trees);
    return { position: [-side, side * 0.35, -side], target: [0, 5, 0] };
  }
  function orbit(cam, yawDeg, pitchDeg, scale) {
    const o = cam.position.map((p, i) => p - cam.target[i]);
    const r = Math.max(1, Math.hypot(...o) * scale);
    let az = Math.atan2(o[2], o[0]) + (yawDeg * Math.PI) / 180;
    let elv = Math.asin(Math.max(-1, Math.min(1, o[1] / Math.max(1e-6, Math.hypot(...o))))) + (pitchDeg * Math.PI) / 180;
    elv = Math.max((-10 * Math.PI) / 180, Math.min((85 * Math.PI) / 180, elv));
    return {
      position: [cam.target[0] + r * Math.cos(elv) * Math.cos(az), cam.target[1] + r * Math.sin(elv), cam.target[2] + r * Math.cos(elv) * Math.sin(az)].map((x) => round(x, 2)),
      target: cam.target.map((x) => round(x, 2)),
    };
  }
  function applyCamera(cam) {
    setAt(scene, '/camera/position', cam.position);
    setAt(scene, '/camera/target', cam.target);
    sceneChanged();
  }
  let drag = null;
  let wheel = { scale: 1, timer: 0 };
  function gesture(text) {
    const g = $('gesture');
    g.hidden = !text;
    g.textContent = text || '';
  }
  function startLooking() {
    const wrap = $('frame-wrap');
    wrap.addEventListener('pointerdown', (e) => {
      if (e.button !== 0) return;
      drag = { x: e.clientX, y: e.clientY, cam: cameraNow(), moved: false };
      wrap.setPointerCapture(e.pointerId);
      wrap.classList.add('dragging');
    });
    wrap.addEventListener('pointermove', (e) => {
      if (!drag) return;
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.moved = drag.moved || Math.hypot(dx, dy) > 3;
      drag.yaw = -dx * 0.4;
      drag.pitch = dy * 0.3;
      if (drag.moved) gesture(`orbit ${drag.yaw.toFixed(0)}°, ${drag.pitch.toFixed(0)}° — release for a new picture`);
    });
    const end = () => {
      if (!drag) return;
      const d = drag;
      drag = null;
      wrap.classList.remove('dragging');
      gesture('');
      if (d.moved) applyCamera(orbit(d.cam, d.yaw, d.pitch, 1));
    };
    wrap.addEventListener('pointerup', end);
    wrap.addEventListener('pointercancel', end);
    wrap.addEventListener('wheel', (e) => {
      e.preventDefault();
      wheel.scale *= Math.exp(Math.max(-200, Math.min(200, e.deltaY)) * 0.0015);
      gesture(`dolly ×${wheel.scale.toFixed(2)}`);
      clearTimeout(wheel.timer);
      wheel.timer = setTimeout(() => {
        const scale = wheel.scale;
        wheel.scale = 1;
        gesture('');
        applyCamera(orbit(cameraNow(), 0, 0, scale));
      }, WHEEL_SETTLE_MS);
    }, { passive: false });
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
    const e = document.createElementNS(SVG, name);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, String(v));
    if (text !== undefined) e.textContent = text;
    return e;
  }

  function drawBenchmark(report) {
    const paper = report.paper && report.paper.counts ? report.paper : PAPER;
    const rows = (report.variants?.[0]?.rows ?? []).filter((r) => r.reached && r.fps > 0);
    const series = [
      { name: 'Sylva: ' + (report.device ?? 'this device'), cls: 'sylva', points: rows.map((r) => [r.trees, r.fps]) },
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
    const tableEl = $('bench-table');
    tableEl.replaceChildren();
    const head = tableEl.createTHead().insertRow();
    for (const h of ['trees', 'reached', 'FPS', 'frame ms (mean)', 'frame ms (p95)', 'device ms', 'draw calls', 'GTX 980 Ti', 'GTX 950M']) {
      const th = document.createElement('th');
      th.textContent = h;
      head.append(th);
    }
    const tbody = tableEl.createTBody();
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
  async function start() {
    $('token').value = localStorage.getItem(TOKEN_KEY) || '';
    let speciesTimer = 0;
    $('token').addEventListener('input', () => {
      if (token()) localStorage.setItem(TOKEN_KEY, token());
      else localStorage.removeItem(TOKEN_KEY);
      writeCurl();
      clearTimeout(speciesTimer);
      // The species list, once the token is typed (it needs one when the service has one).
      speciesTimer = setTimeout(async () => {
        if (catalogue) return;
        await loadSpecies();
        if (catalogue) {
          buildSpecies();
          buildForm();
        }
      }, DEBOUNCE_MS);
      if ($('auto-render').checked) schedule();
    });
    const form = $('controls');
    const onControl = (e) => {
      const t = e.target;
      if (t.id === 'auto-render') return;
      if (t.id === 'with-truth') {
        writeNote();
        if ($('auto-render').checked) schedule();
        return;
      }
      if (t.dataset.species || t.dataset.weight) return speciesChanged(t);
      const c = t.closest('[data-pointer]');
      if (!c || c.dataset.kind === 'object' || c.dataset.kind === 'list') return;
      const v = readControl(c);
      if (v === undefined) deleteAt(scene, c.dataset.pointer);
      else setAt(scene, c.dataset.pointer, v);
      sceneChanged();
    };
    form.addEventListener('input', onControl);
    form.addEventListener('change', (e) => {
      if (e.target.tagName === 'SELECT' || e.target.type === 'checkbox') onControl(e);
    });
    form.addEventListener('click', (e) => {
      const b = e.target.closest('button[data-action]');
      if (b) listAction(b);
    });
    $('render').addEventListener('click', render);
    $('reset-scene').addEventListener('click', () => {
      scene = clone(FIRST_SCENE);
      sceneChanged({ rebuild: true });
    });
    $('request').addEventListener('input', () => {
      try {
        const parsed = JSON.parse($('request').value);
        if (!parsed || typeof parsed !== 'object' || Array.isArray(parsed)) throw new Error('not an object');
        scene = parsed;
        requestInvalid = false;
      } catch {
        requestInvalid = true;
      }
      sceneChanged({ rebuild: true, fromRequest: true });
    });
    // A channel, the boxes or the trees in view that the shown answer lacks: the same scene
    // again with the ground truth (ticked from then on; the tree cache makes it a cache hit).
    const withTruth = (v) => {
      pendingView = v;
      $('with-truth').checked = true;
      writeNote();
      render();
    };
    $('views').addEventListener('click', (e) => {
      const b = e.target.closest('button[data-view]');
      if (!b) return;
      if (!b.dataset.held) return withTruth(b.dataset.view);
      view = b.dataset.view;
      showView();
    });
    $('show-boxes').addEventListener('change', () => {
      if ($('show-boxes').checked && current && !current.metadata && !outgoing(true).why.length) return withTruth(view);
      drawBoxes();
    });
    $('metadata-box').addEventListener('click', (e) => {
      if (e.target.id === 'load-truth') withTruth(view);
    });
    $('keep-a').addEventListener('click', keepA);
    $('clear-a').addEventListener('click', clearA);
    $('copy-curl').addEventListener('click', copyCurl);
    $('tab-render').addEventListener('click', () => showTab('render'));
    $('tab-bench').addEventListener('click', () => showTab('bench'));
    $('bench-run').addEventListener('click', runBenchmark);
    $('bench-cancel').addEventListener('click', () => benchController && benchController.abort());
    startLooking();

    try {
      const res = await fetch('/openapi.json');
      openapi = await res.json();
      sceneSchema = openapi.components.schemas.Scene;
    } catch (e) {
      showError($('error'), { code: 'page_error', message: 'the scene schema (GET /openapi.json) could not be loaded: ' + (e.message || e) });
    }
    await loadSpecies();
    buildSpecies();
    buildForm();
    writeRequest();
    document.body.dataset.form = sceneSchema ? 'ready' : 'failed';
    render();
  }

  // Exposed for scripting the page (and for its tests).
  window.sylvaPlayground = {
    scene: () => clone(scene),
    setScene: (s) => {
      scene = clone(s);
      sceneChanged({ rebuild: true });
    },
    outgoing: () => outgoing(),
    schemaTemplates,
    formTemplates: () => [...new Set([...document.querySelectorAll('#schema-fields [data-schema]')].map((c) => c.dataset.schema))],
    render,
    curlLine,
    cameraNow,
    serverTiming: () => lastServerTiming,
    shown: () => (current ? clone(current.scene) : null),  // the scene the shown answer was rendered from
  };

  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
  else start();
})();

// The xanim behaviour page: draws everything from window.xanimPage (data.js, written by
// scenes/page/page_writer.cpp). Plain browser JavaScript, no libraries, no network: the page
// must work from file:// and from any static server.
//
// Test hooks (documented in scenes/page/README.md): `?frame=N` or `#frame=N` opens frame N;
// <body data-ready="1"> once drawn; window.xanimPageView = { seek(frame), frame(), index() }.
// Every value of the controller state carries data-field (and data-track for track rows) and
// data-value = the JSON text of the value, so a test can compare it with the timeline JSON.

(function () {
  'use strict';

  const data = window.xanimPage;
  if (!data || !data.timeline || !data.timeline.frames || data.timeline.frames.length === 0) {
    document.getElementById('main').textContent = 'data.js is missing or holds no frames.';
    return;
  }

  const SVG = 'http://www.w3.org/2000/svg';
  const timeline = data.timeline;
  const frames = timeline.frames;
  const fps = timeline.fps;
  const trackCount = frames[0].tracks.length;
  const COLORS = ['#2f6fde', '#e8590c', '#0ca678', '#ae3ec9', '#f59f00', '#1098ad', '#d6336c',
                  '#5c7cfa'];
  const EVENT_COLORS = { enable: '#475467', speed: '#2f6fde', weight: '#0ca678',
                         position: '#ae3ec9', priority_blend: '#f59f00' };
  const trackColor = (t) => COLORS[t % COLORS.length];

  // ---- small helpers ---------------------------------------------------------------------

  // Numbers are shown to 6 significant digits (integers in full): enough to read, and the same
  // text whatever the last bits of a double. Every digit the JSON holds (JavaScript's String(),
  // the shortest text that reads back as the same double) is the element's title, shown on
  // hover, wherever the two differ; state cells also carry the value in data-value.
  function show(v) {
    if (v === null || v === undefined) return '\u2014';
    if (typeof v !== 'number' || Number.isInteger(v) || !Number.isFinite(v)) return String(v);
    return String(Number(v.toPrecision(6)));
  }

  function exact(v) {
    return v === null || v === undefined ? '\u2014' : String(v);
  }

  // {text, title} for h() of a label written by make(format): the text with show, the title
  // with exact (none where they agree).
  function label(make) {
    const text = make(show);
    const full = make(exact);
    return { text: text, title: full === text ? null : full };
  }

  // A cell's attributes for the number v (class "num" unless given, an optional unit).
  function numAttrs(v, unit, cls) {
    return Object.assign({ class: cls === undefined ? 'num' : cls },
                         label((f) => f(v) + (unit || '')));
  }

  // Sets are named as `xanim info` names them: a set without a name is "(unnamed)".
  function setName(name) {
    return name === '' ? '(unnamed)' : name;
  }

  function h(tag, attrs, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (v === null || v === undefined || v === false) continue;
      if (k === 'class') e.className = v;
      else if (k === 'text') e.textContent = v;
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
      else e.setAttribute(k, v === true ? '' : v);
    }
    for (const c of children) {
      if (c === null || c === undefined) continue;
      e.append(c instanceof Node ? c : String(c));
    }
    return e;
  }

  function s(tag, attrs, parent) {
    const e = document.createElementNS(SVG, tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (v === null || v === undefined) continue;
      if (k === 'text') e.textContent = v;
      else e.setAttribute(k, v);
    }
    if (parent) parent.appendChild(e);
    return e;
  }

  // A value cell of the state panel: visible text plus the exact JSON value for tests; a number
  // (or a list of numbers) shown with fewer digits than it holds has them all as its title.
  function valueCell(tag, field, value, extra) {
    const numbers = typeof value === 'number' ? [value] :
      (Array.isArray(value) && value.every((v) => typeof v === 'number') ? value : []);
    const full = numbers.map(exact).join(', ');
    const attrs = Object.assign({ 'data-field': field, 'data-value': JSON.stringify(value),
      title: full !== numbers.map(show).join(', ') ? full : null }, extra || {});
    return h(tag, attrs);
  }

  function chip(text, cls) { return h('span', { class: 'chip ' + (cls || '') , text: text }); }

  function frameLink(frame, text) {
    return h('a', { href: '#frame=' + frame, 'data-frame': frame, text: text === undefined ?
      String(frame) : text });
  }

  // A nice step for an axis over `span` with about `count` ticks.
  function niceStep(span, count) {
    const raw = span / Math.max(1, count);
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    for (const m of [1, 2, 2.5, 5, 10]) if (m * p >= raw) return m * p;
    return 10 * p;
  }

  function ticks(lo, hi, count) {
    if (!(hi > lo)) return [lo];
    const step = niceStep(hi - lo, count);
    const out = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) {
      out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
    }
    return out;
  }

  // Tick values are sums of a nice step: shown to 6 digits, the sums' rounding noise goes.
  function tickText(v) {
    return show(v);
  }

  // ---- derived facts -------------------------------------------------------------------

  const frameIndex = new Map(frames.map((f, i) => [f.frame, i]));
  const times = frames.map((f) => f.time);
  const images = new Map((data.images || []).map((im) => [im.frame, im]));
  const imagedIndices = frames.map((f, i) => (images.has(f.frame) ? i : -1)).filter((i) => i >= 0);
  const transitions = new Map((data.events || []).map((e) => [e.handle, e.transition]));

  // Between resets the controller's global time advances with the frame time, so a global time
  // g seen in frame i happened at frame time g + offset[i].
  const offset = frames.map((f) => f.time - f.global_time);
  const resets = [];
  frames.forEach((f, i) => {
    if (f.reset_before && i > 0) resets.push({ index: i, time: frames[i - 1].time,
                                               global: frames[i - 1].global_time });
  });

  // Each event's occurrences: the frames where it leaves "pending" (a reset re-arms it).
  const eventOccurrences = [];  // {handle, desc (the JSON of that frame), index, startTime}
  const eventDescs = new Map();
  {
    const previous = new Map();
    frames.forEach((f, i) => {
      const present = new Set();
      for (const e of f.events) {
        present.add(e.handle);
        if (!eventDescs.has(e.handle)) eventDescs.set(e.handle, e);
        const before = previous.get(e.handle);
        if (e.state !== 'pending' && (before === undefined || before === 'pending' ||
                                      (f.reset_before && i > 0))) {
          eventOccurrences.push({ handle: e.handle, desc: e, index: i,
                                  startTime: e.start + offset[i] });
        }
        previous.set(e.handle, e.state);
      }
      for (const k of [...previous.keys()]) if (!present.has(k)) previous.delete(k);
    });
  }
  const eventHandles = [...eventDescs.keys()];

  const callbacks = [];  // {index, frame, cb, time}
  frames.forEach((f, i) => {
    for (const cb of f.callbacks) {
      callbacks.push({ index: i, frame: f.frame, cb: cb, time: cb.global_time + offset[i] });
    }
  });
  const labels = [...new Set(callbacks.map((c) => c.cb.label === null ? '(key of the model)' :
    c.cb.label))];
  const labelColor = (label) => COLORS[(labels.indexOf(label) + 3) % COLORS.length];
  const cbLabel = (cb) => (cb.label === null ? '(key of the model)' : cb.label);

  const t0 = times[0];
  const t1 = times.length > 1 ? times[times.length - 1] : times[0] + 1 / fps;

  function nearestIndex(t) {
    let lo = 0, hi = times.length - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid;
    }
    return Math.abs(times[hi] - t) < Math.abs(t - times[lo]) ? hi : lo;
  }

  // ---- state -----------------------------------------------------------------------------

  const view = { index: 0, playing: false, speed: 1, positionMode: 'periodic_position' };
  const listeners = [];  // called with the index after every seek
  const plotListeners = [];  // called with (svg, x of a frame time) after every plot redraw

  // ---- header ------------------------------------------------------------------------------

  function drawHeader() {
    const facts = document.getElementById('facts');
    // `v`: a text, or {text, title} (label()).
    const add = (k, v) => {
      const attrs = typeof v === 'string' || v === null || v === undefined ? { text: v } : v;
      if (attrs.text === '' || attrs.text === null || attrs.text === undefined) return;
      facts.append(h('div', null, h('dt', { text: k }), h('dd', attrs)));
    };
    add('source', data.source);
    add('model', data.model);
    add('fps', label((f) => f(fps)));
    add('frames', frames[0].frame + '\u2013' + frames[frames.length - 1].frame + ' (' +
      frames.length + ')');
    add('time', label((f) => f(t0) + ' \u2013 ' + f(times[times.length - 1]) + ' s'));
    add('tracks', String(trackCount));
    if (data.reset_time_at !== null) {
      add('reset_time_at', label((f) => f(data.reset_time_at) + ' s'));
    }
    add('images', imagedIndices.length === frames.length ? 'every frame' :
      imagedIndices.length + ' of ' + frames.length + ' frames');
  }

  // ---- viewer ------------------------------------------------------------------------------

  const img = document.getElementById('frame-image');
  const movie = document.getElementById('movie');
  const noImage = document.getElementById('no-image');
  const badge = document.getElementById('frame-badge');
  const scrubber = document.getElementById('scrubber');
  const readout = document.getElementById('readout');
  const media = document.getElementById('media');

  if (data.images && data.images.length) {
    media.style.aspectRatio = data.images[0].width + ' / ' + data.images[0].height;
  }
  if (data.movie) movie.src = data.movie.src;

  function showImage(i) {
    const f = frames[i];
    const im = images.get(f.frame);
    const badgeText = label((n) => 'frame ' + f.frame + '  \u00b7  t = ' + n(f.time) + ' s');
    badge.textContent = badgeText.text;
    badge.title = badgeText.title || '';
    if (im) {
      img.hidden = false;
      movie.hidden = true;
      noImage.hidden = true;
      if (img.getAttribute('src') !== im.src) img.setAttribute('src', im.src);
      img.alt = 'frame ' + f.frame;
      img.dataset.frame = f.frame;
      return;
    }
    img.hidden = true;
    img.removeAttribute('src');
    delete img.dataset.frame;
    if (data.movie) {
      movie.hidden = false;
      noImage.hidden = true;
      movie.dataset.frame = f.frame;
      // The middle of the movie's frame: a seek to its start may land on the previous one.
      const target = (f.frame - data.movie.first_frame + 0.5) / fps;
      if (!view.playing && Math.abs(movie.currentTime - target) > 0.25 / fps) {
        movie.currentTime = target;
      }
      return;
    }
    movie.hidden = true;
    noImage.hidden = false;
    noImage.replaceChildren();
    const before = [...imagedIndices].reverse().find((k) => k < i);
    const after = imagedIndices.find((k) => k > i);
    noImage.append(h('div', { text: 'Frame ' + f.frame + ' was not rendered.' }));
    if (before !== undefined || after !== undefined) {
      const line = h('div', null, 'Nearest rendered: ');
      if (before !== undefined) line.append(frameLink(frames[before].frame, '\u25c0 frame ' +
        frames[before].frame));
      if (before !== undefined && after !== undefined) line.append('  \u00b7  ');
      if (after !== undefined) line.append(frameLink(frames[after].frame, 'frame ' +
        frames[after].frame + ' \u25b6'));
      noImage.append(line);
    }
  }

  function drawReadout(i) {
    const f = frames[i];
    const clock = label((n) => 't = ' + n(f.time) + ' s   global time = ' + n(f.global_time) +
      ' s');
    readout.replaceChildren(
      h('b', { text: 'frame ' + f.frame }), '  (' + (i + 1) + ' of ' + frames.length + ')   ',
      h('span', clock));
  }

  // ---- state panel -------------------------------------------------------------------------

  function drawState(i) {
    const f = frames[i];
    document.getElementById('state-frame').textContent = String(f.frame);
    const globals = document.getElementById('state-globals');
    globals.replaceChildren();
    const kv = (k, field, v, text) => {
      const dd = valueCell('dd', field, v);
      dd.textContent = text === undefined ? show(v) : text;
      globals.append(h('dt', { text: k }), dd);
    };
    kv('frame', 'frame', f.frame);
    kv('time (t\u2096)', 'time', f.time, show(f.time) + ' s');
    kv('global time', 'global_time', f.global_time, show(f.global_time) + ' s');
    kv('priority blend', 'priority_blend', f.priority_blend);
    kv('reset before', 'reset_before', f.reset_before,
      f.reset_before ? 'yes \u2014 ResetTime ran before this advance' : 'no');

    const table = document.getElementById('tracks-table');
    table.replaceChildren();
    table.append(h('thead', null, h('tr', null, h('th', { text: 'track' }), h('th', { text: 'set' }),
      h('th', { text: 'enable' }), h('th', { class: 'num', text: 'weight' }),
      h('th', { class: 'num', text: 'speed' }), h('th', { text: 'priority' }),
      h('th', { class: 'num' }, 'position', h('br'), '(s)'),
      h('th', { class: 'num' }, 'periodic', h('br'), 'position (s)'))));
    const body = h('tbody');
    const before = i > 0 ? frames[i - 1] : null;
    for (const t of f.tracks) {
      const tr = h('tr', { 'data-track': t.track, class: t.set === null ? 'dim' : null });
      const was = before ? before.tracks[t.track] : null;
      const cell = (field, cls, content) => {
        const changed = was && was[field] !== t[field] && field !== 'track';
        const td = valueCell('td', field, t[field], { 'data-track': t.track,
          class: [cls, changed ? 'changed' : null].filter(Boolean).join(' ') || null });
        if (content instanceof Node) td.append(content); else td.textContent = content;
        tr.append(td);
      };
      cell('track', null, h('span', null, h('span', { class: 'swatch',
        style: 'background:' + trackColor(t.track) }), String(t.track)));
      cell('set', null, t.set === null ? h('span', { class: 'empty', text: 'empty' }) :
        setName(t.set));
      cell('enable', null, chip(t.enable ? 'on' : 'off', t.enable ? 'on' : 'off'));
      cell('weight', 'num', show(t.weight));
      cell('speed', 'num', show(t.speed));
      cell('priority', null, chip(t.priority, t.priority));
      cell('position', 'num', show(t.position));
      cell('periodic_position', 'num', show(t.periodic_position));
      body.append(tr);
    }
    table.append(body);

    const fired = document.getElementById('callbacks-now');
    fired.replaceChildren();
    if (f.callbacks.length === 0) {
      fired.append(h('p', { class: 'empty', 'data-field': 'callbacks', 'data-value': '[]',
        text: 'none' }));
    } else {
      const list = h('ul', { class: 'fired', 'data-field': 'callbacks',
        'data-value': JSON.stringify(f.callbacks) });
      f.callbacks.forEach((cb, k) => {
        const li = h('li', { 'data-callback': k, style: 'border-left-color:' +
          labelColor(cbLabel(cb)) });
        const field = (name, text) => {
          const e = valueCell('span', name, cb[name]);
          e.textContent = text;
          return e;
        };
        li.append(h('div', { class: 'label' }, field('label', cbLabel(cb))));
        li.append(h('div', { class: 'sub' }, 'track ', field('track', String(cb.track)),
          ' \u00b7 set ', field('set', setName(cb.set)), ' \u00b7 global time ',
          field('global_time', show(cb.global_time)), ' s \u00b7 position ',
          field('position', show(cb.position)), ' s'));
        list.append(li);
      });
      fired.append(list);
    }

    const events = document.getElementById('events-now');
    events.replaceChildren();
    if (f.events.length === 0) {
      events.append(h('tbody', null, h('tr', null, h('td', { class: 'empty', text: 'none' }))));
    } else {
      events.append(h('thead', null, h('tr', null, h('th', { text: '#' }), h('th', { text: 'type' }),
        h('th', { text: 'track' }), h('th', { class: 'num', text: 'value' }),
        h('th', { class: 'num', text: 'start (s)' }), h('th', { class: 'num', text: 'duration (s)' }),
        h('th', { text: 'state' }))));
      const tb = h('tbody');
      const was = new Map(i > 0 ? frames[i - 1].events.map((e) => [e.handle, e.state]) : []);
      for (const e of f.events) {
        const changed = i > 0 && was.get(e.handle) !== e.state;
        const tr = h('tr', { 'data-event': e.handle, class: changed ? 'changed' :
          (e.state === 'running' ? 'current' : null) });
        const cell = (field, cls, content) => {
          const td = valueCell('td', field, e[field], { class: cls });
          if (content instanceof Node) td.append(content); else td.textContent = content;
          tr.append(td);
        };
        cell('handle', null, String(e.handle));
        cell('type', null, e.type);
        cell('track', null, e.track === null ? '\u2014' : String(e.track));
        cell('value', 'num', show(e.value));
        cell('start', 'num', show(e.start));
        cell('duration', 'num', show(e.duration));
        cell('state', null, chip(e.state, e.state));
        tb.append(tr);
      }
      events.append(tb);
    }
  }

  // ---- the timeline plot -------------------------------------------------------------------

  const plotBox = document.getElementById('plot');
  const LEFT = 150, RIGHT = 18;
  let plot = null;  // {svg, width, x(t), cursor, cursorLabel, hover}

  // The time axis of a chart `width` wide whose plotting area starts at `left`.
  function xOf(t, width, left = LEFT) { return left + (t - t0) / (t1 - t0) * (width - left - RIGHT); }
  function tOf(x, width, left = LEFT) { return t0 + (x - left) / (width - left - RIGHT) * (t1 - t0); }

  function domain(values, lo, hi) {
    let a = lo, b = hi;
    for (const v of values) if (v !== null && Number.isFinite(v)) { a = Math.min(a, v); b = Math.max(b, v); }
    if (!(b > a)) { a -= 0.5; b += 0.5; }
    const pad = (b - a) * 0.06;
    return [a - pad, b + pad];
  }

  // A chart lane: horizontal grid, y labels, one polyline per series (broken at nulls).
  function chartLane(g, width, y, height, title, series, lo, hi, left = LEFT) {
    const all = [];
    for (const sr of series) for (const v of sr.values) all.push(v);
    const [a, b] = domain(all, lo, hi);
    const yOf = (v) => y + height - (v - a) / (b - a) * height;
    s('rect', { class: 'lane-bg', x: left, y: y, width: width - left - RIGHT, height: height }, g);
    for (const v of ticks(a, b, 3)) {
      s('line', { x1: left, x2: width - RIGHT, y1: yOf(v), y2: yOf(v), stroke: '#eaecf0' }, g);
      s('text', { x: left - 6, y: yOf(v) + 3.5, 'text-anchor': 'end', text: tickText(v) }, g);
    }
    if (title) s('text', { class: 'lane-label', x: 8, y: y + height / 2 + 4, text: title }, g);
    for (const sr of series) {
      let d = '';
      let pen = false;
      sr.values.forEach((v, i) => {
        if (v === null || !Number.isFinite(v)) { pen = false; return; }
        d += (pen ? 'L' : 'M') + xOf(times[i], width, left).toFixed(2) + ' ' + yOf(v).toFixed(2);
        pen = true;
      });
      if (d) {
        s('path', { d: d, fill: 'none', stroke: sr.color, 'stroke-width': sr.width || 1.6,
          'stroke-dasharray': sr.dash || null, 'stroke-linejoin': 'round',
          'data-series': sr.name }, g);
      }
    }
    return y + height;
  }

  function drawPlot() {
    const width = Math.max(600, Math.floor(plotBox.clientWidth || 1000));
    plotBox.replaceChildren();
    const svg = s('svg', { width: width, 'data-t0': t0, 'data-t1': t1, 'data-left': LEFT,
      'data-right': RIGHT, role: 'img', 'aria-label': 'timeline plot' });
    plotBox.append(svg);
    const g = s('g', null, svg);
    // A band on top for the labels: the cursor's on the first line, the reset rules' on the
    // second, so they never cover each other.
    const band = 30;
    let y = band + 4;
    const gap = 10;

    // Rendered frames (only when not every frame has an image).
    if (imagedIndices.length && imagedIndices.length < frames.length) {
      s('text', { class: 'lane-label', x: 8, y: y + 9, text: 'rendered' }, g);
      for (const i of imagedIndices) {
        s('rect', { x: xOf(times[i], width) - 1.5, y: y + 2, width: 3, height: 9, rx: 1,
          fill: '#98a2b3', 'data-rendered': frames[i].frame }, g);
      }
      y += 14 + gap;
    }

    // Enable: one row per track, a bar where enabled.
    s('text', { class: 'lane-label', x: 8, y: y + 10, text: 'enabled' }, g);
    const row = 11;
    for (let t = 0; t < trackCount; ++t) {
      const yy = y + t * (row + 3);
      s('rect', { class: 'lane-bg', x: LEFT, y: yy, width: width - LEFT - RIGHT, height: row }, g);
      s('text', { x: LEFT - 6, y: yy + 9, 'text-anchor': 'end', text: 'T' + t }, g);
      let start = -1;
      const dt = frames.length > 1 ? (t1 - t0) / (frames.length - 1) : 1 / fps;
      for (let i = 0; i <= frames.length; ++i) {
        const on = i < frames.length && frames[i].tracks[t] && frames[i].tracks[t].enable &&
          frames[i].tracks[t].set !== null;
        if (on && start < 0) start = i;
        if (!on && start >= 0) {
          const xa = xOf(times[start] - (start === 0 ? 0 : dt / 2), width);
          const xb = xOf(i >= frames.length ? times[frames.length - 1] : times[i] - dt / 2, width);
          s('rect', { x: xa, y: yy + 1, width: Math.max(1, xb - xa), height: row - 2, rx: 2,
            fill: trackColor(t), opacity: 0.85 }, g);
          start = -1;
        }
      }
    }
    y += trackCount * (row + 3) + gap;

    const perTrack = (field) => {
      const out = [];
      for (let t = 0; t < trackCount; ++t) {
        // Earlier tracks drawn wider underneath, so equal values show every track's colour.
        out.push({ name: 'T' + t + ' ' + field, color: trackColor(t),
          width: 1.5 + 1.1 * (trackCount - 1 - t),
          values: frames.map((f) => (f.tracks[t] && f.tracks[t].set !== null ? f.tracks[t][field] :
            null)) });
      }
      return out;
    };
    y = chartLane(g, width, y, 70, 'weight', perTrack('weight'), 0, 1) + gap;
    y = chartLane(g, width, y, 70, 'speed', perTrack('speed'), 0, 1) + gap;
    y = chartLane(g, width, y, 96, view.positionMode === 'position' ? 'position (s)' :
      'periodic pos. (s)', perTrack(view.positionMode), 0, 0) + gap;
    const blends = frames.map((f) => f.priority_blend);
    if (blends.some((b) => b !== blends[0])) {
      y = chartLane(g, width, y, 50, 'priority blend', [{ name: 'blend', color: '#f59f00',
        values: blends }], 0, 1) + gap;
    }

    // Sequencer events: one row per event, a span from start to start + duration per
    // occurrence, a diamond for an instant event.
    if (eventHandles.length) {
      s('text', { class: 'lane-label', x: 8, y: y + 10, text: 'events' }, g);
      const erow = 13;
      eventHandles.forEach((handle, k) => {
        const e = eventDescs.get(handle);
        const yy = y + k * (erow + 2);
        s('rect', { class: 'lane-bg', x: LEFT, y: yy, width: width - LEFT - RIGHT, height: erow }, g);
        s('text', { x: LEFT - 6, y: yy + 10, 'text-anchor': 'end',
          text: '#' + handle + ' ' + e.type + (e.track === null ? '' : ' T' + e.track) }, g);
        const color = EVENT_COLORS[e.type] || '#475467';
        for (const occ of eventOccurrences.filter((o) => o.handle === handle)) {
          const xa = xOf(occ.startTime, width);
          const text = describeEvent(occ.desc);
          if (occ.desc.duration > 0) {
            const xb = xOf(occ.startTime + occ.desc.duration, width);
            const r = s('rect', { x: xa, y: yy + 1, width: Math.max(2, xb - xa), height: erow - 2,
              rx: 3, fill: color, opacity: 0.8, 'data-event': handle }, g);
            s('title', { text: text }, r);
          } else {
            const c = yy + erow / 2;
            const d = s('path', { d: 'M' + xa + ' ' + (c - 5) + 'L' + (xa + 5) + ' ' + c + 'L' + xa +
              ' ' + (c + 5) + 'L' + (xa - 5) + ' ' + c + 'Z', fill: color, 'data-event': handle }, g);
            s('title', { text: text }, d);
          }
          // The label after the span (or the diamond), in ink: it never hides in the bar.
          const xEnd = occ.desc.duration > 0 ? xOf(occ.startTime + occ.desc.duration, width) : xa;
          s('text', { x: xEnd + (occ.desc.duration > 0 ? 4 : 8), y: yy + 10,
            text: shortEvent(occ.desc) }, g);
        }
      });
      y += eventHandles.length * (erow + 2) + gap;
    }

    // Callback keys: a marker at the exact time each fired, labels staggered on three rows.
    if (callbacks.length) {
      s('text', { class: 'lane-label', x: 8, y: y + 20, text: 'callbacks' }, g);
      const lane = 40;
      s('rect', { class: 'lane-bg', x: LEFT, y: y, width: width - LEFT - RIGHT, height: lane }, g);
      const rowEnds = [-Infinity, -Infinity, -Infinity];
      callbacks.forEach((c) => {
        const x = xOf(c.time, width);
        const color = labelColor(cbLabel(c.cb));
        s('line', { x1: x, x2: x, y1: y, y2: y + lane, stroke: color, 'stroke-width': 1.5 }, g);
        const m = s('path', { d: 'M' + (x - 4.5) + ' ' + y + 'L' + (x + 4.5) + ' ' + y + 'L' + x +
          ' ' + (y + 7) + 'Z', fill: color, 'data-callback-time': c.time }, g);
        s('title', { text: cbLabel(c.cb) + ' at global time ' + exact(c.cb.global_time) +
          ' s (frame ' + c.frame + ')' }, m);
        // The first of three rows where the label fits after the previous one; none fits: the
        // marker's tooltip still names it.
        const label = s('text', { x: x + 3, y: y + 17, style: 'font-size:10px;fill:' + color,
          text: cbLabel(c.cb) }, g);
        const w = label.getComputedTextLength();
        const row = rowEnds.findIndex((end) => x + 3 >= end + 4);
        if (row < 0) { label.remove(); return; }
        label.setAttribute('y', y + 17 + row * 10);
        rowEnds[row] = x + 3 + w;
      });
      y += lane + gap;
    }

    // Time axis.
    const axisY = y;
    const ax = s('g', { class: 'axis' }, g);
    for (const v of ticks(t0, t1, Math.max(4, Math.floor((width - LEFT) / 90)))) {
      const x = xOf(v, width);
      s('line', { x1: x, x2: x, y1: 4, y2: axisY, stroke: '#f0f2f5' }, ax);
      s('text', { x: x, y: axisY + 14, 'text-anchor': 'middle', text: tickText(v) }, ax);
    }
    s('text', { class: 'lane-label', x: 8, y: axisY + 14, text: 'time (s)' }, g);
    g.insertBefore(ax, g.firstChild);

    // reset_time_at: a rule where ResetTime ran (after the frame whose global time reached it).
    for (const r of resets) {
      const x = xOf(r.time, width);
      s('line', { class: 'reset', x1: x, x2: x, y1: 2, y2: axisY }, g);
      const resetText = label((n) => 'ResetTime: global time ' + n(r.global) +
        ' s \u2265 reset_time_at ' + n(data.reset_time_at) + ' s');
      const resetLabel = s('text', { class: 'reset-label', x: x + 4, y: 26,
        text: resetText.text }, g);
      if (resetText.title) s('title', { text: resetText.title }, resetLabel);
    }
    if (data.reset_time_at !== null && resets.length === 0) {
      // Never reached in these frames: where it would be, in the first cycle, if in range.
      const t = data.reset_time_at + offset[0];
      if (t >= t0 && t <= t1) {
        const x = xOf(t, width);
        s('line', { class: 'reset', x1: x, x2: x, y1: 2, y2: axisY }, g);
        const atText = label((n) => 'reset_time_at ' + n(data.reset_time_at) + ' s');
        const atLabel = s('text', { class: 'reset-label', x: x + 4, y: 26, text: atText.text }, g);
        if (atText.title) s('title', { text: atText.title }, atLabel);
      }
    }

    const height = axisY + 22;
    svg.setAttribute('height', height);
    svg.setAttribute('viewBox', '0 0 ' + width + ' ' + height);
    const hover = s('line', { class: 'hover', x1: -10, x2: -10, y1: 0, y2: axisY, visibility: 'hidden' }, g);
    const cursor = s('line', { class: 'cursor', id: 'plot-cursor', x1: 0, x2: 0, y1: band, y2: axisY }, g);
    const cursorLabel = s('text', { class: 'cursor-label', x: 0, y: 12, text: '' }, g);
    const hoverLabel = s('text', { class: 'hover-label', x: width - RIGHT, y: 12,
      'text-anchor': 'end', text: '' }, g);
    plot = { svg: svg, width: width, cursor: cursor, cursorLabel: cursorLabel, hover: hover };

    svg.addEventListener('click', (ev) => {
      const t = tOf(svgX(svg, ev), width);
      seek(nearestIndex(t));
    });
    svg.addEventListener('mousemove', (ev) => {
      const x = svgX(svg, ev);
      if (x < LEFT || x > width - RIGHT) { hover.setAttribute('visibility', 'hidden'); return; }
      hover.setAttribute('x1', x);
      hover.setAttribute('x2', x);
      hover.setAttribute('visibility', 'visible');
      const t = tOf(x, width);
      const i = nearestIndex(t);
      svg.dataset.hoverFrame = frames[i].frame;
      hoverLabel.textContent = 't \u2248 ' + tickText(t) + ' s \u2192 click for frame ' +
        frames[i].frame + ' (t = ' + show(frames[i].time) + ' s)';
    });
    svg.addEventListener('mouseleave', () => {
      hover.setAttribute('visibility', 'hidden');
      hoverLabel.textContent = '';
    });
    placeCursor(view.index);
    for (const l of plotListeners) l(svg, (t) => xOf(t, width));

    const note = document.getElementById('plot-note');
    const noteText = label((n) => 'Lines are sampled at the frames (' + n(fps) + ' fps). ' +
      'Event spans and callback markers are at their exact times' + (resets.length ?
      '; each ResetTime re-arms the events, so they recur.' : '.') +
      ' Click anywhere to seek to the nearest frame.');
    note.textContent = noteText.text;
    note.title = noteText.title || '';
  }

  function svgX(svg, ev) {
    const r = svg.getBoundingClientRect();
    return (ev.clientX - r.left) * (Number(svg.getAttribute('width')) / r.width);
  }

  function placeCursor(i) {
    if (!plot) return;
    const x = xOf(times[i], plot.width);
    plot.cursor.setAttribute('x1', x);
    plot.cursor.setAttribute('x2', x);
    plot.cursor.dataset.frame = frames[i].frame;
    const label = 'frame ' + frames[i].frame;
    plot.cursorLabel.textContent = label;
    const right = x > plot.width - 120;
    plot.cursorLabel.setAttribute('x', right ? x - 5 : x + 5);
    plot.cursorLabel.setAttribute('text-anchor', right ? 'end' : 'start');
  }

  function describeEvent(e) {
    let v = e.type === 'enable' ? (e.value ? 'enable' : 'disable') :
      e.type + ' \u2192 ' + exact(e.value);
    if (e.track !== null) v = 'track ' + e.track + ': ' + v;
    v += ' at ' + exact(e.start) + ' s';
    if (e.duration > 0) v += ' over ' + exact(e.duration) + ' s (' + (transitions.get(e.handle) ||
      '') + ')';
    return v;
  }

  function shortEvent(e) {
    if (e.type === 'enable') return e.value ? 'on' : 'off';
    return '\u2192 ' + show(e.value) + (e.duration > 0 && transitions.get(e.handle) ?
      ' ' + (transitions.get(e.handle) === 'linear' ? 'linear' : 'ease') : '');
  }

  // ---- outputs -----------------------------------------------------------------------------

  // D3DX's yaw (about Y), pitch (about X), roll (about Z) in degrees: the rotation is
  // roll, then pitch, then yaw (D3DXMatrixRotationYawPitchRoll). From the quaternion's matrix
  // R = Ry(yaw) Rx(pitch) Rz(roll) (column vectors): pitch = asin(-R12), yaw = atan2(R02, R22),
  // roll = atan2(R10, R11); at pitch = ±90° roll is folded into yaw.
  function eulerDeg(q) {
    const n = Math.hypot(q[0], q[1], q[2], q[3]) || 1;
    const x = q[0] / n, y = q[1] / n, z = q[2] / n, w = q[3] / n;
    const r02 = 2 * (x * z + y * w), r22 = 1 - 2 * (x * x + y * y);
    const r10 = 2 * (x * y + z * w), r11 = 1 - 2 * (x * x + z * z);
    const r12 = 2 * (y * z - x * w);
    const r00 = 1 - 2 * (y * y + z * z), r20 = 2 * (x * z - y * w);
    const deg = 180 / Math.PI;
    const sp = Math.max(-1, Math.min(1, -r12));
    if (Math.abs(sp) > 0.999999) {
      return [Math.atan2(-r20, r00) * deg, Math.asin(sp) * deg, 0];
    }
    return [Math.atan2(r02, r22) * deg, Math.asin(sp) * deg, Math.atan2(r10, r11) * deg];
  }

  // Yaw / pitch / roll over time without the jumps of their principal values: atan2 wraps yaw
  // and roll at ±180°, and as a rotation carries pitch past ±90° asin folds it back while yaw
  // and roll jump by 180°. Each frame takes, of the triples that describe its rotation —
  // (yaw, pitch, roll) and (yaw + 180°, 180° − pitch, roll + 180°), each angle plus any whole
  // turn — the one nearest the previous frame's (the first frame keeps its principal values).
  // Only the plotted angles change: the quaternions on the page and in data.js are as mixed.
  function unwrapEuler(list) {
    const out = [];
    for (const e of list) {
      const prev = out.length ? out[out.length - 1] : null;
      if (prev === null) {
        out.push(e.slice());
        continue;
      }
      let best = null;
      let bestDistance = Infinity;
      for (const c of [e, [e[0] + 180, 180 - e[1], e[2] + 180]]) {
        const near = c.map((a, k) => a - 360 * Math.round((a - prev[k]) / 360));
        const distance = near.reduce((sum, a, k) => sum + Math.abs(a - prev[k]), 0);
        if (distance < bestDistance) {
          best = near;
          bestDistance = distance;
        }
      }
      out.push(best);
    }
    return out;
  }

  const outputCharts = [];  // {svg, width, cursor}
  const OUTPUT_LEFT = 56;

  function drawOutputs() {
    const card = document.getElementById('outputs-card');
    const box = document.getElementById('outputs');
    box.replaceChildren();
    outputCharts.length = 0;
    if (!data.outputs || data.outputs.length === 0) {
      box.append(h('p', { class: 'empty', text: 'No per-output curves on this page: ask for ' +
        'them with --outputs NAME,\u2026 (the names are the model\u2019s animated frames).' }));
      card.classList.add('quiet');
      return;
    }
    for (const out of data.outputs) {
      const block = h('div', { class: 'output-block', 'data-output': out.name });
      block.append(h('h3', { text: out.name }));
      const current = h('div', { class: 'table-wrap' }, h('table', { class: 'data compact values',
        'data-output-values': out.name }));
      block.append(current);
      const grid = h('div', { class: 'output-grid' });
      block.append(grid);
      const euler = unwrapEuler(out.rotation.map(eulerDeg));
      const comp = (arr, k) => arr.map((v) => v[k]);
      const xyz = ['#d92d20', '#0ca678', '#2f6fde', '#475467'];
      const charts = [
        ['scale S', ['x', 'y', 'z'], [0, 1, 2].map((k) => comp(out.scale, k))],
        ['rotation R: yaw / pitch / roll (\u00b0)', ['yaw (Y)', 'pitch (X)', 'roll (Z)'],
          [0, 1, 2].map((k) => comp(euler, k))],
        ['rotation R: quaternion', ['x', 'y', 'z', 'w'], [0, 1, 2, 3].map((k) => comp(out.rotation, k))],
        ['translation T', ['x', 'y', 'z'], [0, 1, 2].map((k) => comp(out.translation, k))],
      ];
      for (const [title, names, values] of charts) {
        const cell = h('div', { class: 'output-chart' });
        grid.append(cell);
        cell.append(h('div', { class: 'legend' }, h('b', { text: title + '  ' }),
          ...names.map((n, k) => h('span', null, h('span', { class: 'swatch',
            style: 'background:' + xyz[k] }), n))));
        const holder = h('div', { class: 'plot' });
        cell.append(holder);
        outputCharts.push({ holder: holder, names: names, values: values, colors: xyz,
          title: title });
      }
      box.append(block);
      out.euler = euler;
    }
    layoutOutputCharts();
  }

  function layoutOutputCharts() {
    for (const c of outputCharts) {
      const width = Math.max(300, Math.floor(c.holder.clientWidth || 500));
      c.holder.replaceChildren();
      const svg = s('svg', { width: width, height: 130, viewBox: '0 0 ' + width + ' 130' });
      c.holder.append(svg);
      const g = s('g', null, svg);
      const series = c.values.map((v, k) => ({ name: c.names[k], color: c.colors[k], values: v,
        width: 1.4 }));
      const bottom = chartLane(g, width, 6, 100, '', series, 0, 0, OUTPUT_LEFT);
      for (const v of ticks(t0, t1, Math.max(3, Math.floor((width - OUTPUT_LEFT) / 90)))) {
        s('text', { x: xOf(v, width, OUTPUT_LEFT), y: bottom + 14, 'text-anchor': 'middle',
          text: tickText(v) }, g);
      }
      const cursor = s('line', { class: 'cursor', x1: 0, x2: 0, y1: 6, y2: bottom }, g);
      c.svg = svg;
      c.width = width;
      c.cursor = cursor;
      svg.addEventListener('click', (ev) => seek(nearestIndex(tOf(svgX(svg, ev), width,
        OUTPUT_LEFT))));
    }
    placeOutputCursors(view.index);
  }

  function placeOutputCursors(i) {
    for (const c of outputCharts) {
      if (!c.cursor) continue;
      const x = xOf(times[i], c.width, OUTPUT_LEFT);
      c.cursor.setAttribute('x1', x);
      c.cursor.setAttribute('x2', x);
    }
    for (const out of data.outputs || []) {
      const table = document.querySelector('table[data-output-values="' + CSS.escape(out.name) + '"]');
      if (!table) continue;
      table.replaceChildren();
      const row = (name, field, values, unit) => {
        const td = valueCell('td', field, values, { class: 'num' });
        td.textContent = values.map(show).join(',  ') + (unit || '');
        table.append(h('tr', null, h('th', { text: name }), td));
      };
      row('S', 'scale', out.scale[i]);
      row('R quaternion (x, y, z, w)', 'rotation', out.rotation[i]);
      row('R yaw, pitch, roll', 'euler', out.euler[i], '  \u00b0');
      row('T', 'translation', out.translation[i]);
    }
  }

  // ---- compressed sets ---------------------------------------------------------------------

  const COMPRESSION_LEFT = 70;
  const compressionCharts = [];

  // "1 234 567": byte counts read at a glance.
  function bytesText(n) {
    return String(n).replace(/\B(?=(\d{3})+(?!\d))/g, '\u2009');
  }

  function drawCompression() {
    const card = document.getElementById('compression-card');
    const box = document.getElementById('compression');
    box.replaceChildren();
    compressionCharts.length = 0;
    const sets = data.compression || [];
    card.hidden = sets.length === 0;
    for (const c of sets) {
      const block = h('div', { class: 'compression-block', 'data-set': c.set });
      block.append(h('h3', { text: setName(c.set) + '  (' + c.field + ')' }));
      const ratio = c.bytes_after > 0 ? c.bytes_before / c.bytes_after : 0;
      const worst = c.max_output === null ? '' : ' on ' + c.max_output;
      block.append(h('p', Object.assign({ class: 'report', 'data-report': c.set },
        label((f) => (c.lossiness === null ? 'error bound ' : 'lossiness ' + f(c.lossiness) +
          ' \u2192 bound ') + f(c.bound) + ' model units (virtual vertices ' +
          f(c.shell_distance) + ' from each joint; model size ' + f(c.model_size) + ')' +
          ' \u00b7 ' + bytesText(c.bytes_before) + ' \u2192 ' + bytesText(c.bytes_after) +
          ' bytes (' + f(ratio) + '\u00d7)' + ' \u00b7 max error ' + f(c.max) +
          ' (99th percentile ' + f(c.p99) + ') at ' + f(c.max_time) + ' s' + worst))));
      const holder = h('div', { class: 'plot' });
      block.append(holder);
      // Per output, worst first; outputs that never move are counted, not listed.
      const moved = c.outputs.filter((o) => o.max > 0).sort((a, b) => b.max - a.max);
      const table = h('table', { class: 'data compact', 'data-compression-table': c.set });
      table.append(h('tr', null, h('th', { text: 'output' }), h('th', { class: 'num', text: 'max' }),
        h('th', { class: 'num', text: '99th percentile' }), h('th', { class: 'num', text: 'at (s)' })));
      for (const o of moved) {
        table.append(h('tr', { 'data-output': o.name }, h('td', { text: o.name }),
          h('td', numAttrs(o.max)), h('td', numAttrs(o.p99)), h('td', numAttrs(o.max_time))));
      }
      const still = c.outputs.length - moved.length;
      block.append(h('div', { class: 'table-wrap scroll' }, table));
      if (still > 0) {
        block.append(h('p', { class: 'note', text: still + ' output' + (still === 1 ? '' : 's') +
          ' without error (no animation moves them or a parent of theirs).' }));
      }
      box.append(block);
      compressionCharts.push({ set: c, holder: holder, outputs: moved });
    }
    layoutCompressionCharts();
  }

  function layoutCompressionCharts() {
    for (const chart of compressionCharts) {
      const c = chart.set;
      const width = Math.max(400, Math.floor(chart.holder.clientWidth || 900));
      const height = 180, top = 8;
      chart.holder.replaceChildren();
      const svg = s('svg', { width: width, height: height + 26, role: 'img',
        'aria-label': 'error of ' + setName(c.set) + ' against its original' });
      chart.holder.append(svg);
      const g = s('g', null, svg);
      const span = c.times.length > 0 ? Math.max(c.period, c.times[c.times.length - 1]) : c.period;
      const xOfT = (t) => COMPRESSION_LEFT + (span > 0 ? t / span : 0) *
        (width - COMPRESSION_LEFT - RIGHT);
      const hi = Math.max(c.bound, c.max) * 1.08 || 1;
      const yOf = (v) => top + height - v / hi * height;
      s('rect', { class: 'lane-bg', x: COMPRESSION_LEFT, y: top,
        width: width - COMPRESSION_LEFT - RIGHT, height: height }, g);
      for (const v of ticks(0, hi, 4)) {
        s('line', { x1: COMPRESSION_LEFT, x2: width - RIGHT, y1: yOf(v), y2: yOf(v),
          stroke: '#eaecf0' }, g);
        s('text', { x: COMPRESSION_LEFT - 6, y: yOf(v) + 3.5, 'text-anchor': 'end',
          text: tickText(v) }, g);
      }
      for (const v of ticks(0, span, Math.max(3, Math.floor((width - COMPRESSION_LEFT) / 90)))) {
        s('text', { x: xOfT(v), y: top + height + 16, 'text-anchor': 'middle',
          text: tickText(v) }, g);
      }
      chart.outputs.forEach((o, k) => {
        let d = '';
        o.errors.forEach((v, i) => {
          d += (i ? 'L' : 'M') + xOfT(c.times[i]).toFixed(2) + ' ' + yOf(v).toFixed(2);
        });
        const path = s('path', { d: d, fill: 'none', stroke: COLORS[k % COLORS.length],
          'stroke-width': k === 0 ? 2 : 1, 'stroke-linejoin': 'round', 'data-output': o.name,
          opacity: k === 0 ? 1 : 0.75 }, g);
        s('title', { text: o.name + ': max ' + show(o.max) + ' at ' + show(o.max_time) + ' s' },
          path);
      });
      s('line', { class: 'bound', x1: COMPRESSION_LEFT, x2: width - RIGHT, y1: yOf(c.bound),
        y2: yOf(c.bound), stroke: '#d92d20', 'stroke-dasharray': '6 4', 'data-bound': c.bound }, g);
      s('text', { x: width - RIGHT - 4, y: yOf(c.bound) - 4, 'text-anchor': 'end',
        fill: '#d92d20', text: 'bound ' + show(c.bound) }, g);
      chart.cursor = s('line', { class: 'cursor', x1: 0, x2: 0, y1: top, y2: top + height }, g);
      chart.xOfT = xOfT;
    }
    placeCompressionCursors(view.index);
  }

  // The cursor at the periodic position of the first track that plays the set in frame i;
  // hidden when none does.
  function placeCompressionCursors(i) {
    for (const chart of compressionCharts) {
      if (!chart.cursor) continue;
      const track = frames[i].tracks.find((t) => t.set === chart.set.set &&
        t.periodic_position !== null);
      chart.cursor.style.display = track ? '' : 'none';
      chart.cursor.dataset.position = track ? String(track.periodic_position) : '';
      if (!track) continue;
      const x = chart.xOfT(track.periodic_position);
      chart.cursor.setAttribute('x1', x);
      chart.cursor.setAttribute('x2', x);
    }
  }

  // ---- tables ------------------------------------------------------------------------------

  function drawEventsTable() {
    const table = document.getElementById('events-table');
    if (eventDescs.size === 0) {
      table.append(h('tbody', null, h('tr', null, h('td', { class: 'empty',
        text: 'The scene keys no sequencer events.' }))));
      return;
    }
    table.append(h('thead', null, h('tr', null, ...['#', 'type', 'track', 'value', 'start (s)',
      'duration (s)', 'transition', 'at t (s)', 'frame'].map((t, k) =>
      h('th', { class: k === 3 || k === 4 || k === 5 || k === 7 ? 'num' : null, text: t })))));
    const body = h('tbody');
    const rows = eventOccurrences.slice().sort((a, b) => a.startTime - b.startTime ||
      a.handle - b.handle);
    for (const occ of rows) {
      const e = occ.desc;
      body.append(h('tr', { 'data-event': e.handle, 'data-frame': frames[occ.index].frame },
        h('td', { text: String(e.handle) }),
        h('td', null, h('span', { class: 'swatch', style: 'background:' +
          (EVENT_COLORS[e.type] || '#475467') }), e.type),
        h('td', { text: e.track === null ? '\u2014' : String(e.track) }),
        h('td', numAttrs(e.value)),
        h('td', numAttrs(e.start)),
        h('td', numAttrs(e.duration)),
        h('td', { text: e.duration > 0 ? (transitions.get(e.handle) || '') : '\u2014' }),
        h('td', numAttrs(occ.startTime)),
        h('td', null, frameLink(frames[occ.index].frame))));
    }
    // Events that never left "pending" in these frames.
    for (const [handle, e] of eventDescs) {
      if (eventOccurrences.some((o) => o.handle === handle)) continue;
      body.append(h('tr', { class: 'dim', 'data-event': handle },
        h('td', { text: String(handle) }), h('td', { text: e.type }),
        h('td', { text: e.track === null ? '\u2014' : String(e.track) }),
        h('td', numAttrs(e.value)), h('td', numAttrs(e.start)),
        h('td', numAttrs(e.duration)),
        h('td', { text: e.duration > 0 ? (transitions.get(handle) || '') : '\u2014' }),
        h('td', { colspan: 2, class: 'empty', text: 'not reached in these frames' })));
    }
    table.append(body);
  }

  function drawCallbacksTable() {
    const table = document.getElementById('callbacks-table');
    if (callbacks.length === 0) {
      table.append(h('tbody', null, h('tr', null, h('td', { class: 'empty',
        text: 'No callback key fired in these frames.' }))));
      return;
    }
    table.append(h('thead', null, h('tr', null, ...['frame', 'label', 'track', 'set',
      'global time (s)', 'position (s)', 'at t (s)'].map((t, k) =>
      h('th', { class: k >= 4 ? 'num' : null, text: t })))));
    const body = h('tbody');
    for (const c of callbacks) {
      body.append(h('tr', { 'data-frame': c.frame },
        h('td', null, frameLink(c.frame)),
        h('td', { class: 'nowrap' }, h('span', { class: 'swatch', style: 'background:' +
          labelColor(cbLabel(c.cb)) }), cbLabel(c.cb)),
        h('td', { text: String(c.cb.track) }),
        h('td', { text: setName(c.cb.set) }),
        h('td', numAttrs(c.cb.global_time)),
        h('td', numAttrs(c.cb.position)),
        h('td', numAttrs(c.time))));
    }
    table.append(body);
  }

  function drawModel() {
    const box = document.getElementById('model');
    const info = data.info;
    if (!info) {
      box.append(h('p', { class: 'empty', text: 'No model report on this page.' }));
      return;
    }
    const grid = h('div', { class: 'model-grid' });
    box.append(grid);
    const left = h('div');
    const right = h('div');
    grid.append(left, right);

    const kv = h('dl', { class: 'kv' });
    const add = (k, v) => kv.append(h('dt', { text: k }), h('dd', { text: v }));
    add('file', info.file);
    add('format', info.format.name + ' ' + info.format.version + ', ' + info.format.float_bits +
      '-bit floats, ' + info.format.file_bytes + ' bytes');
    add('frames', info.frames.total + ' (' + info.frames.named + ' named)');
    add('meshes', info.meshes.total + ' (' + info.meshes.skinned + ' skinned), ' +
      info.meshes.vertices + ' vertices, ' + info.meshes.triangles + ' triangles');
    add('materials', String(info.materials));
    left.append(h('h3', { text: 'File' }), kv);

    // The hierarchy, from frame_tree's parent indices (parents come first).
    left.append(h('h3', { text: 'Hierarchy' }));
    const tree = info.frame_tree || [];
    const meshes = info.mesh_list || [];
    if (tree.length === 0) {
      left.append(h('p', { class: 'empty', text: 'This report has no frame tree.' }));
    } else {
      const items = tree.map((f, i) => {
        const li = h('li', { 'data-frame-index': i });
        li.append(h('span', { class: 'fname' + (f.name === '' ? ' unnamed' : ''),
          text: f.name === '' ? '(unnamed)' : f.name }));
        if (f.synthetic) li.append(h('span', { class: 'synthetic', text: 'meshes outside frames' }));
        const own = meshes.filter((m) => m.frame === i);
        for (const m of own) {
          li.append(h('span', { class: 'mesh', title: m.vertices + ' vertices, ' + m.triangles +
            ' triangles' + (m.skin_weights ? ', ' + m.skin_weights + ' skin weights' : ''),
            text: '\u25a3 ' + (m.name || 'mesh') + ' (' + m.triangles + ' tris' +
              (m.skin_weights ? ', skinned' : '') + ')' }));
        }
        if (own.length === 0 && f.meshes > 0) {
          li.append(h('span', { class: 'mesh', text: f.meshes + ' mesh' + (f.meshes > 1 ? 'es' : '') }));
        }
        return li;
      });
      const root = h('ul', { class: 'tree' });
      const lists = new Map();
      tree.forEach((f, i) => {
        const parentList = f.parent === null ? root : (() => {
          if (!lists.has(f.parent)) {
            const ul = h('ul');
            lists.set(f.parent, ul);
            items[f.parent].append(ul);
          }
          return lists.get(f.parent);
        })();
        parentList.append(items[i]);
      });
      left.append(root);
    }

    right.append(h('h3', { text: 'Animation sets' }));
    const sets = h('table', { class: 'data', id: 'sets-table' });
    sets.append(h('thead', null, h('tr', null, ...['set', 'period (s)', 'period (ticks)',
      'ticks / s', 'playback', 'animations', 'keys S / R / T', 'key types', 'from'].map((t, k) =>
      h('th', { class: k === 0 || k === 4 || k >= 7 ? null : 'num', text: t })))));
    const sb = h('tbody');
    for (const st of info.animation_sets) {
      sb.append(h('tr', { 'data-set': st.name },
        h('td', { class: st.name === '' ? 'empty' : null, text: setName(st.name) }),
        h('td', numAttrs(st.period_s)),
        h('td', numAttrs(st.period_ticks)),
        h('td', numAttrs(st.ticks_per_second, (st.ticks_per_second_defaulted ? ' (default)' : '') +
          (st.ticks_per_second_overridden ? ' (override)' : ''))),
        h('td', { text: st.playback }),
        h('td', { class: 'num', text: String(st.animations) }),
        h('td', { class: 'num', text: st.keys.scale + ' / ' + st.keys.rotation + ' / ' +
          st.keys.translation }),
        h('td', { text: st.key_types.join(', ') }),
        // The animation file it came from, as given (a scene's resolved against its folder).
        h('td', st.file === null || st.file === undefined ?
          { class: 'empty', text: 'the model' } : { 'data-field': 'file', text: st.file })));
    }
    if (info.animation_sets.length === 0) {
      sb.append(h('tr', null, h('td', { colspan: 9, class: 'empty', text: 'no animation sets' })));
    }
    sets.append(sb);
    right.append(h('div', { class: 'table-wrap' }, sets));
    right.append(h('p', { class: 'note', text: 'As the file defines them; the scene may set ' +
      'another playback type or add callback keys (see the tracks above).' }));

    right.append(h('h3', { text: 'Loader warnings' }));
    if (info.warnings.length === 0) {
      right.append(h('p', { class: 'empty', text: 'none' }));
    } else {
      right.append(h('ul', { class: 'warnings' }, ...info.warnings.map((w) =>
        h('li', null, h('b', { text: w.kind + ': ' }), w.message))));
    }
  }

  function drawLegend() {
    const legend = document.getElementById('track-legend');
    for (let t = 0; t < trackCount; ++t) {
      const set = frames[0].tracks[t].set;
      legend.append(h('span', null, h('span', { class: 'swatch', style: 'background:' +
        trackColor(t) }), 'T' + t + ' ' + (set === null ? '(empty)' : setName(set))));
    }
  }

  // ---- seeking and playing -----------------------------------------------------------------

  function seek(i) {
    i = Math.max(0, Math.min(frames.length - 1, i | 0));
    view.index = i;
    scrubber.value = String(i);
    showImage(i);
    drawReadout(i);
    drawState(i);
    placeCursor(i);
    placeOutputCursors(i);
    placeCompressionCursors(i);
    document.body.dataset.frame = frames[i].frame;
    for (const l of listeners) l(i);
  }

  function seekFrame(frame) {
    if (frameIndex.has(frame)) seek(frameIndex.get(frame));
  }

  const playButton = document.getElementById('play');
  let lastTick = 0;
  let carry = 0;

  function setPlaying(on) {
    view.playing = on;
    playButton.innerHTML = on ? '&#10074;&#10074;' : '&#9654;';
    playButton.setAttribute('aria-label', on ? 'Pause' : 'Play');
    if (on) {
      if (view.index >= frames.length - 1) seek(0);
      lastTick = performance.now();
      carry = 0;
      if (data.movie && !images.has(frames[view.index].frame)) {
        movie.playbackRate = view.speed;
        movie.play().catch(() => {});
      }
      requestAnimationFrame(tick);
    } else {
      movie.pause();
    }
  }

  // Steps at the timeline's fps (times the speed), however often the browser paints.
  function tick(now) {
    if (!view.playing) return;
    carry += (now - lastTick) / 1000 * fps * view.speed;
    lastTick = now;
    const steps = Math.floor(carry);
    if (steps > 0) {
      carry -= steps;
      if (view.index + steps > frames.length - 1) {
        seek(frames.length - 1);
        setPlaying(false);
        return;
      }
      seek(view.index + steps);
    }
    requestAnimationFrame(tick);
  }

  function onKey(ev) {
    const tag = ev.target && ev.target.tagName;
    if (tag === 'SELECT' || tag === 'TEXTAREA' || (tag === 'INPUT' && ev.target.type !== 'range')) {
      return;
    }
    const step = ev.shiftKey ? 10 : 1;
    if (ev.key === 'ArrowRight') { seek(view.index + step); ev.preventDefault(); }
    else if (ev.key === 'ArrowLeft') { seek(view.index - step); ev.preventDefault(); }
    else if (ev.key === 'Home') { seek(0); ev.preventDefault(); }
    else if (ev.key === 'End') { seek(frames.length - 1); ev.preventDefault(); }
    else if (ev.key === ' ' || ev.code === 'Space') { setPlaying(!view.playing); ev.preventDefault(); }
  }

  function frameFromUrl() {
    const fromQuery = new URLSearchParams(location.search).get('frame');
    const hash = /(?:^#|&)frame=(-?\d+)/.exec(location.hash);
    const text = hash ? hash[1] : fromQuery;
    if (text === null || text === undefined || !/^-?\d+$/.test(text)) return null;
    return Number(text);
  }

  function start() {
    drawHeader();
    drawLegend();
    scrubber.max = String(frames.length - 1);
    scrubber.addEventListener('input', () => seek(Number(scrubber.value)));
    document.getElementById('prev').addEventListener('click', () => seek(view.index - 1));
    document.getElementById('next').addEventListener('click', () => seek(view.index + 1));
    playButton.addEventListener('click', () => setPlaying(!view.playing));
    document.getElementById('speed').addEventListener('change', (ev) => {
      view.speed = Number(ev.target.value);
      movie.playbackRate = view.speed;
    });
    document.getElementById('position-mode').addEventListener('change', (ev) => {
      view.positionMode = ev.target.value;
      drawPlot();
    });
    document.addEventListener('keydown', onKey);
    // Links to frames (tables, placeholders) seek in place instead of reloading.
    document.addEventListener('click', (ev) => {
      const a = ev.target.closest && ev.target.closest('a[data-frame]');
      if (!a) return;
      ev.preventDefault();
      seekFrame(Number(a.dataset.frame));
      document.getElementById('main').scrollIntoView({ behavior: 'smooth' });
    });
    movie.addEventListener('timeupdate', () => {
      if (!view.playing || !data.movie) return;
      const frame = data.movie.first_frame + Math.floor(movie.currentTime * fps);
      if (frameIndex.has(frame)) seek(frameIndex.get(frame));
    });
    window.addEventListener('hashchange', () => {
      const f = frameFromUrl();
      if (f !== null) seekFrame(f);
    });

    drawPlot();
    drawOutputs();
    drawCompression();
    drawEventsTable();
    drawCallbacksTable();
    drawModel();

    const wanted = frameFromUrl();
    seek(wanted !== null && frameIndex.has(wanted) ? frameIndex.get(wanted) : 0);

    let resizeTimer = 0;
    window.addEventListener('resize', () => {
      clearTimeout(resizeTimer);
      resizeTimer = setTimeout(() => {
        drawPlot();
        layoutOutputCharts();
        layoutCompressionCharts();
      }, 100);
    });

    window.xanimPageView = {
      seek: (frame) => seekFrame(frame),
      frame: () => frames[view.index].frame,
      index: () => view.index,
      // For split.js (the range editor) and other add-ons: follow seeks and plot redraws (the
      // plot listener is called at once if the plot is drawn), and stop playback.
      onSeek: (fn) => { listeners.push(fn); },
      onPlot: (fn) => {
        plotListeners.push(fn);
        if (plot) fn(plot.svg, (t) => xOf(t, plot.width));
      },
      pause: () => { if (view.playing) setPlaying(false); },
    };
    document.body.dataset.ready = '1';
  }

  start();
})();

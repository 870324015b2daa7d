// The range editor of an xanim behaviour page (issue 27: Lab 10.2's splitter as people use it).
// Drawn when data.js has "split" (`xanim page MODEL.x --split`, scenes/page/split_editor.h):
// mark clip ranges on the frames, loop each, and get the exact `xanim split` command and the
// ranges.json (schema xanim-split/1, scenes/file/SPLIT-JSON.md) that `xanim split --ranges`
// takes. Plain browser JavaScript, no network (works from file://).
//
// window.xanimSplit.check(ranges, rules) is anim/xfile/split.h's check_split_ranges rule for
// rule and message for message (tests/anim/xfile/split_cases.json runs through both).
//
// A range is [start, end) in whole ticks of the set's local time (the track's periodic
// position): the set split cuts loops, so its time end − start is its time 0 again and a set
// played at the page's fps shows the frames whose local time is in [start, end). Marking in at
// frame i gives start = time(i); marking out at frame o (the last frame the loop shows) gives
// end = time(o) + one frame. Snapping: frames (default), the set's key times, or whole ticks.

(function () {
  'use strict';

  // ---- the rules (mirror of check_split_ranges) ---------------------------------------------

  // printf's "%g": 6 significant digits, trailing zeros dropped, exponent form below 1e-4 and
  // from 1e6 (base/number_text.h's format_g).
  function formatG(v) {
    if (Number.isNaN(v)) return 'nan';
    if (!Number.isFinite(v)) return v > 0 ? 'inf' : '-inf';
    if (v === 0) return Object.is(v, -0) ? '-0' : '0';
    const strip = (t) => (t.includes('.') ? t.replace(/0+$/, '').replace(/\.$/, '') : t);
    const [mantissa, exponent] = v.toExponential(5).split('e');
    const x = Number(exponent);
    if (x < -4 || x >= 6) {
      return strip(mantissa) + 'e' + (x < 0 ? '-' : '+') + String(Math.abs(x)).padStart(2, '0');
    }
    return strip(v.toFixed(5 - x));
  }

  const isXName = (name) => /^[A-Za-z_][A-Za-z0-9_-]*$/.test(name);

  // One '_' per character that is not [A-Za-z0-9_-] (a code point, as a UTF-8 sequence in C++);
  // a leading digit or '-' gets a '_' before it.
  function xNameFix(name) {
    let out = '';
    for (const ch of name) out += /^[A-Za-z0-9_-]$/.test(ch) ? ch : '_';
    return /^[0-9-]/.test(out) ? '_' + out : out;
  }

  const ticksText = (t) => (Number.isInteger(t) && Math.abs(t) < 1e15 ? String(t) :
    String(Number(t.toPrecision(9))));

  // ranges: [{name, start_ticks, end_ticks}]; rules: {ticks_per_second, period_ticks,
  // kept_names, allow_empty (optional, false)}. Returns [{kind, range, other, message, fix}] in check_split_ranges' order.
  function check(ranges, rules) {
    const out = [];
    const tps = rules.ticks_per_second;
    const when = (t) => ticksText(t) + ' ticks (' + formatG(t / tps) + ' s)';
    const label = (i) => 'range ' + (i + 1) + (ranges[i].name === '' ? '' : " '" +
      ranges[i].name + "'");
    const add = (kind, range, other, message, fix) =>
      out.push({ kind: kind, range: range, other: other, message: message, fix: fix || '' });
    if (ranges.length === 0) add('no_ranges', 0, 0, 'no ranges');
    ranges.forEach((r, i) => {
      if (r.name === '') {
        add('no_name', i, 0, label(i) + ' has no name');
      } else {
        if (!isXName(r.name)) {
          const fix = xNameFix(r.name);
          add('bad_name', i, 0, label(i) + ': not an .X name (letters, digits, _ and -, not ' +
            "starting with a digit or -); '" + fix + "' is one", fix);
        }
        const earlier = ranges.findIndex((o, j) => j < i && o.name === r.name);
        if (earlier >= 0) {
          add('name_clash', i, earlier, label(i) + ': range ' + (earlier + 1) +
            ' has that name too');
        } else if (rules.kept_names.includes(r.name)) {
          add('name_taken', i, 0, label(i) + ': the file keeps a set of that name');
        }
      }
      if (r.end_ticks < r.start_ticks) {
        add('reversed', i, 0, label(i) + ' ends at ' + when(r.end_ticks) +
          ', before it starts at ' + when(r.start_ticks));
      } else if (r.end_ticks === r.start_ticks && !rules.allow_empty) {
        add('empty', i, 0, label(i) + ' is empty: it starts and ends at ' + when(r.start_ticks));
      }
      if (r.start_ticks < 0) {
        add('before_zero', i, 0, label(i) + ' starts at ' + when(r.start_ticks) + ', before 0');
      }
      if (r.end_ticks > rules.period_ticks) {
        add('past_period', i, 0, label(i) + ' ends at ' + when(r.end_ticks) +
          ", past the set's period of " + when(rules.period_ticks));
      }
      for (let j = 0; j < i; ++j) {
        const o = ranges[j];
        const from = Math.max(r.start_ticks, o.start_ticks);
        const to = Math.min(r.end_ticks, o.end_ticks);
        if (r.start_ticks < o.end_ticks && o.start_ticks < r.end_ticks && from < to) {
          add('overlap', i, j, label(j) + ' and ' + label(i) + ' overlap: ' + ticksText(from) +
            '-' + ticksText(to) + ' ticks (' + formatG(from / tps) + '-' + formatG(to / tps) +
            ' s) is in both');
        }
      }
    });
    return out;
  }

  const api = { check: check, isXName: isXName, xNameFix: xNameFix, formatG: formatG };
  window.xanimSplit = api;

  const data = window.xanimPage;
  const page = window.xanimPageView;
  const sp = data && data.split;
  if (!sp || !page || !data.timeline || !data.timeline.frames.length) return;

  // ---- the set and the frames -----------------------------------------------------------------

  const card = document.getElementById('split-card');
  const frames = data.timeline.frames;
  const fps = data.timeline.fps;
  const tps = sp.ticks_per_second;
  const period = sp.period_ticks;
  const perFrame = tps / fps;  // ticks per frame
  const BAND_COLORS = ['#2f6fde', '#e8590c', '#0ca678', '#ae3ec9', '#f59f00', '#1098ad'];
  const setLabel = sp.set === '' ? '(unnamed)' : sp.set;

  function h(tag, attrs, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (v === null || v === undefined || v === false) continue;
      if (k === 'class') e.className = v;
      else if (k === 'text') e.textContent = v;
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
      else e.setAttribute(k, v === true ? '' : v);
    }
    for (const c of children) if (c !== null && c !== undefined) e.append(c);
    return e;
  }

  // The set's local time of each frame in ticks (track 0's periodic position), and the runs of
  // frames within one cycle (a new run where the local time wraps).
  const playsSet = frames.every((f) => f.tracks[0] && f.tracks[0].set === sp.set);
  const local = frames.map((f) => f.tracks[0].periodic_position * tps);
  const runStart = [];
  local.forEach((t, k) => { runStart.push(k === 0 || t < local[k - 1] ? k : runStart[k - 1]); });
  const offTick = local.some((t) => Math.abs(t - Math.round(t)) > 1e-6);
  const frameTicks = (k) => Math.round(local[k]);
  const afterFrameTicks = (k) => Math.round(local[k] + perFrame);

  // Snap targets: frame boundaries (every frame's time and the time one frame after it), the
  // set's key times (with 0 and the period), or any whole tick.
  const frameBounds = [...new Set(local.flatMap((t) => [Math.round(t), Math.round(t + perFrame)]))]
    .sort((a, b) => a - b);
  const keyBounds = [...new Set([0, period, ...sp.key_ticks.map(Math.round)])]
    .sort((a, b) => a - b);

  const state = { ranges: [], selected: -1, snap: 'frames', keepSource: false, out: sp.out,
                  loop: null, nextId: 1 };

  function bounds() { return state.snap === 'keys' ? keyBounds : frameBounds; }

  function snap(t) {
    if (state.snap === 'ticks') return Math.round(t);
    let best = null;
    for (const b of bounds()) if (best === null || Math.abs(b - t) < Math.abs(best - t)) best = b;
    return best === null ? Math.round(t) : best;
  }

  // The next snap target after (dir +1) or before (dir −1) t.
  function stepFrom(t, dir) {
    if (state.snap === 'ticks') return t + dir;
    const list = bounds();
    if (dir > 0) { const b = list.find((v) => v > t); return b === undefined ? t : b; }
    const before = list.filter((v) => v < t);
    return before.length ? before[before.length - 1] : t;
  }

  // The page frames a range's loop shows: in the first run holding any, the frames whose local
  // time is in [start, end).
  function loopFrames(r) {
    if (r.start === null || r.end === null || !(r.end > r.start)) return [];
    const eps = 1e-6;
    let run = -1;
    const out = [];
    for (let k = 0; k < frames.length; ++k) {
      if (local[k] >= r.start - eps && local[k] < r.end - eps) {
        if (run < 0) run = runStart[k];
        if (runStart[k] !== run) break;
        out.push(k);
      } else if (run >= 0 && runStart[k] !== run) {
        break;
      }
    }
    return out;
  }

  function outName(r) { return xNameFix(r.name); }

  // ---- the checks -------------------------------------------------------------------------

  function rules() {
    const kept = sp.kept_names.slice();
    if (state.keepSource) kept.push(sp.set);
    return { ticks_per_second: tps, period_ticks: period, kept_names: kept };
  }

  // Problems that block the command: incomplete ranges (the page's own), then the shared rules
  // on the names as written out. Notes: names fixed on the way out, frames off whole ticks.
  function problems() {
    const blocking = [];
    const notes = [];
    if (!playsSet) blocking.push('track 0 does not play set ' + setLabel + ' in every frame');
    state.ranges.forEach((r, i) => {
      const name = r.name === '' ? '' : " '" + outName(r) + "'";
      if (r.start === null) blocking.push('range ' + (i + 1) + name + ' has no in point yet (i at its first frame)');
      if (r.end === null) blocking.push('range ' + (i + 1) + name + ' has no out point yet (o at its last frame)');
      if (r.name !== '' && outName(r) !== r.name) {
        notes.push("range " + (i + 1) + " '" + r.name + "' is written as '" + outName(r) +
          "' (an .X name is letters, digits, _ and -, not starting with a digit or -)");
      }
    });
    // No ranges yet: the table says what to do; the rule's "no ranges" would only repeat it.
    const complete = state.ranges.length > 0 &&
      state.ranges.every((r) => r.start !== null && r.end !== null);
    if (complete) {
      const shared = check(state.ranges.map((r) => ({ name: outName(r), start_ticks: r.start,
        end_ticks: r.end })), rules());
      for (const p of shared) blocking.push(p.message);
    }
    if (offTick) {
      notes.push('At ' + formatG(fps) + ' fps and ' + formatG(tps) + ' ticks per second the ' +
        'frames are not all on whole ticks: split cuts at whole ticks, so a set may start or end ' +
        'up to half a tick from the frame shown.');
    }
    return { blocking: blocking, notes: notes };
  }

  // ---- what the page gives out ---------------------------------------------------------------

  function quote(s) {
    return /^[A-Za-z0-9_\/.,:=@%+-]+$/.test(s) ? s : "'" + s.replace(/'/g, "'\\''") + "'";
  }

  function commonFlags() {
    const parts = [];
    if (sp.set_flag) parts.push('--set', quote(sp.set));
    if (sp.ticks_per_second_flag !== null) parts.push('--ticks-per-second', String(sp.ticks_per_second_flag));
    for (const d of sp.texture_paths) parts.push('--texture-path', quote(d));
    return parts;
  }

  function rangeCommand() {
    const parts = ['xanim', 'split', quote(sp.model), ...commonFlags()];
    for (const r of state.ranges) {
      parts.push('--range', quote(outName(r) + '=' + String(r.start / tps) + ':' + String(r.end / tps)));
    }
    if (state.keepSource) parts.push('--keep-source');
    parts.push('-o', quote(state.out));
    return parts.join(' ');
  }

  function rangesCommand() {
    const parts = ['xanim', 'split', quote(sp.model), ...commonFlags(), '--ranges', 'ranges.json'];
    if (state.keepSource) parts.push('--keep-source');
    parts.push('-o', quote(state.out));
    return parts.join(' ');
  }

  function rangesJson() {
    const doc = {
      schema: 'xanim-split/1', model: sp.model, set: sp.set, ticks_per_second: tps,
      period_ticks: period, fps: fps,
      ranges: state.ranges.map((r) => {
        const shown = loopFrames(r);
        const entry = { name: outName(r), start_ticks: r.start, end_ticks: r.end,
          start_s: r.start / tps, end_s: r.end / tps };
        if (shown.length) {
          entry.first_frame = frames[shown[0]].frame;
          entry.last_frame = frames[shown[shown.length - 1]].frame;
        }
        return entry;
      }),
    };
    return JSON.stringify(doc, null, 2) + '\n';
  }

  // ---- editing ---------------------------------------------------------------------------

  function defaultName() {
    for (let n = state.ranges.length + 1; ; ++n) {
      const name = 'Clip' + n;
      if (!state.ranges.some((r) => r.name === name)) return name;
    }
  }

  function addRange() {
    stopLoop();
    state.ranges.push({ id: state.nextId++, name: defaultName(), start: null, end: null });
    state.selected = state.ranges.length - 1;
    render();
    return state.ranges[state.selected];
  }

  function current() {
    if (state.selected < 0 || state.selected >= state.ranges.length) return addRange();
    return state.ranges[state.selected];
  }

  function markIn() {
    const r = current();
    r.start = state.snap === 'keys' ? snap(local[page.index()]) : frameTicks(page.index());
    render();
  }

  function markOut() {
    const r = current();
    r.end = state.snap === 'keys' ? snap(local[page.index()] + perFrame) :
      afterFrameTicks(page.index());
    render();
  }

  function move(i, by) {
    const j = i + by;
    if (j < 0 || j >= state.ranges.length) return;
    const [r] = state.ranges.splice(i, 1);
    state.ranges.splice(j, 0, r);
    state.selected = j;
    render();
  }

  function remove(i) {
    if (state.loop && state.loop.id === state.ranges[i].id) stopLoop();
    state.ranges.splice(i, 1);
    state.selected = Math.min(state.selected, state.ranges.length - 1);
    render();
  }

  // ---- looping -------------------------------------------------------------------------------

  function stopLoop() {
    if (!state.loop) return;
    cancelAnimationFrame(state.loop.raf);
    state.loop = null;
    delete document.body.dataset.splitLoop;
    render();
  }

  // Plays the range's frames, first to last and again, at the page's fps times its speed.
  function startLoop(i) {
    stopLoop();
    const r = state.ranges[i];
    const shown = loopFrames(r);
    if (!shown.length) return;
    page.pause();
    state.selected = i;
    const speed = Number((document.getElementById('speed') || {}).value || 1);
    const loop = { id: r.id, frames: shown, at: 0, last: performance.now(), carry: 0, raf: 0 };
    state.loop = loop;
    document.body.dataset.splitLoop = outName(r);
    page.seek(frames[shown[0]].frame);
    const tick = (now) => {
      if (state.loop !== loop) return;
      loop.carry += (now - loop.last) / 1000 * fps * speed;
      loop.last = now;
      const steps = Math.floor(loop.carry);
      if (steps > 0) {
        loop.carry -= steps;
        loop.at = (loop.at + steps) % loop.frames.length;
        page.seek(frames[loop.frames[loop.at]].frame);
      }
      loop.raf = requestAnimationFrame(tick);
    };
    loop.raf = requestAnimationFrame(tick);
    render();
  }

  // ---- drawing -----------------------------------------------------------------------------

  const els = {};

  function pointCell(r, i, which) {
    const value = which === 'in' ? r.start : r.end;
    const input = h('input', { type: 'text', class: 'time', inputmode: 'decimal',
      'aria-label': 'range ' + (i + 1) + (which === 'in' ? ' start' : ' end') + ' (s)',
      'data-split-point': which,
      value: value === null ? '' : String(value / tps) });
    input.addEventListener('change', () => {
      const seconds = Number(input.value.trim());
      if (input.value.trim() === '' || !Number.isFinite(seconds)) { render(); return; }
      const t = snap(seconds * tps);
      if (which === 'in') r.start = t; else r.end = t;
      render();
    });
    const nudge = (dir) => () => {
      const base = value === null ? (which === 'in' ? frameTicks(page.index()) :
        afterFrameTicks(page.index())) : value;
      const t = stepFrom(base, dir);
      if (which === 'in') r.start = t; else r.end = t;
      render();
    };
    const unit = state.snap === 'keys' ? 'key' : state.snap === 'ticks' ? 'tick' : 'frame';
    const shown = loopFrames(r);
    let sub = '';
    if (value !== null) {
      sub = ticksText(value) + ' ticks';
      if (which === 'in' && shown.length) sub += ' \u00b7 first frame ' + frames[shown[0]].frame;
      if (which === 'out' && shown.length) sub += ' \u00b7 last frame ' + frames[shown[shown.length - 1]].frame;
    }
    return h('td', null,
      h('span', { class: 'point' },
        h('button', { type: 'button', class: 'btn', title: 'one ' + unit + ' earlier',
          'aria-label': (which === 'in' ? 'start' : 'end') + ' one ' + unit + ' earlier',
          onclick: nudge(-1) }, '\u2212'),
        input,
        h('button', { type: 'button', class: 'btn', title: 'one ' + unit + ' later',
          'aria-label': (which === 'in' ? 'start' : 'end') + ' one ' + unit + ' later',
          onclick: nudge(1) }, '+'),
        h('button', { type: 'button', class: 'btn', title: which === 'in' ?
          'mark in at the current frame (i)' : 'mark out at the current frame (o)',
          onclick: () => { state.selected = i; if (which === 'in') markIn(); else markOut(); } },
          which === 'in' ? 'in' : 'out')),
      h('span', { class: 'sub', text: sub }));
  }

  function drawRows() {
    const body = h('tbody');
    state.ranges.forEach((r, i) => {
      const tr = h('tr', { 'data-range': i, class: i === state.selected ? 'selected' : null });
      tr.addEventListener('focusin', () => { if (state.selected !== i) { state.selected = i; markSelected(); } });
      tr.addEventListener('click', () => { if (state.selected !== i) { state.selected = i; markSelected(); } });
      const name = h('input', { type: 'text', value: r.name, 'aria-label': 'range ' + (i + 1) + ' name',
        'data-split-name': i, spellcheck: 'false' });
      name.addEventListener('input', () => { r.name = name.value; refresh(); });
      name.addEventListener('change', () => render());
      const fixed = r.name !== '' && outName(r) !== r.name ?
        h('span', { class: 'fixed', text: "written as '" + outName(r) + "'" }) : null;
      const length = r.start !== null && r.end !== null ? r.end - r.start : null;
      const shown = loopFrames(r);
      const looping = state.loop && state.loop.id === r.id;
      tr.append(
        h('td', null, h('span', { class: 'swatch', style: 'background:' +
          BAND_COLORS[i % BAND_COLORS.length] }), String(i + 1)),
        h('td', null, name, fixed),
        pointCell(r, i, 'in'),
        pointCell(r, i, 'out'),
        h('td', { class: 'num' }, length === null ? '\u2014' : formatG(length / tps) + ' s',
          h('span', { class: 'sub', text: length === null ? '' : ticksText(length) + ' ticks \u00b7 ' +
            shown.length + ' frames' })),
        h('td', { class: 'nowrap' },
          h('button', { type: 'button', class: 'btn' + (looping ? ' primary' : ''),
            'data-split-loop': i, 'aria-pressed': looping ? 'true' : 'false',
            title: 'play this range looping (l)', disabled: shown.length ? null : true,
            onclick: () => (looping ? stopLoop() : startLoop(i)) }, looping ? '\u25a0 stop' : '\u25b6 loop'),
          ' ',
          h('button', { type: 'button', class: 'btn', title: 'move up', 'aria-label': 'move range ' +
            (i + 1) + ' up', disabled: i === 0 ? true : null, onclick: () => move(i, -1) }, '\u2191'),
          h('button', { type: 'button', class: 'btn', title: 'move down', 'aria-label': 'move range ' +
            (i + 1) + ' down', disabled: i === state.ranges.length - 1 ? true : null,
            onclick: () => move(i, 1) }, '\u2193'),
          h('button', { type: 'button', class: 'btn', title: 'delete', 'aria-label': 'delete range ' +
            (i + 1), 'data-split-delete': i, onclick: () => remove(i) }, '\u2715')));
      body.append(tr);
    });
    if (state.ranges.length === 0) {
      body.append(h('tr', null, h('td', { colspan: 6, class: 'empty', text: 'No ranges yet: ' +
        'scrub to where a clip starts and press i, to its last frame and press o.' })));
    }
    els.table.replaceChildren(h('thead', null, h('tr', null, ...['#', 'name', 'in (s)',
      'out: end (s)', 'length', ''].map((t) => h('th', { text: t })))), body);
  }

  function markSelected() {
    els.table.querySelectorAll('tbody tr[data-range]').forEach((tr) => {
      tr.classList.toggle('selected', Number(tr.dataset.range) === state.selected);
    });
    drawBands();
  }

  let downloadUrl = null;

  // Everything that follows from the ranges without redrawing the rows (so typing a name keeps
  // its focus): problems, commands, the JSON and its download, the bands.
  function refresh() {
    const p = problems();
    const ok = p.blocking.length === 0 && state.ranges.length > 0;
    els.problems.replaceChildren(...p.blocking.map((m) => h('li', { text: m })),
      ...p.notes.map((m) => h('li', { class: 'note', text: m })));
    els.ok.hidden = !ok;
    const blocked = state.ranges.length === 0 ? '# mark a range first (i, o)' :
      '# fix the problems above first';
    els.command.textContent = ok ? rangeCommand() : blocked;
    els.command.classList.toggle('blocked', !ok);
    els.rangesCommand.textContent = ok ? rangesCommand() : blocked;
    els.rangesCommand.classList.toggle('blocked', !ok);
    const json = rangesJson();
    els.json.textContent = json;
    if (downloadUrl) URL.revokeObjectURL(downloadUrl);
    downloadUrl = null;
    for (const b of [els.copy, els.copyRanges, els.download]) {
      b.setAttribute('aria-disabled', ok ? 'false' : 'true');
      b.tabIndex = ok ? 0 : -1;
    }
    if (ok) {
      downloadUrl = URL.createObjectURL(new Blob([json], { type: 'application/json' }));
      els.download.href = downloadUrl;
    } else {
      els.download.removeAttribute('href');
    }
    card.dataset.ok = ok ? '1' : '0';
    drawBands();
  }

  function render() {
    drawRows();
    refresh();
  }

  // Bands on the timeline plot: each range in every cycle of the page, labelled with its name.
  let plotSvg = null;
  let plotX = null;
  function drawBands() {
    if (!plotSvg) return;
    const old = plotSvg.querySelector('g.split-bands');
    if (old) old.remove();
    const cursor = plotSvg.querySelector('#plot-cursor');
    const top = cursor ? Number(cursor.getAttribute('y1')) : 30;
    const bottom = cursor ? Number(cursor.getAttribute('y2')) : 200;
    const g = document.createElementNS('http://www.w3.org/2000/svg', 'g');
    g.setAttribute('class', 'split-bands');
    const svgEl = (tag, attrs) => {
      const e = document.createElementNS('http://www.w3.org/2000/svg', tag);
      for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
      g.append(e);
      return e;
    };
    const t0 = frames[0].time;
    const t1 = frames[frames.length - 1].time + 1 / fps;
    const runs = [...new Set(runStart)];
    state.ranges.forEach((r, i) => {
      if (r.start === null || r.end === null || !(r.end > r.start)) return;
      const color = BAND_COLORS[i % BAND_COLORS.length];
      for (const k0 of runs) {
        const a = Math.max(t0, frames[k0].time + (r.start - local[k0]) / tps);
        const b = Math.min(t1, frames[k0].time + (r.end - local[k0]) / tps);
        if (!(b > a)) continue;
        const xa = plotX(a), xb = plotX(b);
        svgEl('rect', { x: xa, y: top, width: Math.max(1, xb - xa), height: bottom - top,
          fill: color, 'fill-opacity': i === state.selected ? 0.16 : 0.09, stroke: color,
          'stroke-opacity': 0.6, 'data-split-band': i });
        const text = svgEl('text', { x: xa + 3, y: top + 10, fill: color });
        text.textContent = outName(r) || '(no name)';
      }
    });
    if (cursor) plotSvg.querySelector('g').insertBefore(g, cursor); else plotSvg.append(g);
  }

  function copy(text, status) {
    const done = (ok) => { status.textContent = ok ? 'copied' : 'select and copy by hand'; };
    const fallback = () => {
      const area = h('textarea', { style: 'position:fixed;left:-1000px;top:0' });
      area.value = text;
      document.body.append(area);
      area.select();
      let ok = false;
      try { ok = document.execCommand('copy'); } catch (e) { ok = false; }
      area.remove();
      done(ok);
    };
    if (navigator.clipboard && navigator.clipboard.writeText) {
      navigator.clipboard.writeText(text).then(() => done(true), fallback);
    } else {
      fallback();
    }
  }

  function build() {
    card.hidden = false;
    const snapSelect = h('select', { id: 'split-snap', 'aria-label': 'snap to' },
      h('option', { value: 'frames', selected: true, text: 'frames' }),
      h('option', { value: 'keys', text: 'key times of the set' }),
      h('option', { value: 'ticks', text: 'whole ticks' }));
    snapSelect.addEventListener('change', () => { state.snap = snapSelect.value; render(); });
    const keep = h('input', { type: 'checkbox', id: 'split-keep' });
    keep.addEventListener('change', () => { state.keepSource = keep.checked; refresh(); });
    const out = h('input', { type: 'text', id: 'split-out', value: state.out, spellcheck: 'false',
      'aria-label': 'output file (-o)' });
    out.addEventListener('input', () => { state.out = out.value.trim() || sp.out; refresh(); });
    els.table = h('table', { class: 'data split-ranges', id: 'split-ranges' });
    els.problems = h('ul', { class: 'split-problems', id: 'split-problems' });
    els.ok = h('p', { class: 'split-ok', text: 'Ready: the sets will play exactly the loops above.' });
    els.command = h('pre', { id: 'split-command' });
    els.rangesCommand = h('pre', { id: 'split-ranges-command' });
    els.json = h('pre', { class: 'json', id: 'split-json' });
    const status1 = h('span', { class: 'split-status', 'aria-live': 'polite' });
    const status2 = h('span', { class: 'split-status', 'aria-live': 'polite' });
    els.copy = h('button', { type: 'button', class: 'btn', id: 'split-copy',
      onclick: () => copy(els.command.textContent, status1) }, 'Copy');
    els.copyRanges = h('button', { type: 'button', class: 'btn', id: 'split-copy-ranges',
      onclick: () => copy(els.rangesCommand.textContent, status2) }, 'Copy');
    els.download = h('a', { class: 'btn', id: 'split-download', download: 'ranges.json',
      role: 'button' }, 'Download ranges.json');
    const facts = 'Set ' + setLabel + ': ' + formatG(period / tps) + ' s (' + ticksText(period) +
      ' ticks at ' + formatG(tps) + '/s), ' + sp.key_ticks.length + ' key times; frames at ' +
      formatG(fps) + ' fps (' + formatG(perFrame) + ' ticks each).';
    card.append(
      h('div', { class: 'card-head' }, h('h2', { text: 'Split into sets' }),
        h('div', { class: 'tools' },
          h('label', null, 'snap to', snapSelect),
          h('label', null, keep, 'keep the whole set too (--keep-source)'),
          h('button', { type: 'button', class: 'btn', id: 'split-new', title: 'new range (n)',
            onclick: () => addRange() }, '+ New range'))),
      h('p', { class: 'note', text: facts }),
      h('div', { class: 'table-wrap' }, els.table),
      h('p', { class: 'hint' }, h('kbd', { text: 'i' }), ' mark in at this frame \u00b7 ',
        h('kbd', { text: 'o' }), ' mark out (the last frame the loop shows) \u00b7 ',
        h('kbd', { text: 'n' }), ' new range \u00b7 ', h('kbd', { text: 'l' }),
        ' loop the selected range \u00b7 ', h('kbd', { text: 'Esc' }), ' stop. A set loops: its ' +
        'end is one frame after its out frame, where it starts again.'),
      els.problems, els.ok,
      h('h3', { text: 'Command' }),
      h('label', { class: 'hint' }, 'output file (-o) ', out),
      h('div', { class: 'split-command' }, els.command, els.copy, status1),
      h('div', { class: 'split-command' }, els.rangesCommand, els.copyRanges, status2),
      h('p', null, els.download),
      h('details', null, h('summary', { text: 'ranges.json (xanim-split/1)' }), els.json));
    page.onPlot((svg, x) => { plotSvg = svg; plotX = x; drawBands(); });
    document.addEventListener('keydown', onKey, true);
    document.getElementById('play').addEventListener('click', () => stopLoop(), true);
    render();
  }

  // Keys outside text fields: i, o, n, l, Escape (and space stops a loop instead of playing).
  function onKey(ev) {
    const t = ev.target;
    const tag = t && t.tagName;
    if (tag === 'TEXTAREA' || tag === 'SELECT' || (tag === 'INPUT' && t.type !== 'range' &&
        t.type !== 'checkbox')) {
      return;
    }
    if (ev.ctrlKey || ev.metaKey || ev.altKey) return;
    const handled = () => { ev.preventDefault(); ev.stopImmediatePropagation(); };
    if (ev.key === 'i') { stopLoop(); markIn(); handled(); }
    else if (ev.key === 'o') { stopLoop(); markOut(); handled(); }
    else if (ev.key === 'n') { addRange(); handled(); }
    else if (ev.key === 'l') {
      if (state.loop) stopLoop(); else if (state.selected >= 0) startLoop(state.selected);
      handled();
    } else if (ev.key === 'Escape' && state.loop) { stopLoop(); handled(); }
    else if ((ev.key === ' ' || ev.code === 'Space') && state.loop) { stopLoop(); handled(); }
    else if (state.loop && (ev.key === 'ArrowLeft' || ev.key === 'ArrowRight' ||
             ev.key === 'Home' || ev.key === 'End')) {
      stopLoop();  // the page steps from where the loop was
    }
  }

  api.state = () => ({
    ranges: state.ranges.map((r) => ({ name: r.name, out_name: outName(r), start_ticks: r.start,
      end_ticks: r.end, frames: loopFrames(r).map((k) => frames[k].frame) })),
    selected: state.selected, snap: state.snap, loop: state.loop ? outName(state.ranges.find(
      (r) => r.id === state.loop.id) || { name: '' }) : null,
    problems: problems(), command: els.command.textContent,
    ranges_command: els.rangesCommand.textContent, json: els.json.textContent,
  });

  build();
  card.dataset.ready = '1';
})();

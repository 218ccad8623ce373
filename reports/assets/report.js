// The behaviour of a rasterproof report's case pages (docs/reports.md): views (side by side,
// flicker, swipe), zoom with a pixel grid, and the pixel inspector. The inspector reads the
// case's per-pixel verdict file a tile at a time (pixels-TX-TY.js, written by
// reports/case_artifacts.cpp) and the violating pixels' explanations (details.js), each a script
// the page adds when first needed: a page opened from a folder may load scripts, nothing else.
// Everything shown comes from those files and is set as text, never as markup.
(function () {
  'use strict';

  const tiles = new Map();     // "tx,ty" -> Promise of a decoded tile
  const waiting = new Map();   // "tx,ty" -> resolve of the script's promise
  let details = null;          // Promise of Map "x,y" -> explanation
  let detailsResolve = null;

  window.rasterproof_tile = function (header, data) {
    const key = header.tx + ',' + header.ty;
    const resolve = waiting.get(key);
    if (resolve) { waiting.delete(key); resolve(decodeTile(header, data)); }
  };
  window.rasterproof_details = function (list, total) {
    const m = new Map();
    for (const d of list) m.set(d.x + ',' + d.y, d);
    if (detailsResolve) detailsResolve({ map: m, total: total, shown: list.length });
  };

  function loadScript(src) {
    return new Promise(function (resolve, reject) {
      const s = document.createElement('script');
      s.src = src;
      s.onload = resolve;
      s.onerror = function () { reject(new Error('cannot load ' + src)); };
      document.head.appendChild(s);
    });
  }

  async function inflate(bytes) {
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
    return new Uint8Array(await new Response(stream).arrayBuffer());
  }

  // Undoes the Sub filter of a w x h byte image in place (each byte was less its left neighbour).
  function unSub(p, w, h) {
    for (let y = 0; y < h; ++y)
      for (let x = 1; x < w; ++x) p[y * w + x] = (p[y * w + x] + p[y * w + x - 1]) & 255;
  }

  // A tile: planes in the header's order, each w*h values. A u8 plane is one Sub-filtered byte
  // image; an f32 plane four, byte k of every value (little-endian), each Sub-filtered.
  async function decodeTile(h, data) {
    const bin = Uint8Array.from(atob(data), function (c) { return c.charCodeAt(0); });
    const raw = await inflate(bin);
    const n = h.w * h.h, planes = {};
    let off = 0;
    for (const [name, type] of h.planes) {
      if (type === 'f32') {
        const split = raw.slice(off, off + 4 * n), bytes = new Uint8Array(4 * n);
        for (let k = 0; k < 4; ++k) {
          unSub(split.subarray(k * n, (k + 1) * n), h.w, h.h);
          for (let i = 0; i < n; ++i) bytes[i * 4 + k] = split[k * n + i];
        }
        planes[name] = new Float32Array(bytes.buffer);
        off += 4 * n;
      } else {
        const p = raw.slice(off, off + n);
        unSub(p, h.w, h.h);
        planes[name] = p;
        off += n;
      }
    }
    return { h: h, planes: planes };
  }

  function tileOf(tx, ty) {
    const key = tx + ',' + ty;
    if (!tiles.has(key)) {
      tiles.set(key, new Promise(function (resolve, reject) {
        waiting.set(key, resolve);
        loadScript('pixels-' + tx + '-' + ty + '.js').catch(reject);
      }));
    }
    return tiles.get(key);
  }

  function detailsOf() {
    if (!details) {
      details = new Promise(function (resolve, reject) {
        detailsResolve = resolve;
        loadScript('details.js').catch(reject);
      });
    }
    return details;
  }

  function fmt(v) {
    if (v === undefined || v === null) return '-';
    if (typeof v === 'string') return v;
    if (Number.isNaN(v)) return 'NaN';
    if (!Number.isFinite(v)) return v > 0 ? 'inf' : '-inf';
    return Number.isInteger(v) ? String(v) : v.toPrecision(7);
  }
  function ivText(iv) { return '[' + fmt(iv[0]) + ', ' + fmt(iv[1]) + ']'; }

  function el(tag, text, cls) {
    const e = document.createElement(tag);
    if (text !== undefined) e.textContent = text;
    if (cls) e.className = cls;
    return e;
  }

  function verdictText(code, reasons) {
    if (code === 0) return 'exact (identical to the reference)';
    if (code === 1) return 'permitted (inside the envelope)';
    if (code === 255) return 'violation';
    return 'violation: ' + (reasons[code - 2] || ('reason ' + (code - 2)));
  }

  // The inspector's text for pixel (x, y): what the tile says, then the explanation if any.
  async function inspect(view, x, y) {
    const info = view.data;
    const box = view.inspector;
    const T = info.tile;
    const t = await tileOf(Math.floor(x / T), Math.floor(y / T));
    if (view.current !== x + ',' + y) return;
    const i = (y - t.h.y0) * t.h.w + (x - t.h.x0), p = t.planes;
    const code = p['class'][i];
    box.replaceChildren();
    box.appendChild(el('h3', 'pixel (' + x + ', ' + y + ')' + (view.pinned ? ' (kept: click again to release)' : '')));
    box.appendChild(el('p', 'verdict: ' + verdictText(code, info.reason_names), code >= 2 ? 'verdict bad' : 'verdict'));
    box.appendChild(el('p', 'coverage: ' + p['must'][i] + ' MUST and ' + p['may'][i] + ' MAY fragment(s); ' +
      p['states'][i] + ' admissible histor' + (p['states'][i] === 1 ? 'y' : 'ies')));
    const table = el('table', undefined, 'inspect');
    const head = el('tr');
    for (const c of ['channel', 'target', 'reference', 'envelope', '']) head.appendChild(el('th', c));
    table.appendChild(head);
    const rowOf = function (label, key) {
      const tv = p['target.' + key][i], rv = p['reference.' + key][i];
      const lo = p['lo.' + key][i], hi = p['hi.' + key][i];
      const ok = tv >= lo && tv <= hi || (Number.isNaN(tv) && lo === -Infinity && hi === Infinity);
      const tr = el('tr', undefined, ok ? '' : 'out');
      tr.appendChild(el('td', label));
      tr.appendChild(el('td', fmt(tv)));
      tr.appendChild(el('td', info.reference ? fmt(rv) : '-'));
      tr.appendChild(el('td', '[' + fmt(lo) + ', ' + fmt(hi) + ']'));
      tr.appendChild(el('td', ok ? 'inside' : 'OUTSIDE'));
      table.appendChild(tr);
    };
    for (const c of ['r', 'g', 'b', 'a']) rowOf(c + (info.color_format === 'rgba8' ? ' (0-255)' : ''), c);
    // Stored units (the attachment's): UNORM depth as the integer k of k / (2^n - 1).
    if (info.depth) rowOf('depth (' + info.depth_format + (info.depth_format === 'd32f' ? ')' : ' integer)'), 'z');
    if (info.stencil) rowOf('stencil', 's');
    box.appendChild(table);
    if (code >= 2) {
      const d = await detailsOf();
      if (view.current !== x + ',' + y) return;
      const x1 = d.map.get(x + ',' + y);
      if (!x1) {
        box.appendChild(el('p', 'Explained for the first ' + d.shown + ' of ' + d.total +
          ' violating pixels only; the reason above is this one\'s.'));
      } else {
        box.appendChild(el('p', 'reason: ' + x1.reason + ', draw ' + x1.draw + ', primitive ' + x1.primitive, 'reason'));
        box.appendChild(el('p', 'bound broken: ' + x1.bound, 'bound'));
        const ft = el('table', undefined, 'inspect fragments');
        const fh = el('tr');
        for (const c of ['draw', 'primitive', 'coverage verdict', 'depth candidate', 'colour (before fragment operations)'])
          fh.appendChild(el('th', c));
        ft.appendChild(fh);
        for (const f of x1.fragments) {
          const tr = el('tr');
          tr.appendChild(el('td', String(f.draw)));
          tr.appendChild(el('td', f.primitive + (f.piece ? ' (piece ' + f.piece + ')' : '')));
          tr.appendChild(el('td', f.cover + (f.pair >= 0 ? ' (shared edge pair ' + f.pair + ')' : '')));
          tr.appendChild(el('td', ivText(f.depth)));
          tr.appendChild(el('td', f.colour.map(ivText).join(' ')));
          ft.appendChild(tr);
        }
        if (!x1.fragments.length) ft.appendChild(el('tr')).appendChild(el('td', 'no primitive may cover this pixel'));
        box.appendChild(el('p', 'fragments at this pixel, in draw order:'));
        box.appendChild(ft);
      }
    }
  }

  function setupCase(root) {
    const data = JSON.parse(document.getElementById('case-data').textContent);
    const viewer = root.querySelector('.viewer');
    const view = { data: data, inspector: document.getElementById('inspector'), current: '', pinned: false, zoom: 1 };
    const zoomSel = viewer.querySelector('.zoom'), gridBox = viewer.querySelector('.grid-toggle');
    const pxs = Array.from(viewer.querySelectorAll('.px'));
    const applyZoom = function () {
      view.zoom = parseInt(zoomSel.value, 10);
      viewer.style.setProperty('--z', view.zoom + 'px');
      for (const px of pxs) {
        px.style.width = data.width * view.zoom + 'px';
        px.style.height = data.height * view.zoom + 'px';
        px.classList.toggle('gridded', gridBox.checked && view.zoom >= 8);
        for (const img of px.querySelectorAll('img')) {
          img.style.width = data.width * view.zoom + 'px';
          img.style.height = data.height * view.zoom + 'px';
        }
      }
      mark();
    };
    const mark = function () {
      for (const px of pxs) {
        const m = px.querySelector('.mark');
        if (!view.current) { m.hidden = true; continue; }
        const [x, y] = view.current.split(',').map(Number);
        m.hidden = false;
        m.style.left = x * view.zoom + 'px';
        m.style.top = y * view.zoom + 'px';
        m.style.width = m.style.height = Math.max(view.zoom, 1) + 'px';
      }
    };
    const show = function (x, y) {
      if (x < 0 || y < 0 || x >= data.width || y >= data.height) return;
      view.current = x + ',' + y;
      mark();
      inspect(view, x, y).catch(function (e) { view.inspector.textContent = String(e); });
    };
    const at = function (px, ev) {
      const r = px.getBoundingClientRect();
      return [Math.floor((ev.clientX - r.left) / view.zoom), Math.floor((ev.clientY - r.top) / view.zoom)];
    };
    for (const px of pxs) {
      px.addEventListener('mousemove', function (ev) {
        if (view.pinned) return;
        const [x, y] = at(px, ev);
        if (x + ',' + y !== view.current) show(x, y);
      });
      px.addEventListener('click', function (ev) {
        const [x, y] = at(px, ev);
        view.pinned = !(view.pinned && view.current === x + ',' + y);
        show(x, y);
      });
    }
    for (const row of document.querySelectorAll('tr.goto')) {
      row.addEventListener('click', function () {
        view.pinned = true;
        show(parseInt(row.dataset.x, 10), parseInt(row.dataset.y, 10));
        viewer.scrollIntoView({ block: 'start' });
      });
    }
    zoomSel.addEventListener('change', applyZoom);
    gridBox.addEventListener('change', applyZoom);
    // Views.
    let flicker = null;
    const flick = viewer.querySelector('img.flick');
    const startFlicker = function () {
      if (!flick || flicker) return;
      flicker = setInterval(function () {
        const b = flick.getAttribute('src') === flick.dataset.a;
        flick.setAttribute('src', b ? flick.dataset.b : flick.dataset.a);
        viewer.querySelector('.which').textContent = b ? 'reference' : 'target';
      }, 500);
    };
    const stopFlicker = function () { clearInterval(flicker); flicker = null; };
    for (const b of viewer.querySelectorAll('button[data-mode]')) {
      b.addEventListener('click', function () {
        for (const o of viewer.querySelectorAll('button[data-mode]')) o.classList.toggle('on', o === b);
        for (const m of viewer.querySelectorAll('.mode')) m.hidden = !m.classList.contains('mode-' + b.dataset.mode);
        if (b.dataset.mode === 'flicker') startFlicker(); else stopFlicker();
      });
    }
    const pause = viewer.querySelector('button.pause');
    if (pause) pause.addEventListener('click', function () { if (flicker) stopFlicker(); else startFlicker(); });
    const swipe = viewer.querySelector('.swipe-pos');
    if (swipe) {
      const clip = viewer.querySelector('img.clip');
      const apply = function () { clip.style.clipPath = 'inset(0 ' + (100 - swipe.value) + '% 0 0)'; };
      swipe.addEventListener('input', apply);
      apply();
    }
    applyZoom();
  }

  document.addEventListener('DOMContentLoaded', function () {
    if (document.getElementById('case-data')) setupCase(document.body);
  });
})();

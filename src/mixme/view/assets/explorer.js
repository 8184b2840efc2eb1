// The archive explorer of `mixme view` and `mixme study view` (src/mixme/view/page.h): draws
// archive maps, plays the replays recorded by the engine in three.js, plots the learning and
// generalisation curves. Everything it shows comes from the JSON in #mixme-data; nothing is
// fetched. A run's page shows one run; a study's page has a tab per robot with its methods'
// runs side by side (one colour scale per robot). ?autotest=1 runs the browser test's hook
// (tests/view/browser_test.sh) and reports in document.title.
"use strict";
(function () {
  const T_START = performance.now();
  const PAGE = JSON.parse(document.getElementById("mixme-data").textContent);
  const params = new URLSearchParams(window.location.search);
  const AUTOTEST = params.get("autotest") === "1";
  const STUDY = !!PAGE.study;
  // The groups of runs shown together: a study's robots (each entry one method's run, or its
  // recorded results only), or the one run of a run's page.
  const GROUPS = STUDY
    ? PAGE.robots.map((r) => ({ title: r.robot, entries: r.entries }))
    : [{ title: PAGE.run.env, entries: [{ label: PAGE.run.method, unit: "", run: PAGE }] }];

  // ---------------------------------------------------------------- formatting, colours
  function fmt(v, digits) {
    if (v === null || v === undefined) return "n/a";
    if (typeof v !== "number") return String(v);
    const a = Math.abs(v);
    if (a !== 0 && (a >= 1e7 || a < 1e-3)) return v.toExponential(digits === undefined ? 3 : digits);
    return v.toFixed(digits === undefined ? 3 : digits);
  }
  function fmtVec(v) { return "[" + v.map((x) => fmt(x, 3)).join(" ") + "]"; }
  // matplotlib's viridis at 0, 0.1, ..., 1 (the colour map of `mixme plot`)
  const VIRIDIS = [[68, 1, 84], [72, 36, 117], [65, 68, 135], [53, 95, 141], [42, 120, 142],
    [33, 145, 140], [34, 168, 132], [68, 191, 112], [122, 209, 81], [189, 223, 38], [253, 231, 37]];
  function viridis(t) {
    t = Math.min(1, Math.max(0, t)) * 10;
    const i = Math.min(9, Math.floor(t));
    const f = t - i, a = VIRIDIS[i], b = VIRIDIS[i + 1];
    return [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f];
  }
  let fmin = 0, fmax = 1;  // the colour scale of the group shown
  function setScale(group) {
    fmin = Infinity; fmax = -Infinity;
    for (const e of group.entries) {
      if (!e.run) continue;
      for (const f of e.run.archive.fitness) {
        if (f === null) continue;
        fmin = Math.min(fmin, f);
        fmax = Math.max(fmax, f);
      }
    }
    if (!(fmin <= fmax)) { fmin = 0; fmax = 1; }
    if (fmin === fmax) { fmin -= 0.5; fmax += 0.5; }
  }
  function fitnessColour(f) { return viridis((f - fmin) / (fmax - fmin)); }
  const EMPTY = [255, 255, 255];
  const METHOD_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"];

  // ---------------------------------------------------------------- archive maps
  // One interactive map of a run's archive in parent: hover shows a cell, a click selects it.
  function makeMapView(entry, entryIndex, parent, width) {
    const data = entry.run;
    const archive = data.archive;
    const DIM = archive.dim;
    const NCELLS = archive.cells;
    const fitness = archive.fitness;
    const mv = { entry, entryIndex, data, selectedCell: -1, frameCache: new Map(), replayByCell: new Map() };
    data.replays.forEach((r, i) => mv.replayByCell.set(r.cell, i));
    let filledCount = 0, best = -Infinity;
    for (const f of fitness) if (f !== null) { filledCount++; best = Math.max(best, f); }

    const block = document.createElement("div");
    block.className = "map-block";
    const heading = document.createElement("h3");
    heading.textContent = STUDY ? `${entry.label} (${entry.unit})` : "";
    const summary = document.createElement("div");
    summary.className = "summary";
    summary.textContent = `${filledCount}/${NCELLS} cells filled, max fitness ${fmt(filledCount ? best : null, 2)}`;
    if (STUDY) block.appendChild(heading);
    block.appendChild(summary);
    let axisX = 0, axisY = Math.min(1, DIM - 1);
    if (DIM > 2) {
      const choice = document.createElement("div");
      const ax = document.createElement("select"), ay = document.createElement("select");
      data.axes.forEach((name, k) => {
        ax.add(new Option(name, k, false, k === axisX));
        ay.add(new Option(name, k, false, k === axisY));
      });
      choice.append("x ", ax, " y ", ay);
      const note = document.createElement("div");
      note.className = "note";
      note.textContent = "other descriptor entries: each bin shows its best elite";
      block.append(choice, note);
      const change = () => { axisX = +ax.value; axisY = +ay.value; describeAxes(); buildMap(); };
      ax.addEventListener("change", change);
      ay.addEventListener("change", change);
    }
    const wrap = document.createElement("div");
    wrap.className = "map-wrap";
    const mapCanvas = document.createElement("canvas");
    mapCanvas.className = "map";
    mapCanvas.width = width;
    mapCanvas.height = width;
    const tooltip = document.createElement("div");
    tooltip.className = "tooltip";
    tooltip.hidden = true;
    wrap.append(mapCanvas, tooltip);
    block.appendChild(wrap);
    const axesNote = document.createElement("div");  // axis names, as `mixme plot` labels them
    axesNote.className = "note";
    const range = (k) => `${data.axes[k]} in [${fmt(archive.low[k], 2)}, ${fmt(archive.high[k], 2)}]`;
    const describeAxes = () => {
      axesNote.textContent = DIM === 1 ? `x: ${range(0)}` : `x: ${range(axisX)}; y (up): ${range(axisY)}`;
    };
    describeAxes();
    block.appendChild(axesNote);
    parent.appendChild(block);
    const mapCtx = mapCanvas.getContext("2d");
    let mapLayout = null;  // {kind, draw(), cellAt(px, py) -> cell or -1, cellPixel(cell) -> [px, py]}

    function descriptorOf(c) {
      const d = [];
      for (let k = 0; k < DIM; ++k) d.push(archive.descriptors[c * DIM + k]);
      return d;
    }
    function centroidOf(c) {
      const d = [];
      for (let k = 0; k < DIM; ++k) d.push(archive.centroids[c * DIM + k]);
      return d;
    }
    function unit(v, k) {
      const lo = archive.low[k], hi = archive.high[k];
      return hi > lo ? (v - lo) / (hi - lo) : 0.5;
    }

    function layoutStrip() {
      // 1-D: grid cells as equal intervals, CVT cells as the intervals between midpoints.
      const W = mapCanvas.width;
      mapCanvas.height = 80;
      const order = [...Array(NCELLS).keys()].sort((a, b) => archive.centroids[a] - archive.centroids[b]);
      const edges = new Float64Array(NCELLS + 1);  // in unit coordinates
      edges[0] = 0;
      edges[NCELLS] = 1;
      for (let i = 1; i < NCELLS; ++i) {
        edges[i] = unit(0.5 * (archive.centroids[order[i - 1]] + archive.centroids[order[i]]), 0);
      }
      const pixelCell = new Int32Array(W);
      let i = 0;
      for (let px = 0; px < W; ++px) {
        const u = (px + 0.5) / W;
        while (i < NCELLS - 1 && edges[i + 1] < u) ++i;
        pixelCell[px] = order[i];
      }
      return {
        kind: "strip",
        draw() {
          const img = mapCtx.createImageData(W, mapCanvas.height);
          for (let px = 0; px < W; ++px) {
            const f = fitness[pixelCell[px]];
            const col = f === null ? EMPTY : fitnessColour(f);
            for (let py = 0; py < mapCanvas.height; ++py) {
              const o = 4 * (py * W + px);
              img.data[o] = col[0]; img.data[o + 1] = col[1]; img.data[o + 2] = col[2]; img.data[o + 3] = 255;
            }
          }
          mapCtx.putImageData(img, 0, 0);
        },
        cellAt(px) { return pixelCell[Math.min(W - 1, Math.max(0, Math.floor(px)))]; },
        cellPixel(c) {
          const u = unit(archive.centroids[c], 0);
          let px = Math.min(W - 1, Math.max(0, Math.floor(u * W)));
          // the pixel nearest the centroid that belongs to the cell
          for (let d = 0; d < W; ++d) {
            if (px + d < W && pixelCell[px + d] === c) return [px + d + 0.5, mapCanvas.height / 2];
            if (px - d >= 0 && pixelCell[px - d] === c) return [px - d + 0.5, mapCanvas.height / 2];
          }
          return [px + 0.5, mapCanvas.height / 2];
        },
      };
    }

    function layoutVoronoi2D() {
      // 2-D (grid or CVT): every pixel shows the cell of its nearest centroid; for a grid that
      // is the grid's rectangles. A bucket grid over the centroids keeps it linear in pixels.
      const W = mapCanvas.width, H = (mapCanvas.height = mapCanvas.width);
      const R = NCELLS > 1024 ? 240 : W;  // label resolution (drawn scaled up)
      const G = Math.max(1, Math.ceil(Math.sqrt(NCELLS)));
      const cx = new Float64Array(NCELLS), cy = new Float64Array(NCELLS);
      const buckets = Array.from({ length: G * G }, () => []);
      for (let c = 0; c < NCELLS; ++c) {
        cx[c] = unit(archive.centroids[c * 2], 0);
        cy[c] = unit(archive.centroids[c * 2 + 1], 1);
        const bx = Math.min(G - 1, Math.max(0, Math.floor(cx[c] * G)));
        const by = Math.min(G - 1, Math.max(0, Math.floor(cy[c] * G)));
        buckets[by * G + bx].push(c);
      }
      const labels = new Int32Array(R * R);
      for (let py = 0; py < R; ++py) {
        const y = 1 - (py + 0.5) / R;  // descriptor 1 grows upwards
        const by = Math.min(G - 1, Math.floor(y * G));
        for (let px = 0; px < R; ++px) {
          const x = (px + 0.5) / R;
          const bx = Math.min(G - 1, Math.floor(x * G));
          let best = -1, bestD = Infinity;
          for (let r = 0; r <= G; ++r) {
            for (let j = by - r; j <= by + r; ++j) {
              if (j < 0 || j >= G) continue;
              const ring = j === by - r || j === by + r;
              for (let i = bx - r; i <= bx + r; i += ring ? 1 : 2 * r) {
                if (i < 0 || i >= G) { if (r === 0) break; continue; }
                const list = buckets[j * G + i];
                for (let n = 0; n < list.length; ++n) {
                  const c = list[n], dx = cx[c] - x, dy = cy[c] - y, d = dx * dx + dy * dy;
                  if (d < bestD || (d === bestD && c < best)) { bestD = d; best = c; }
                }
                if (r === 0) break;
              }
            }
            if (best >= 0 && Math.sqrt(bestD) <= r / G) break;
          }
          labels[py * R + px] = best;
        }
      }
      const off = document.createElement("canvas");
      off.width = R; off.height = R;
      const offCtx = off.getContext("2d");
      return {
        kind: archive.type === "grid" ? "grid" : "voronoi",
        draw() {
          const img = offCtx.createImageData(R, R);
          for (let p = 0; p < R * R; ++p) {
            const c = labels[p];
            const f = fitness[c];
            let col = f === null ? EMPTY : fitnessColour(f);
            const px = p % R, py = (p - px) / R;
            // cell borders: a label change to the right or below
            if ((px + 1 < R && labels[p + 1] !== c) || (py + 1 < R && labels[p + R] !== c)) {
              col = f === null ? [215, 215, 215] : [col[0] * 0.8, col[1] * 0.8, col[2] * 0.8];
            }
            img.data[4 * p] = col[0]; img.data[4 * p + 1] = col[1]; img.data[4 * p + 2] = col[2];
            img.data[4 * p + 3] = 255;
          }
          offCtx.putImageData(img, 0, 0);
          mapCtx.imageSmoothingEnabled = false;
          mapCtx.drawImage(off, 0, 0, W, H);
        },
        cellAt(px, py) {
          const i = Math.min(R - 1, Math.max(0, Math.floor(px * R / W)));
          const j = Math.min(R - 1, Math.max(0, Math.floor(py * R / H)));
          return labels[j * R + i];
        },
        cellPixel(c) {
          let px = cx[c] * W, py = (1 - cy[c]) * H;
          if (this.cellAt(px, py) === c) return [px, py];
          for (let p = 0; p < R * R; ++p) {  // a centroid outside its own drawn cell (edge)
            if (labels[p] === c) return [((p % R) + 0.5) * W / R, (Math.floor(p / R) + 0.5) * H / R];
          }
          return [px, py];
        },
      };
    }

    function layoutBins() {
      // > 2-D: the two chosen descriptor entries binned; a bin shows its best elite.
      const W = mapCanvas.width, H = (mapCanvas.height = mapCanvas.width);
      const B = Math.max(4, Math.min(64, Math.round(Math.sqrt(NCELLS))));
      const binBest = new Int32Array(B * B).fill(-1);
      const binOf = new Int32Array(NCELLS).fill(-1);
      for (let c = 0; c < NCELLS; ++c) {
        if (fitness[c] === null) continue;
        const d = archive.type === "grid" ? centroidOf(c) : descriptorOf(c);
        const bx = Math.min(B - 1, Math.max(0, Math.floor(unit(d[axisX], axisX) * B)));
        const by = Math.min(B - 1, Math.max(0, Math.floor(unit(d[axisY], axisY) * B)));
        const b = by * B + bx;
        binOf[c] = b;
        if (binBest[b] < 0 || fitness[c] > fitness[binBest[b]]) binBest[b] = c;
      }
      return {
        kind: "bins",
        draw() {
          mapCtx.fillStyle = "#fff";
          mapCtx.fillRect(0, 0, W, H);
          for (let b = 0; b < B * B; ++b) {
            const c = binBest[b];
            const bx = b % B, by = (b - bx) / B;
            const col = c < 0 ? EMPTY : fitnessColour(fitness[c]);
            mapCtx.fillStyle = `rgb(${col[0] | 0},${col[1] | 0},${col[2] | 0})`;
            mapCtx.fillRect(bx * W / B, (B - 1 - by) * H / B, W / B + 0.5, H / B + 0.5);
          }
        },
        cellAt(px, py) {
          const bx = Math.min(B - 1, Math.max(0, Math.floor(px * B / W)));
          const by = B - 1 - Math.min(B - 1, Math.max(0, Math.floor(py * B / H)));
          return binBest[by * B + bx];
        },
        cellPixel(c) {
          const b = binOf[c];
          if (b < 0) return [0, 0];
          const bx = b % B, by = (b - bx) / B;
          return [(bx + 0.5) * W / B, (B - 1 - by + 0.5) * H / B];
        },
      };
    }

    const mapBase = document.createElement("canvas");  // the map without rings, drawn once per layout
    function buildMap() {
      if (DIM === 1) mapLayout = layoutStrip();
      else if (DIM === 2) mapLayout = layoutVoronoi2D();
      else mapLayout = layoutBins();
      mapLayout.draw();
      mapBase.width = mapCanvas.width;
      mapBase.height = mapCanvas.height;
      mapBase.getContext("2d").drawImage(mapCanvas, 0, 0);
      drawMap();
    }
    function drawMap() {
      mapCtx.drawImage(mapBase, 0, 0);
      // rings: cells with a replay; the selected cell in red
      for (const r of data.replays) {
        const [px, py] = mapLayout.cellPixel(r.cell);
        if (mapLayout.kind === "bins" && mapLayout.cellAt(px, py) !== r.cell) continue;  // hidden by a better elite
        mapCtx.beginPath();
        mapCtx.arc(px, py, mapLayout.kind === "strip" ? 2.5 : 4, 0, 2 * Math.PI);
        mapCtx.lineWidth = mapLayout.kind === "strip" ? 1 : 1.5;
        mapCtx.strokeStyle = "#fff";
        mapCtx.stroke();
      }
      if (mv.selectedCell >= 0) {
        const [px, py] = mapLayout.cellPixel(mv.selectedCell);
        mapCtx.beginPath();
        mapCtx.arc(px, py, 6, 0, 2 * Math.PI);
        mapCtx.lineWidth = 2;
        mapCtx.strokeStyle = "#d62728";
        mapCtx.stroke();
      }
    }
    function eventPixel(ev) {
      const rect = mapCanvas.getBoundingClientRect();
      return [(ev.clientX - rect.left) * mapCanvas.width / rect.width,
        (ev.clientY - rect.top) * mapCanvas.height / rect.height];
    }
    function cellText(c) {
      const lines = [`cell ${c}`];
      if (fitness[c] === null) {
        lines.push("empty", "centroid " + fmtVec(centroidOf(c)));
      } else {
        lines.push(`fitness ${fmt(fitness[c], 3)}`, "descriptor " + fmtVec(descriptorOf(c)));
      }
      if (mv.replayByCell.has(c)) lines.push("replay: click to play");
      return lines.join("\n");
    }
    // The cell under a point, or a replayed cell whose ring is within 5 pixels (its cell may be
    // narrower than a pixel: 1024 cells on a 480-pixel strip).
    function cellNear(px, py) {
      const c = mapLayout.cellAt(px, py);
      if (c < 0 || mv.replayByCell.has(c)) return c;
      let best = c, bestD = 25;
      for (const r of data.replays) {
        const [qx, qy] = mapLayout.cellPixel(r.cell);
        if (mapLayout.kind === "bins" && mapLayout.cellAt(qx, qy) !== r.cell) continue;
        const d = (qx - px) * (qx - px) + (qy - py) * (qy - py);
        if (d <= bestD) { bestD = d; best = r.cell; }
      }
      return best;
    }
    mapCanvas.addEventListener("mousemove", (ev) => {
      const [px, py] = eventPixel(ev);
      const c = cellNear(px, py);
      if (c < 0) { tooltip.hidden = true; return; }
      tooltip.textContent = cellText(c);
      tooltip.hidden = false;
      const rect = mapCanvas.getBoundingClientRect();
      tooltip.style.left = Math.max(0, Math.min(ev.clientX - rect.left + 12, rect.width - tooltip.offsetWidth - 2)) + "px";
      tooltip.style.top = (ev.clientY - rect.top + 12) + "px";
    });
    mapCanvas.addEventListener("mouseleave", () => { tooltip.hidden = true; });
    mapCanvas.addEventListener("click", (ev) => {
      const t0 = performance.now();
      const [px, py] = eventPixel(ev);
      const c = cellNear(px, py);
      if (c >= 0) selectCell(mv, c);
      clickHandled = { cell: c, ms: performance.now() - t0 };
    });
    Object.assign(mv, {
      canvas: mapCanvas, tooltip, fitness, buildMap, drawMap,
      layout: () => mapLayout,
      // the point of the map canvas, in client coordinates, that shows cell c
      clientPoint(c) {
        const [px, py] = mapLayout.cellPixel(c);
        const rect = mapCanvas.getBoundingClientRect();
        return { clientX: rect.left + px * rect.width / mapCanvas.width, clientY: rect.top + py * rect.height / mapCanvas.height, bubbles: true };
      },
      shows(c) { const [px, py] = mapLayout.cellPixel(c); return cellNear(px, py) === c; },
    });
    buildMap();
    return mv;
  }
  let clickHandled = null;  // {cell, ms}: the last click's cell and the time its handler took
  function drawColourbar() {
    const cb = document.getElementById("colourbar");
    const ctx = cb.getContext("2d");
    for (let x = 0; x < cb.width; ++x) {
      const c = viridis(x / (cb.width - 1));
      ctx.fillStyle = `rgb(${c[0] | 0},${c[1] | 0},${c[2] | 0})`;
      ctx.fillRect(x, 0, 1, cb.height);
    }
    document.getElementById("cb-min").textContent = fmt(fmin, 2);
    document.getElementById("cb-max").textContent = fmt(fmax, 2);
  }

  // ---------------------------------------------------------------- replay decoding
  function base64Bytes(text) {
    const bin = atob(text);
    const out = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) out[i] = bin.charCodeAt(i);
    return out;
  }
  // zlib (RFC 1950/1951) inflate, synchronous, after zlib's puff.c: the replays are small
  // enough to decode on a click, and a synchronous decode keeps a click one task.
  const LBASE = [3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258];
  const LEXT = [0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0];
  const DBASE = [1, 2, 3, 4, 5, 7, 9, 13, 17, 25, 33, 49, 65, 97, 129, 193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577];
  const DEXT = [0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13];
  const CLORDER = [16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15];
  function huffman(lengths) {
    const count = new Uint16Array(16), offs = new Uint16Array(16), symbol = new Uint16Array(lengths.length);
    for (let i = 0; i < lengths.length; ++i) count[lengths[i]]++;
    count[0] = 0;
    for (let i = 1; i < 16; ++i) offs[i] = offs[i - 1] + count[i - 1];
    for (let i = 0; i < lengths.length; ++i) if (lengths[i]) symbol[offs[lengths[i]]++] = i;
    return { count, symbol };
  }
  const FIXED_LIT = huffman(Uint8Array.from({ length: 288 }, (_, i) => (i < 144 ? 8 : i < 256 ? 9 : i < 280 ? 7 : 8)));
  const FIXED_DIST = huffman(new Uint8Array(30).fill(5));
  function inflate(src, size) {
    const out = new Uint8Array(size);
    if ((src[0] & 15) !== 8 || ((src[0] << 8) | src[1]) % 31 !== 0 || (src[1] & 32)) throw new Error("inflate: not a zlib stream");
    let pos = 2, buf = 0, cnt = 0, op = 0;
    const bits = (n) => {
      while (cnt < n) {
        if (pos >= src.length) throw new Error("inflate: truncated");
        buf |= src[pos++] << cnt;
        cnt += 8;
      }
      const v = buf & ((1 << n) - 1);
      buf >>>= n;
      cnt -= n;
      return v;
    };
    const decode = (h) => {
      let code = 0, first = 0, index = 0;
      for (let len = 1; len < 16; ++len) {
        code |= bits(1);
        const c = h.count[len];
        if (code - c < first) return h.symbol[index + (code - first)];
        index += c;
        first = (first + c) << 1;
        code <<= 1;
      }
      throw new Error("inflate: bad code");
    };
    const codes = (lit, dist) => {
      for (;;) {
        let sym = decode(lit);
        if (sym < 256) {
          if (op >= size) throw new Error("inflate: output overflow");
          out[op++] = sym;
        } else if (sym === 256) {
          return;
        } else {
          sym -= 257;
          if (sym >= 29) throw new Error("inflate: bad length");
          const len = LBASE[sym] + bits(LEXT[sym]);
          const ds = decode(dist);
          if (ds >= 30) throw new Error("inflate: bad distance");
          const d = DBASE[ds] + bits(DEXT[ds]);
          if (d > op || op + len > size) throw new Error("inflate: bad copy");
          for (let k = 0; k < len; ++k, ++op) out[op] = out[op - d];
        }
      }
    };
    let last;
    do {
      last = bits(1);
      const type = bits(2);
      if (type === 0) {
        buf = 0; cnt = 0;  // to a byte boundary
        const len = src[pos] | (src[pos + 1] << 8);
        pos += 4;
        if (pos + len > src.length || op + len > size) throw new Error("inflate: bad stored block");
        out.set(src.subarray(pos, pos + len), op);
        pos += len; op += len;
      } else if (type === 1) {
        codes(FIXED_LIT, FIXED_DIST);
      } else if (type === 2) {
        const nlen = bits(5) + 257, ndist = bits(5) + 1, ncode = bits(4) + 4;
        const cl = new Uint8Array(19);
        for (let i = 0; i < ncode; ++i) cl[CLORDER[i]] = bits(3);
        const clcode = huffman(cl);
        const lens = new Uint8Array(nlen + ndist);
        for (let i = 0; i < nlen + ndist;) {
          const sym = decode(clcode);
          if (sym < 16) { lens[i++] = sym; continue; }
          let len = 0, rep;
          if (sym === 16) {
            if (i === 0) throw new Error("inflate: repeat without a length");
            len = lens[i - 1];
            rep = 3 + bits(2);
          } else {
            rep = sym === 17 ? 3 + bits(3) : 11 + bits(7);
          }
          if (i + rep > nlen + ndist) throw new Error("inflate: too many lengths");
          while (rep--) lens[i++] = len;
        }
        codes(huffman(lens.subarray(0, nlen)), huffman(lens.subarray(nlen)));
      } else {
        throw new Error("inflate: bad block type");
      }
    } while (!last);
    if (op !== size) throw new Error(`inflate: ${op} bytes, expected ${size}`);
    return out;
  }
  // The frames of replay `index` of a map view's run: inflate, undo the per-channel deltas
  // (int16), scale. Decoded once, on first use.
  function decodeReplay(mv, index) {
    if (mv.frameCache.has(index)) return mv.frameCache.get(index);
    const r = mv.data.replays[index];
    const nb = mv.data.model.bodies.length - 1, nf = r.frames;
    const bytes = inflate(base64Bytes(r.data), nb * 7 * nf * 2);
    const out = new Float32Array(nf * nb * 7);
    for (let c = 0; c < nb * 7; ++c) {
      const b = Math.floor(c / 7), k = c % 7;
      let code = 0;
      for (let f = 0; f < nf; ++f) {
        const i = 2 * (c * nf + f);
        code = (code + (bytes[i] | (bytes[i + 1] << 8))) << 16 >> 16;  // int16 wrap
        out[(f * nb + b) * 7 + k] = k < 3 ? r.lo[k] + (code + 32767) / 65534 * (r.hi[k] - r.lo[k]) : code / 32767;
      }
    }
    mv.frameCache.set(index, out);
    return out;
  }

  // ---------------------------------------------------------------- the 3D scene
  const sceneCanvas = document.getElementById("scene");
  const renderer = new THREE.WebGLRenderer({ canvas: sceneCanvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(sceneCanvas.width, sceneCanvas.height, false);
  const BACKGROUND = 0xdfe8f0;
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BACKGROUND);
  const camera = new THREE.PerspectiveCamera(45, sceneCanvas.width / sceneCanvas.height, 0.05, 500);
  camera.up.set(0, 0, 1);  // MuJoCo is z-up
  camera.position.set(0, -4, 1.6);
  const controls = new THREE.OrbitControls(camera, sceneCanvas);
  controls.target.set(0, 0, 0.8);
  controls.update();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 0.75));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(3, -5, 8);
  scene.add(sun);

  function checkerTexture() {
    const c = document.createElement("canvas");
    c.width = c.height = 64;
    const ctx = c.getContext("2d");
    ctx.fillStyle = "#c8ccd2"; ctx.fillRect(0, 0, 64, 64);
    ctx.fillStyle = "#a9afb8"; ctx.fillRect(0, 0, 32, 32); ctx.fillRect(32, 32, 32, 32);
    const tex = new THREE.CanvasTexture(c);
    tex.wrapS = tex.wrapT = THREE.RepeatWrapping;
    tex.magFilter = THREE.NearestFilter;
    return tex;
  }
  function geomObject(g) {
    const colour = new THREE.Color(g.rgba[0], g.rgba[1], g.rgba[2]);
    const material = new THREE.MeshLambertMaterial({ color: colour });
    const s = g.size;
    const zAxis = (geometry) => geometry.rotateX(Math.PI / 2);  // three's cylinders run along y
    let object = null;
    switch (g.type) {
      case 0: {  // plane: size 0 = infinite
        const w = s[0] > 0 ? 2 * s[0] : 400, h = s[1] > 0 ? 2 * s[1] : 400;
        const tex = checkerTexture();
        tex.repeat.set(w, h);  // 1 m squares of 4 tiles
        object = new THREE.Mesh(new THREE.PlaneGeometry(w, h), new THREE.MeshLambertMaterial({ map: tex }));
        break;
      }
      case 2: object = new THREE.Mesh(new THREE.SphereGeometry(s[0], 20, 14), material); break;
      case 3: {  // capsule: radius, half-length along z
        object = new THREE.Group();
        object.add(new THREE.Mesh(zAxis(new THREE.CylinderGeometry(s[0], s[0], 2 * s[1], 20, 1, true)), material));
        for (const z of [-s[1], s[1]]) {
          const cap = new THREE.Mesh(new THREE.SphereGeometry(s[0], 20, 14), material);
          cap.position.set(0, 0, z);
          object.add(cap);
        }
        break;
      }
      case 4: {
        object = new THREE.Mesh(new THREE.SphereGeometry(1, 20, 14), material);
        object.scale.set(s[0], s[1], s[2]);
        break;
      }
      case 5: object = new THREE.Mesh(zAxis(new THREE.CylinderGeometry(s[0], s[0], 2 * s[1], 20)), material); break;
      case 6: object = new THREE.Mesh(new THREE.BoxGeometry(2 * s[0], 2 * s[1], 2 * s[2]), material); break;
      default: return null;  // heightfields and meshes are not drawn
    }
    object.position.set(g.pos[0], g.pos[1], g.pos[2]);
    object.quaternion.set(g.quat[1], g.quat[2], g.quat[3], g.quat[0]);
    return object;
  }
  // The robot of a run: its geoms, grouped by body (world geoms at the root).
  let model = null, robotRoot = null, bodyObjects = [], skippedGeoms = 0;
  function setModel(m) {
    if (m === model) return;
    if (robotRoot) scene.remove(robotRoot);
    model = m;
    // a particle world has no torso to follow: its camera stays fixed above it
    if (m.robot === "simple_spread") document.getElementById("camera").value = "orbit";
    robotRoot = new THREE.Group();
    scene.add(robotRoot);
    bodyObjects = model.bodies.map((_, b) => {
      const o = new THREE.Group();
      if (b > 0) robotRoot.add(o);
      return o;
    });
    skippedGeoms = 0;
    for (const g of model.geoms) {
      if (g.rgba[3] === 0) continue;  // invisible in MuJoCo too
      const o = geomObject(g);
      if (!o) { skippedGeoms++; continue; }
      if (g.body === 0) robotRoot.add(o); else bodyObjects[g.body].add(o);
    }
    const legend = document.getElementById("legend");
    legend.innerHTML = model.agents.map((name, a) => {
      const c = model.agent_colours[a].map((x) => Math.round(255 * x));
      return `<span class="swatch" style="background: rgb(${c.join(",")})"></span>${name}`;
    }).join("") + (model.body_agent.some((a, b) => b > 0 && a < 0) ? ' <span class="swatch" style="background: #ccc"></span>no agent (model colour)' : "");
  }

  let current = null;  // {mv, index, replay, frames: Float32Array, frame}
  let playing = false, lastTick = null;
  const scrub = document.getElementById("scrub");
  const playButton = document.getElementById("play");
  const frameLabel = document.getElementById("frame-label");
  const cameraMode = document.getElementById("camera");
  const speedChoice = document.getElementById("speed");

  function torsoPosition(frames, f) {
    const nb = model.bodies.length - 1, o = (f * nb + 0) * 7;  // body 1 = the main body
    return new THREE.Vector3(frames[o], frames[o + 1], frames[o + 2]);
  }
  function placeBodies(fr, f) {
    const nb = model.bodies.length - 1;
    for (let b = 1; b <= nb; ++b) {
      const o = (f * nb + b - 1) * 7;
      bodyObjects[b].position.set(fr[o], fr[o + 1], fr[o + 2]);
      bodyObjects[b].quaternion.set(fr[o + 4], fr[o + 5], fr[o + 6], fr[o + 3]);
    }
  }
  function showFrame(f) {
    if (!current) return;
    const nf = current.replay.frames;
    f = Math.max(0, Math.min(nf - 1, f | 0));
    current.frame = f;
    const fr = current.frames;
    placeBodies(fr, f);
    if (cameraMode.value === "follow") {
      const p = torsoPosition(fr, f);
      const offset = camera.position.clone().sub(controls.target);
      controls.target.set(p.x, p.y, controls.target.z);
      camera.position.copy(controls.target).add(offset);
      controls.update();
    }
    scrub.value = f;
    frameLabel.textContent = `frame ${f}/${nf - 1} \u00b7 t = ${(f * model.dt).toFixed(2)} s`;
    renderer.render(scene, camera);
  }
  function resetCamera() {
    // looking from the side (-y, as mixme render's default azimuth), far enough to see the
    // whole robot of frame 0 (the bounding box of its geoms)
    placeBodies(current.frames, 0);
    const box = new THREE.Box3();
    for (let b = 1; b < bodyObjects.length; ++b) box.expandByObject(bodyObjects[b]);
    const centre = box.getCenter(new THREE.Vector3());
    const radius = Math.max(0.3, box.getSize(new THREE.Vector3()).length() / 2);
    const d = 2.6 * radius + 0.4;
    controls.target.set(centre.x, centre.y, Math.max(0.2, centre.z));
    if (model.robot === "simple_spread") {
      // the particle world is flat: look down on it from high above its -y side
      controls.target.set(centre.x, centre.y, 0);
      camera.position.set(centre.x, centre.y - 0.9 * d, 2.4 * d);
    } else {
      camera.position.set(centre.x + 0.3 * d, centre.y - d, centre.z + 0.35 * d);
    }
    controls.update();
  }
  function episodeTable(mv, r) {
    const run = mv.data.run;
    const table = document.getElementById("episode-table");
    const row = (name, a, b) => `<tr><th>${name}</th><td>${a}</td><td>${b}</td></tr>`;
    table.innerHTML = "<tr><th></th><th>this replay</th><th>archived</th></tr>" +
      row("return / fitness", fmt(r.return, 4), fmt(r.archived_fitness, 4)) +
      row("length (steps)", `${r.length}${r.terminated ? " (terminated)" : ""}${r.diverged ? " (diverged)" : ""}`,
        `\u2264 ${run.episode_length}`) +
      row("descriptor", fmtVec(r.descriptor), fmtVec(r.archived_descriptor));
    document.getElementById("episode-note").textContent =
      `The replay is episode ${r.episode} of mixme eval --run ${run.dir} --cell ${r.cell} ` +
      `(initial state from seed ${r.seed}), recorded by the engine's episode runner; the archived ` +
      `values are the training evaluation's.` + (skippedGeoms ? ` ${skippedGeoms} mesh geoms not drawn.` : "");
  }
  function openReplay(mv, index, frames) {
    const r = mv.data.replays[index];
    setModel(mv.data.model);
    current = { mv, index, replay: r, frames, frame: 0 };
    document.getElementById("replay-title").textContent = (STUDY ? `${mv.entry.label} ` : "") +
      `cell ${r.cell}` + (index === 0 ? " (best elite)" : "");
    scrub.max = r.frames - 1;
    resetCamera();
    episodeTable(mv, r);
    for (const b of document.querySelectorAll("#replay-list button")) {
      b.classList.toggle("current", +b.dataset.entry === mv.entryIndex && +b.dataset.cell === r.cell);
    }
    showFrame(0);
    return true;
  }
  let selectedView = null;
  // Selects cell c of a map view and opens its replay (decoded on first use). Returns whether
  // it has one.
  function selectCell(mv, c) {
    if (selectedView && selectedView !== mv) {
      selectedView.selectedCell = -1;
      selectedView.drawMap();
    }
    selectedView = mv;
    mv.selectedCell = c;
    mv.drawMap();
    const msg = document.getElementById("map-message");
    if (!mv.replayByCell.has(c)) {
      msg.textContent = mv.fitness[c] === null
        ? `Cell ${c} is empty.`
        : `Cell ${c} has no replay in this page: mixme view --run ${mv.data.run.dir} --cells ${c} --out FILE.html adds one.`;
      return false;
    }
    msg.textContent = "";
    const index = mv.replayByCell.get(c);
    let frames;
    try {
      frames = decodeReplay(mv, index);
    } catch (e) {
      console.error(e);
      msg.textContent = String(e);
      return false;
    }
    return openReplay(mv, index, frames);
  }
  playButton.addEventListener("click", () => {
    playing = !playing;
    playButton.textContent = playing ? "Pause" : "Play";
    if (current && playing && current.frame >= current.replay.frames - 1) showFrame(0);
    lastTick = null;
  });
  scrub.addEventListener("input", () => { showFrame(+scrub.value); });
  cameraMode.addEventListener("change", () => { if (current) { resetCamera(); showFrame(current.frame); } });
  controls.addEventListener("change", () => { if (!playing) renderer.render(scene, camera); });
  let playTime = 0;
  function tick(now) {
    if (playing && current) {
      if (lastTick === null) { lastTick = now; playTime = current.frame * model.dt; }
      playTime += (now - lastTick) / 1000 * (+speedChoice.value);
      lastTick = now;
      const f = Math.floor(playTime / model.dt);
      if (f >= current.replay.frames - 1) {
        showFrame(current.replay.frames - 1);
        playing = false;
        playButton.textContent = "Play";
      } else if (f !== current.frame) {
        showFrame(f);
      }
    }
    requestAnimationFrame(tick);
  }

  // ---------------------------------------------------------------- curves
  function parseCsv(text) {
    const lines = text.trim().split("\n");
    const header = lines[0].split(",");
    const rows = lines.slice(1).filter((l) => l.length).map((l) => l.split(","));
    const col = (name) => {
      const i = header.indexOf(name);
      return i < 0 ? null : rows.map((r) => (r[i] === "" ? NaN : +r[i]));
    };
    return { header, rows, col, raw: (name) => { const i = header.indexOf(name); return rows.map((r) => r[i]); } };
  }
  function axisTick(v, span) {  // short axis labels: 1.25M, 336k, 0.72; enough digits for span
    const a = Math.abs(v);
    if (a >= 1e6) return (v / 1e6).toFixed(2) + "M";
    if (a >= 1e4) return (v / 1e3).toFixed(0) + "k";
    const digits = Math.max(0, Math.min(6, Math.ceil(-Math.log10(span / 4 || 1)) + 1));
    return v.toFixed(a >= 100 ? 0 : digits);
  }
  function linePlot(parent, title, xLabel, series) {
    // series: [{name, x: [], y: [], colour}]
    const W = 300, H = 200, L = 58, R = 10, TOP = series.length > 1 ? 34 : 22, BOT = 36;
    const c = document.createElement("canvas");
    c.width = W; c.height = H;
    parent.appendChild(c);
    const ctx = c.getContext("2d");
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const s of series) {
      s.x.forEach((x, i) => {
        const y = s.y[i];
        if (!isFinite(x) || !isFinite(y)) return;
        x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
      });
    }
    ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, W, H);
    ctx.fillStyle = "#222"; ctx.font = "12px sans-serif";
    ctx.fillText(title, L, 14);
    if (!(x0 <= x1)) { ctx.fillText("no data", L, H / 2); return; }
    if (x0 === x1) { x0 -= 1; x1 += 1; }
    if (y0 === y1) { y0 -= 1; y1 += 1; }
    const pad = (y1 - y0) * 0.05; y0 -= pad; y1 += pad;
    const X = (x) => L + (x - x0) / (x1 - x0) * (W - L - R);
    const Y = (y) => H - BOT - (y - y0) / (y1 - y0) * (H - BOT - TOP);
    ctx.strokeStyle = "#888"; ctx.lineWidth = 1;
    ctx.strokeRect(L, TOP, W - L - R, H - BOT - TOP);
    ctx.font = "10px sans-serif";
    for (let i = 0; i <= 4; ++i) {
      const xv = x0 + (x1 - x0) * i / 4, yv = y0 + (y1 - y0) * i / 4;
      const xt = axisTick(xv, x1 - x0);
      ctx.fillText(xt, Math.min(W - 4 - ctx.measureText(xt).width, X(xv) - ctx.measureText(xt).width / 2), H - BOT + 12);
      ctx.fillText(axisTick(yv, y1 - y0), 2, Y(yv) + 3);
    }
    ctx.font = "11px sans-serif";
    ctx.fillText(xLabel, L + (W - L - R) / 2 - 30, H - 6);
    series.forEach((s, k) => {
      ctx.strokeStyle = s.colour; ctx.lineWidth = 1.6;
      ctx.beginPath();
      let started = false;
      s.x.forEach((x, i) => {
        const y = s.y[i];
        if (!isFinite(x) || !isFinite(y)) return;
        if (!started) { ctx.moveTo(X(x), Y(y)); started = true; } else ctx.lineTo(X(x), Y(y));
      });
      ctx.stroke();
      if (series.length > 1) {  // legend above the plot
        ctx.fillStyle = s.colour;
        ctx.fillText(s.name, L + 115 * k, TOP - 4);
      }
    });
  }
  // Curves of a group: one line per entry (a study's methods), from its run or its results.
  function drawCurves(group) {
    const div = document.getElementById("curves"), gdiv = document.getElementById("generalise");
    div.textContent = "";
    gdiv.textContent = "";
    document.getElementById("corrected").textContent = "";
    const entries = group.entries.map((e, k) => ({
      label: e.label, colour: METHOD_COLOURS[k % METHOD_COLOURS.length],
      metrics: (e.run ? e.run.metrics_csv : e.metrics_csv) || "",
      generalise: (e.run ? e.run.generalise_csv : e.generalise_csv) || {},
      corrected: e.run ? e.run.corrected : e.summary && e.summary.corrected,
    }));
    const parsed = entries.map((e) => (e.metrics ? parseCsv(e.metrics) : null));
    if (!parsed.some((m) => m)) { div.textContent = "no metrics.csv"; return; }
    const useSteps = parsed.some((m) => m && (m.col("env_steps") || []).some((v) => v > 0));
    const xl = useSteps ? "Environment steps" : "Evaluations";
    for (const [key, label] of [["qd_score", "QD score"], ["coverage", "Coverage"], ["max_fitness", "Max fitness"], ["mean_fitness", "Mean fitness"]]) {
      const series = [];
      entries.forEach((e, k) => {
        const m = parsed[k];
        if (!m || !m.col(key)) return;
        series.push({ name: e.label, x: m.col(useSteps ? "env_steps" : "evaluations"), y: m.col(key), colour: e.colour });
      });
      if (series.length) linePlot(div, label, xl, series);
    }
    const lines = [];
    for (const e of entries) {
      const c = e.corrected;
      if (!c) continue;
      lines.push((STUDY ? `${e.label}: ` : "") +
        `corrected metrics (every elite re-evaluated over ${c.episodes} episodes): ` +
        `QD score ${fmt(c.qd_score, 1)}, coverage ${fmt(c.coverage, 4)}, max fitness ${fmt(c.max_fitness, 2)}, ` +
        `mean fitness ${fmt(c.mean_fitness, 2)}, ${c.num_elites} of ${c.archived_elites} elites kept.`);
    }
    document.getElementById("corrected").textContent = lines.join("\n");
    const perturbations = [...new Set(entries.flatMap((e) => Object.keys(e.generalise)))].sort();
    document.getElementById("generalise-title").hidden = perturbations.length === 0;
    for (const name of perturbations) {
      const series = [];
      entries.forEach((e) => {
        if (!e.generalise[name]) return;
        const g = parseCsv(e.generalise[name]);
        const mult = g.col("multiplier");
        if (STUDY) {
          series.push({ name: e.label, x: mult, y: g.col("max_median_fitness"), colour: e.colour });
        } else {
          series.push({ name: "max of median", x: mult, y: g.col("max_median_fitness"), colour: "#1f77b4" },
            { name: "mean of median", x: mult, y: g.col("mean_median"), colour: "#ff7f0e" });
        }
      });
      linePlot(gdiv, `${name}: ${STUDY ? "max of median fitness" : "fitness under perturbation"}`, `${name} multiplier`, series);
    }
  }

  // ---------------------------------------------------------------- groups (a study's robots)
  let views = [];  // the map views of the group shown
  function showGroup(g) {
    const group = GROUPS[g];
    setScale(group);
    drawColourbar();
    const maps = document.getElementById("maps");
    maps.textContent = "";
    const width = !STUDY ? 480 : group.entries.length > 2 ? 300 : 400;
    views = [];
    selectedView = null;
    group.entries.forEach((e, k) => {
      if (e.run) {
        views.push(makeMapView(e, k, maps, width));
      } else {
        const block = document.createElement("div");
        block.className = "map-block";
        block.innerHTML = "<h3></h3><div class='note'></div>";
        block.firstChild.textContent = `${e.label} (${e.unit})`;
        block.lastChild.textContent = e.note || "no run folder";
        maps.appendChild(block);
      }
    });
    const list = document.getElementById("replay-list");
    list.textContent = "";
    for (const mv of views) {
      mv.data.replays.forEach((r, i) => {
        const b = document.createElement("button");
        b.type = "button";
        b.dataset.cell = r.cell;
        b.dataset.entry = mv.entryIndex;
        b.textContent = (STUDY ? `${mv.entry.label} ` : "") + `cell ${r.cell}: ${fmt(r.archived_fitness, 1)}` + (i === 0 ? " (best)" : "");
        b.title = "descriptor " + fmtVec(r.archived_descriptor);
        b.addEventListener("click", () => selectCell(mv, r.cell));
        list.appendChild(b);
      });
    }
    drawCurves(group);
    if (STUDY) {
      document.getElementById("title").textContent = `study ${PAGE.study.name} \u00b7 ${group.title}`;
      document.getElementById("subtitle").textContent = (PAGE.study.description ? `${PAGE.study.description} \u00b7 ` : "") +
        `plan ${PAGE.study.plan}, results ${PAGE.study.results}, runs ${PAGE.study.runs}`;
      document.getElementById("map-heading").textContent = "Archives (one colour scale)";
      for (const b of document.querySelectorAll("#tabs button")) b.classList.toggle("current", +b.dataset.group === g);
    } else {
      const run = PAGE.run, archive = PAGE.archive;
      document.getElementById("title").textContent =
        `${run.env} \u00b7 ${run.method} \u00b7 seed ${run.seed} \u00b7 iteration ${run.iteration}`;
      document.getElementById("subtitle").textContent =
        `${run.dir} \u00b7 ${archive.type} archive, ${archive.cells} cells, ${archive.dim}-D descriptor (${run.descriptor}) ` +
        `\u00b7 ${run.evaluations} evaluations \u00b7 agents: ${PAGE.model.agents.join(", ")}`;
    }
  }
  if (STUDY) {
    document.body.classList.add("study");
    const tabs = document.getElementById("tabs");
    tabs.hidden = false;
    GROUPS.forEach((group, g) => {
      const b = document.createElement("button");
      b.type = "button";
      b.dataset.group = g;
      b.textContent = group.title;
      b.addEventListener("click", () => { showGroup(g); openFirst(); });
      tabs.appendChild(b);
    });
  }
  function openFirst() {
    const mv = views.find((v) => v.data.replays.length);
    if (mv) selectCell(mv, mv.data.replays[0].cell);
  }

  // ---------------------------------------------------------------- start, test hook
  document.title = STUDY ? `mixme study view: ${PAGE.study.name}` : `mixme view: ${PAGE.run.env} ${PAGE.run.method} seed ${PAGE.run.seed}`;
  window.addEventListener("error", (e) => { document.title = "MIXME-AUTOTEST FAIL error " + e.message; });
  // The first render compiles the materials' shaders (slow in software WebGL): done at load
  // with the first run's robot, so that a click only decodes and draws.
  {
    const first = GROUPS.flatMap((g) => g.entries).find((e) => e.run);
    if (first) setModel(first.run.model);
  }
  renderer.render(scene, camera);
  const startGroup = STUDY && params.has("robot") ? Math.max(0, GROUPS.findIndex((g) => g.title === params.get("robot"))) : 0;
  const tMap0 = performance.now();
  showGroup(startGroup);
  const mapMs = performance.now() - tMap0;
  requestAnimationFrame(tick);

  function readPixels() {
    const gl = renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    return px;
  }
  function autotest() {
    const out = [`map_ms=${mapMs.toFixed(1)}`, `load_ms=${(performance.now() - T_START).toFixed(1)}`];
    const fail = (why) => { document.title = "MIXME-AUTOTEST FAIL " + why + " " + out.join(" "); };
    const mv = views.find((v) => v.data.replays.length);
    if (!mv) return fail("no replays");
    const cell = params.has("cell") ? +params.get("cell") : mv.data.replays[0].cell;
    // hover: the tooltip names the cell
    const at = mv.clientPoint(cell);
    mv.canvas.dispatchEvent(new MouseEvent("mousemove", at));
    if (!mv.tooltip.textContent.startsWith(`cell ${cell}\n`)) return fail(`tooltip "${mv.tooltip.textContent.split("\n")[0]}" is not cell ${cell}`);
    // the page has loaded when the GPU has drawn the initial scene (shaders compiled)
    const gl = renderer.getContext();
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    out.push(`ready_ms=${(performance.now() - T_START).toFixed(1)}`);
    // the click: the map's own handler finds the cell, decodes its replay and draws frame 0,
    // until the frame is on the canvas
    const t0 = performance.now();
    mv.canvas.dispatchEvent(new MouseEvent("click", at));
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    const clickMs = performance.now() - t0;
    out.push(`click_ms=${clickMs.toFixed(1)}`, `handler_ms=${clickHandled ? clickHandled.ms.toFixed(2) : "none"}`, `cell=${cell}`);
    if (!current || current.mv !== mv || current.replay.cell !== cell) return fail("the click did not open the replay");
    // a second click, on another replayed cell (of the next run on a study's page)
    const mv2 = views.find((v) => v !== mv && v.data.replays.length) || mv;
    const other = mv2.data.replays.find((r) => (mv2 !== mv || r.cell !== cell) && mv2.shows(r.cell));
    if (other) {
      const t1 = performance.now();
      mv2.canvas.dispatchEvent(new MouseEvent("click", mv2.clientPoint(other.cell)));
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
      out.push(`click2_ms=${(performance.now() - t1).toFixed(1)}`, `cell2=${other.cell}`);
      if (!current || current.mv !== mv2 || current.replay.cell !== other.cell) return fail(`the click on cell ${other.cell} did not open its replay`);
      mv.canvas.dispatchEvent(new MouseEvent("click", at));  // back to the first cell
    }
    cameraMode.value = "orbit";  // fixed camera: what changes is the robot
    resetCamera();
    const second = Math.min(current.replay.frames - 1, 25);
    showFrame(0);
    const a = readPixels();
    showFrame(second);
    const b = readPixels();
    const bg = new THREE.Color(BACKGROUND);
    const bgc = [bg.r * 255, bg.g * 255, bg.b * 255];
    let nonBackground = 0, changed = 0;
    for (let i = 0; i < a.length; i += 4) {
      if (Math.abs(a[i] - bgc[0]) + Math.abs(a[i + 1] - bgc[1]) + Math.abs(a[i + 2] - bgc[2]) > 12) nonBackground++;
      if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 24) changed++;
    }
    out.push(`frames=0,${second}`, `nonbackground=${nonBackground}`, `changed=${changed}`, `pixels=${a.length / 4}`);
    if (second === 0) return fail("a one-frame replay");
    if (changed < 50) return fail("the robot did not move on the canvas");
    // Play: the animation loop advances the replay from frame 0 (the page's clock)
    showFrame(0);
    playButton.click();
    let polls = 0;
    const waitForPlay = () => {  // animation frames come when the browser draws: poll, up to 10 s
      if (current.frame === 0 && ++polls < 100) { setTimeout(waitForPlay, 100); return; }
      const reached = current.frame;
      if (playing) playButton.click();  // pause (unless it reached the end and stopped)
      out.push(`played_to=${reached}`);
      if (!(reached > 0)) return fail("Play did not advance the replay");
      showFrame(second);
      if (STUDY && GROUPS.length > 1) {  // the next robot's tab: its maps and first replay
        document.querySelector('#tabs button[data-group="1"]').click();
        const blocks = document.querySelectorAll("#maps .map-block").length;
        out.push(`tab2_blocks=${blocks}`);
        if (blocks !== GROUPS[1].entries.length) return fail(`tab 2 shows ${blocks} maps`);
        if (views.some((v) => v.data.replays.length) && !(current && current.mv === views.find((v) => v.data.replays.length))) {
          return fail("tab 2 did not open its first replay");
        }
      }
      document.title = "MIXME-AUTOTEST PASS " + out.join(" ");
      console.log("MIXME-AUTOTEST " + out.join(" "));
    };
    setTimeout(waitForPlay, 100);
  }
  if (AUTOTEST) {
    try { autotest(); } catch (e) { document.title = "MIXME-AUTOTEST FAIL exception " + e; }
  } else {
    // ?cell=C&frame=F&camera=orbit opens a replay at a frame (links, screenshots); on a study's
    // page ?robot=R picks the tab and the cell is of its first run
    if (params.get("camera") === "orbit") cameraMode.value = "orbit";
    const mv = views.find((v) => v.data.replays.length);
    if (mv) {
      const cell = params.has("cell") ? +params.get("cell") : mv.data.replays[0].cell;
      if (selectCell(mv, cell) && params.has("frame") && current) showFrame(+params.get("frame"));
    }
  }
})();

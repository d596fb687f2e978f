// Live Monte Carlo for the lecture's slides, computed in the browser. The estimators follow the
// labs' formulas (docs/lecture.md): lab 1's integrate(), lab 2's integrateStratified(), lab 3's
// sampleDiscRejection(), squareToDiscPolar() and squareToDiscConcentric(). The random numbers
// come from a small seeded generator of this file, not from the C++ mc::Rng, so the numbers
// differ from the labs' while their distribution is the same. Plain JavaScript, no framework.
(function () {
  'use strict';

  // f(x) = exp(sin(3x²)) on [0, 1] and its integral (REFERENCES: 1.7760990452...).
  function f(x) { return Math.exp(Math.sin(3 * x * x)); }
  var EXACT = 1.7760990452428437; // the integral (REFERENCES.md)

  // σ² of f(U), U uniform: ∫f² − I², by Simpson's rule (20 000 intervals; f is smooth).
  function varianceOfF() {
    var m = 20000, h = 1 / m, sum = 0, sum2 = 0;
    for (var i = 0; i <= m; ++i) {
      var w = i === 0 || i === m ? 1 : i % 2 ? 4 : 2, v = f(i * h);
      sum += w * v;
      sum2 += w * v * v;
    }
    var mean = sum * h / 3;
    return sum2 * h / 3 - mean * mean;
  }
  var SIGMA2 = varianceOfF();

  // A seeded generator (mulberry32): u uniform in [0, 1) with 32 random bits.
  function rng(seed) {
    var a = seed >>> 0;
    return function () {
      a = (a + 0x6D2B79F5) >>> 0;
      var t = a;
      t = Math.imul(t ^ (t >>> 15), t | 1);
      t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
      return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
    };
  }

  // Lab 1: the mean of f at n uniform points. Lab 2: one jittered point in each of n strata.
  function plainEstimate(n, u) {
    var s = 0;
    for (var i = 0; i < n; ++i) s += f(u());
    return s / n;
  }
  function jitteredEstimate(n, u) {
    var s = 0;
    for (var i = 0; i < n; ++i) s += f((i + u()) / n);
    return s / n;
  }

  // Lab 3's disc samplers on the unit disc.
  function discRejection(u) {
    for (var tries = 1; ; ++tries) {
      var x = 2 * u() - 1, y = 2 * u() - 1;
      if (x * x + y * y <= 1) return { x: x, y: y, tries: tries };
    }
  }
  function discPolar(a, b, wrong) {
    var r = wrong ? a : Math.sqrt(a), phi = 2 * Math.PI * b;
    return { x: r * Math.cos(phi), y: r * Math.sin(phi) };
  }
  function discConcentric(a, b) {
    var x = 2 * a - 1, y = 2 * b - 1;
    if (x === 0 && y === 0) return { x: 0, y: 0 };
    var r, phi;
    if (Math.abs(x) > Math.abs(y)) { r = x; phi = Math.PI / 4 * (y / x); }
    else { r = y; phi = Math.PI / 2 - Math.PI / 4 * (x / y); }
    return { x: r * Math.cos(phi), y: r * Math.sin(phi) };
  }

  // ---- drawing -------------------------------------------------------------------------------

  function canvasIn(parent) {
    var c = document.createElement('canvas');
    parent.appendChild(c);
    return c;
  }
  function fit(c) {
    var r = c.getBoundingClientRect(), d = window.devicePixelRatio || 1;
    c.width = Math.max(1, Math.round(r.width * d));
    c.height = Math.max(1, Math.round(r.height * d));
    var g = c.getContext('2d');
    g.setTransform(d, 0, 0, d, 0, 0);
    return { g: g, w: r.width, h: r.height };
  }
  function button(parent, text, act) {
    var b = document.createElement('button');
    b.type = 'button';
    b.textContent = text;
    b.addEventListener('click', function (e) { act(b); e.stopPropagation(); });
    parent.appendChild(b);
    return b;
  }
  // "auto": calls step() every `ms` until it returns true or the button is pressed again.
  function autoButton(parent, ms, step) {
    var timer = null;
    return button(parent, 'auto', function (b) {
      var stop = function () { clearInterval(timer); timer = null; b.setAttribute('aria-pressed', 'false'); };
      if (timer) { stop(); return; }
      b.setAttribute('aria-pressed', 'true');
      timer = setInterval(function () { if (step()) stop(); }, ms);
    });
  }
  function label(g, text, x, y, colour, size) {
    g.fillStyle = colour;
    g.font = size + 'px system-ui, sans-serif';
    g.fillText(text, x, y);
  }

  // Estimate against N on a log N axis: the running estimate, its ±2 s/√N band, the exact value
  // and the envelope I ± 2σ/√N.
  function plotRunning(c, history) {
    var p = fit(c), g = p.g, w = p.w, h = p.h, font = Math.max(16, Math.min(28, h / 24));
    if (w < 50 || h < 50) return; // on a slide not shown: drawn when it is
    var left = 4.5 * font, bottom = 2.8 * font, right = 2 * font;
    g.clearRect(0, 0, w, h);
    var nMax = Math.max(10, history.length ? history[history.length - 1].n : 10);
    var lo = EXACT - 0.6, hi = EXACT + 0.6;
    var X = function (n) { return left + (w - left - right) * Math.log(n) / Math.log(nMax); };
    var Y = function (v) { return 10 + (h - bottom - 10) * (hi - v) / (hi - lo); };
    g.strokeStyle = '#555';
    g.strokeRect(left, 10, w - left - right, h - bottom - 10);
    g.textAlign = 'center';
    for (var k = 0; Math.pow(10, k) <= nMax; ++k)
      label(g, k === 0 ? '1' : '10^' + k, X(Math.pow(10, k)), h - bottom + 1.1 * font, '#aaa', font * 0.8);
    label(g, 'N (log scale)', left + (w - left - right) / 2, h - 0.4 * font, '#aaa', font * 0.85);
    g.textAlign = 'right';
    [lo + 0.1, EXACT, hi - 0.1].forEach(function (v) { label(g, v.toFixed(2), left - 8, Y(v) + 6, '#aaa', font * 0.8); });
    g.textAlign = 'left';
    g.save();
    g.beginPath(); g.rect(left, 10, w - left - right, h - bottom - 10); g.clip();
    // The envelope I ± 2σ/√N.
    g.fillStyle = 'rgba(255, 210, 122, 0.15)';
    g.beginPath();
    for (var n = 1; n <= nMax; n *= 1.1) g.lineTo(X(n), Y(EXACT + 2 * Math.sqrt(SIGMA2 / n)));
    for (n /= 1.1; n >= 1; n /= 1.1) g.lineTo(X(n), Y(EXACT - 2 * Math.sqrt(SIGMA2 / n)));
    g.fill();
    g.strokeStyle = '#ffd27a';
    g.beginPath(); g.moveTo(left, Y(EXACT)); g.lineTo(w - right, Y(EXACT)); g.stroke();
    // The running estimate.
    g.strokeStyle = '#7fc8ff';
    g.lineWidth = 2;
    g.beginPath();
    history.forEach(function (pt, i) {
      var y = Y(Math.min(hi, Math.max(lo, pt.v)));
      if (i === 0) g.moveTo(X(pt.n), y); else g.lineTo(X(pt.n), y);
    });
    g.stroke();
    g.lineWidth = 1;
    g.restore();
    label(g, 'exact I ± 2σ/√N', left + 10, 10 + font, '#ffd27a', font * 0.9);
    label(g, 'running estimate', left + 10, 10 + 2.2 * font, '#7fc8ff', font * 0.9);
  }

  function integrateDemo(root) {
    var u = rng(1), n = 0, sum = 0, sum2 = 0, history = [];
    var panels = document.createElement('div'); panels.className = 'panels'; root.appendChild(panels);
    var panel = document.createElement('div'); panel.className = 'panel'; panels.appendChild(panel);
    var c = canvasIn(panel);
    var out = document.createElement('div'); out.className = 'readout'; panel.appendChild(out);
    function add(k) {
      for (var i = 0; i < k; ++i) {
        var v = f(u());
        sum += v; sum2 += v * v; ++n;
        if (n < 100 || n % Math.max(1, Math.floor(n / 200)) === 0) history.push({ n: n, v: sum / n });
      }
      show();
    }
    function state() {
      var mean = sum / n, s2 = n > 1 ? (sum2 - n * mean * mean) / (n - 1) : 0;
      return { n: n, estimate: mean, standardError: Math.sqrt(s2 / n), exact: EXACT, sigma2: SIGMA2 };
    }
    function show() {
      var s = state();
      plotRunning(c, history);
      out.textContent = n ? 'plain Monte Carlo: N = ' + n + ', estimate ' + s.estimate.toFixed(5) +
        ' ± ' + (2 * s.standardError).toFixed(5) + ' (2σ), exact 1.77610' : 'press “draw” to start';
    }
    function reset() { u = rng(1); n = 0; sum = 0; sum2 = 0; history = []; show(); }
    var controls = document.createElement('div'); controls.className = 'controls'; root.appendChild(controls);
    button(controls, 'draw 10', function () { add(10); });
    button(controls, 'draw 1000', function () { add(1000); });
    autoButton(controls, 50, function () { add(Math.max(1, Math.floor(n / 20))); return n > 1e6; });
    button(controls, 'reset', reset);
    window.addEventListener('resize', show);
    add(100); // the slide opens on a run under way
    return { add: add, state: state, reset: reset, redraw: show };
  }

  // Plain and jittered side by side: the error of a fresh estimate at each N, on log-log axes.
  function stratifyDemo(root) {
    var u = rng(2), sizes = [], plain = [], jittered = [], n = 1;
    var panels = document.createElement('div'); panels.className = 'panels'; root.appendChild(panels);
    var sides = ['plain Monte Carlo', 'jittered: one sample per stratum'].map(function (name) {
      var panel = document.createElement('div'); panel.className = 'panel'; panels.appendChild(panel);
      var c = canvasIn(panel), out = document.createElement('div');
      out.className = 'readout'; out.textContent = name; panel.appendChild(out);
      return { name: name, c: c, out: out };
    });
    function plot(side, errors, slope) {
      var p = fit(side.c), g = p.g, w = p.w, h = p.h, font = Math.max(16, Math.min(26, h / 24));
      if (w < 50 || h < 50) return; // on a slide not shown: drawn when it is
      var left = 4.5 * font, bottom = 2.8 * font, right = 2 * font;
      g.clearRect(0, 0, w, h);
      var X = function (m) { return left + (w - left - right) * Math.log10(m) / 6; };
      var Y = function (e) { return 10 + (h - bottom - 10) * (-Math.log10(e)) / 10; };
      g.strokeStyle = '#555'; g.strokeRect(left, 10, w - left - right, h - bottom - 10);
      g.textAlign = 'center';
      for (var k = 0; k <= 6; k += 2) label(g, k ? '10^' + k : '1', X(Math.pow(10, k)), h - bottom + 1.1 * font, '#aaa', font * 0.8);
      label(g, 'N (log scale)', left + (w - left - right) / 2, h - 0.4 * font, '#aaa', font * 0.85);
      g.textAlign = 'right';
      for (var e = 0; e <= 10; e += 2) label(g, e ? '10^-' + e : '1', left - 8, Y(Math.pow(10, -e)) + 6, '#aaa', font * 0.8);
      g.textAlign = 'left';
      label(g, '|error|', 4, 10 + font, '#aaa', font * 0.8);
      g.strokeStyle = '#ffd27a'; g.setLineDash([6, 6]); g.beginPath();
      g.moveTo(X(1), Y(Math.sqrt(SIGMA2))); g.lineTo(X(1e6), Y(Math.sqrt(SIGMA2) * Math.pow(1e6, slope))); g.stroke();
      g.setLineDash([]);
      label(g, 'σ·N^' + (slope === -0.5 ? '(−1/2)' : '(−3/2)'), X(1e3) + 10, Y(Math.sqrt(SIGMA2) * Math.pow(1e3, slope)) - 10, '#ffd27a', font * 0.9);
      g.fillStyle = '#7fc8ff';
      errors.forEach(function (err, i) { g.beginPath(); g.arc(X(sizes[i]), Y(Math.max(err, 1e-10)), 5, 0, 7); g.fill(); });
    }
    function show() {
      plot(sides[0], plain, -0.5);
      plot(sides[1], jittered, -1.5);
      if (sizes.length) {
        var m = sizes[sizes.length - 1];
        sides[0].out.textContent = 'plain, N = ' + m + ': |error| = ' + plain[plain.length - 1].toExponential(2);
        sides[1].out.textContent = 'jittered, N = ' + m + ': |error| = ' + jittered[jittered.length - 1].toExponential(2);
      }
    }
    function step() {
      if (n > 1e6) return;
      sizes.push(n);
      plain.push(Math.abs(plainEstimate(n, u) - EXACT));
      jittered.push(Math.abs(jitteredEstimate(n, u) - EXACT));
      n = n < 10 ? n + 3 : Math.round(n * 1.8);
      show();
    }
    var controls = document.createElement('div'); controls.className = 'controls'; root.appendChild(controls);
    button(controls, 'next N', step);
    button(controls, 'run to 10⁶', function () { while (n <= 1e6) step(); });
    button(controls, 'reset', function () { u = rng(2); sizes = []; plain = []; jittered = []; n = 1; show(); });
    window.addEventListener('resize', show);
    while (n <= 1000) step(); // the slide opens with N = 1 to 1000 drawn
    return { step: step, sizes: sizes, redraw: show };
  }

  // Points appearing one by one: rejection (with its counter), polar r = u, polar r = √u,
  // concentric.
  function discDemo(root) {
    var panels = document.createElement('div'); panels.className = 'panels'; root.appendChild(panels);
    var kinds = [
      { name: 'rejection', pts: [], rejected: [] },
      { name: 'polar, r = u (wrong)', pts: [] },
      { name: 'polar, r = √u', pts: [] },
      { name: 'concentric', pts: [] }];
    var u = rng(3), accepted = 0, draws = 0;
    kinds.forEach(function (k) {
      var panel = document.createElement('div'); panel.className = 'panel'; panels.appendChild(panel);
      k.c = canvasIn(panel);
      k.out = document.createElement('div'); k.out.className = 'readout'; panel.appendChild(k.out);
    });
    function add(m) {
      for (var i = 0; i < m; ++i) {
        var r;
        do { var x = 2 * u() - 1, y = 2 * u() - 1; ++draws; r = x * x + y * y <= 1;
             (r ? kinds[0].pts : kinds[0].rejected).push({ x: x, y: y }); } while (!r);
        ++accepted;
        var a = u(), b = u();
        kinds[1].pts.push(discPolar(a, b, true));
        kinds[2].pts.push(discPolar(a, b, false));
        kinds[3].pts.push(discConcentric(a, b));
      }
      show();
    }
    function show() {
      kinds.forEach(function (k, i) {
        var p = fit(k.c), g = p.g, s = Math.min(p.w, p.h) / 2 - 6, cx = p.w / 2, cy = p.h / 2;
        if (s < 20) return; // on a slide not shown: drawn when it is
        g.clearRect(0, 0, p.w, p.h);
        g.strokeStyle = '#666';
        g.beginPath(); g.arc(cx, cy, s, 0, 7); g.stroke();
        if (i === 0) g.strokeRect(cx - s, cy - s, 2 * s, 2 * s);
        var dot = Math.max(1.5, s / 90);
        g.fillStyle = '#777';
        (k.rejected || []).forEach(function (q) { g.fillRect(cx + q.x * s, cy - q.y * s, dot, dot); });
        g.fillStyle = '#7fc8ff';
        k.pts.forEach(function (q) { g.fillRect(cx + q.x * s, cy - q.y * s, dot, dot); });
        k.out.textContent = k.name + (i === 0 && draws ? ': ' + accepted + ' of ' + draws + ' draws kept (' +
          (accepted / draws).toFixed(3) + '; π/4 = 0.785)' : ': ' + k.pts.length + ' points');
      });
    }
    var controls = document.createElement('div'); controls.className = 'controls'; root.appendChild(controls);
    button(controls, 'draw 1', function () { add(1); });
    button(controls, 'draw 100', function () { add(100); });
    autoButton(controls, 30, function () { add(5); return accepted >= 3000; });
    button(controls, 'reset', function () { u = rng(3); accepted = 0; draws = 0; kinds.forEach(function (k) { k.pts = []; if (k.rejected) k.rejected = []; }); show(); });
    window.addEventListener('resize', show);
    add(300); // the slide opens with 300 points of each
    return { add: add, state: function () { return { accepted: accepted, draws: draws }; }, redraw: show };
  }

  var demos = { integrate: integrateDemo, stratify: stratifyDemo, disc: discDemo };
  var mounted = {};
  document.querySelectorAll('.live[data-live]').forEach(function (el) {
    var kind = el.getAttribute('data-live');
    if (demos[kind]) mounted[kind] = demos[kind](el);
    else console.error('live_mc.js: no live demonstration named ' + kind);
  });

  window.mclabLive = {
    f: f, exact: EXACT, sigma2: SIGMA2, rng: rng, plainEstimate: plainEstimate,
    jitteredEstimate: jitteredEstimate, discRejection: discRejection, discPolar: discPolar,
    discConcentric: discConcentric, demos: mounted
  };
})();

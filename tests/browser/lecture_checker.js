// Injected after page_checker.js into a copy of lecture.html by check_demo_page.sh --lecture:
// walks every slide with the keys a lecturer uses and checks what each shows, steps a series,
// moves a wipe, runs the live estimator to 10^4 samples, and holds the browser's estimators to
// the distribution of the labs' C++ ones (mean I and variance σ²/N for lab 1, whose tests hold
// the C++ integrate() to the same). Problems go to page_checker.js's report.
(function () {
  'use strict';
  function key(name) {
    document.dispatchEvent(new KeyboardEvent('keydown', { key: name, bubbles: true }));
  }
  window.addEventListener('load', function () {
    var problem = window.mclabCheck.problem;
    var L = window.mclabLecture, live = window.mclabLive;
    if (!L || !live) {
      problem('lecture: lecture.js or live_mc.js did not run (no window.mclabLecture / mclabLive)');
      return;
    }
    var count = L.slides.length;
    key('Home');
    for (var i = 0; i < count; ++i) {
      if (i > 0) key('ArrowRight');
      var where = 'slide ' + (i + 1) + ' (' + L.slides[i].querySelector('h1').textContent + '): ';
      if (L.current() !== i) problem(where + 'the right arrow did not bring it up');
      if (location.hash !== '#' + (i + 1)) problem(where + 'the URL reads ' + location.hash);
      var slide = L.slides[i];
      var shown = L.slides.filter(function (s) { return getComputedStyle(s).display !== 'none'; });
      if (shown.length !== 1 || shown[0] !== slide) problem(where + shown.length + ' slides shown at once');
      if (slide.querySelector('.missing')) problem(where + slide.querySelector('.missing').textContent);
      slide.querySelectorAll('figure img').forEach(function (img) {
        if (!img.complete || img.naturalWidth === 0) problem(where + 'image not loaded: ' + img.getAttribute('src'));
        if (img.closest('figure').style.display === 'none') return; // a wipe's second figure
        var r = img.getBoundingClientRect();
        if (r.height < 0.3 * window.innerHeight)
          problem(where + 'a figure only ' + Math.round(r.height) + ' px high in a ' + window.innerHeight + ' px window');
      });
      slide.querySelectorAll('table.numbers td').forEach(function (td, k) {
        if (k === 0 && parseFloat(getComputedStyle(td).fontSize) < 28 * window.innerHeight / 1080)
          problem(where + 'table text ' + getComputedStyle(td).fontSize + ', below 28 px at 1080p');
      });
      slide.querySelectorAll('.live canvas').forEach(function (c) {
        if (c.width < 100 || c.height < 100) problem(where + 'a live canvas of ' + c.width + ' x ' + c.height);
      });
      if (slide.step) {
        var fig = slide.querySelector('figure.series');
        var frames = JSON.parse(fig.getAttribute('data-frames'));
        key('ArrowDown');
        var img = fig.querySelector('img');
        if (slide.frame !== 1 || img.getAttribute('src') !== frames[Math.min(1, frames.length - 1)].src)
          problem(where + 'the down arrow did not step the series to its second image');
        key('ArrowUp');
        if (slide.frame !== 0) problem(where + 'the up arrow did not step back');
      }
      if (slide.wipe) {
        var before = slide.wipe.position();
        key(']');
        var after = slide.wipe.position();
        var over = slide.querySelector('.wipe-frame img.over');
        if (!(Math.abs(after - before - 0.1) < 1e-9)) problem(where + 'the ] key did not move the wipe');
        if (!over || over.style.clipPath.indexOf(String(Math.round(after * 100))) < 0)
          problem(where + 'the wipe does not cut the top image at its handle');
        key('[');
      }
    }
    key('Home');
    if (L.current() !== 0) problem('Home did not go to the first slide');
    key('End');
    if (L.current() !== count - 1) problem('End did not go to the last slide');
    key('Home'); key('PageDown');
    if (L.current() !== 1) problem('PageDown did not go to the next slide');
    key('PageUp');
    if (L.current() !== 0) problem('PageUp did not go back');

    // The live estimate after 10^4 samples: within 5σ/√N of I (false failure < 6e-7).
    var demo = live.demos.integrate;
    if (!demo) problem('no live integrate demonstration on any slide');
    else {
      demo.reset();
      demo.add(10000);
      var s = demo.state(), bound = 5 * Math.sqrt(live.sigma2 / s.n);
      if (!(s.n === 10000 && Math.abs(s.estimate - live.exact) <= bound))
        problem('live estimate after ' + s.n + ' samples: ' + s.estimate + ', more than 5σ/√N = ' + bound + ' from ' + live.exact);
    }

    // σ² of f(U) by another quadrature (Gauss-Legendre, 200 panels of 5 nodes) against live_mc's.
    var gx = [0.9061798459386640, 0.5384693101056831, 0], gw = [0.2369268850561891, 0.4786286704993665, 0.5688888888888889];
    var m1 = 0, m2 = 0;
    for (var p = 0; p < 200; ++p) {
      var mid = (p + 0.5) / 200, half = 0.5 / 200;
      for (var k = 0; k < 5; ++k) {
        var x = mid + half * (k < 2 ? gx[k] : k === 2 ? 0 : -gx[4 - k]), wk = half * gw[k < 3 ? k : 4 - k];
        m1 += wk * live.f(x); m2 += wk * live.f(x) * live.f(x);
      }
    }
    var sigma2 = m2 - m1 * m1;
    if (Math.abs(m1 - live.exact) > 1e-9) problem('the integral by quadrature, ' + m1 + ', is not live_mc.js\'s exact ' + live.exact);
    if (Math.abs(sigma2 / live.sigma2 - 1) > 1e-6) problem('σ² by quadrature ' + sigma2 + ' against live_mc.js\'s ' + live.sigma2);

    // In distribution: 4000 estimates of N = 100 (lab 1's integrate(100): mean I, variance
    // σ²/100). Each bound is 5 standard errors (false failure below 1e-5 for the two together).
    function moments(estimator, n, m, seed) {
      var u = live.rng(seed), sum = 0, sum2 = 0;
      for (var r = 0; r < m; ++r) { var e = estimator(n, u); sum += e; sum2 += e * e; }
      var mean = sum / m;
      return { mean: mean, variance: (sum2 - m * mean * mean) / (m - 1) };
    }
    var m = 4000, plain = moments(live.plainEstimate, 100, m, 2026);
    if (Math.abs(plain.mean - live.exact) > 5 * Math.sqrt(sigma2 / 100 / m))
      problem('plain estimator: mean of ' + m + ' estimates at N = 100 is ' + plain.mean + ', not I = ' + live.exact + ' within 5 standard errors');
    var ratio = plain.variance / (sigma2 / 100), spread = 5 * Math.sqrt(2 / (m - 1));
    if (Math.abs(ratio - 1) > spread)
      problem('plain estimator: variance at N = 100 is ' + ratio + ' times σ²/N (needs 1 within ' + spread + ')');
    var jittered = moments(live.jitteredEstimate, 100, m, 2027);
    if (Math.abs(jittered.mean - live.exact) > 5 * Math.sqrt(jittered.variance / m) + 1e-12)
      problem('jittered estimator: mean ' + jittered.mean + ' is not I within 5 standard errors');
    if (!(jittered.variance < 0.01 * plain.variance))
      problem('jittered estimator: variance ' + jittered.variance + ' is not far below plain Monte Carlo\'s ' + plain.variance);
    // The disc samplers: rejection keeps π/4 of its draws; E[r²] = 1/2 on the uniform disc.
    var u = live.rng(7), kept = 0, draws = 0, r2 = [0, 0, 0];
    for (var t = 0; t < 20000; ++t) {
      var q = live.discRejection(u); ++kept; draws += q.tries;
      var a = u(), b = u();
      [live.discPolar(a, b, false), live.discConcentric(a, b), q].forEach(function (pt, j) {
        r2[j] += pt.x * pt.x + pt.y * pt.y;
      });
    }
    var rate = kept / draws, rateSe = Math.sqrt(Math.PI / 4 * (1 - Math.PI / 4) / draws);
    if (Math.abs(rate - Math.PI / 4) > 5 * rateSe) problem('rejection keeps ' + rate + ' of its draws, not π/4');
    ['polar', 'concentric', 'rejection'].forEach(function (name, j) {
      var mean = r2[j] / 20000, se = Math.sqrt(1 / 12 / 20000); // r² is uniform on [0, 1]
      if (Math.abs(mean - 0.5) > 5 * se) problem(name + ' disc sampler: E[r²] = ' + mean + ', not 1/2');
    });
    key('Home');
  });
})();

// The lecture's controls: one slide at a time; ←/→, PageUp/PageDown (presenter clickers), space,
// Home/End; f for full screen. The slide number is the URL's #N, so a reload keeps the place.
// A series steps with ↑/↓ or its buttons, every figure of the slide at once; a wipe compares two.
(function () {
  'use strict';
  var slides = Array.prototype.slice.call(document.querySelectorAll('.slide'));
  var current = 0;

  function fromHash() {
    var n = parseInt((location.hash || '').replace('#', ''), 10);
    return isNaN(n) ? 0 : Math.min(Math.max(n - 1, 0), slides.length - 1);
  }
  function show(i) {
    current = Math.min(Math.max(i, 0), slides.length - 1);
    slides.forEach(function (s, k) { s.classList.toggle('current', k === current); });
    if (location.hash !== '#' + (current + 1)) history.replaceState(null, '', '#' + (current + 1));
    var live = slides[current].querySelector('.live');
    if (live && window.mclabLive) {
      var demo = window.mclabLive.demos[live.getAttribute('data-live')];
      if (demo) demo.redraw(); // its canvas had no size while the slide was hidden
    }
    if (slides[current].wipe) slides[current].wipe.update();
  }

  // A slide's series: one stepper for all of them (equal samples beside equal time).
  slides.forEach(function (slide) {
    var series = Array.prototype.slice.call(slide.querySelectorAll('figure.series'));
    if (!series.length) return;
    var frames = series.map(function (fig) { return JSON.parse(fig.getAttribute('data-frames')); });
    var captions = series.map(function (fig) { return fig.querySelector('.frame'); });
    var longest = Math.max.apply(null, frames.map(function (f) { return f.length; }));
    var controls = document.createElement('div');
    controls.className = 'controls';
    var buttons = [];
    for (var i = 0; i < longest; ++i) {
      var b = document.createElement('button');
      b.type = 'button';
      b.textContent = frames.map(function (f) { return f[Math.min(i, f.length - 1)].label; })
        .filter(function (t, k, all) { return all.indexOf(t) === k; }).join(' | ');
      buttons.push(b);
      controls.appendChild(b);
    }
    slide.step = function (i) {
      i = Math.min(Math.max(i, 0), longest - 1);
      slide.frame = i;
      series.forEach(function (fig, k) {
        var f = frames[k][Math.min(i, frames[k].length - 1)];
        fig.querySelectorAll('img').forEach(function (img) { img.src = f.src; });
        captions[k].textContent = ' — ' + f.label;
      });
      buttons.forEach(function (b, k) { b.setAttribute('aria-pressed', k === i ? 'true' : 'false'); });
      var wipe = slide.querySelector('.wipe-frame');
      if (wipe) wipe.update();
    };
    buttons.forEach(function (b, i) {
      b.addEventListener('click', function (e) { slide.step(i); e.stopPropagation(); });
    });
    slide.querySelector('.body').appendChild(controls);
    slide.querySelector('.body').style.flexDirection = 'column';
    slide.step(0);
  });

  // The wipe: the second figure's image laid over the first's, cut at a handle that follows the
  // pointer (drag) or the keys [ and ].
  slides.forEach(function (slide) {
    var box = slide.querySelector('.figures.wipe');
    if (!box) return;
    var figs = box.querySelectorAll('figure');
    if (figs.length !== 2) return;
    var under = figs[0].querySelector('img'), over = figs[1].querySelector('img');
    var frame = document.createElement('div');
    frame.className = 'wipe-frame';
    var top = over.cloneNode();
    top.className = 'over';
    var handle = document.createElement('div');
    handle.className = 'wipe-handle';
    figs[0].insertBefore(frame, figs[0].firstChild);
    frame.appendChild(under);
    frame.appendChild(top);
    frame.appendChild(handle);
    // One caption for both: the first's, "◀ wipe ▶", the second's (its label still stepping).
    figs[1].style.display = 'none';
    var caption = figs[0].querySelector('figcaption');
    caption.appendChild(document.createTextNode('  ◀ wipe ▶  '));
    Array.prototype.slice.call(figs[1].querySelector('figcaption').childNodes)
      .forEach(function (node) { caption.appendChild(node); });
    var at = 0.5;
    // Both images at the largest size the frame holds, centred, the top one cut at the handle.
    frame.update = function () {
      top.src = over.src;
      var nw = under.naturalWidth || 4, nh = under.naturalHeight || 3;
      var scale = Math.min(frame.clientWidth / nw, frame.clientHeight / nh);
      var w = nw * scale, h = nh * scale;
      var left = (frame.clientWidth - w) / 2, topAt = (frame.clientHeight - h) / 2;
      [under, top].forEach(function (img) {
        img.style.left = left + 'px';
        img.style.top = topAt + 'px';
        img.style.width = w + 'px';
        img.style.height = h + 'px';
      });
      top.style.clipPath = 'inset(0 0 0 ' + (at * 100) + '%)';
      handle.style.left = (left + at * w - 2) + 'px';
      handle.style.top = topAt + 'px';
      handle.style.height = h + 'px';
    };
    frame.set = function (x) { at = Math.min(Math.max(x, 0), 1); frame.update(); };
    frame.position = function () { return at; };
    var dragging = false;
    function move(e) {
      var r = under.getBoundingClientRect();
      frame.set((e.clientX - r.left) / r.width);
    }
    frame.addEventListener('pointerdown', function (e) { dragging = true; move(e); });
    window.addEventListener('pointermove', function (e) { if (dragging) move(e); });
    window.addEventListener('pointerup', function () { dragging = false; });
    under.addEventListener('load', frame.update);
    window.addEventListener('resize', frame.update);
    slide.wipe = frame;
  });

  document.addEventListener('keydown', function (e) {
    var slide = slides[current];
    switch (e.key) {
    case 'ArrowRight': case 'PageDown': case ' ': show(current + 1); break;
    case 'ArrowLeft': case 'PageUp': show(current - 1); break;
    case 'Home': show(0); break;
    case 'End': show(slides.length - 1); break;
    case 'ArrowDown': if (slide.step) slide.step(slide.frame + 1); break;
    case 'ArrowUp': if (slide.step) slide.step(slide.frame - 1); break;
    case '[': if (slide.wipe) slide.wipe.set(slide.wipe.position() - 0.1); break;
    case ']': if (slide.wipe) slide.wipe.set(slide.wipe.position() + 0.1); break;
    case 'f':
      if (document.fullscreenElement) document.exitFullscreen();
      else if (document.documentElement.requestFullscreen)
        document.documentElement.requestFullscreen().catch(function () {});
      break;
    default: return;
    }
    e.preventDefault();
  });
  window.addEventListener('hashchange', function () { show(fromHash()); });
  show(fromHash());
  window.mclabLecture = { show: show, current: function () { return current; }, slides: slides };
})();

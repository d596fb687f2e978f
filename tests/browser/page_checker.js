// Injected first into a copy of the demo page by check_demo_page.sh: records every resource that
// fails to load, every script error and console.error, then, once the page has loaded, checks
// each image (and each image a figure's stepper can show) and writes its findings into the page
// as <pre id="mclab-check">, which chromium --dump-dom prints.
(function () {
  var problems = [];
  var checked = 0;
  var pending = [];
  window.addEventListener('error', function (e) {
    var t = e.target;
    if (t && t !== window && t.getAttribute) {
      problems.push('failed to load: ' + (t.getAttribute('src') || t.getAttribute('href') || t.tagName));
    } else {
      problems.push('script error: ' + e.message + ' (' + e.filename + ':' + e.lineno + ')');
    }
  }, true);
  window.addEventListener('unhandledrejection', function (e) {
    problems.push('unhandled promise rejection: ' + e.reason);
  });
  var consoleError = console.error;
  console.error = function () {
    problems.push('console.error: ' + Array.prototype.join.call(arguments, ' '));
    consoleError.apply(console, arguments);
  };
  function offline(url, what) {
    if (/^[a-z][a-z0-9+.-]*:/i.test(url) && !/^(file|data|blob|about):/i.test(url))
      problems.push(what + ' is not offline: ' + url);
  }
  function loadImage(src) {
    return new Promise(function (resolve) {
      var img = new Image();
      img.onload = function () {
        if (img.naturalWidth === 0) problems.push('image with no width: ' + src);
        resolve();
      };
      img.onerror = function () {
        problems.push('image does not load: ' + src);
        resolve();
      };
      img.src = src;
    });
  }
  window.addEventListener('load', function () {
    Array.prototype.forEach.call(document.images, function (img) {
      var src = img.getAttribute('src');
      ++checked;
      offline(src, 'image');
      if (!img.complete || img.naturalWidth === 0) problems.push('broken image: ' + src);
    });
    document.querySelectorAll('[data-src]').forEach(function (el) {
      ++checked;
      offline(el.getAttribute('data-src'), 'stepper image');
      pending.push(loadImage(el.getAttribute('data-src')));
    });
    document.querySelectorAll('script[src], link[href], iframe[src], object[data], embed[src]')
      .forEach(function (el) {
        offline(el.getAttribute('src') || el.getAttribute('href') || el.getAttribute('data'),
                el.tagName.toLowerCase());
      });
    performance.getEntriesByType('resource').forEach(function (r) { offline(r.name, 'resource'); });
    if (checked === 0) problems.push('the page shows no image at all');
    // After the other load handlers (a page's own checker, lecture_checker.js) have added theirs.
    setTimeout(function () { Promise.all(pending).then(report); }, 0);
    function report() {
      var pre = document.createElement('pre');
      pre.id = 'mclab-check';
      pre.textContent = problems.length
        ? 'MCLAB-' + 'CHECK-FAIL\n' + problems.join('\n') + '\nMCLAB-' + 'CHECK-END'
        : 'MCLAB-' + 'CHECK-OK ' + checked + ' images';
      document.body.appendChild(pre);
    }
  });
  // For other checkers injected after this one: record a problem, or wait for a promise.
  window.mclabCheck = {
    problem: function (text) { problems.push(text); },
    wait: function (promise) { pending.push(promise); }
  };
})();

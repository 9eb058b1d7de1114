// The studio's web player: one clock for the whole scene. It drives every interpolator's
// set_fraction itself (the page has no TimeSensor) and keeps HTML5 <audio> elements for speech
// and music on the same time, so pausing and seeking are exact. An address ending in #t=SECONDS
// opens the page paused at that time, with the controls hidden until the mouse moves.
(function () {
  "use strict";
  var data = JSON.parse(document.getElementById("studio-data").textContent);
  var duration = data.duration_s;
  var kinds = ["orientationinterpolator", "positioninterpolator", "coordinateinterpolator",
               "colorinterpolator", "scalarinterpolator"];
  var interpolators = Array.prototype.slice.call(document.querySelectorAll(kinds.join(",")));
  var sounds = data.sounds.map(function (s) {
    var audio = document.getElementById(s.id);
    audio.addEventListener("error", function () { console.error("cannot play " + s.src); });
    return { start: s.start_s, audio: audio };
  });
  var button = document.getElementById("studio-play");
  var slider = document.getElementById("studio-time");
  var label = document.getElementById("studio-clock");
  var controls = document.getElementById("studio-controls");
  var time = 0, playing = false, startedAt = 0, startTime = 0, shown = -1, bound = "";

  function clamp(t) { return Math.min(Math.max(t, 0), duration); }

  function viewpointAt(t) {
    var name = data.first_viewpoint;
    data.cuts.forEach(function (cut) {
      if (cut.start_s <= t && (t < cut.end_s || cut.end_s >= duration)) { name = cut.viewpoint; }
    });
    return name;
  }

  function bind(t) {
    var name = viewpointAt(t);
    if (!name || name === bound) { return; }
    var node = document.querySelector('viewpoint[def="' + name + '"]');
    if (node) { node.setAttribute("set_bind", "true"); bound = name; }
  }

  function show(t) {
    if (t === shown) { return; }
    shown = t;
    bind(t);
    var fraction = duration > 0 ? String(t / duration) : "0";
    for (var i = 0; i < interpolators.length; i++) {
      interpolators[i].setAttribute("set_fraction", fraction);
    }
    slider.value = String(t);
    label.textContent = t.toFixed(2) + " / " + duration.toFixed(2) + " s";
    document.body.setAttribute("data-studio-time", t.toFixed(3));
  }

  function syncAudio(t) {
    sounds.forEach(function (s) {
      var local = t - s.start, audio = s.audio;
      var inside = local >= 0 && (!isFinite(audio.duration) || local < audio.duration);
      if (playing && inside) {
        if (audio.paused || Math.abs(audio.currentTime - local) > 0.15) {
          audio.currentTime = local;
        }
        if (audio.paused) { audio.play().catch(function () {}); }
      } else {
        if (!audio.paused) { audio.pause(); }
        if (audio.readyState > 0) { audio.currentTime = Math.max(local, 0); }
      }
    });
  }

  function now() { return playing ? clamp(startTime + (performance.now() - startedAt) / 1000) : time; }

  function tick() {
    if (!playing) { return; }
    time = now();
    show(time);
    syncAudio(time);
    if (time >= duration) { pause(); return; }
    requestAnimationFrame(tick);
  }

  function play() {
    if (time >= duration) { time = 0; }
    playing = true; startTime = time; startedAt = performance.now();
    button.textContent = "Pause";
    syncAudio(time);
    requestAnimationFrame(tick);
  }

  function pause() {
    time = now(); playing = false;
    button.textContent = "Play";
    show(time); syncAudio(time);
  }

  function seek(t) {
    time = clamp(t); startTime = time; startedAt = performance.now();
    show(time); syncAudio(time);
  }

  function fromAddress() {
    var match = /(?:^#|&)t=([0-9.]+)/.exec(window.location.hash);
    if (!match) { return false; }
    if (playing) { pause(); }
    seek(parseFloat(match[1]));
    controls.classList.add("studio-hidden");
    return true;
  }

  button.addEventListener("click", function () { if (playing) { pause(); } else { play(); } });
  slider.max = String(duration);
  slider.addEventListener("input", function () { seek(parseFloat(slider.value)); });
  window.addEventListener("hashchange", fromAddress);
  function reveal() { controls.classList.remove("studio-hidden"); }
  // captured before X3DOM's canvas, which keeps the mouse to itself
  window.addEventListener("mousemove", reveal, true);
  window.addEventListener("touchstart", reveal, true);
  document.addEventListener("keydown", function (e) {
    if (e.key === " ") { e.preventDefault(); button.click(); }
  });
  window.studioPlayer = { play: play, pause: pause, seek: seek, time: function () { return now(); } };
  // X3DOM builds its scene from the page's DOM after the page has loaded (and x3dom.runtime.ready
  // is not called on every page): show the first frame, or the one the address asks for, once
  // every interpolator has its X3DOM node.
  function built() {
    var scene = document.querySelector("scene");
    if (!scene || !scene._x3domNode) { return false; }
    return interpolators.every(function (node) { return node._x3domNode; });
  }
  function whenBuilt() {
    if (!built()) { setTimeout(whenBuilt, 50); return; }
    shown = -1; bound = "";
    if (!fromAddress()) { seek(time); }
    document.body.setAttribute("data-studio-ready", "true");
  }
  whenBuilt();
})();

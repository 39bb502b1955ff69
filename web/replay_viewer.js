// MgReplay: the 3-D replay viewer of a morphogrid trajectory
// ("morphogrid-trajectory/1", docs/replay.md), for the standalone replay
// page and the dashboard. Needs the global THREE (three.js r111, the
// non-module build) loaded first.
//
//   var viewer = MgReplay.mount(containerElement, trajectory, {autoplay: true});
//   (autoplay: start playing at once; default false, paused at frame 0)
//   viewer.play(); viewer.pause(); viewer.setSpeed(2); viewer.time(); viewer.destroy();
//
// The viewer fills the container (its height, or 480 px when it has
// none at mount): a WebGL view with the ground plane, 1 m checks, every body as a
// box (the root red), the root's path, the light source (a yellow sphere
// and a point light, following its relocations) and a camera that
// follows the root (drag to turn it, wheel to zoom); below it a bar with
// play/pause, speed, a time slider and the caption. Time loops at the
// end. The container's dataset tells tests what happens:
//   data-replay-state  "playing" or "paused"
//   data-replay-frame  index of the frame shown (last frame with t <= time)
//   data-replay-webgl  "yes", or "no" when WebGL is unavailable (the
//                      clock and controls still work, nothing is drawn)
(function (global) {
  'use strict';

  var SPEEDS = [0.25, 0.5, 1, 2, 4];

  function frameIndexAt(frames, t) {
    var lo = 0, hi = frames.length - 1;
    if (hi < 0) return -1;
    if (t <= frames[0].t) return 0;
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (frames[mid].t <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  function el(tag, className, parent) {
    var e = document.createElement(tag);
    if (className) e.className = className;
    if (parent) parent.appendChild(e);
    return e;
  }

  function fitnessText(traj) {
    if (!traj.valid) return 'invalid (' + traj.failure + ')';
    var unit = traj.fitness_task === 'light' ? ' m/s' : ' m';
    return Number(traj.fitness).toPrecision(4) + unit + (traj.light_off ? ' (light off: walked)' : '');
  }

  function captionText(traj) {
    return 'ground ' + traj.ground + ' \u00b7 individual ' + traj.individual + ' \u00b7 task ' + traj.task +
        (traj.vision ? ' (' + traj.vision + ')' : '') + ' \u00b7 seed ' + (traj.seed_text || traj.seed) +
        ' \u00b7 fitness ' + fitnessText(traj);
  }

  function lightAt(traj, t) {
    if (!traj.light) return null;
    var p = traj.light.position;
    var moves = traj.light.moves || [];
    for (var i = 0; i < moves.length && moves[i].t <= t; ++i) p = moves[i].position;
    return p;
  }

  // Whether WebGL is rendered in software (SwiftShader, llvmpipe): there
  // multisampling costs several times the frame time, so it is left off.
  function softwareWebgl() {
    try {
      var gl = document.createElement('canvas').getContext('webgl');
      if (!gl) return true;
      var info = gl.getExtension('WEBGL_debug_renderer_info');
      var name = info ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) : '';
      var lose = gl.getExtension('WEBGL_lose_context');
      if (lose) lose.loseContext();
      return /swiftshader|llvmpipe|software/i.test(name);
    } catch (e) {
      return true;
    }
  }

  function mount(container, traj, options) {
    var THREE = global.THREE;
    if (!THREE) throw new Error('MgReplay.mount: three.js (global THREE) is not loaded');
    options = options || {};
    var frames = traj.frames || [];
    var bodies = traj.bodies || [];
    var duration = frames.length ? frames[frames.length - 1].t : 0;
    var playing = false, speed = 1, now = 0, lastTick = null, rafId = 0, destroyed = false;
    var shownFrame = -1;

    container.classList.add('mg-replay');
    var root = el('div', 'mg-replay-root', container);
    root.style.cssText = 'display:flex;flex-direction:column;width:100%;height:' +
        (container.clientHeight > 0 ? '100%' : '480px') +
        ';font:13px sans-serif;color:#222;background:#f4f4f4;';
    var view = el('div', 'mg-replay-view', root);
    view.style.cssText = 'position:relative;flex:1 1 auto;min-height:120px;overflow:hidden;cursor:grab;';
    var bar = el('div', 'mg-replay-bar', root);
    bar.style.cssText = 'flex:0 0 auto;display:flex;align-items:center;gap:8px;padding:6px 8px;' +
        'background:#e6e6e6;border-top:1px solid #ccc;flex-wrap:wrap;';
    var playButton = el('button', 'mg-replay-play', bar);
    playButton.type = 'button';
    var speedSelect = el('select', 'mg-replay-speed', bar);
    SPEEDS.forEach(function (s) {
      var o = el('option', null, speedSelect);
      o.value = String(s);
      o.textContent = s + '\u00d7';
      if (s === 1) o.selected = true;
    });
    var slider = el('input', 'mg-replay-slider', bar);
    slider.type = 'range';
    slider.min = '0';
    slider.max = String(Math.max(0, frames.length - 1));
    slider.value = '0';
    slider.style.cssText = 'flex:1 1 200px;';
    var clock = el('span', 'mg-replay-clock', bar);
    clock.style.cssText = 'font-variant-numeric:tabular-nums;min-width:9em;';
    var caption = el('div', 'mg-replay-caption', root);
    caption.style.cssText = 'flex:0 0 auto;padding:4px 8px 6px;background:#e6e6e6;';
    caption.textContent = captionText(traj);
    if (!frames.length) {
      var empty = el('div', 'mg-replay-empty', view);
      empty.style.cssText = 'position:absolute;inset:0;display:flex;align-items:center;justify-content:center;';
      empty.textContent = 'no frames: the creature failed while settling (' + traj.failure + ': ' +
          (traj.detail || '') + ')';
    }

    // ---- three.js scene (z up, metres)
    var renderer = null, scene = null, camera = null, meshes = [], lightMesh = null, pointLight = null, pole = null;
    try {
      renderer = new THREE.WebGLRenderer({antialias: !softwareWebgl(), preserveDrawingBuffer: true});
    } catch (e) {
      renderer = null;
    }
    if (renderer && !renderer.getContext()) renderer = null;
    container.dataset.replayWebgl = renderer ? 'yes' : 'no';

    var extent = 0.5;
    bodies.forEach(function (b) { extent = Math.max(extent, b.size[0], b.size[1], b.size[2]); });
    var orbit = {azimuth: -Math.PI / 2 - 0.6, elevation: 0.3, distance: Math.max(2.5, 4 * extent)};
    var target = new THREE.Vector3();

    if (renderer) {
      renderer.setPixelRatio(global.devicePixelRatio || 1);
      view.appendChild(renderer.domElement);
      renderer.domElement.style.display = 'block';
      scene = new THREE.Scene();
      scene.background = new THREE.Color(0xdfe8f0);
      scene.fog = new THREE.Fog(0xdfe8f0, 30, 120);
      camera = new THREE.PerspectiveCamera(45, 1, 0.01, 500);
      camera.up.set(0, 0, 1);
      var hemi = new THREE.HemisphereLight(0xffffff, 0x7a6a50, 0.6);
      hemi.position.set(0, 0, 1);
      scene.add(hemi);
      var sun = new THREE.DirectionalLight(0xffffff, 0.55);
      sun.position.set(4, -6, 10);
      scene.add(sun);

      // The ground: 1 m checks (a canvas texture repeated over 400 m).
      var checks = document.createElement('canvas');
      checks.width = checks.height = 64;
      var g2 = checks.getContext('2d');
      g2.fillStyle = '#c9bfa8';
      g2.fillRect(0, 0, 64, 64);
      g2.fillStyle = '#b3a88f';
      g2.fillRect(0, 0, 32, 32);
      g2.fillRect(32, 32, 32, 32);
      var texture = new THREE.CanvasTexture(checks);
      texture.wrapS = texture.wrapT = THREE.RepeatWrapping;
      texture.repeat.set(200, 200);
      texture.anisotropy = renderer.capabilities.getMaxAnisotropy();
      var ground = new THREE.Mesh(new THREE.PlaneGeometry(400, 400),
                                  new THREE.MeshLambertMaterial({map: texture}));
      scene.add(ground);

      bodies.forEach(function (b, i) {
        var geometry = new THREE.BoxGeometry(b.size[0], b.size[1], b.size[2]);
        var mesh = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({color: i === 0 ? 0xd9534f : 0x3d7cc9}));
        var edges = new THREE.LineSegments(new THREE.EdgesGeometry(geometry),
                                           new THREE.LineBasicMaterial({color: 0x1b2a3a}));
        mesh.add(edges);
        scene.add(mesh);
        meshes.push(mesh);
      });

      if (frames.length) {
        var points = frames.map(function (f) {
          var p = f.bodies[0].p;
          return new THREE.Vector3(p[0], p[1], 0.01);  // on the ground
        });
        var path = new THREE.Line(new THREE.BufferGeometry().setFromPoints(points),
                                  new THREE.LineBasicMaterial({color: 0xd62728}));
        scene.add(path);
      }

      if (traj.light) {
        lightMesh = new THREE.Mesh(new THREE.SphereGeometry(0.2, 24, 16),
                                   new THREE.MeshBasicMaterial({color: 0xffd21f}));
        scene.add(lightMesh);
        pointLight = new THREE.PointLight(0xffe08a, 0.35, 15);
        scene.add(pointLight);
        pole = new THREE.Line(new THREE.BufferGeometry().setFromPoints(
            [new THREE.Vector3(0, 0, 0), new THREE.Vector3(0, 0, 1)]),
            new THREE.LineBasicMaterial({color: 0xb08000}));
        scene.add(pole);
      }
    }

    function resize() {
      if (!renderer) return;
      var w = Math.max(1, view.clientWidth), h = Math.max(1, view.clientHeight);
      renderer.setSize(w, h);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
    }

    // Pose at time t: linear between frames for positions, slerp for rotations.
    function pose(t) {
      var i = frameIndexAt(frames, t);
      var a = frames[i], b = frames[Math.min(i + 1, frames.length - 1)];
      var f = b.t > a.t ? Math.min(1, Math.max(0, (t - a.t) / (b.t - a.t))) : 0;
      return {index: i, a: a, b: b, f: f};
    }

    var qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
    function draw() {
      if (!frames.length) return;
      var p = pose(now);
      if (renderer) {
        for (var k = 0; k < meshes.length; ++k) {
          var A = p.a.bodies[k], B = p.b.bodies[k];
          meshes[k].position.set(A.p[0] + (B.p[0] - A.p[0]) * p.f, A.p[1] + (B.p[1] - A.p[1]) * p.f,
                                 A.p[2] + (B.p[2] - A.p[2]) * p.f);
          qa.set(A.q[1], A.q[2], A.q[3], A.q[0]);
          qb.set(B.q[1], B.q[2], B.q[3], B.q[0]);
          meshes[k].quaternion.copy(qa).slerp(qb, p.f);
        }
        var l = lightAt(traj, now);
        if (l && lightMesh) {
          var lz = Math.max(l[2], 0.2);
          lightMesh.position.set(l[0], l[1], lz);
          pointLight.position.set(l[0], l[1], lz + 0.5);
          pole.position.set(l[0], l[1], 0);
          pole.scale.set(1, 1, Math.max(lz, 0.01));
        }
        // The camera follows the root, smoothly.
        var r = meshes[0].position;
        target.set(target.x + (r.x - target.x) * 0.15, target.y + (r.y - target.y) * 0.15,
                   target.z + (r.z - target.z) * 0.15);
        var ce = Math.cos(orbit.elevation);
        camera.position.set(target.x + orbit.distance * ce * Math.cos(orbit.azimuth),
                            target.y + orbit.distance * ce * Math.sin(orbit.azimuth),
                            target.z + orbit.distance * Math.sin(orbit.elevation));
        camera.lookAt(target);
        renderer.render(scene, camera);
      }
      if (p.index !== shownFrame) {
        shownFrame = p.index;
        container.dataset.replayFrame = String(p.index);
        slider.value = String(p.index);
      }
      clock.textContent = 't = ' + now.toFixed(2) + ' s / ' + duration.toFixed(2) + ' s';
    }

    function setState() {
      container.dataset.replayState = playing ? 'playing' : 'paused';
      playButton.textContent = playing ? 'Pause' : 'Play';
    }

    // The clock reads performance.now(), not animation-frame timestamps:
    // where frames are throttled (a hidden tab, a headless browser) a
    // timer keeps time and the dataset moving and draws in their place.
    var lastFrameAt = -1e9, timerId = 0;
    function advance() {
      var t = global.performance.now();
      if (playing && lastTick !== null && duration > 0) {
        now += Math.max(0, t - lastTick) / 1000 * speed;
        if (now > duration) now = now % duration;
      }
      lastTick = t;
    }
    function tick() {
      if (destroyed) return;
      lastFrameAt = global.performance.now();
      advance();
      draw();
      rafId = global.requestAnimationFrame(tick);
    }
    function timerTick() {
      if (destroyed) return;
      if (global.performance.now() - lastFrameAt < 100) return;
      advance();
      draw();
    }

    playButton.addEventListener('click', function () { if (playing) api.pause(); else api.play(); });
    speedSelect.addEventListener('change', function () { api.setSpeed(Number(speedSelect.value)); });
    slider.addEventListener('input', function () {
      var i = Number(slider.value);
      if (frames[i]) now = frames[i].t;
      draw();
    });

    // Drag turns the camera around the creature; the wheel zooms.
    var drag = null;
    function onDown(e) { drag = {x: e.clientX, y: e.clientY}; view.style.cursor = 'grabbing'; }
    function onMove(e) {
      if (!drag) return;
      orbit.azimuth -= (e.clientX - drag.x) * 0.01;
      orbit.elevation = Math.min(1.45, Math.max(0.05, orbit.elevation + (e.clientY - drag.y) * 0.01));
      drag = {x: e.clientX, y: e.clientY};
    }
    function onUp() { drag = null; view.style.cursor = 'grab'; }
    function onWheel(e) {
      e.preventDefault();
      orbit.distance = Math.min(200, Math.max(0.5, orbit.distance * Math.exp(e.deltaY * 0.001)));
    }
    view.addEventListener('mousedown', onDown);
    global.addEventListener('mousemove', onMove);
    global.addEventListener('mouseup', onUp);
    view.addEventListener('wheel', onWheel, {passive: false});
    global.addEventListener('resize', resize);

    var api = {
      play: function () {
        if (frames.length && !playing) {
          playing = true;
          lastTick = global.performance.now();
        }
        setState();
      },
      pause: function () {
        advance();
        playing = false;
        setState();
      },
      setSpeed: function (x) {
        var s = Number(x);
        if (isFinite(s) && s > 0) speed = s;
        speedSelect.value = String(speed);
      },
      time: function () {
        advance();
        return now;
      },
      destroy: function () {
        destroyed = true;
        global.cancelAnimationFrame(rafId);
        global.clearInterval(timerId);
        global.removeEventListener('mousemove', onMove);
        global.removeEventListener('mouseup', onUp);
        global.removeEventListener('resize', resize);
        if (renderer) {
          scene.traverse(function (o) {
            if (o.geometry) o.geometry.dispose();
            if (o.material) o.material.dispose();
          });
          renderer.dispose();
        }
        if (root.parentNode) root.parentNode.removeChild(root);
        delete container.dataset.replayState;
        delete container.dataset.replayFrame;
        delete container.dataset.replayWebgl;
      }
    };

    if (frames.length) {
      var r0 = frames[0].bodies[0].p;
      target.set(r0[0], r0[1], r0[2]);
      // Start behind the creature as seen from the light, a little to the side, so both are in view.
      if (traj.light) {
        var lp = traj.light.position;
        orbit.azimuth = Math.atan2(r0[1] - lp[1], r0[0] - lp[0]) + 0.5;
      }
    }
    resize();
    if (options.autoplay === true && frames.length) playing = true;
    setState();
    container.dataset.replayFrame = frames.length ? '0' : '-1';
    draw();
    rafId = global.requestAnimationFrame(tick);
    timerId = global.setInterval(timerTick, 50);
    return api;
  }

  global.MgReplay = {mount: mount, frameIndexAt: frameIndexAt};
})(window);

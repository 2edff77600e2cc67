// The rearrange viewer page: draws the data document (include/rearrange/viz/viewer_page.hpp)
// with three.js. Every pose comes from the document; this script computes no kinematics.
(function () {
  'use strict';

  var SEGMENTS = ['at home', 'transit in', 'transfer', 'transit out'];
  var ROBOT_COLOUR = 0x9aa3ad, GRIPPER_COLOUR = 0x5d6670, OBSTACLE_COLOUR = 0xb4b4b4;
  var REGION_COLOUR = 0x7fa7c9, REACHABLE_COLOUR = 0x2e9e44, UNREACHABLE_COLOUR = 0xd64541;
  var TOUCH_COLOUR = 0xffd400;

  function fail(message) { throw new Error(message); }

  function parseFragment() {
    var out = {};
    var text = (window.location.hash || '').replace(/^#/, '');
    text.split('&').forEach(function (part) {
      var eq = part.indexOf('=');
      if (eq > 0) out[decodeURIComponent(part.slice(0, eq))] = decodeURIComponent(part.slice(eq + 1));
    });
    return out;
  }

  function setPose(object, pose, offset) {
    var i = offset || 0;
    object.position.set(pose[i], pose[i + 1], pose[i + 2]);
    object.quaternion.set(pose[i + 3], pose[i + 4], pose[i + 5], pose[i + 6]);
  }

  function geometryOf(shape) {
    var g;
    switch (shape.type) {
      case 'box':
        return new THREE.BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
      case 'cylinder':
        g = new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 40);
        g.rotateX(Math.PI / 2);  // three.js cylinders run along y, ours along z
        return g;
      case 'capsule':
        g = new THREE.CapsuleGeometry(shape.radius, shape.length, 8, 24);
        g.rotateX(Math.PI / 2);
        return g;
      case 'sphere':
        return new THREE.SphereGeometry(shape.radius, 24, 16);
      case 'mesh':
        g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.Float32BufferAttribute(shape.vertices, 3));
        g.setIndex(shape.triangles);
        g.computeVertexNormals();
        return g;
      default:
        fail('unknown shape type ' + shape.type);
    }
  }

  // A shape placed in its parent frame, as a Group holding the mesh (and outline edges).
  function shapeObject(shape, pose, material, edgeColour) {
    var geometry = geometryOf(shape);
    var holder = new THREE.Group();
    holder.add(new THREE.Mesh(geometry, material));
    if (edgeColour !== undefined) {
      var edges = new THREE.LineSegments(new THREE.EdgesGeometry(geometry, 25),
                                         new THREE.LineBasicMaterial({color: edgeColour}));
      holder.add(edges);
    }
    if (pose) setPose(holder, pose);
    return holder;
  }

  function colourNumber(hex) { return parseInt(hex.slice(1), 16); }

  function swatch(colour, cls) {
    var s = document.createElement('span');
    s.className = 'swatch' + (cls ? ' ' + cls : '');
    if (colour) s.style.background = colour;
    return s;
  }

  function legendItem(list, swatchElement, text) {
    var li = document.createElement('li');
    li.appendChild(swatchElement);
    li.appendChild(document.createTextNode(text));
    list.appendChild(li);
  }

  function hexOf(n) { return '#' + ('000000' + n.toString(16)).slice(-6); }

  // A polyline as a curve, for a tube along an explained move's TCP path.
  class PolylineCurve extends THREE.Curve {
    constructor(points) {
      super();
      this.points = points;
    }
    getPoint(t, target) {
      var out = target || new THREE.Vector3();
      var n = this.points.length - 1;
      var x = Math.min(Math.max(t, 0), 1) * n;
      var i = Math.min(Math.floor(x), n - 1);
      return out.copy(this.points[i]).lerp(this.points[i + 1], x - i);
    }
  }

  function main() {
    if (!window.THREE) fail('three.js did not load');
    if (!THREE.OrbitControls) fail('OrbitControls did not load');
    var data = JSON.parse(document.getElementById('rearrange-data').textContent);
    if (data.format !== 'rearrange-view') fail('not a rearrange-view document');
    var frames = data.frames;

    THREE.Object3D.DefaultUp.set(0, 0, 1);
    var canvas = document.getElementById('view');
    var renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true, preserveDrawingBuffer: true});
    var pixelRatio = window.devicePixelRatio || 1;
    renderer.setPixelRatio(pixelRatio);
    renderer.setSize(window.innerWidth, window.innerHeight, false);
    var scene = new THREE.Scene();
    scene.background = new THREE.Color(0xeef1f5);
    scene.add(new THREE.AmbientLight(0xffffff, 0.6));
    var sun = new THREE.DirectionalLight(0xffffff, 0.55);
    sun.position.set(1.5, -2.0, 3.0);
    scene.add(sun);
    var fill = new THREE.DirectionalLight(0xffffff, 0.2);
    fill.position.set(-2.0, 1.0, 1.0);
    scene.add(fill);
    var grid = new THREE.GridHelper(4, 40, 0xb8c0c8, 0xd5dbe1);
    grid.rotateX(Math.PI / 2);
    scene.add(grid);

    var cam = data.camera;
    var camera = new THREE.PerspectiveCamera(cam.fov, window.innerWidth / window.innerHeight, 0.02, 50);
    camera.up.set(cam.up[0], cam.up[1], cam.up[2]);
    camera.position.set(cam.position[0], cam.position[1], cam.position[2]);
    camera.lookAt(cam.target[0], cam.target[1], cam.target[2]);
    var controls = new THREE.OrbitControls(camera, canvas);
    controls.target.set(cam.target[0], cam.target[1], cam.target[2]);
    controls.update();

    // The robot.
    var robotMaterial = new THREE.MeshLambertMaterial({color: ROBOT_COLOUR});
    var gripperMaterial = new THREE.MeshLambertMaterial({color: GRIPPER_COLOUR});
    var links = data.links.map(function (link, i) {
      var group = new THREE.Group();
      var material = /gripper|finger|tcp/.test(link.name) ? gripperMaterial : robotMaterial;
      link.shapes.forEach(function (s) { group.add(shapeObject(s.shape, s.pose, material)); });
      setPose(group, data.static_link_poses, 7 * i);
      scene.add(group);
      return group;
    });

    // Static obstacles, translucent so that what they hide stays visible, and support regions.
    var obstacleMaterial = new THREE.MeshLambertMaterial({color: OBSTACLE_COLOUR, transparent: true,
                                                          opacity: 0.25, depthWrite: false});
    data.obstacles.forEach(function (o) {
      scene.add(shapeObject(o.shape, o.pose, obstacleMaterial, 0x6c6c6c));
    });
    var regionMaterial = new THREE.MeshBasicMaterial({color: REGION_COLOUR, transparent: true,
                                                      opacity: 0.35, depthWrite: false,
                                                      side: THREE.DoubleSide});
    data.regions.forEach(function (r) {
      var plane = new THREE.Mesh(new THREE.PlaneGeometry(r.size[0], r.size[1]), regionMaterial);
      plane.position.set(r.center[0], r.center[1], r.z + 0.002);
      plane.rotation.z = r.yaw;
      scene.add(plane);
    });

    // The pose pool (scene mode): a small disc per candidate pose.
    var reachableCount = 0;
    [true, false].forEach(function (reachable) {
      var poses = data.pool.filter(function (p) { return p.reachable === reachable; });
      if (reachable) reachableCount = poses.length;
      if (poses.length === 0) return;
      var radius = Math.max(0.006, 0.35 * data.types[poses[0].type].radius);
      var disc = new THREE.CircleGeometry(radius, 16);
      var material = new THREE.MeshBasicMaterial({color: reachable ? REACHABLE_COLOUR : UNREACHABLE_COLOUR,
                                                  });
      var mesh = new THREE.InstancedMesh(disc, material, poses.length);
      var m = new THREE.Matrix4();
      poses.forEach(function (p, i) {
        m.makeTranslation(p.pose[0], p.pose[1], p.pose[2] + (reachable ? 0.004 : 0.003));
        mesh.setMatrixAt(i, m);
      });
      scene.add(mesh);
    });

    // The objects: solid where they are, a ghost at the goal, each in its own colour.
    var objectMeshes = data.objects.map(function (o) {
      var type = data.types[o.type];
      var colour = colourNumber(o.colour);
      var material = new THREE.MeshLambertMaterial({color: colour});
      var holder = new THREE.Group();
      holder.add(shapeObject(type.shape, type.shape_pose, material));
      scene.add(holder);
      var ghostMaterial = new THREE.MeshLambertMaterial({color: colour, transparent: true, opacity: 0.22,
                                                         depthWrite: false});
      var ghost = new THREE.Group();
      ghost.add(shapeObject(type.shape, type.shape_pose, ghostMaterial, colour));
      // A little smaller than the object: an object standing on another's goal hides the ghost
      // and shows in its own colour.
      ghost.scale.setScalar(0.96);
      setPose(ghost, o.goal);
      scene.add(ghost);
      setPose(holder, o.start);
      return holder;
    });

    // The explanation: each MCR move's TCP path and the poses it touches.
    var explainText = document.getElementById('explain-text');
    data.explain.objects.forEach(function (e) {
      var o = data.objects[e.object];
      var p = document.createElement('p');
      p.appendChild(swatch(o.colour));
      p.appendChild(document.createTextNode(' ' + e.text));
      explainText.appendChild(p);
      if (e.tcp_path.length >= 6) {
        var points = [];
        for (var i = 0; i + 2 < e.tcp_path.length; i += 3)
          points.push(new THREE.Vector3(e.tcp_path[i], e.tcp_path[i + 1], e.tcp_path[i + 2]));
        var tube = new THREE.TubeGeometry(new PolylineCurve(points), Math.min(2000, 2 * points.length),
                                          0.004, 6, false);
        scene.add(new THREE.Mesh(tube, new THREE.MeshBasicMaterial({color: colourNumber(o.colour)})));
      }
      e.touches.forEach(function (t) {
        var other = data.objects[t.object];
        var radius = data.types[other.type].radius;
        var ring = new THREE.Mesh(new THREE.TorusGeometry(radius * 1.45, 0.006, 8, 40),
                                  new THREE.MeshBasicMaterial({color: TOUCH_COLOUR}));
        ring.position.set(t.pose[0], t.pose[1], t.pose[2] + 0.006);
        scene.add(ring);
        var inner = new THREE.Mesh(new THREE.TorusGeometry(radius * 1.15, 0.004, 8, 40),
                                   new THREE.MeshBasicMaterial({color: colourNumber(o.colour)}));
        inner.position.set(t.pose[0], t.pose[1], t.pose[2] + 0.006);
        scene.add(inner);
      });
    });
    data.explain.cycles.forEach(function (cycle) {
      var p = document.createElement('p');
      p.className = 'cycle';
      p.textContent = 'cycle: ' + cycle.map(function (i) { return data.objects[i].name; }).join(' \u2194 ');
      explainText.appendChild(p);
    });

    // The legend.
    document.getElementById('title').textContent = data.title;
    var modeText = {scene: 'scene: robot at home, pose pool', problem: 'problem: objects at their starts, goals as ghosts',
                    plan: 'plan: ' + data.moves.length + ' moves, ' + frames.duration.toFixed(1) + ' s within the velocity and acceleration limits'};
    document.getElementById('mode').textContent = modeText[data.mode] +
        (data.explain.objects.length ? '; MCR moves of the explanation' : '');
    if (data.violation) {
      var invalid = document.createElement('div');
      invalid.className = 'invalid';
      invalid.textContent = 'INVALID PLAN: ' + data.violation;
      document.getElementById('mode').appendChild(invalid);
    }
    var items = document.getElementById('legend-items');
    data.objects.forEach(function (o) {
      var li = document.createElement('li');
      li.appendChild(swatch(o.colour));
      li.appendChild(swatch(o.colour, 'ghost'));
      li.appendChild(document.createTextNode(o.name));
      items.appendChild(li);
    });
    if (data.objects.length) {
      var note = document.createElement('li');
      note.className = 'note';
      note.textContent = 'solid: where an object is; faint: its goal';
      items.appendChild(note);
    }
    legendItem(items, swatch(hexOf(ROBOT_COLOUR)), 'robot (collision shapes)');
    if (data.obstacles.length) legendItem(items, swatch(hexOf(OBSTACLE_COLOUR)), 'static obstacles');
    if (data.regions.length) legendItem(items, swatch(hexOf(REGION_COLOUR)), 'support regions');
    if (data.pool.length) {
      legendItem(items, swatch(hexOf(REACHABLE_COLOUR)), 'reachable pool pose (' + reachableCount + ')');
      legendItem(items, swatch(hexOf(UNREACHABLE_COLOUR)),
                 'unreachable pool pose (' + (data.pool.length - reachableCount) + ')');
    }
    if (data.explain.objects.length) {
      legendItem(items, swatch('#888'), 'line: the TCP path of an object\u2019s MCR move');
      legendItem(items, swatch(null, 'ring'), 'ring: a start or goal pose that move touches');
    }

    // Frames.
    var status = document.getElementById('status');
    var controlsBar = document.getElementById('controls');
    var slider = document.getElementById('timeline');
    var clock = document.getElementById('clock');
    var playButton = document.getElementById('play');
    var speedSelect = document.getElementById('speed');
    var moving = frames.moving_links;
    var current = 0;

    function setFrame(f) {
      f = Math.max(0, Math.min(frames.count - 1, f | 0));
      current = f;
      for (var i = 0; i < moving.length; ++i)
        setPose(links[moving[i]], frames.link_poses, 7 * (f * moving.length + i));
      var arrangement = data.arrangements[frames.arrangement[f]];
      var held = frames.held[f];
      objectMeshes.forEach(function (mesh, o) {
        if (o === held) setPose(mesh, frames.held_poses, 7 * f);
        else setPose(mesh, arrangement[o]);
      });
      if (data.mode === 'plan') {
        var move = frames.move[f], segment = frames.segment[f];
        var o = data.objects[data.moves[move].object];
        status.innerHTML = '';
        status.appendChild(swatch(o.colour));
        status.appendChild(document.createTextNode(' move ' + (move + 1) + ' / ' + data.moves.length +
                                                   ' \u00b7 ' + o.name + ' '));
        var seg = document.createElement('span');
        seg.className = 'seg';
        seg.textContent = '\u00b7 ' + SEGMENTS[segment] + (held >= 0 ? ' (held)' : '');
        status.appendChild(seg);
        clock.textContent = frames.time[f].toFixed(2) + ' / ' + frames.duration.toFixed(2) + ' s';
        slider.value = String(f);
      }
      document.body.setAttribute('data-frame', String(f));
    }

    function render() { renderer.render(scene, camera); }

    var playing = false, playTime = 0, last = null, speed = 1;
    function setPlaying(on) {
      playing = on && frames.count > 1;
      playButton.textContent = playing ? 'Pause' : 'Play';
      if (playing) {
        if (current >= frames.count - 1) current = 0;
        playTime = frames.time[current];
        last = null;
        window.requestAnimationFrame(tick);
      }
    }
    function tick(now) {
      if (!playing) return;
      if (last !== null) playTime += speed * (now - last) / 1000;
      last = now;
      var f = Math.min(frames.count - 1, Math.round(playTime * frames.fps));
      setFrame(f);
      render();
      if (f >= frames.count - 1) setPlaying(false);
      else window.requestAnimationFrame(tick);
    }

    if (data.mode === 'plan') {
      status.hidden = false;
      controlsBar.hidden = false;
      slider.max = String(frames.count - 1);
      slider.addEventListener('input', function () {
        setPlaying(false);
        setFrame(parseInt(slider.value, 10));
        render();
      });
      playButton.addEventListener('click', function () { setPlaying(!playing); });
      speedSelect.addEventListener('change', function () { speed = parseFloat(speedSelect.value); });
      window.addEventListener('keydown', function (event) {
        if (event.code === 'Space') {
          event.preventDefault();
          setPlaying(!playing);
        }
      });
    }
    controls.addEventListener('change', function () { if (!playing) render(); });
    window.addEventListener('resize', function () {
      camera.aspect = window.innerWidth / window.innerHeight;
      camera.updateProjectionMatrix();
      renderer.setSize(window.innerWidth, window.innerHeight, false);
      render();
    });

    var fragment = parseFragment();
    var start = fragment.frame !== undefined ? parseInt(fragment.frame, 10) : 0;
    if (!(start >= 0 && start < frames.count)) fail('frame ' + fragment.frame + ' is not in 0..' + (frames.count - 1));
    setFrame(start);
    render();
    if (fragment.probe !== undefined) probe(renderer, fragment.probe, pixelRatio);
    document.title = 'rearrange view: ready';
    if (data.mode === 'plan' && fragment.frame === undefined) setPlaying(true);
  }

  // Reads the canvas around each pixel of `text` ("x,y" or "x,y;x,y;...", CSS pixels from the
  // top left), and the share of pixels that differ from the background, into <pre id="probe">.
  function probe(renderer, text, pixelRatio) {
    var gl = renderer.getContext();
    var w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    var radius = 4, size = 2 * radius + 1;
    var points = text.split(';').map(function (pair) {
      var xy = pair.split(',').map(Number);
      var cx = Math.round(xy[0] * pixelRatio), cy = Math.round(xy[1] * pixelRatio);
      var patch = new Uint8Array(4 * size * size);
      gl.readPixels(cx - radius, h - 1 - cy - radius, size, size, gl.RGBA, gl.UNSIGNED_BYTE, patch);
      var pixels = [];
      for (var i = 0; i < size * size; ++i) pixels.push([patch[4 * i], patch[4 * i + 1], patch[4 * i + 2]]);
      return {x: xy[0], y: xy[1], pixels: pixels};
    });
    var all = new Uint8Array(4 * w * h);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, all);
    var differ = 0, samples = 0;
    for (var p = 0; p < w * h; p += 7) {
      ++samples;
      if (Math.abs(all[4 * p] - 0xee) + Math.abs(all[4 * p + 1] - 0xf1) + Math.abs(all[4 * p + 2] - 0xf5) > 24) ++differ;
    }
    document.getElementById('probe').textContent = JSON.stringify(
        {width: w / pixelRatio, height: h / pixelRatio, points: points, non_background: differ / samples});
  }

  try {
    main();
  } catch (e) {
    window.rearrangeError(e && e.message ? e.message : String(e));
  }
})();

// gp-view's pages in the browser: the viewer (one motion) and the review
// grid (nine motions in sync).  One WebGL canvas draws every viewport
// (scissored), with three.js from Debian's libjs-three.  The page's data
// (what to show, or in an exported page the motions themselves) is the JSON
// in <script id="gp-data">.
(function () {
	'use strict';
	var DATA = JSON.parse(document.getElementById('gp-data').textContent);
	var OPT = DATA.options || {};
	var EMBED = !!DATA.embedded;
	var dirty = true;
	function invalidate() { dirty = true; }
	window.addEventListener('resize', invalidate);
	var PALETTE = [0xd9822b, 0x3b7dd8, 0x5aa55a, 0xc04848, 0x8a5ac0, 0xc0a030, 0x40a8a8, 0xb0607a];
	// A motion capture clip's skeleton (bodies named clip:JOINT) in one colour of its own.
	var CLIP_COLOUR = 0x2e9e6a;
	function bodyColour(s, i) { return s.name.indexOf('clip:') === 0 ? CLIP_COLOUR : PALETTE[i % PALETTE.length]; }

	function el(tag, attrs, text) {
		var e = document.createElement(tag);
		for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
		if (text !== undefined) e.textContent = text;
		return e;
	}
	function fmt(x) {
		if (x === null || x === undefined) return '-';
		var v = Number(x);
		return isFinite(v) ? String(Number(v.toPrecision(6))) : String(x);
	}
	function query(o) {
		return Object.keys(o).filter(function (k) { return o[k] !== undefined && o[k] !== null && o[k] !== ''; })
			.map(function (k) { return encodeURIComponent(k) + '=' + encodeURIComponent(o[k]); }).join('&');
	}
	function status(text, error) {
		var s = document.getElementById('status');
		if (!s) return;
		s.textContent = text;
		s.className = error ? 'error' : '';
	}

	function loadMotion(pick) {
		if (EMBED) {
			for (var i = 0; i < DATA.motions.length; i++) {
				var m = DATA.motions[i];
				if (m.run === pick.run && m.file === pick.file && m.id === pick.id) return Promise.resolve(m);
			}
			return Promise.reject(new Error('motion ' + pick.id + ' is not in this page'));
		}
		return fetch('/api/motion?' + query(pick)).then(function (r) {
			return r.json().then(function (j) {
				if (!r.ok) throw new Error(j.error || ('HTTP ' + r.status));
				return j;
			});
		});
	}

	// One motion: poses of every body at every frame of one test.
	function Motion(data, test) {
		this.data = data;
		this.test = data.tests[Math.min(test || 0, data.tests.length - 1)] || { steps: [0], poses: [], driver: [0], blend: [0] };
		this.nb = data.shapes.length;
		this.n = this.test.steps.length;
		this.dt = data.dt;
		this.duration = Math.max(this.n - 1, 1) * this.dt;
		var main = 0;
		data.shapes.forEach(function (s, i) { if (s.name === data.main) main = i; });
		this.main = main;
	}
	Motion.prototype.frameAt = function (t) {
		return Math.max(0, Math.min(this.n - 1, Math.round(t / this.dt)));
	};
	Motion.prototype.pos = function (f, b) {
		var o = (f * this.nb + b) * 7, p = this.test.poses;
		return new THREE.Vector3(p[o], p[o + 1], p[o + 2]);
	};
	Motion.prototype.quat = function (f, b) {
		var o = (f * this.nb + b) * 7, p = this.test.poses;
		return new THREE.Quaternion(p[o + 4], p[o + 5], p[o + 6], p[o + 3]);
	};
	Motion.prototype.reach = function () {
		var r = 0;
		this.data.shapes.forEach(function (s) {
			var d = s.kind === 'sphere' ? s.size[0] : 0.5 * Math.sqrt(s.size[0] * s.size[0] + s.size[1] * s.size[1] + s.size[2] * s.size[2]);
			r = Math.max(r, d);
		});
		return r;
	};
	// The box around every body over the whole motion.
	Motion.prototype.bounds = function () {
		var box = new THREE.Box3(), r = this.reach();
		var step = Math.max(1, Math.floor(this.n / 200));
		for (var f = 0; f < this.n; f += step)
			for (var b = 0; b < this.nb; b++) box.expandByPoint(this.pos(f, b));
		box.expandByPoint(this.pos(this.n - 1, this.main));
		box.min.subScalar(r);
		box.max.addScalar(r);
		box.min.y = Math.min(box.min.y, 0);
		return box;
	};
	Motion.prototype.travel = function () {
		var a = this.pos(0, this.main), b = this.pos(this.n - 1, this.main);
		var d = new THREE.Vector3(b.x - a.x, 0, b.z - a.z);
		return { from: a, to: b, dir: d };
	};

	var boxGeometry = null, sphereGeometry = null, discGeometry = null;
	function bodyGeometry(shape) {
		if (shape.kind === 'sphere') {
			sphereGeometry = sphereGeometry || new THREE.SphereBufferGeometry(1, 16, 12);
			return sphereGeometry;
		}
		boxGeometry = boxGeometry || new THREE.BoxBufferGeometry(1, 1, 1);
		return boxGeometry;
	}
	function shapeScale(shape) {
		return shape.kind === 'sphere' ? new THREE.Vector3(shape.size[0], shape.size[0], shape.size[0])
			: new THREE.Vector3(shape.size[0], shape.size[1], shape.size[2]);
	}

	// One viewport: a scene, a camera, orbit controls on `area`.
	function Cell(area, index) {
		this.area = area;
		this.index = index;
		this.scene = new THREE.Scene();
		this.scene.background = new THREE.Color(0xdfe6ee);
		this.camera = new THREE.PerspectiveCamera(40, 1, 0.05, 2000);
		this.controls = new THREE.OrbitControls(this.camera, area);
		this.controls.enableKeys = false;
		this.controls.addEventListener('change', invalidate);
		this.scene.add(new THREE.HemisphereLight(0xffffff, 0x6a6a60, 0.75));
		var sun = new THREE.DirectionalLight(0xffffff, 0.6);
		sun.position.set(0.4, 1, 0.3);
		this.scene.add(sun);
		var ground = new THREE.Mesh(new THREE.PlaneBufferGeometry(2000, 2000),
			new THREE.MeshLambertMaterial({ color: 0xb9b49c }));
		ground.rotation.x = -Math.PI / 2;
		this.scene.add(ground);
		this.grid = new THREE.GridHelper(60, 30, 0x8c8672, 0xa8a28a);
		this.grid.position.y = 0.002;
		this.scene.add(this.grid);
		this.motion = null;
		this.ghostsOn = !!(OPT.ghosts && OPT.ghosts !== '0');
		this.radius = 10;
	}
	// Water, as ghost images draw it: the water's tint behind everything and
	// as a fog with distance, and its surface a translucent plane.
	var SKY = 0xdfe6ee, WATER_TINT = 0xb0cede, WATER_COLOUR = 0x286eaa, WATER_OPACITY = 0.35;
	Cell.prototype.clear = function () {
		if (this.group) this.scene.remove(this.group);
		if (this.ghosts) this.scene.remove(this.ghosts);
		if (this.arrow) this.scene.remove(this.arrow);
		if (this.water) this.scene.remove(this.water);
		this.group = this.ghosts = this.arrow = this.water = null;
		this.scene.background = new THREE.Color(SKY);
		this.scene.fog = null;
		this.motion = null;
	};
	Cell.prototype.setWater = function (data) {
		if (!data.water) return;
		this.scene.background = new THREE.Color(WATER_TINT);
		this.scene.fog = new THREE.FogExp2(WATER_TINT, 0.02);
		if (data.surface === null || data.surface === undefined) return;
		this.water = new THREE.Mesh(new THREE.PlaneBufferGeometry(2000, 2000),
			new THREE.MeshBasicMaterial({ color: WATER_COLOUR, transparent: true, opacity: WATER_OPACITY,
				side: THREE.DoubleSide, depthWrite: false }));
		this.water.name = 'water';
		this.water.rotation.x = -Math.PI / 2;
		this.water.position.y = data.surface;
		this.water.renderOrder = 1;
		this.scene.add(this.water);
	};
	Cell.prototype.setMotion = function (data, test) {
		this.clear();
		var m = this.motion = new Motion(data, test);
		this.group = new THREE.Group();
		this.bodies = [];
		this.shadows = [];
		discGeometry = discGeometry || new THREE.CircleBufferGeometry(1, 24);
		var self = this;
		data.shapes.forEach(function (s, i) {
			var mesh = new THREE.Mesh(bodyGeometry(s), new THREE.MeshLambertMaterial({ color: bodyColour(s, i) }));
			mesh.scale.copy(shapeScale(s));
			var frame = new THREE.Group();
			frame.add(mesh);
			self.group.add(frame);
			self.bodies.push(frame);
			// The contact cue: a dark disc under each body, darker near the ground.
			var shadow = new THREE.Mesh(discGeometry, new THREE.MeshBasicMaterial({ color: 0x000000, transparent: true, opacity: 0.3, depthWrite: false }));
			shadow.rotation.x = -Math.PI / 2;
			var r = s.kind === 'sphere' ? s.size[0] : 0.5 * Math.max(s.size[0], s.size[2]);
			shadow.scale.set(r, r, r);
			self.group.add(shadow);
			self.shadows.push(shadow);
		});
		this.scene.add(this.group);
		this.setWater(data);
		// Ghosts: copies at evenly spaced distances along the path (or times,
		// for a motion that stays in place), so a slow motion does not pile up.
		this.ghosts = new THREE.Group();
		var count = 6, frames = ghostFrames(m, count);
		frames.forEach(function (f) {
			data.shapes.forEach(function (s, b) {
				var g = new THREE.Mesh(bodyGeometry(s), new THREE.MeshLambertMaterial({ color: bodyColour(s, b), transparent: true, opacity: 0.25, depthWrite: false }));
				g.scale.copy(shapeScale(s));
				var holder = new THREE.Group();
				holder.position.copy(m.pos(f, b));
				holder.quaternion.copy(m.quat(f, b));
				holder.add(g);
				self.ghosts.add(holder);
			});
		});
		this.ghosts.visible = this.ghostsOn;
		this.scene.add(this.ghosts);
		// The direction of travel, on the ground.
		var tr = m.travel(), len = tr.dir.length();
		if (len > 1e-3) {
			this.arrow = new THREE.ArrowHelper(tr.dir.clone().normalize(), new THREE.Vector3(tr.from.x, 0.02, tr.from.z),
				len, 0x2050c0, Math.min(len * 0.3, 1.5), Math.min(len * 0.15, 0.8));
			this.scene.add(this.arrow);
		}
		this.frameCamera();
		this.setTime(0);
		invalidate();
	};
	function ghostFrames(m, count) {
		var path = [0], total = 0;
		for (var f = 1; f < m.n; f++) {
			total += m.pos(f, m.main).distanceTo(m.pos(f - 1, m.main));
			path.push(total);
		}
		var frames = [];
		for (var k = 0; k < count; k++) {
			var want = k / (count - 1);
			if (total > 2 * m.reach()) {
				var d = want * total, f2 = 0;
				while (f2 < m.n - 1 && path[f2] < d) f2++;
				frames.push(f2);
			} else {
				frames.push(Math.round(want * (m.n - 1)));
			}
		}
		return frames;
	}
	// A side view of the whole motion: across the direction of travel.
	Cell.prototype.frameCamera = function () {
		if (!this.motion) return;
		var box = this.motion.bounds(), center = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3());
		var dir = this.motion.travel().dir;
		if (dir.length() < 1e-3) dir.set(1, 0, 0);
		dir.normalize();
		var side = new THREE.Vector3(-dir.z, 0, dir.x);
		var aspect = this.camera.aspect || 1;
		var half = 0.5 * Math.max(size.y, Math.abs(size.x * dir.x) + Math.abs(size.z * dir.z) + 0.2 * size.y / aspect, 1) * 1.15;
		var halfAlong = 0.5 * (Math.abs(size.x * dir.x) + Math.abs(size.z * dir.z)) * 1.1 / aspect;
		var fov = this.camera.fov * Math.PI / 180;
		var dist = Math.max(half, halfAlong, 0.5 * size.y * 1.2) / Math.tan(fov / 2) + 0.5 * (Math.abs(size.x * side.x) + Math.abs(size.z * side.z));
		this.radius = dist;
		this.controls.target.copy(center);
		this.camera.position.copy(center).addScaledVector(side, dist).add(new THREE.Vector3(0, 0.25 * dist, 0));
		this.camera.near = Math.max(0.01, dist / 500);
		this.camera.far = dist * 50;
		this.camera.updateProjectionMatrix();
		// The fog a third of the way at the point looked at, as ghost-render's
		// (three.js squares density times distance; OpenGL's GL_EXP does not).
		if (this.scene.fog) this.scene.fog.density = Math.sqrt(0.4) / Math.max(1e-6, dist);
		this.controls.update();
	};
	Cell.prototype.setTime = function (t) {
		var m = this.motion;
		if (!m) return;
		var f = m.frameAt(t);
		this.frame = f;
		for (var b = 0; b < m.nb; b++) {
			var p = m.pos(f, b);
			this.bodies[b].position.copy(p);
			this.bodies[b].quaternion.copy(m.quat(f, b));
			var h = Math.max(0, p.y);
			this.shadows[b].position.set(p.x, 0.004 + 0.0005 * b, p.z);
			this.shadows[b].material.opacity = 0.45 / (1 + 0.5 * h);
		}
	};
	Cell.prototype.setGhosts = function (on) {
		this.ghostsOn = on;
		if (this.ghosts) this.ghosts.visible = on;
		invalidate();
	};

	// The canvas behind every viewport; each cell draws into its area's rectangle.
	function Stage(container) {
		this.renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
		this.renderer.setPixelRatio(1);
		this.renderer.autoClear = false;
		this.canvas = this.renderer.domElement;
		this.canvas.className = 'gl';
		container.appendChild(this.canvas);
		this.cells = [];
	}
	Stage.prototype.render = function () {
		var r = this.renderer, w = window.innerWidth, h = window.innerHeight;
		var size = r.getSize(new THREE.Vector2());
		if (size.x !== w || size.y !== h) r.setSize(w, h, false);
		r.setScissorTest(false);
		r.setClearColor(0xf4f4f0);
		r.clear();
		r.setScissorTest(true);
		var canvasRect = this.canvas.getBoundingClientRect();
		this.cells.forEach(function (c) {
			var a = c.area.getBoundingClientRect();
			if (a.width < 2 || a.height < 2) return;
			var x = a.left - canvasRect.left, y = canvasRect.bottom - a.bottom;
			r.setViewport(x, y, a.width, a.height);
			r.setScissor(x, y, a.width, a.height);
			var aspect = a.width / a.height;
			if (Math.abs(c.camera.aspect - aspect) > 1e-6) {
				c.camera.aspect = aspect;
				c.camera.updateProjectionMatrix();
				if (!c.framed && c.motion) c.frameCamera();
			}
			if (c.motion) c.framed = true;
			r.render(c.scene, c.camera);
		});
	};

	// The clock all viewports follow.
	function Clock() {
		this.t = Number(OPT.t || 0);
		this.playing = !(OPT.paused && OPT.paused !== '0') && OPT.t === undefined;
		this.speed = Number(OPT.speed || 1);
		this.last = null;
		this.frames = 0;
	}
	Clock.prototype.tick = function (now, duration) {
		if (this.last !== null && this.playing) {
			this.t += (now - this.last) / 1000 * this.speed;
			if (duration > 0 && this.t > duration) this.t = this.t % duration;
		}
		this.last = now;
	};

	function statusBar(parent) {
		var s = el('div', { id: 'status' });
		parent.appendChild(s);
		return s;
	}

	function controlsBar(clock, onGhosts, duration) {
		var bar = el('div', { 'class': 'bar' });
		var play = el('button', { id: 'play' }, clock.playing ? 'pause' : 'play');
		play.onclick = function () { invalidate(); clock.playing = !clock.playing; play.textContent = clock.playing ? 'pause' : 'play'; };
		var speed = el('select', { id: 'speed', title: 'speed' });
		[0.1, 0.25, 0.5, 1, 2, 4].forEach(function (s) {
			var o = el('option', { value: s }, s + '\u00d7');
			if (s === clock.speed) o.selected = true;
			speed.appendChild(o);
		});
		speed.onchange = function () { clock.speed = Number(speed.value); };
		var timeline = el('input', { id: 'timeline', type: 'range', min: 0, max: 1000, value: 0 });
		timeline.oninput = function () { invalidate(); clock.t = Number(timeline.value) / 1000 * duration(); };
		var time = el('span', { id: 'time' }, '0.00 s');
		var ghosts = el('label', {}, '');
		var gbox = el('input', { type: 'checkbox', id: 'ghosts' });
		gbox.checked = !!(OPT.ghosts && OPT.ghosts !== '0');
		gbox.onchange = function () { onGhosts(gbox.checked); };
		ghosts.appendChild(gbox);
		ghosts.appendChild(document.createTextNode(' ghosts'));
		[play, speed, timeline, time, ghosts].forEach(function (e) { bar.appendChild(e); });
		bar.update = function () {
			var d = duration();
			if (document.activeElement !== timeline) timeline.value = d > 0 ? Math.round(clock.t / d * 1000) : 0;
			time.textContent = clock.t.toFixed(2) + ' / ' + d.toFixed(2) + ' s';
		};
		return bar;
	}

	function fitnessLine(m) {
		var rec = m.recorded.fitness, rep = m.replayed.fitness;
		var div = el('div', { 'class': 'fitness' + (m.match ? '' : ' mismatch error') });
		div.textContent = m.match ? ('fitness ' + fmt(rec) + ' (replayed ' + fmt(rep) + ')')
			: ('replayed fitness ' + rep + ' differs from recorded ' + rec + ' (seed ' + m.seed + ', generation ' + m.generation + ')');
		return div;
	}

	function termsTable(m) {
		var t = el('table', { 'class': 'terms' });
		var head = el('tr');
		['term', 'recorded', 'replayed'].forEach(function (h) { head.appendChild(el('th', {}, h)); });
		t.appendChild(head);
		var rep = {};
		m.replayed.terms.forEach(function (p) { rep[p[0]] = p[1]; });
		m.recorded.terms.forEach(function (p) {
			var tr = el('tr', rep[p[0]] !== p[1] ? { 'class': 'error' } : {});
			tr.appendChild(el('td', {}, p[0]));
			tr.appendChild(el('td', {}, fmt(p[1])));
			tr.appendChild(el('td', {}, fmt(rep[p[0]])));
			t.appendChild(tr);
		});
		return t;
	}

	var TERM_COLOURS = ['#1f5fbf', '#c0392b', '#2e8b3a', '#8e44ad', '#d68910', '#17a2a2', '#7f5f3f', '#c2185b'];
	var SET_COLOURS = ['#d0d8e8', '#f0d0a0', '#c8e8c0', '#e8c0c8'];

	// The name of controller set k of a motion: a blend's own names, else "set k".
	function setName(m, k) {
		var sets = m.data.sets || [];
		return sets[k] ? sets[k] + ' (set ' + k + ')' : 'set ' + k;
	}

	// Over time: which controller set drove each step (the band at the top,
	// the blend weight as a line), the main body's height, and every fitness
	// term as it stands after each step with the running fitness
	// (goal - phi * penalties), each line scaled to its own range.  Below,
	// a table gives the values at the cursor.
	function timeChart(motion) {
		var m = motion, wrap = el('div', { 'class': 'chartwrap', id: 'over-time' });
		var names = m.data.term_names || [], terms = m.test.terms || [];
		var c = el('canvas', { 'class': 'chart', id: 'terms-chart', width: 360, height: 150 });
		var g = c.getContext('2d'), w = c.width, h = c.height, band = 14;
		var drivers = m.test.driver, blend = m.test.blend;
		var blended = (m.data.sets || []).length > 0 || blend.some(function (b) { return b; }) ||
			drivers.some(function (d) { return d; });
		g.fillStyle = '#ffffff';
		g.fillRect(0, 0, w, h);
		for (var f = 0; f < m.n; f++) {
			g.fillStyle = SET_COLOURS[(drivers[f] || 0) % SET_COLOURS.length];
			g.fillRect(f / m.n * w, 0, w / m.n + 1, band);
		}
		function line(values, colour, width, top, bottom) {
			var lo = Infinity, hi = -Infinity;
			values.forEach(function (v) { lo = Math.min(lo, v); hi = Math.max(hi, v); });
			if (!isFinite(lo)) return;
			var span = hi - lo || 1;
			g.strokeStyle = colour; g.lineWidth = width || 1.5; g.beginPath();
			values.forEach(function (v, i) {
				var x = i / (m.n - 1 || 1) * w, y = bottom - (v - lo) / span * (bottom - top);
				if (i) g.lineTo(x, y); else g.moveTo(x, y);
			});
			g.stroke();
		}
		if (blended) line(blend, '#a03020', 1, 1, band - 1);
		var heights = [];
		for (f = 0; f < m.n; f++) heights.push(m.pos(f, m.main).y);
		line(heights, '#b8b8b8', 1, band + 4, h - 4);
		var phi = Number(m.data.phi || 0), fitness = [];
		if (terms.length && phi) {
			for (f = 0; f < m.n; f++) {
				var pen = 0;
				for (var k = 1; k < terms.length; k++) pen += terms[k][f];
				fitness.push(terms[0][f] - phi * pen);
			}
			line(fitness, '#000000', 2.5, band + 4, h - 4);
		}
		terms.forEach(function (values, k) { line(values, TERM_COLOURS[k % TERM_COLOURS.length], 1.5, band + 4, h - 4); });
		var cursor = el('div', { 'class': 'cursor' });
		wrap.appendChild(c);
		wrap.appendChild(cursor);

		var driving = el('div', { id: 'driving', 'class': 'driving' });
		wrap.appendChild(driving);
		var table = el('table', { 'class': 'terms-now', id: 'terms-now' });
		var head = el('tr');
		['', 'over time', 'at the cursor'].forEach(function (t) { head.appendChild(el('th', {}, t)); });
		table.appendChild(head);
		var cells = [];
		function row(name, colour) {
			var tr = el('tr', { 'data-term': name });
			var key = el('td'), swatch = el('span', { 'class': 'swatch' });
			swatch.style.background = colour;
			key.appendChild(swatch);
			tr.appendChild(key);
			tr.appendChild(el('td', {}, name));
			var v = el('td', { 'class': 'now' }, '-');
			tr.appendChild(v);
			table.appendChild(tr);
			return v;
		}
		if (fitness.length) cells.push({ values: fitness, td: row('fitness', '#000000') });
		names.forEach(function (n, k) { cells.push({ values: terms[k] || [], td: row(n, TERM_COLOURS[k % TERM_COLOURS.length]) }); });
		cells.push({ values: heights, td: row('height of ' + m.data.main, '#b8b8b8') });
		wrap.appendChild(table);
		if (!names.length) wrap.appendChild(el('div', { 'class': 'legend' }, 'this motion has no fitness terms over time'));
		wrap.appendChild(el('div', { 'class': 'legend' }, 'top band: the controller set driving' +
			(blended ? ' (red: the blend weight of set 1)' : '') + '; each line scaled to its own range'));
		wrap.setTime = function (frame) {
			cursor.style.left = (frame / Math.max(1, m.n - 1) * 100) + '%';
			cells.forEach(function (cell) { cell.td.textContent = fmt(cell.values[frame]); });
			var d = drivers[frame] || 0;
			var text = blended ? 'driving: ' + setName(m, d) + ', blend weight ' + fmt(blend[frame] || 0)
				: 'driving: its one controller set';
			driving.textContent = text;
			driving.setAttribute('data-driver', d);
			driving.style.borderLeft = '12px solid ' + SET_COLOURS[d % SET_COLOURS.length];
		};
		wrap.setTime(0);
		return wrap;
	}

	function viewer() {
		var main = document.getElementById('stage'), panel = document.getElementById('panel');
		var stage = new Stage(main);
		var area = el('div', { 'class': 'area' });
		main.appendChild(area);
		var cell = new Cell(area, 0);
		stage.cells.push(cell);
		var clock = new Clock();
		var bar = controlsBar(clock, function (on) { cell.setGhosts(on); }, function () { return cell.motion ? cell.motion.duration : 0; });
		panel.appendChild(bar);
		var reset = el('button', { id: 'reset' }, 'reset camera');
		reset.onclick = function () { cell.frameCamera(); };
		bar.appendChild(reset);
		statusBar(panel);
		var info = el('div', { id: 'info' });
		panel.appendChild(info);
		var chart = null;
		var pick = DATA.picks[0];
		status('replaying ' + pick.id + ' \u2026');
		loadMotion(pick).then(function (m) {
			var testSel = el('select', { id: 'test', title: 'test' });
			m.tests.forEach(function (_, i) { testSel.appendChild(el('option', { value: i }, 'test ' + i)); });
			testSel.value = OPT.test || 0;
			testSel.onchange = function () { cell.setMotion(m, Number(testSel.value)); showInfo(); };
			bar.appendChild(testSel);
			function showInfo() {
				info.innerHTML = '';
				info.appendChild(el('div', { 'class': 'label' }, m.id + ' \u00b7 ' + m.run + ' ' + m.file + ' \u00b7 rank ' + m.rank + ' \u00b7 generation ' + m.generation));
				info.appendChild(fitnessLine(m));
				info.appendChild(termsTable(m));
				chart = timeChart(cell.motion);
				info.appendChild(chart);
				var r = chart.querySelector('canvas').getBoundingClientRect();
				document.body.setAttribute('data-chart', [r.left, r.top, r.width, r.height].map(Math.round).join(','));
			}
			cell.setMotion(m, Number(OPT.test || 0));
			showInfo();
			status(m.match ? 'ready' : 'error: replayed fitness differs', !m.match);
			document.body.setAttribute('data-ready', '1');
			document.body.setAttribute('data-frames', cell.motion.n);
		}).catch(function (e) {
			status('error: ' + e.message, true);
			document.body.setAttribute('data-ready', 'error');
		});
		loop(stage, clock, function () {
			cell.setTime(clock.t);
			bar.update();
			if (chart) chart.setTime(cell.frame);
		}, function () { return cell.motion ? cell.motion.duration : 0; });
	}

	function loop(stage, clock, update, duration) {
		var start = null, readyAt = null, readyFrames = 0;
		function frame(now) {
			if (start === null) start = now;
			clock.tick(now, duration());
			if (clock.playing || dirty) {
				dirty = false;
				update();
				stage.render();
				clock.frames++;
				// When the first motion was first drawn (ms since the page was asked for).
				if (!document.body.hasAttribute('data-first-frame') && stage.cells.some(function (c) { return c.motion; }))
					document.body.setAttribute('data-first-frame', performance.now().toFixed(0));
			}
			// Frames per second of playback: counted from when every motion
			// is loaded (data-ready), over at least a second.
			if (readyAt === null && document.body.getAttribute('data-ready') === '1') { readyAt = now; readyFrames = clock.frames; }
			if (readyAt !== null && now - readyAt > 1000)
				document.body.setAttribute('data-fps', ((clock.frames - readyFrames) * 1000 / (now - readyAt)).toFixed(1));
			requestAnimationFrame(frame);
		}
		requestAnimationFrame(frame);
	}

	function review() {
		var main = document.getElementById('stage'), panel = document.getElementById('panel');
		main.className = 'grid3';
		var stage = new Stage(main);
		var clock = new Clock();
		var choices = DATA.choices || {};
		var locked = false, syncing = false;
		var cells = [];
		function maxDuration() {
			return cells.reduce(function (d, c) { return c.motion ? Math.max(d, c.motion.duration) : d; }, 0);
		}
		var bar = controlsBar(clock, function (on) { cells.forEach(function (c) { c.setGhosts(on); }); }, maxDuration);
		panel.appendChild(bar);
		var lock = el('label', {});
		var lockBox = el('input', { type: 'checkbox', id: 'lock' });
		lock.appendChild(lockBox);
		lock.appendChild(document.createTextNode(' lock cameras'));
		lockBox.onchange = function () { locked = lockBox.checked; };
		var reset = el('button', { id: 'reset' }, 'reset');
		reset.onclick = function () {
			clock.t = 0;
			cells.forEach(function (c) { c.frameCamera(); c.div.classList.remove('enlarged'); });
			main.classList.remove('one');
			invalidate();
		};
		var exportButton = el('button', { id: 'export' }, 'export as samples');
		[lock, reset, exportButton].forEach(function (e) { bar.appendChild(e); });
		statusBar(panel);
		var result = el('div', { id: 'result' });
		panel.appendChild(result);

		function follow(source) {
			if (!locked || syncing) return;
			syncing = true;
			var offset = source.camera.position.clone().sub(source.controls.target);
			cells.forEach(function (c) {
				if (c === source) return;
				var scale = c.radius / (source.radius || 1);
				c.camera.position.copy(c.controls.target).addScaledVector(offset, scale);
				c.controls.update();
			});
			syncing = false;
		}

		function choicesFor(batch) {
			if (choices[batch]) return Promise.resolve(choices[batch]);
			if (EMBED) return Promise.resolve({ runs: {} });
			return fetch('/api/choices?' + query({ batch: batch })).then(function (r) { return r.json(); })
				.then(function (j) { if (j.error) throw new Error(j.error); choices[batch] = j; return j; });
		}

		function fill(select, values, value) {
			select.innerHTML = '';
			values.forEach(function (v) {
				var o = el('option', { value: v[0] }, v[1]);
				select.appendChild(o);
			});
			if (value !== undefined) select.value = value;
		}

		function batchOf(run) { return run.split(':').slice(0, 4).join(':'); }

		for (var i = 0; i < 9; i++) (function (i) {
			var div = el('div', { 'class': 'cell', id: 'cell-' + i });
			var head = el('div', { 'class': 'cellbar' });
			var sb = el('select', { 'class': 'batch', title: 'batch' }), sr = el('select', { 'class': 'run', title: 'run' });
			var sg = el('select', { 'class': 'gen', title: 'generation' }), sk = el('select', { 'class': 'rank', title: 'rank' });
			var mark = el('input', { type: 'checkbox', 'class': 'mark', title: 'mark for export' });
			var big = el('button', { 'class': 'enlarge', title: 'enlarge' }, '\u2922');
			[sb, sr, sg, sk, mark, big].forEach(function (e) { head.appendChild(e); });
			var area = el('div', { 'class': 'area' });
			var label = el('div', { 'class': 'celllabel' });
			div.appendChild(head);
			div.appendChild(area);
			div.appendChild(label);
			main.appendChild(div);
			var cell = new Cell(area, i);
			cell.div = div;
			cell.label = label;
			cell.mark = mark;
			cell.pick = DATA.picks[i] || null;
			cells.push(cell);
			stage.cells.push(cell);
			cell.controls.addEventListener('change', function () { follow(cell); });
			big.onclick = function () {
				var on = !div.classList.contains('enlarged');
				cells.forEach(function (c) { c.div.classList.remove('enlarged'); });
				if (on) div.classList.add('enlarged');
				main.classList.toggle('one', on);
				cell.framed = false;
				invalidate();
			};
			function show() {
				var p = cell.pick;
				if (!p) { label.textContent = 'empty: choose a run'; return; }
				label.textContent = 'replaying ' + p.id + ' \u2026';
				loadMotion(p).then(function (m) {
					cell.setMotion(m, 0);
					cell.data = m;
					label.innerHTML = '';
					label.appendChild(el('span', {}, m.id + ' \u00b7 gen ' + m.generation + ' \u00b7 #' + m.rank + ' \u00b7 '));
					label.appendChild(fitnessLine(m));
					loaded();
				}).catch(function (e) {
					label.textContent = 'error: ' + e.message;
					label.className = 'celllabel error';
					loaded();
				});
			}
			function choose(batch, run, file, rank) {
				return choicesFor(batch).then(function (ch) {
					var runs = Object.keys(ch.runs).sort();
					fill(sr, runs.map(function (r) { return [r, r]; }), run);
					var files = ch.runs[sr.value] || [];
					fill(sg, files.map(function (f) { return [f.file, f.file.replace(/\.sx$/, '') + ' (' + f.count + ')']; }), file);
					var count = 0;
					files.forEach(function (f) { if (f.file === sg.value) count = f.count; });
					var ranks = [];
					for (var k = 1; k <= count; k++) ranks.push([k, '#' + k]);
					fill(sk, ranks, rank);
				});
			}
			var batches = (DATA.batches || []).slice();
			var first = cell.pick ? batchOf(cell.pick.run) : DATA.batch;
			if (first && batches.indexOf(first) < 0) batches.push(first);
			fill(sb, batches.map(function (b) { return [b, b]; }), first);
			if (EMBED) [sb, sr, sg, sk].forEach(function (s) { s.disabled = true; });
			var ready = cell.pick ? choose(first, cell.pick.run.split(':').pop(), cell.pick.file) : choose(first);
			ready.then(function () {
				if (cell.pick && !EMBED) {
					// The rank of the picked individual, once its records are known.
					fetch('/api/records?' + query({ run: cell.pick.run, file: cell.pick.file })).then(function (r) { return r.json(); })
						.then(function (rs) { rs.forEach(function (r) { if (r.id === cell.pick.id) sk.value = r.rank; }); });
				}
				if (EMBED && cell.pick) { fill(sr, [[0, cell.pick.run.split(':').pop()]]); fill(sg, [[0, cell.pick.file]]); fill(sk, [[0, cell.pick.id]]); }
			}).catch(function (e) { label.textContent = 'error: ' + e.message; });
			show();
			function pickFromSelects() {
				cell.pick = { run: sb.value + ':' + sr.value, file: sg.value, rank: sk.value };
				cell.pick.id = undefined;
				show();
			}
			sb.onchange = function () { choose(sb.value).then(pickFromSelects); };
			sr.onchange = function () { choose(sb.value, sr.value).then(pickFromSelects); };
			sg.onchange = function () { choose(sb.value, sr.value, sg.value).then(pickFromSelects); };
			sk.onchange = pickFromSelects;
		})(i);

		var pending = 9;
		function loaded() {
			pending--;
			if (pending <= 0) {
				var bad = cells.filter(function (c) { return c.data && !c.data.match; }).length;
				status(bad ? 'error: ' + bad + ' replayed fitness(es) differ from the recorded' : 'ready', bad > 0);
				document.body.setAttribute('data-ready', '1');
			}
		}
		if (DATA.picks.length < 9) {
			for (var k = DATA.picks.length; k < 9; k++) loaded();
			status('this batch has ' + DATA.picks.length + ' individuals to show in nine cells');
		}

		exportButton.onclick = function () {
			var picks = cells.filter(function (c) { return c.mark.checked && c.data; })
				.map(function (c) { return { run: c.data.run, file: c.data.file, id: c.data.id }; });
			if (EMBED) { result.textContent = 'this page has no server: export as samples from gp-view'; return; }
			fetch('/api/export', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ picks: picks }) })
				.then(function (r) { return r.json().then(function (j) { if (!r.ok) throw new Error(j.error); return j; }); })
				.then(function (j) {
					result.className = '';
					result.textContent = 'wrote ' + j.count + ' individual' + (j.count === 1 ? '' : 's') + ' to ' + j.address + ' ' + j.file +
						' \u2014 seed a run with: gp-evolve --samples "$GP_DATA_ROOT/' + j.address.replace('.', '/').split(':').join('/') + '/' + j.file + '" \u2026';
					result.setAttribute('data-address', j.address);
					result.setAttribute('data-file', j.file);
				}).catch(function (e) { result.className = 'error'; result.textContent = 'export failed: ' + e.message; });
		};

		loop(stage, clock, function () {
			var d = maxDuration();
			cells.forEach(function (c) { c.setTime(Math.min(clock.t, c.motion ? c.motion.duration : 0)); });
			bar.update();
			void d;
		}, maxDuration);
	}

	if (DATA.mode === 'review') review(); else viewer();
})();

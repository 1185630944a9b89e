// The plan view's drawing, shared by the instructor's console and the
// classroom: a /plan (structure outlines, the vehicle with its heading
// and camera cone, its track, the umbilical in its state's colour, the
// inspection points) onto a canvas, and the depth strip of a track.

const PLAN_STATE_COLOUR = { slack: '#86efac', reach_limit: '#fde047', snagged: '#f87171' };

// A view of where the lesson is: the vehicle, the umbilical, the vessel,
// its points and the scenario's obstacles (not the whole quay, which runs
// far beyond them), 5 m round.
function fitPlanView(canvas, p) {
  const xs = [p.vehicle.east_m], ys = [p.vehicle.north_m];
  const add = ([x, y]) => { xs.push(x); ys.push(y); };
  for (const s of p.structures) if (s.name.startsWith('vessel') || s.name === 'obstacle') s.polygon.forEach(add);
  for (const pt of p.points) add([pt.east_m, pt.north_m]);
  if (p.cable) p.cable.points.forEach(add);
  const w = canvas.clientWidth, h = canvas.clientHeight;
  const spanX = Math.max(...xs) - Math.min(...xs) + 10, spanY = Math.max(...ys) - Math.min(...ys) + 10;
  return { cx: (Math.max(...xs) + Math.min(...xs)) / 2, cy: (Math.max(...ys) + Math.min(...ys)) / 2,
           scale: Math.min(w / spanX, h / spanY) };
}

// Draws plan `p` with `view` (fitted when null); returns the view used.
function drawPlanView(canvas, p, view) {
  canvas.width = canvas.clientWidth; canvas.height = canvas.clientHeight;
  view = view || fitPlanView(canvas, p);
  const toPx = (e, n) => [canvas.width / 2 + (e - view.cx) * view.scale, canvas.height / 2 - (n - view.cy) * view.scale];
  const path = (g, pts) => { g.beginPath(); pts.forEach(([e, n], i) => { const [x, y] = toPx(e, n); i ? g.lineTo(x, y) : g.moveTo(x, y); }); };
  const g = canvas.getContext('2d');
  g.clearRect(0, 0, canvas.width, canvas.height);
  for (const s of p.structures) {
    const vessel = s.name.startsWith('vessel');
    path(g, s.polygon); g.closePath();
    g.fillStyle = vessel ? (s.name.endsWith('keel') ? 'rgba(120,140,150,0.25)' : 'rgba(120,140,150,0.15)') : 'rgba(160,160,150,0.35)';
    g.strokeStyle = vessel ? '#8fa9b3' : '#b5b5a8';
    g.lineWidth = 1; g.fill(); g.stroke();
  }
  g.strokeStyle = 'rgba(147,197,253,0.6)'; g.lineWidth = 1.5;
  path(g, p.track.map(([, e, n]) => [e, n])); g.stroke();
  if (p.cable) {
    g.strokeStyle = PLAN_STATE_COLOUR[p.cable.state] || '#eab308'; g.lineWidth = 2;
    path(g, p.cable.points); g.stroke();
  }
  for (const pt of p.points) {
    const [x, y] = toPx(pt.east_m, pt.north_m);
    g.fillStyle = pt.captured ? '#22c55e' : '#f59e0b';
    g.beginPath(); g.arc(x, y, 4, 0, 2 * Math.PI); g.fill();
  }
  const v = p.vehicle, [vx, vy] = toPx(v.east_m, v.north_m);
  const a = v.heading_deg * Math.PI / 180, half = v.camera_fov_deg * Math.PI / 360;
  g.fillStyle = 'rgba(253,224,71,0.12)'; g.beginPath(); g.moveTo(vx, vy);
  g.arc(vx, vy, v.camera_range_m * view.scale, a - half - Math.PI / 2, a + half - Math.PI / 2); g.closePath(); g.fill();
  g.save(); g.translate(vx, vy); g.rotate(a);
  g.fillStyle = '#facc15'; g.beginPath(); g.moveTo(0, -9); g.lineTo(6, 7); g.lineTo(-6, 7); g.closePath(); g.fill();
  g.restore();
  return view;
}

// Depth over time from a track's [t, east, north, depth] points.
function drawDepthProfile(canvas, t) {
  canvas.width = canvas.clientWidth; canvas.height = canvas.clientHeight;
  const g = canvas.getContext('2d');
  if (t.length < 2) return;
  const t0 = t[0][0], t1 = t[t.length - 1][0], dmax = Math.max(5, ...t.map((q) => q[3]));
  g.fillStyle = '#84a4ad'; g.font = '11px system-ui';
  g.fillText('0 m', 4, 12); g.fillText(`${dmax.toFixed(0)} m`, 4, canvas.height - 4);
  g.strokeStyle = '#93c5fd'; g.beginPath();
  t.forEach(([ts, , , d], i) => {
    const x = 36 + (ts - t0) / Math.max(1, t1 - t0) * (canvas.width - 40), y = 4 + d / dmax * (canvas.height - 8);
    i ? g.lineTo(x, y) : g.moveTo(x, y);
  });
  g.stroke();
}

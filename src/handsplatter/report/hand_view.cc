#include "handsplatter/report/hand_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "handsplatter/core/assets.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/goniometry/hand_model.h"
#include "handsplatter/report/html.h"

namespace hs {

namespace {

using nlohmann::json;

// MediaPipe's landmark of a row's joint, or nullopt for names it does not know.
std::optional<int> landmark_of_row(const ResultAngle& row) {
  const auto finger = finger_from_name(row.finger);
  const auto joint = joint_from_name(row.joint);
  if (!finger || !joint) return std::nullopt;
  return landmark_of({*finger, *joint});
}

// Every k-th of n indices, k the smallest that keeps at most `most` (deterministic thinning).
std::vector<std::size_t> thinned(std::size_t n, std::size_t most) {
  std::vector<std::size_t> kept;
  const std::size_t step = (n + most - 1) / most;
  for (std::size_t i = 0; step > 0 && i < n; i += step) kept.push_back(i);
  return kept;
}

// Three.js inside a <script> element: "</script" cannot occur in it unescaped.
std::string script_safe(std::string text) {
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) {
    text.replace(at, 2, "<\\/");
  }
  return text;
}

constexpr const char* kViewer = R"JS(
(function () {
  const data = JSON.parse(document.getElementById('hand3d-data').textContent);
  const canvas = document.getElementById('hand3d');
  const box = canvas.parentElement;
  const renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  // `hand` turns about the middle of the joints; `content` holds the drawing, moved so that
  // middle is the origin.
  const hand = new THREE.Group();
  const content = new THREE.Group();
  hand.add(content);
  scene.add(hand);
  const unit = data.length / 1000;  // the data's integers are thousandths of the hand's length
  // The carved cloud as opaque points (the clearer picture of the hand's shape), or on request
  // the hand's own splats as Gaussians, loaded the first time they are asked for.
  let cloudPoints = null;
  if (data.points.length > 0) {
    const n = data.points.length / 3;
    const position = new Float32Array(data.points.length);
    for (let i = 0; i < data.points.length; i++) position[i] = data.points[i] * unit;
    const colour = new Float32Array(data.points.length);
    for (let i = 0; i < n; i++) {
      for (let k = 0; k < 3; k++) {
        colour[3 * i + k] = data.colours.length ? parseInt(data.colours.substr(6 * i + 2 * k, 2), 16) / 255 : 0.6;
      }
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(position, 3));
    g.setAttribute('color', new THREE.BufferAttribute(colour, 3));
    cloudPoints = new THREE.Points(g, new THREE.PointsMaterial({size: data.length * 0.012, vertexColors: true}));
    content.add(cloudPoints);
  }
  const GS = window['Gaussian Splats 3D'];
  let splatViewer = null;
  function showSplats(on) {
    if (on && !splatViewer) {
      // antimatter15's .splat layout, about the hand's centre.
      const raw = atob(data.splats);
      const bytes = new Uint8Array(raw.length);
      for (let i = 0; i < raw.length; i++) bytes[i] = raw.charCodeAt(i);
      splatViewer = new GS.DropInViewer({gpuAcceleratedSort: false, sharedMemoryForWorkers: false});
      content.add(splatViewer);
      splatViewer.addSplatScene(URL.createObjectURL(new Blob([bytes])),
          {format: GS.SceneFormat.Splat, showLoadingUI: false, progressiveLoad: false})
        .then(redraw, function (e) { console.error('the 3-D view could not load the splats: ' + e); });
    }
    if (splatViewer) splatViewer.visible = on;
    if (cloudPoints) cloudPoints.visible = !on;
    redraw();
  }
  const toggle = document.getElementById('hand3d-splats');
  if (toggle && data.splats && GS) {
    toggle.addEventListener('change', function () { showSplats(toggle.checked); });
  } else if (toggle) {
    toggle.parentElement.style.display = 'none';
  }
  const joint = data.joints.map(function (p) { return p ? new THREE.Vector3(p[0] * unit, p[1] * unit, p[2] * unit) : null; });
  const bones = [];
  data.bones.forEach(function (b) {
    if (joint[b[0]] && joint[b[1]]) bones.push(joint[b[0]], joint[b[1]]);
  });
  // The skeleton lies inside the hand's surface: drawn over it, not hidden by it.
  const skeleton = new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(bones),
                                          new THREE.LineBasicMaterial({color: 0x1a5fd0, depthTest: false}));
  skeleton.renderOrder = 1000;
  content.add(skeleton);
  const ball = new THREE.SphereGeometry(data.length * 0.018, 12, 8);
  const ok = new THREE.MeshBasicMaterial({color: 0x1a5fd0, depthTest: false});
  const bad = new THREE.MeshBasicMaterial({color: 0xcc2222, depthTest: false});
  const excluded = {};
  data.labels.forEach(function (l) { if (!l.ok) excluded[l.landmark] = true; });
  joint.forEach(function (p, i) {
    if (!p) return;
    const m = new THREE.Mesh(ball, excluded[i] ? bad : ok);
    m.renderOrder = 1001;
    m.position.copy(p);
    content.add(m);
  });
  const labels = data.labels.filter(function (l) { return joint[l.landmark]; }).map(function (l) {
    const div = document.createElement('div');
    div.className = 'hand3d-label' + (l.ok ? '' : ' excluded');
    div.textContent = l.text;
    // A label pushed away from its joint keeps a line to it (under the label).
    const leader = document.createElement('div');
    leader.className = 'hand3d-leader';
    box.appendChild(leader);
    box.appendChild(div);
    return {div: div, leader: leader, at: joint[l.landmark]};
  });

  const camera = new THREE.PerspectiveCamera(35, 1, data.length * 0.05, data.length * 50);
  // First view: fingers up, looking onto the palm's plane (wrist, index and small MCPs) and a
  // little from the side, so the fingers stand apart and their flexion still shows.
  const axis = new THREE.Vector3().fromArray(data.axis).normalize();
  const other = Math.abs(axis.x) < 0.9 ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, 1, 0);
  let toward = new THREE.Vector3().crossVectors(axis, other).normalize();
  if (joint[0] && joint[5] && joint[17]) {
    const normal = new THREE.Vector3().crossVectors(
        new THREE.Vector3().subVectors(joint[5], joint[0]), new THREE.Vector3().subVectors(joint[17], joint[0]));
    normal.addScaledVector(axis, -normal.dot(axis));
    if (normal.lengthSq() > 0) {
      normal.normalize();
      const across = new THREE.Vector3().crossVectors(axis, normal);
      toward = normal.multiplyScalar(0.85).addScaledVector(across, 0.5).normalize();
    }
  }
  // Looking at the middle of the joints' box, near enough that they fill the view's height: a
  // fist is half an open hand's size.
  const bounds = new THREE.Box3();
  joint.forEach(function (p) { if (p) bounds.expandByPoint(p); });
  const centre = bounds.isEmpty() ? new THREE.Vector3() : bounds.getCenter(new THREE.Vector3());
  content.position.copy(centre).negate();
  let reach = 0, count = 0;
  const mean = new THREE.Vector3();
  joint.forEach(function (p) {
    if (!p) return;
    reach = Math.max(reach, p.distanceTo(centre));
    mean.add(p);
    ++count;
  });
  if (count > 0) mean.divideScalar(count).sub(centre);
  let distance = reach > 0 ? 1.3 * reach / Math.sin(camera.fov / 2 * Math.PI / 180) : data.length * 2.4;
  const first = {q: hand.quaternion.clone(), distance: distance};
  function place() {
    camera.position.copy(toward).multiplyScalar(distance);
    camera.up.copy(axis);
    camera.lookAt(0, 0, 0);
  }
  const spot = new THREE.Vector3();
  function draw() {
    const w = box.clientWidth, h = box.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    place();
    renderer.render(scene, camera);
    // Each label on the side of its joint away from the joints' mean, so they fan out; one
    // that would cover a label already placed moves down past it (top to bottom), so every
    // label stays readable however tightly the joints crowd, as in a fist.
    const middle = mean.clone().applyQuaternion(hand.quaternion).project(camera);
    const placed = [];
    labels.map(function (l) {
      spot.copy(l.at).sub(centre).applyQuaternion(hand.quaternion).project(camera);
      const visible = spot.z < 1 && Math.abs(spot.x) < 1.1 && Math.abs(spot.y) < 1.1;
      l.div.style.display = visible ? '' : 'none';
      return {l: l, visible: visible, x: (spot.x + 1) / 2 * w, y: (1 - spot.y) / 2 * h, left: spot.x < middle.x};
    }).sort(function (a, b) { return a.y - b.y; }).forEach(function (p) {
      const l = p.l;
      l.leader.style.display = 'none';
      if (!p.visible) return;
      const width = l.div.offsetWidth, height = l.div.offsetHeight;
      const x0 = p.left ? p.x - 9 - width : p.x + 9;
      let top = p.y - height / 2;
      for (let moved = true; moved;) {
        moved = false;
        placed.forEach(function (q) {
          if (x0 < q.x1 && q.x0 < x0 + width && top < q.y1 && q.y0 < top + height) {
            top = q.y1 + 1;
            moved = true;
          }
        });
      }
      placed.push({x0: x0, x1: x0 + width, y0: top, y1: top + height});
      l.div.style.left = x0 + 'px';
      l.div.style.top = top + 'px';
      const ex = p.left ? x0 + width : x0, ey = top + height / 2;
      const dx = ex - p.x, dy = ey - p.y, length = Math.hypot(dx, dy);
      if (Math.abs(dy) > 3) {
        l.leader.style.display = '';
        l.leader.style.left = p.x + 'px';
        l.leader.style.top = p.y + 'px';
        l.leader.style.width = length + 'px';
        l.leader.style.transform = 'rotate(' + Math.atan2(dy, dx) + 'rad)';
      }
    });
  }
  // Drawn on demand; for a second after each change, since the splats are sorted by depth in a
  // worker and arrive a few frames later.
  let until = 0, running = false;
  function redraw() {
    until = performance.now() + 1000;
    if (running) return;
    running = true;
    (function frame() {
      draw();
      if (performance.now() < until) requestAnimationFrame(frame); else running = false;
    })();
  }
  let drag = null;
  canvas.addEventListener('pointerdown', function (e) { drag = {x: e.clientX, y: e.clientY}; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener('pointerup', function () { drag = null; });
  canvas.addEventListener('pointermove', function (e) {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag = {x: e.clientX, y: e.clientY};
    const right = new THREE.Vector3().crossVectors(camera.up, toward).normalize();
    const turn = new THREE.Quaternion().setFromAxisAngle(camera.up, dx * 0.01)
        .multiply(new THREE.Quaternion().setFromAxisAngle(right, -dy * 0.01));
    hand.quaternion.premultiply(turn);
    redraw();
  });
  canvas.addEventListener('wheel', function (e) {
    e.preventDefault();
    distance = Math.min(data.length * 20, Math.max(data.length * 0.6, distance * Math.exp(e.deltaY * 0.001)));
    redraw();
  }, {passive: false});
  canvas.addEventListener('dblclick', function () { hand.quaternion.copy(first.q); distance = first.distance; redraw(); });
  window.addEventListener('resize', redraw);
  redraw();
})();
)JS";

}  // namespace

std::string hand_view_section(const MeasureResult& result, const ReportCloud& cloud) {
  const std::vector<ResultPoint>* points_of_method = result.default_points();
  if (!points_of_method) return "";
  std::vector<std::optional<Eigen::Vector3d>> positions;
  for (const ResultPoint& point : *points_of_method) {
    if (point.position) {
      positions.push_back(Eigen::Vector3d{(*point.position)[0], (*point.position)[1], (*point.position)[2]});
    } else {
      positions.push_back(std::nullopt);
    }
  }
  // The hand's frame from the cloud when there is one, else from the joints themselves: their
  // mean, the wrist-to-middle-MCP direction and twice that distance as the hand's length (a
  // hand is about twice as long as its palm).
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  double length = 0.0;
  if (result.hand_frame) {
    for (int k = 0; k < 3; ++k) {
      centre[k] = result.hand_frame->centroid[k];
      axis[k] = result.hand_frame->axis[k];
    }
    length = result.hand_frame->length;
  } else if (positions.size() == 21 && positions[0] && positions[9]) {
    int n = 0;
    for (const auto& p : positions) {
      if (p) centre += *p, ++n;
    }
    centre /= n;
    axis = (*positions[9] - *positions[0]).normalized();
    length = 2.0 * (*positions[9] - *positions[0]).norm();
  }
  if (!(length > 0.0) || !std::isfinite(length)) return "";
  // Integers in thousandths of the hand's length, about the hand's centre: compact, and exact
  // enough to see (0.2 mm on an adult hand).
  auto quantise = [&](const Eigen::Vector3d& p, json& into) {
    for (int k = 0; k < 3; ++k) into.push_back(std::lround((p[k] - centre[k]) / length * 1000.0));
  };
  json joints = json::array();
  for (const auto& p : positions) {
    if (!p) {
      joints.push_back(nullptr);
      continue;
    }
    json q = json::array();
    quantise(*p, q);
    joints.push_back(q);
  }
  json labels = json::array();
  for (const ResultAngle& row : result.angles) {
    const std::optional<int> landmark = landmark_of_row(row);
    if (!landmark) continue;
    const bool measured = row.angle_deg.has_value();
    const std::string name = row.finger + " " + row.joint;
    char text[128];
    if (measured && row.ci95_low && row.ci95_high) {
      std::snprintf(text, sizeof text, "%s %.0f\xC2\xB0 (%.0f to %.0f)", name.c_str(), *row.angle_deg,
                    *row.ci95_low, *row.ci95_high);
    } else if (measured) {
      std::snprintf(text, sizeof text, "%s %.0f\xC2\xB0", name.c_str(), *row.angle_deg);
    } else {
      std::snprintf(text, sizeof text, "%s excluded", name.c_str());
    }
    labels.push_back({{"landmark", *landmark}, {"text", text}, {"ok", measured}});
  }
  json points = json::array();
  std::string colours;
  static const char* kHex = "0123456789abcdef";
  for (std::size_t i : thinned(cloud.xyz.size(), kMaxViewPoints)) {
    quantise(cloud.xyz[i].cast<double>(), points);
    if (cloud.rgb.size() == cloud.xyz.size()) {
      for (std::uint8_t c : cloud.rgb[i]) {
        colours += kHex[c >> 4];
        colours += kHex[c & 15];
      }
    }
  }
  // Every k-th splat: a finger's splats are small, so keeping the largest would drop the fingers.
  const std::vector<std::size_t> order = thinned(cloud.splats.size(), kMaxViewSplats);
  std::vector<std::uint8_t> splat_bytes;
  for (std::size_t i : order) {
    const ReportSplat& r = cloud.splats[i];
    float values[6];
    for (int k = 0; k < 3; ++k) {
      values[k] = static_cast<float>(r.position[k] - centre[k]);
      values[3 + k] = r.scale[k];
    }
    const auto* raw = reinterpret_cast<const std::uint8_t*>(values);
    splat_bytes.insert(splat_bytes.end(), raw, raw + sizeof values);
    splat_bytes.insert(splat_bytes.end(), r.rgba.begin(), r.rgba.end());
    const Eigen::Vector4f q = r.rotation.normalized();
    for (int k = 0; k < 4; ++k) {
      splat_bytes.push_back(static_cast<std::uint8_t>(std::clamp(q[k] * 128.0f + 128.0f, 0.0f, 255.0f)));
    }
  }
  // The rays (each landmark to its proximal one, as the photos' overlay draws them) and the
  // knuckle line across the finger MCPs.
  json bones = json::array();
  for (int l = 1; l < kNumLandmarks; ++l) bones.push_back({proximal_landmark(l), l});
  for (int base : {5, 9, 13}) bones.push_back({base, base + 4});
  const json data = {{"length", length},
                     {"axis", {axis[0], axis[1], axis[2]}},
                     {"joints", joints},
                     {"labels", labels},
                     {"bones", bones},
                     {"points", points},
                     {"colours", colours},
                     {"splats", base64_encode(splat_bytes)}};

  std::ostringstream out;
  out << "<h2>The hand in 3-D</h2>\n<p class=\"note\">The measured joints and bones (blue; red: "
         "excluded by quality control), each joint labelled with its angle";
  if (!points.empty()) {
    out << ", inside the hand's cloud: the centres of the splats inside every mask ("
        << points.size() / 3 << " of " << cloud.xyz.size() << " drawn)";
    if (!order.empty()) {
      out << "; tick <i>splats</i> to see the same splats as the Gaussians they are ("
          << order.size() << " of " << cloud.splats.size() << ")";
    }
  } else {
    out << " (measure with <code>--splats</code> to see the hand's surface around them)";
  }
  out << ". Drag to turn the hand, scroll to zoom, double-click to return.</p>\n";
  std::string three;
  std::string splat_viewer;
  try {
    three = read_file(asset_path("three.min.js"));
    if (!order.empty()) splat_viewer = read_file(asset_path("gaussian-splats-3d.umd.cjs"));
  } catch (const Error& e) {
    out << "<p class=\"note\">The 3-D view needs scripts this installation lacks ("
        << html_escape(e.what()) << ").</p>\n";
    return out.str();
  }
  out << "<div class=\"hand3d\"><canvas id=\"hand3d\"></canvas><label class=\"hand3d-toggle\">"
         "<input type=\"checkbox\" id=\"hand3d-splats\"> splats</label></div>\n"
      << "<script type=\"application/json\" id=\"hand3d-data\">" << script_safe(data.dump())
      << "</script>\n<script>" << script_safe(three) << "</script>\n";
  if (!splat_viewer.empty()) out << "<script>" << script_safe(splat_viewer) << "</script>\n";
  out << "<script>" << kViewer << "</script>\n";
  return out.str();
}

}  // namespace hs

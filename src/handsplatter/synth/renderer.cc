#include "handsplatter/synth/renderer.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>

#include "handsplatter/core/error.h"
#include "handsplatter/core/parallel.h"
#include "handsplatter/synth/noise.h"

namespace hs {
namespace {

constexpr unsigned kHandGeometry = 0;
constexpr unsigned kTableGeometry = 1;
constexpr unsigned kSleeveGeometry = 2;
constexpr unsigned kPropGeometry = 3;
constexpr unsigned kTrianglesPerProp = 12;
constexpr float kTableHalfSizeMm = 900.0f;
// Rays start this far off a surface so they do not hit it again (float precision at ~0.5 m).
constexpr double kRayOffsetMm = 0.05;
constexpr double kSkinShadowSkipMm = 1.0;

// Lighting is the scene's (SceneSetting::light, linear radiance units: an unshadowed white
// surface facing the key reads about 1). The studio's is a large diffuse ceiling lamp, a little
// aside: its 400 mm radius makes the shadows and the shading across the fingers soft (a 140 mm
// lamp gave harder shadows and worse MediaPipe landmarks, BENCHMARKS.md).
constexpr double kExposure = 1.35;
// Radiance of a blocker seen from a shaded point, relative to the horizon: skin and wood lit by
// the room. A one-bounce stand-in that keeps crevices from going black.
constexpr double kBounce = 0.55;

Eigen::Vector3d environment(const Light& light, const Eigen::Vector3d& dir) {
  const double t = std::clamp(dir.z(), 0.0, 1.0);
  return (1.0 - t) * light.horizon + t * light.sky;
}

// A triangle mesh as an Embree geometry attached under `id`.
template <class Vertex, class Face>
void attach_mesh(RTCDevice device, RTCScene rtc, unsigned id, const std::vector<Vertex>& vertices,
                 const std::vector<Face>& faces) {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices.size()));
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(vertices[i][k]);
  }
  auto* f = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), faces.size()));
  for (std::size_t i = 0; i < faces.size(); ++i) {
    for (int k = 0; k < 3; ++k) f[3 * i + k] = static_cast<unsigned>(faces[i][k]);
  }
  rtcCommitGeometry(g);
  rtcAttachGeometryByID(rtc, g, id);
  rtcReleaseGeometry(g);
}

// The props' boxes as one mesh, kTrianglesPerProp triangles each in prop order.
void prop_mesh(const std::vector<Prop>& props, std::vector<Eigen::Vector3f>& vertices,
               std::vector<std::array<unsigned, 3>>& faces) {
  static constexpr unsigned kBoxFaces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7},
                                                {0, 1, 5}, {0, 5, 4}, {1, 2, 6}, {1, 6, 5},
                                                {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  for (const Prop& p : props) {
    const auto base = static_cast<unsigned>(vertices.size());
    const double c = std::cos(p.yaw_deg * std::numbers::pi / 180.0), s = std::sin(p.yaw_deg * std::numbers::pi / 180.0);
    for (int k = 0; k < 8; ++k) {
      const double lx = ((k == 1 || k == 2 || k == 5 || k == 6) ? 0.5 : -0.5) * p.size.x();
      const double ly = ((k == 2 || k == 3 || k == 6 || k == 7) ? 0.5 : -0.5) * p.size.y();
      const double z = k >= 4 ? p.size.z() : 0.0;
      vertices.emplace_back(static_cast<float>(p.centre.x() + c * lx - s * ly),
                            static_cast<float>(p.centre.y() + s * lx + c * ly), static_cast<float>(z));
    }
    for (const auto& t : kBoxFaces) faces.push_back({base + t[0], base + t[1], base + t[2]});
  }
}

// Orthonormal basis around n (Duff et al. 2017).
void basis(const Eigen::Vector3d& n, Eigen::Vector3d& t, Eigen::Vector3d& b) {
  const double sign = std::copysign(1.0, n.z());
  const double a = -1.0 / (sign + n.z());
  const double c = n.x() * n.y() * a;
  t = Eigen::Vector3d(1.0 + sign * n.x() * n.x() * a, sign * c, -sign * n.x());
  b = Eigen::Vector3d(c, sign + n.y() * n.y() * a, -n.y());
}

double filmic(double x) {
  // Exposure, a soft shoulder (no clipped highlights) and the sRGB transfer curve.
  const double y = 1.0 - std::exp(-kExposure * x);
  return y <= 0.0031308 ? 12.92 * y : 1.055 * std::pow(y, 1.0 / 2.4) - 0.055;
}

}  // namespace

struct Renderer::Impl {
  const HandScene& scene;
  SkinMaterial skin;
  RTCDevice device = nullptr;
  RTCScene rtc = nullptr;

  explicit Impl(const HandScene& s) : scene(s), skin(s) {
    device = rtcNewDevice("threads=1");
    if (!device) throw Error("cannot create an Embree device", "synth renderer");
    rtc = rtcNewScene(device);
    rtcSetSceneBuildQuality(rtc, RTC_BUILD_QUALITY_HIGH);

    attach_mesh(device, rtc, kHandGeometry, s.vertices, s.faces);
    if (!s.sleeve_faces.empty()) attach_mesh(device, rtc, kSleeveGeometry, s.sleeve_vertices, s.sleeve_faces);
    if (!s.setting.props.empty()) {
      std::vector<Eigen::Vector3f> pv;
      std::vector<std::array<unsigned, 3>> pf;
      prop_mesh(s.setting.props, pv, pf);
      attach_mesh(device, rtc, kPropGeometry, pv, pf);
    }
    const float h = kTableHalfSizeMm;
    const std::vector<Eigen::Vector3f> corners = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
    const std::vector<std::array<unsigned, 3>> halves = {{0, 1, 2}, {0, 2, 3}};
    attach_mesh(device, rtc, kTableGeometry, corners, halves);
    rtcCommitScene(rtc);
  }

  ~Impl() {
    if (rtc) rtcReleaseScene(rtc);
    if (device) rtcReleaseDevice(device);
  }

  bool intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, RTCRayHit& rh) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rh.ray.org_x = static_cast<float>(o.x());
    rh.ray.org_y = static_cast<float>(o.y());
    rh.ray.org_z = static_cast<float>(o.z());
    rh.ray.dir_x = static_cast<float>(d.x());
    rh.ray.dir_y = static_cast<float>(d.y());
    rh.ray.dir_z = static_cast<float>(d.z());
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xffffffffu;
    rh.ray.flags = 0;
    rh.ray.time = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(rtc, &context, &rh);
    return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  }

  bool occluded(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tnear, double tfar) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray;
    ray.org_x = static_cast<float>(o.x());
    ray.org_y = static_cast<float>(o.y());
    ray.org_z = static_cast<float>(o.z());
    ray.dir_x = static_cast<float>(d.x());
    ray.dir_y = static_cast<float>(d.y());
    ray.dir_z = static_cast<float>(d.z());
    ray.tnear = static_cast<float>(tnear);
    ray.tfar = static_cast<float>(tfar);
    ray.mask = 0xffffffffu;
    ray.flags = 0;
    ray.time = 0;
    rtcOccluded1(rtc, &context, &ray);
    return ray.tfar < 0;  // Embree marks a blocked ray with tfar = -inf
  }

  // Radiance towards the camera of one camera ray; `hand` says whether it hit the hand.
  // `stratum` (a cell of an n x n grid, as (x + 0.5) / n, (y + 0.5) / n) stratifies the light
  // and environment samples over a pixel's samples the way the pixel positions are, which
  // removes most of the speckle of independent samples.
  Eigen::Vector3d shade(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                        std::uint64_t key, int sx, int sy, int cells, bool& hand) const {
    RTCRayHit rh;
    hand = false;
    const Light& light_source = scene.setting.light;
    if (!intersect(origin, dir, rh)) return environment(light_source, dir);
    const Eigen::Vector3d x = origin + static_cast<double>(rh.ray.tfar) * dir;
    Eigen::Vector3d n;
    SurfaceSample m;
    if (rh.hit.geomID == kHandGeometry) {
      hand = true;
      const auto& face = scene.faces[rh.hit.primID];
      const double u = rh.hit.u, v = rh.hit.v, w = 1.0 - u - v;
      n = (w * scene.normals[face[0]] + u * scene.normals[face[1]] + v * scene.normals[face[2]])
              .cast<double>()
              .normalized();
      const Eigen::Vector3d bind =
          (w * scene.bind_positions[face[0]] + u * scene.bind_positions[face[1]] +
           v * scene.bind_positions[face[2]])
              .cast<double>();
      m = skin.at(bind);
    } else if (rh.hit.geomID == kTableGeometry) {
      n = Eigen::Vector3d::UnitZ();
      m = table_at(x, scene.setting.seed, scene.setting.background);
    } else {
      n = Eigen::Vector3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
      m = rh.hit.geomID == kSleeveGeometry
              ? cloth_at(x, scene.setting.sleeve_albedo, scene.setting.seed)
              : prop_at(x, scene.setting.props[rh.hit.primID / kTrianglesPerProp].albedo,
                        scene.setting.seed + rh.hit.primID / kTrianglesPerProp);
    }
    // The geometric normal, facing the camera, keeps secondary rays off the flat triangles the
    // smooth normal hides (the "shadow terminator" acne of smooth-shaded low-poly meshes).
    Eigen::Vector3d ng(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
    ng.normalize();
    if (ng.dot(dir) > 0) ng = -ng;
    if (n.dot(ng) < 0) n -= 2.0 * n.dot(ng) * ng;
    const Eigen::Vector3d p = x + kRayOffsetMm * ng;
    // Secondary rays from the skin skip its first millimetre: the subdivided mesh is a polygonal
    // stand-in for a smooth surface, and its neighbouring facets would otherwise speckle concave
    // regions (the palm) with shadows the smooth surface does not cast.
    const double tnear = hand ? kSkinShadowSkipMm * scene.subject_scale : 0.0;
    // Key light: one point on the sphere light per sample gives soft shadows.
    // Cells paired differently for the light and the environment (y, x vs x, y), so the two
    // are not correlated.
    const double r1 = (sy + hash_unit(key, 1)) / cells, r2 = (sx + hash_unit(key, 2)) / cells;
    const double z = 2.0 * r1 - 1.0, phi = 2.0 * std::numbers::pi * r2, s = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d light =
        light_source.position +
        light_source.radius_mm * Eigen::Vector3d(s * std::cos(phi), s * std::sin(phi), z);
    Eigen::Vector3d to_light = light - p;
    const double light_distance = to_light.norm();
    to_light /= light_distance;
    const double cos_l = n.dot(to_light);
    Eigen::Vector3d colour = Eigen::Vector3d::Zero();
    const double wrapped = std::max(0.0, (cos_l + m.wrap) / (1.0 + m.wrap));
    // Light arriving from behind the facet only reaches the skin by scattering under it (the
    // wrap term): no shadow ray is cast into the surface itself.
    const bool facing = ng.dot(to_light) > 0;
    if (wrapped > 0 && (!facing || !occluded(p, to_light, tnear, light_distance))) {
      // Wrap lighting reddens the terminator a little more than the other channels, as light
      // scattered under skin does.
      Eigen::Vector3d diffuse = m.albedo * wrapped;
      if (m.wrap > 0) {
        const double plain = std::max(0.0, cos_l);
        diffuse = m.albedo.cwiseProduct(Eigen::Vector3d(wrapped, 0.6 * wrapped + 0.4 * plain,
                                                         0.4 * wrapped + 0.6 * plain));
      }
      const Eigen::Vector3d half = (to_light - dir).normalized();
      const double spec = cos_l > 0 ? m.specular * (m.shininess + 2) / 2.0 *
                                          std::pow(std::max(0.0, n.dot(half)), m.shininess)
                                    : 0.0;
      colour += light_source.colour.cwiseProduct(diffuse + Eigen::Vector3d::Constant(spec));
    }
    // Environment: one cosine-weighted direction per sample, blocked by the scene.
    const double e1 = (sx + hash_unit(key, 3)) / cells, e2 = (sy + hash_unit(key, 4)) / cells;
    Eigen::Vector3d t, b;
    basis(n, t, b);
    const double rr = std::sqrt(e1), ph = 2.0 * std::numbers::pi * e2;
    Eigen::Vector3d d = (rr * std::cos(ph) * t + rr * std::sin(ph) * b +
                         std::sqrt(std::max(0.0, 1.0 - e1)) * n).normalized();
    if (d.dot(ng) < 0) d -= 2.0 * d.dot(ng) * ng;  // mirrored back above the facet
    if (!occluded(p, d, tnear, std::numeric_limits<float>::infinity())) {
      colour += m.albedo.cwiseProduct(environment(light_source, d));
    } else {
      // The blocker is lit too: a rough one-bounce stand-in so crevices are not black.
      colour += kBounce * m.albedo.cwiseProduct(light_source.horizon);
    }
    return colour;
  }
};

Renderer::Renderer(const HandScene& scene) : impl_(std::make_unique<Impl>(scene)) {}
Renderer::~Renderer() = default;

std::optional<RayHit> Renderer::first_hit(const Eigen::Vector3d& origin,
                                          const Eigen::Vector3d& unit_direction) const {
  RTCRayHit rh;
  if (!impl_->intersect(origin, unit_direction, rh)) return std::nullopt;
  return RayHit{static_cast<double>(rh.ray.tfar), rh.hit.geomID == kHandGeometry};
}

RenderedView Renderer::render(const View& view, const RenderOptions& options) const {
  const Camera& camera = view.camera;
  const int w = camera.width, h = camera.height, n = options.samples_per_axis;
  // Each row's camera: the view's, or under a rolling shutter the pose at that row's readout.
  std::vector<Eigen::Matrix3d> row_world_from_cam(static_cast<std::size_t>(h));
  std::vector<Eigen::Vector3d> row_origin(static_cast<std::size_t>(h));
  for (int row = 0; row < h; ++row) {
    Rigid3 pose = view.cam_from_world;
    if (options.rolling_shutter) {
      const double t = (row + 0.5) / h;
      const Rigid3& a = options.rolling_shutter->first_row;
      const Rigid3& b = options.rolling_shutter->last_row;
      const Eigen::Quaterniond q = a.rotation.slerp(t, b.rotation);
      const Eigen::Vector3d centre = (1 - t) * camera_centre(a) + t * camera_centre(b);
      pose = Rigid3::from_matrix(q.toRotationMatrix(), -(q * centre));
    }
    row_world_from_cam[static_cast<std::size_t>(row)] = pose.rotation.toRotationMatrix().transpose();
    row_origin[static_cast<std::size_t>(row)] = camera_centre(pose);
  }
  cv::Mat linear(h, w, CV_32FC3);
  RenderedView out;
  out.mask = cv::Mat::zeros(h, w, CV_8UC1);
  const std::uint64_t view_seed = mix_hash(options.seed ^ mix_hash(static_cast<std::uint64_t>(options.view_index) + 0x51ed));
  parallel_for(static_cast<std::size_t>(h), [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t row = begin; row < end; ++row) {
      const Eigen::Matrix3d& world_from_cam = row_world_from_cam[row];
      const Eigen::Vector3d& origin = row_origin[row];
      for (int col = 0; col < w; ++col) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int hand_hits = 0;
        for (int sy = 0; sy < n; ++sy) {
          for (int sx = 0; sx < n; ++sx) {
            const std::uint64_t key = mix_hash(view_seed ^ mix_hash((row * w + col) * 64 + sy * n + sx));
            const double px = col + (sx + hash_unit(key, 5)) / n;
            const double py = row + (sy + hash_unit(key, 6)) / n;
            const Eigen::Vector2d normalised = camera.cam_from_img(Eigen::Vector2d(px, py));
            const Eigen::Vector3d dir =
                (world_from_cam * Eigen::Vector3d(normalised.x(), normalised.y(), 1.0)).normalized();
            bool hand = false;
            sum += impl_->shade(origin, dir, key, sx, sy, n, hand);
            hand_hits += hand;
          }
        }
        sum /= n * n;
        linear.at<cv::Vec3f>(static_cast<int>(row), col) =
            cv::Vec3f(static_cast<float>(sum.x()), static_cast<float>(sum.y()), static_cast<float>(sum.z()));
        if (2 * hand_hits >= n * n) out.mask.at<std::uint8_t>(static_cast<int>(row), col) = 255;
      }
    }
  });
  if (options.exposure != 1.0 || options.white_balance != Eigen::Vector3d::Ones()) {
    const Eigen::Vector3d gain = options.exposure * options.white_balance;
    linear = linear.mul(cv::Scalar(gain.x(), gain.y(), gain.z()));
  }
  // Lens blur, an autofocus miss and camera shake all act on the light before the sensor.
  const double defocus = std::hypot(options.blur_sigma_px, options.defocus_sigma_px);
  if (defocus > 0) cv::GaussianBlur(linear, linear, cv::Size(0, 0), defocus);
  if (options.motion_blur_px >= 1.0) {
    // A straight streak: a line kernel of that length at that angle, normalised.
    const int half = static_cast<int>(std::ceil(0.5 * options.motion_blur_px));
    cv::Mat kernel = cv::Mat::zeros(2 * half + 1, 2 * half + 1, CV_32F);
    const double a = options.motion_blur_angle_deg * std::numbers::pi / 180.0;
    const int steps = 8 * (2 * half + 1);
    for (int i = 0; i <= steps; ++i) {
      const double t = (static_cast<double>(i) / steps - 0.5) * options.motion_blur_px;
      const int kx = half + static_cast<int>(std::lround(t * std::cos(a)));
      const int ky = half + static_cast<int>(std::lround(t * std::sin(a)));
      kernel.at<float>(ky, kx) += 1.0f;
    }
    kernel /= cv::sum(kernel)[0];
    cv::filter2D(linear, linear, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
  }
  out.rgb.create(h, w, CV_8UC3);
  std::mt19937_64 noise_rng(mix_hash(view_seed + 77));
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const cv::Vec3f c = linear.at<cv::Vec3f>(row, col);
      cv::Vec3b& o = out.rgb.at<cv::Vec3b>(row, col);
      for (int k = 0; k < 3; ++k) {
        double value = 255.0 * filmic(std::max(0.0f, c[k]));
        if (options.noise_sigma > 0) {
          // Shot noise grows with the signal: sigma^2 proportional to the level, `noise_sigma`
          // at mid grey, plus a floor of read noise.
          const double sigma = options.noise_sigma * std::sqrt(0.15 + value / 128.0);
          value += sigma * gauss(noise_rng);
        }
        o[k] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
      }
    }
  }
  return out;
}

}  // namespace hs

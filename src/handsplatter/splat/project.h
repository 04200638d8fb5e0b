// One Gaussian from world space to the image: EWA splatting (Zwicker et al. 2002) as in 3DGS
// (Kerbl et al. 2023, eq. 5), with its vector-Jacobian product beside it.
//
//   Sigma_world = R S S^T R^T           R from the normalised w-first quaternion, S = diag(exp(s))
//   Sigma_image = J W Sigma_world W^T J^T + 0.3 I      W = cam_from_world rotation, J the
//                                                      perspective Jacobian at the mean
//   alpha(pixel) = min(0.99, sigmoid(logit) * exp(-0.5 d^T Sigma_image^-1 d)), d = mean - pixel
//
// The 0.3 px dilation keeps sub-pixel splats at least a pixel wide (3DGS, gsplat, Brush agree).
// Beyond the image the affine approximation degrades, so J is taken at the mean's view ray
// clamped to 1.3x the field of view (3DGS's computeCov2D; gsplat's form, which allows an
// off-centre principal point: limits (W - cx)/fx + 0.15 W/fx to the right, cx/fx + 0.15 W/fx to
// the left, likewise in y); the mean itself is not clamped, and the backward pass follows the
// clamp (no gradient of J through a clamped coordinate). Culling (both renderers use it, so
// they agree): view depth <= near; opacity <= 1/255; no pixel centre inside the extent below
// (a large splat centred outside the image is drawn where it reaches in, as 3DGS and gsplat
// draw it).
// Extent: the opacity-aware box of Brush, outside which alpha < 1/255 exactly: for
// k^2 = 2 ln(255 opacity), the ellipse d^T Sigma^-1 d <= k^2 lies inside |dx| <= k sqrt(S_xx),
// |dy| <= k sqrt(S_yy). It is tighter than 3DGS's 3-sigma circle for all but opaque splats and,
// unlike it, drops nothing that would have been drawn.
//
// Templates: float on the fast path, double in the reference renderer.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>

#include "handsplatter/io/splat_ply.h"
#include "handsplatter/splat/sh.h"
#include "handsplatter/splat/view.h"

namespace hs::splat {

constexpr double kDilation = 0.3;          // px^2 added to the 2-D covariance diagonal
constexpr double kMinAlpha = 1.0 / 255.0;  // contributions below are skipped
constexpr double kMaxAlpha = 0.99;         // keeps 1 - alpha invertible for the backward pass
constexpr double kMinTransmittance = 1e-4; // a pixel stops before T would fall below this
constexpr double kJacobianClampMargin = 0.15;  // of the image size beyond each side, see above

struct RenderSettings {
  int sh_degree = kMaxShDegree;               // active degree, at most the cloud's
  Eigen::Vector3f background{0.f, 0.f, 0.f};  // RGB in [0, 1]
  double near = 0.01;                         // world units (view depth)
};

template <typename T>
struct Projection {
  bool visible = false;
  T mean_x = 0, mean_y = 0;               // pixels, corner-origin
  T conic_a = 0, conic_b = 0, conic_c = 0; // Sigma_image^-1 = [[a, b], [b, c]]
  T opacity = 0;                          // sigmoid(logit)
  T depth = 0;                            // view-space z
  T color[3] = {0, 0, 0};                 // RGB, >= 0
  T extent_x = 0, extent_y = 0;           // half-size of the alpha >= 1/255 box, pixels
};

// Gradient of a loss with respect to one Projection's differentiable outputs.
template <typename T>
struct ProjectionGrad {
  T mean_x = 0, mean_y = 0;
  T conic_a = 0, conic_b = 0, conic_c = 0;  // b counted once (it appears twice in the form)
  T opacity = 0;
  T color[3] = {0, 0, 0};
};

template <typename T>
Eigen::Matrix<T, 3, 3> quat_to_rotmat(T w, T x, T y, T z) {
  Eigen::Matrix<T, 3, 3> r;
  r << T(1) - T(2) * (y * y + z * z), T(2) * (x * y - w * z), T(2) * (x * z + w * y),
      T(2) * (x * y + w * z), T(1) - T(2) * (x * x + z * z), T(2) * (y * z - w * x),
      T(2) * (x * z - w * y), T(2) * (y * z + w * x), T(1) - T(2) * (x * x + y * y);
  return r;
}

// d<loss>/d(w, x, y, z) of a unit quaternion from d<loss>/dR (before normalisation's chain).
template <typename T>
Eigen::Matrix<T, 4, 1> v_quat_to_rotmat(T w, T x, T y, T z, const Eigen::Matrix<T, 3, 3>& v_r) {
  const auto& g = v_r;
  Eigen::Matrix<T, 4, 1> v;
  v[0] = T(2) * (-z * g(0, 1) + y * g(0, 2) + z * g(1, 0) - x * g(1, 2) - y * g(2, 0) +
                 x * g(2, 1));
  v[1] = T(2) * (y * g(0, 1) + z * g(0, 2) + y * g(1, 0) - T(2) * x * g(1, 1) - w * g(1, 2) +
                 z * g(2, 0) + w * g(2, 1) - T(2) * x * g(2, 2));
  v[2] = T(2) * (-T(2) * y * g(0, 0) + x * g(0, 1) + w * g(0, 2) + x * g(1, 0) + z * g(1, 2) -
                 w * g(2, 0) + z * g(2, 1) - T(2) * y * g(2, 2));
  v[3] = T(2) * (-T(2) * z * g(0, 0) - w * g(0, 1) + x * g(0, 2) + w * g(1, 0) -
                 T(2) * z * g(1, 1) + y * g(1, 2) + x * g(2, 0) + y * g(2, 1));
  return v;
}

namespace detail {

// The parts of the projection the forward and backward passes share.
template <typename T>
struct ProjectionCore {
  using V3 = Eigen::Matrix<T, 3, 1>;
  using M3 = Eigen::Matrix<T, 3, 3>;
  V3 mean, point_in_cam;
  M3 cam_rotation;
  T quat[4];        // normalised, w first
  T quat_norm;      // of the stored quaternion
  M3 rotation;      // of the Gaussian
  V3 scale;
  M3 cov_world;
  T tx, ty;                   // the view-space x, y J is taken at (clamped, see above)
  bool clamped_x, clamped_y;
  Eigen::Matrix<T, 2, 3> jw;  // J W
  T cov_a, cov_b, cov_c;      // dilated image covariance [[a, b], [b, c]]
};

// z * clamp(v / z, -below, above), and whether the clamp applied.
template <typename T>
T clamp_ray(T v, T z, T below, T above, bool& clamped) {
  const T r = v / z;
  clamped = !(r >= -below && r <= above);
  return z * (r < -below ? -below : (r > above ? above : r));
}

template <typename T, typename Cloud>
bool project_core(const Cloud& splats, std::size_t i, const View& view,
                  const RenderSettings& settings, ProjectionCore<T>& c) {
  using M3 = typename ProjectionCore<T>::M3;
  c.mean << T(splats.means[3 * i]), T(splats.means[3 * i + 1]), T(splats.means[3 * i + 2]);
  c.cam_rotation = view.rotation.cast<T>();
  c.point_in_cam = c.cam_rotation * c.mean + view.translation.cast<T>();
  const T z = c.point_in_cam.z();
  if (!(z > T(settings.near))) return false;
  T q[4];
  for (int k = 0; k < 4; ++k) q[k] = T(splats.rotations[4 * i + k]);
  c.quat_norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(c.quat_norm > T(0)) || !std::isfinite(c.quat_norm)) return false;
  for (int k = 0; k < 4; ++k) c.quat[k] = q[k] / c.quat_norm;
  c.rotation = quat_to_rotmat(c.quat[0], c.quat[1], c.quat[2], c.quat[3]);
  for (int k = 0; k < 3; ++k) c.scale[k] = std::exp(T(splats.log_scales[3 * i + k]));
  const M3 a = c.rotation * c.scale.asDiagonal();
  c.cov_world = a * a.transpose();
  Eigen::Matrix<T, 2, 3> j;
  const T fx = T(view.fx), fy = T(view.fy);
  const T margin_x = T(kJacobianClampMargin * view.width / view.fx);
  const T margin_y = T(kJacobianClampMargin * view.height / view.fy);
  c.tx = clamp_ray(c.point_in_cam.x(), z, T(view.cx / view.fx) + margin_x,
                   T((view.width - view.cx) / view.fx) + margin_x, c.clamped_x);
  c.ty = clamp_ray(c.point_in_cam.y(), z, T(view.cy / view.fy) + margin_y,
                   T((view.height - view.cy) / view.fy) + margin_y, c.clamped_y);
  j << fx / z, T(0), -fx * c.tx / (z * z), T(0), fy / z, -fy * c.ty / (z * z);
  c.jw = j * c.cam_rotation;
  const Eigen::Matrix<T, 2, 2> cov = c.jw * c.cov_world * c.jw.transpose();
  c.cov_a = cov(0, 0) + T(kDilation);
  c.cov_b = cov(0, 1);
  c.cov_c = cov(1, 1) + T(kDilation);
  return true;
}

template <typename T>
T sigmoid(T x) {
  return T(1) / (T(1) + std::exp(-x));
}

}  // namespace detail

// `Cloud` is SplatCloud (float) or SplatCloud64 (reference.h, for gradient checks).
template <typename T, typename Cloud>
Projection<T> project_gaussian(const Cloud& splats, std::size_t i, int sh_degree,
                               const View& view, const RenderSettings& settings) {
  Projection<T> p;
  detail::ProjectionCore<T> c;
  if (!detail::project_core(splats, i, view, settings, c)) return p;
  const T z = c.point_in_cam.z();
  p.depth = z;
  p.mean_x = T(view.fx) * c.point_in_cam.x() / z + T(view.cx);
  p.mean_y = T(view.fy) * c.point_in_cam.y() / z + T(view.cy);
  p.opacity = detail::sigmoid(T(splats.opacity_logits[i]));
  if (!(p.opacity > T(kMinAlpha))) return p;
  const T det = c.cov_a * c.cov_c - c.cov_b * c.cov_b;
  if (!(det > T(0))) return p;
  p.conic_a = c.cov_c / det;
  p.conic_b = -c.cov_b / det;
  p.conic_c = c.cov_a / det;
  const T k2 = T(2) * std::log(T(255) * p.opacity);
  p.extent_x = std::sqrt(k2 * c.cov_a);
  p.extent_y = std::sqrt(k2 * c.cov_c);
  // Some pixel centre (col + 0.5, row + 0.5) must lie within mean +- extent.
  if (!(p.mean_x + p.extent_x >= T(0.5) && p.mean_x - p.extent_x <= T(view.width - 0.5) &&
        p.mean_y + p.extent_y >= T(0.5) && p.mean_y - p.extent_y <= T(view.height - 0.5))) {
    return p;
  }

  const int stored = splats.sh_coeffs();
  const int count = sh_coeff_count(sh_degree);
  Eigen::Matrix<T, 3, 1> dir = c.mean - view.centre.cast<T>();
  dir /= dir.norm();
  T basis[kMaxShCoeffs];
  sh_basis(sh_degree, dir.x(), dir.y(), dir.z(), basis);
  const auto* sh = &splats.sh[i * stored * 3];
  for (int ch = 0; ch < 3; ++ch) {
    T sum = T(0.5);
    for (int k = 0; k < count; ++k) sum += basis[k] * T(sh[k * 3 + ch]);
    p.color[ch] = sum > T(0) ? sum : T(0);
  }
  p.visible = true;
  return p;
}

// Adds d<loss>/d<parameters of splat i> to `grads` (same shape as `splats`) given the loss's
// gradient with respect to project_gaussian's outputs. Call only for visible splats.
template <typename T>
void v_project_gaussian(const SplatCloud& splats, std::size_t i, int sh_degree, const View& view,
                        const RenderSettings& settings, const ProjectionGrad<T>& v,
                        SplatCloud& grads) {
  using V3 = Eigen::Matrix<T, 3, 1>;
  using M3 = Eigen::Matrix<T, 3, 3>;
  using M2 = Eigen::Matrix<T, 2, 2>;
  detail::ProjectionCore<T> c;
  if (!detail::project_core(splats, i, view, settings, c)) return;
  const T fx = T(view.fx), fy = T(view.fy);
  const T x = c.point_in_cam.x(), y = c.point_in_cam.y(), z = c.point_in_cam.z();
  V3 v_cam = V3::Zero();
  V3 v_mean = V3::Zero();

  // Colour: SH coefficients, and the view direction's dependence on the mean.
  const int stored = splats.sh_coeffs();
  const int count = sh_coeff_count(sh_degree);
  V3 dir = c.mean - view.centre.cast<T>();
  const T dir_norm = dir.norm();
  dir /= dir_norm;
  T basis[kMaxShCoeffs];
  sh_basis(sh_degree, dir.x(), dir.y(), dir.z(), basis);
  const float* sh = &splats.sh[i * stored * 3];
  float* v_sh = &grads.sh[i * stored * 3];
  T v_basis[kMaxShCoeffs] = {};
  for (int ch = 0; ch < 3; ++ch) {
    T sum = T(0.5);
    for (int k = 0; k < count; ++k) sum += basis[k] * T(sh[k * 3 + ch]);
    if (!(sum > T(0))) continue;  // clamped at 0: no gradient
    for (int k = 0; k < count; ++k) {
      v_sh[k * 3 + ch] += static_cast<float>(v.color[ch] * basis[k]);
      v_basis[k] += v.color[ch] * T(sh[k * 3 + ch]);
    }
  }
  T v_dir[3] = {0, 0, 0};
  v_sh_basis(sh_degree, dir.x(), dir.y(), dir.z(), v_basis, v_dir);
  const V3 v_d(v_dir[0], v_dir[1], v_dir[2]);
  v_mean += (v_d - dir * dir.dot(v_d)) / dir_norm;

  const T o = detail::sigmoid(T(splats.opacity_logits[i]));
  grads.opacity_logits[i] += static_cast<float>(v.opacity * o * (T(1) - o));

  // Conic = inverse covariance: dG = -G dCov G.
  const T det = c.cov_a * c.cov_c - c.cov_b * c.cov_b;
  M2 g;
  g << c.cov_c / det, -c.cov_b / det, -c.cov_b / det, c.cov_a / det;
  M2 v_g;
  v_g << v.conic_a, T(0.5) * v.conic_b, T(0.5) * v.conic_b, v.conic_c;
  const M2 v_cov = -g * v_g * g;
  // Cov = (JW) Sigma (JW)^T.
  const Eigen::Matrix<T, 2, 3> v_jw = T(2) * v_cov * c.jw * c.cov_world;
  const M3 v_sigma = c.jw.transpose() * v_cov * c.jw;
  const Eigen::Matrix<T, 2, 3> v_j = v_jw * c.cam_rotation.transpose();
  // J02 = -fx tx / z^2: with tx = x, d/dx = -fx / z^2 and d/dz = 2 fx x / z^3; clamped,
  // tx = z L, so J02 = -fx L / z: no x dependence, d/dz = fx tx / z^3. Likewise J12.
  if (!c.clamped_x) v_cam.x() += v_j(0, 2) * (-fx / (z * z));
  if (!c.clamped_y) v_cam.y() += v_j(1, 2) * (-fy / (z * z));
  const T dj02_dz = (c.clamped_x ? T(1) : T(2)) * fx * c.tx / (z * z * z);
  const T dj12_dz = (c.clamped_y ? T(1) : T(2)) * fy * c.ty / (z * z * z);
  v_cam.z() += v_j(0, 0) * (-fx / (z * z)) + v_j(0, 2) * dj02_dz + v_j(1, 1) * (-fy / (z * z)) +
               v_j(1, 2) * dj12_dz;
  // Mean in the image.
  v_cam.x() += v.mean_x * fx / z;
  v_cam.y() += v.mean_y * fy / z;
  v_cam.z() += -(v.mean_x * fx * x + v.mean_y * fy * y) / (z * z);
  v_mean += c.cam_rotation.transpose() * v_cam;
  for (int k = 0; k < 3; ++k) grads.means[3 * i + k] += static_cast<float>(v_mean[k]);

  // Sigma = A A^T with A = R S.
  const M3 a = c.rotation * c.scale.asDiagonal();
  const M3 v_a = T(2) * v_sigma * a;
  M3 v_r = v_a * c.scale.asDiagonal();
  for (int k = 0; k < 3; ++k) {
    const T v_scale = v_a.col(k).dot(c.rotation.col(k));
    grads.log_scales[3 * i + k] += static_cast<float>(v_scale * c.scale[k]);
  }
  const Eigen::Matrix<T, 4, 1> v_qn = v_quat_to_rotmat(c.quat[0], c.quat[1], c.quat[2], c.quat[3], v_r);
  const Eigen::Matrix<T, 4, 1> qn(c.quat[0], c.quat[1], c.quat[2], c.quat[3]);
  const Eigen::Matrix<T, 4, 1> v_q = (v_qn - qn * qn.dot(v_qn)) / c.quat_norm;
  for (int k = 0; k < 4; ++k) grads.rotations[4 * i + k] += static_cast<float>(v_q[k]);
}

}  // namespace hs::splat

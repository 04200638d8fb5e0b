#include "handsplatter/synth/rig.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hs {
namespace {

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }
double rad(double deg) { return deg * std::numbers::pi / 180.0; }

Eigen::Vector3d orthogonal_unit(const Eigen::Vector3d& v, const Eigen::Vector3d& unit) {
  return (v - v.dot(unit) * unit).normalized();
}

// Rotation about `pivot` (a point) by `rotation`.
Eigen::Isometry3d rotation_about(const Eigen::Vector3d& pivot, const Eigen::Matrix3d& rotation) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation;
  t.translation() = pivot - rotation * pivot;
  return t;
}

// The palm's normal of a skeleton, signed palmar: the thumb's MCP and tip lie on the palmar side
// of the plane through the wrist and the index and small MCPs (the finger chains are too straight
// in the bind pose to tell by their curl).
Eigen::Vector3d palmar_normal_of(const std::array<Eigen::Vector3d, kRigJointCount>& J) {
  const int index_mcp = finger_first_joint(Finger::kIndex) + 1;
  const int small_mcp = finger_first_joint(Finger::kSmall) + 1;
  const Eigen::Vector3d normal = (J[index_mcp] - J[0]).cross(J[small_mcp] - J[0]).normalized();
  const double thumb_side = (J[2] - J[0]).dot(normal) + (J[4] - J[0]).dot(normal);
  return thumb_side > 0 ? normal : Eigen::Vector3d(-normal);
}

// The affine move of one node's segment: x -> shaped_origin + m (x - origin).
struct SegmentMove {
  Eigen::Vector3d origin, shaped_origin;
  Eigen::Matrix3d m;
  Eigen::Vector3d operator()(const Eigen::Vector3d& x) const { return shaped_origin + m * (x - origin); }
};

void apply_anatomy(const HandAnatomy& anatomy, HandAsset& bind) {
  const auto& J = bind.bind_joints;
  const int index_mcp = finger_first_joint(Finger::kIndex) + 1;
  const int small_mcp = finger_first_joint(Finger::kSmall) + 1;
  const Eigen::Vector3d palmar = palmar_normal_of(J);
  const Eigen::Vector3d radial = orthogonal_unit(J[index_mcp] - J[small_mcp], palmar);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d palm = I + (anatomy.palm_width - 1.0) * radial * radial.transpose() +
                               (anatomy.palm_thickness - 1.0) * palmar * palmar.transpose();
  std::array<SegmentMove, kRigJointCount> move;
  move[0] = {J[0], J[0], palm};
  for (int f = 0; f < kFingerCount; ++f) {
    const Finger finger = static_cast<Finger>(f);
    const int first = finger_first_joint(finger);
    const int bones = bone_count(finger);
    for (int b = 0; b < bones; ++b) {
      const int node = first + b;
      const Eigen::Vector3d u = (J[node + 1] - J[node]).normalized();
      const Eigen::Matrix3d along = u * u.transpose();
      const double s = anatomy.bone_length[f][b], g = anatomy.girth[f][b];
      SegmentMove& mv = move[node];
      mv.origin = J[node];
      // A chain starts in the palm, which moves it; each later bone starts where its proximal
      // bone now ends.
      mv.shaped_origin = b == 0 ? move[0](J[node]) : move[node - 1](J[node]);
      mv.m = finger != Finger::kThumb && b == 0 ? Eigen::Matrix3d(palm * (I + (s - 1.0) * along))
                                                : Eigen::Matrix3d(s * along + g * (I - along));
    }
    move[first + bones] = move[first + bones - 1];  // the tip node rides on the distal bone
  }
  std::array<Eigen::Vector3d, kRigJointCount> shaped;
  for (int j = 0; j < kRigJointCount; ++j) shaped[j] = move[j](J[j]);
  for (std::size_t v = 0; v < bind.vertices.size(); ++v) {
    const Eigen::Vector3d x = bind.vertices[v];
    Eigen::Vector3d delta = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) {
      const float w = bind.skin_weights[v][k];
      if (w > 0) delta += w * (move[bind.skin_joints[v][k]](x) - x);
    }
    bind.vertices[v] = x + delta;
  }
  bind.bind_joints = shaped;
}

}  // namespace

std::string_view joint_slot_name(Finger finger, int slot) {
  static constexpr std::array<std::string_view, 3> thumb = {"CMC", "MCP", "IP"};
  static constexpr std::array<std::string_view, 3> other = {"MCP", "PIP", "DIP"};
  return finger == Finger::kThumb ? thumb.at(slot) : other.at(slot);
}

HandRig::HandRig(const HandAsset& model, const SubjectShape& shape) : bind_(model), shape_(shape) {
  // The rig's own proportions stay bit for bit (the studio captures depend on it).
  if (!shape.anatomy.is_identity()) apply_anatomy(shape.anatomy, bind_);
  const Eigen::Vector3d wrist = bind_.bind_joints[0];
  for (auto& j : bind_.bind_joints) j = wrist + shape.scale * (j - wrist);
  for (auto& v : bind_.vertices) v = wrist + shape.scale * (v - wrist);

  const auto& J = bind_.bind_joints;
  const int index_mcp = finger_first_joint(Finger::kIndex) + 1;
  const int small_mcp = finger_first_joint(Finger::kSmall) + 1;
  palmar_ = palmar_normal_of(J);
  radial_ = orthogonal_unit(J[index_mcp] - J[small_mcp], palmar_);

  for (int f = 0; f < kFingerCount; ++f) {
    const Finger finger = static_cast<Finger>(f);
    const int b = finger_first_joint(finger);
    for (int slot = 0; slot < kJointsPerFinger; ++slot) {
      JointFrame& fr = frame(finger, slot);
      if (finger == Finger::kThumb) {
        fr.pivot = b + slot;
        fr.distal_node = b + slot;
        fr.distal_to = b + slot + 1;
        if (slot == 0) {
          fr.proximal_from = index_mcp - 1;
          fr.proximal_to = index_mcp;
          fr.proximal_node = 0;
        } else {
          fr.proximal_from = b + slot - 1;
          fr.proximal_to = b + slot;
          fr.proximal_node = b + slot - 1;
        }
      } else {
        fr.pivot = b + slot + 1;
        fr.proximal_from = b + slot;
        fr.proximal_to = b + slot + 1;
        fr.proximal_node = b + slot;
        fr.distal_node = b + slot + 1;
        fr.distal_to = b + slot + 2;
      }
      fr.hinge = slot != 0;
      fr.u = (J[fr.proximal_to] - J[fr.proximal_from]).normalized();
      Eigen::Vector3d desired_abduction = Eigen::Vector3d::Zero();
      if (finger == Finger::kThumb && slot == 0) {
        fr.a = orthogonal_unit(palmar_, fr.u);
        if (fr.a.cross(fr.u).dot(radial_) > 0) fr.a = -fr.a;  // flexion goes ulnar
        desired_abduction = palmar_;
      } else if (finger == Finger::kThumb) {
        // Anatomical, whatever the bind thumb's own bend (the WebXR hand's bends backwards):
        // flexion turns the distal bones toward the palm and across it, toward the small
        // finger's base. The MCP and IP share one plane (a thumb's two hinges are near parallel),
        // spanned by the metacarpal and the direction from the MCP to the small finger's MCP.
        const Eigen::Vector3d metacarpal = (J[b + 1] - J[b]).normalized();
        const Eigen::Vector3d across = orthogonal_unit(J[small_mcp] - J[b + 1], metacarpal);
        fr.a = orthogonal_unit(metacarpal.cross(across), fr.u);
      } else {
        fr.a = fr.u.cross(palmar_).normalized();
        desired_abduction = (finger == Finger::kIndex || finger == Finger::kMiddle) ? radial_
                                                                                    : -radial_;
      }
      fr.p = fr.a.cross(fr.u);
      fr.abduction_sign = (-fr.a).dot(desired_abduction) >= 0 ? 1.0 : -1.0;
    }
  }
}

Eigen::Vector2d HandRig::decompose(const Eigen::Vector3d& d, const Eigen::Vector3d& u,
                                   const Eigen::Vector3d& a, const Eigen::Vector3d& p) {
  const double abd = std::asin(std::clamp(-d.dot(a), -1.0, 1.0));
  const double flex = std::atan2(d.dot(p), d.dot(u));
  return {flex, abd};
}

JointAngles HandRig::bind_angles() const {
  JointAngles out;
  const auto& J = bind_.bind_joints;
  for (int f = 0; f < kFingerCount; ++f) {
    for (int slot = 0; slot < kJointsPerFinger; ++slot) {
      const JointFrame& fr = frames_[f][slot];
      const Eigen::Vector3d d = (J[fr.distal_to] - J[fr.pivot]).normalized();
      const Eigen::Vector2d fa = decompose(d, fr.u, fr.a, fr.p);
      out.flexion[f][slot] = deg(fa[0]);
      if (!fr.hinge) out.abduction[f] = deg(fa[1]) * fr.abduction_sign;
    }
  }
  return out;
}

PosedHand HandRig::pose(const JointAngles& angles) const {
  PosedHand out;
  out.posed_from_bind.fill(Eigen::Isometry3d::Identity());
  const auto& J = bind_.bind_joints;
  for (int f = 0; f < kFingerCount; ++f) {
    for (int slot = 0; slot < kJointsPerFinger; ++slot) {
      const JointFrame& fr = frames_[f][slot];
      const Eigen::Vector3d d = (J[fr.distal_to] - J[fr.pivot]).normalized();
      const Eigen::Vector2d bind = decompose(d, fr.u, fr.a, fr.p);
      const double flex = rad(angles.flexion[f][slot]);
      const double abd = fr.hinge ? 0.0 : rad(angles.abduction[f]) * fr.abduction_sign;
      // M(flex, abd) = Rot(a, flex) Rot(p, abd) maps u onto the distal axis; the bind's own
      // M is undone first, so the distal bone lands exactly on the requested angles.
      auto m = [&](double fl, double ab) {
        return (Eigen::AngleAxisd(fl, fr.a) * Eigen::AngleAxisd(ab, fr.p)).toRotationMatrix();
      };
      const Eigen::Matrix3d delta = m(flex, abd) * m(bind[0], bind[1]).transpose();
      out.posed_from_bind[fr.distal_node] =
          out.posed_from_bind[fr.proximal_node] * rotation_about(J[fr.pivot], delta);
    }
    const int tip = finger_first_joint(static_cast<Finger>(f)) +
                    finger_joint_count(static_cast<Finger>(f)) - 1;
    out.posed_from_bind[tip] = out.posed_from_bind[tip - 1];
  }
  for (int j = 0; j < kRigJointCount; ++j) out.joints[j] = out.posed_from_bind[j] * J[j];
  // The node that carries joint j is j itself, except that a pivot sits on its proximal bone
  // too; both give the same point because the rotation is about it.
  out.vertices.resize(bind_.vertices.size());
  for (std::size_t v = 0; v < bind_.vertices.size(); ++v) {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) {
      const float w = bind_.skin_weights[v][k];
      if (w > 0) x += w * (out.posed_from_bind[bind_.skin_joints[v][k]] * bind_.vertices[v]);
    }
    out.vertices[v] = x;
  }
  return out;
}

JointAngles HandRig::measure(const PosedHand& posed) const {
  JointAngles out;
  const auto& P = posed.joints;
  for (int f = 0; f < kFingerCount; ++f) {
    for (int slot = 0; slot < kJointsPerFinger; ++slot) {
      const JointFrame& fr = frames_[f][slot];
      const Eigen::Vector3d u = (P[fr.proximal_to] - P[fr.proximal_from]).normalized();
      const Eigen::Vector3d d = (P[fr.distal_to] - P[fr.pivot]).normalized();
      const Eigen::Vector3d a =
          orthogonal_unit(posed.posed_from_bind[fr.proximal_node].linear() * fr.a, u);
      const Eigen::Vector2d fa = decompose(d, u, a, a.cross(u));
      out.flexion[f][slot] = deg(fa[0]);
      if (!fr.hinge) out.abduction[f] = deg(fa[1]) * fr.abduction_sign;
    }
  }
  return out;
}

}  // namespace hs

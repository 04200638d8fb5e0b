#include "handsplatter/synth/hand_asset.h"

#include <tiny_gltf.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <map>
#include <string>

#include "handsplatter/core/assets.h"
#include "handsplatter/core/error.h"

namespace hs {
namespace {

constexpr std::array<std::string_view, kRigJointCount> kJointNames = {
    "wrist",
    "thumb-metacarpal", "thumb-phalanx-proximal", "thumb-phalanx-distal", "thumb-tip",
    "index-finger-metacarpal", "index-finger-phalanx-proximal",
    "index-finger-phalanx-intermediate", "index-finger-phalanx-distal", "index-finger-tip",
    "middle-finger-metacarpal", "middle-finger-phalanx-proximal",
    "middle-finger-phalanx-intermediate", "middle-finger-phalanx-distal", "middle-finger-tip",
    "ring-finger-metacarpal", "ring-finger-phalanx-proximal",
    "ring-finger-phalanx-intermediate", "ring-finger-phalanx-distal", "ring-finger-tip",
    "pinky-finger-metacarpal", "pinky-finger-phalanx-proximal",
    "pinky-finger-phalanx-intermediate", "pinky-finger-phalanx-distal", "pinky-finger-tip"};

constexpr double kMillimetresPerMetre = 1000.0;

// Reads accessor `index` as `components` values per element (float, or unsigned integers of the
// types glTF allows for indices and joints), checking every size against the buffer.
std::vector<double> read_accessor(const tinygltf::Model& model, int index, int components,
                                  const std::string& where) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size())) {
    throw Error("accessor " + std::to_string(index) + " does not exist", where);
  }
  const tinygltf::Accessor& accessor = model.accessors[index];
  const std::string at = where + " accessor " + std::to_string(index);
  if (tinygltf::GetNumComponentsInType(accessor.type) != components) {
    throw Error("expected " + std::to_string(components) + " components per element", at);
  }
  if (accessor.sparse.isSparse) throw Error("sparse accessors are not supported", at);
  if (accessor.bufferView < 0 || accessor.bufferView >= static_cast<int>(model.bufferViews.size())) {
    throw Error("buffer view out of range", at);
  }
  const tinygltf::BufferView& view = model.bufferViews[accessor.bufferView];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size())) {
    throw Error("buffer out of range", at);
  }
  const std::vector<unsigned char>& data = model.buffers[view.buffer].data;
  const int component_size = tinygltf::GetComponentSizeInBytes(accessor.componentType);
  if (component_size <= 0) throw Error("unknown component type", at);
  const std::size_t element_size = static_cast<std::size_t>(component_size) * components;
  const std::size_t stride = view.byteStride ? view.byteStride : element_size;
  const std::size_t begin = view.byteOffset + accessor.byteOffset;
  if (accessor.count > 0 &&
      (begin + (accessor.count - 1) * stride + element_size > data.size() ||
       begin + (accessor.count - 1) * stride + element_size > view.byteOffset + view.byteLength)) {
    throw Error("accessor runs past its buffer", at);
  }
  std::vector<double> out(accessor.count * components);
  for (std::size_t i = 0; i < accessor.count; ++i) {
    const unsigned char* element = data.data() + begin + i * stride;
    for (int c = 0; c < components; ++c) {
      const unsigned char* p = element + c * component_size;
      double value = 0;
      switch (accessor.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); value = f; break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: value = *p; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          std::uint16_t u; std::memcpy(&u, p, 2); value = u; break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
          std::uint32_t u; std::memcpy(&u, p, 4); value = u; break; }
        default: throw Error("unsupported component type", at);
      }
      if (!std::isfinite(value)) throw Error("non-finite value in element " + std::to_string(i), at);
      out[i * components + c] = value;
    }
  }
  return out;
}

}  // namespace

std::string_view rig_joint_name(int joint) { return kJointNames.at(joint); }

int finger_first_joint(Finger finger) {
  return finger == Finger::kThumb ? 1 : 5 * static_cast<int>(finger);
}

int finger_joint_count(Finger finger) { return finger == Finger::kThumb ? 4 : 5; }

HandAsset load_hand_asset(const std::filesystem::path& glb, Handedness hand) {
  const std::string where = glb.string();
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  if (!loader.LoadBinaryFromFile(&model, &err, &warn, glb.string())) {
    throw Error("cannot read glTF binary (" + err + ")", where);
  }
  if (model.skins.size() != 1 || model.meshes.size() != 1 ||
      model.meshes[0].primitives.size() != 1) {
    throw Error("expected one skin and one mesh with one primitive", where);
  }
  const tinygltf::Skin& skin = model.skins[0];
  const tinygltf::Primitive& primitive = model.meshes[0].primitives[0];
  if (primitive.mode != TINYGLTF_MODE_TRIANGLES && primitive.mode != -1) {
    throw Error("mesh primitive is not a triangle list", where);
  }

  // Skin slot -> rig joint, by node name.
  std::vector<int> rig_of_slot(skin.joints.size(), -1);
  std::array<int, kRigJointCount> slot_of_rig;
  slot_of_rig.fill(-1);
  for (std::size_t slot = 0; slot < skin.joints.size(); ++slot) {
    const int node = skin.joints[slot];
    if (node < 0 || node >= static_cast<int>(model.nodes.size())) {
      throw Error("skin joint " + std::to_string(slot) + " names a missing node", where);
    }
    for (int j = 0; j < kRigJointCount; ++j) {
      if (model.nodes[node].name == kJointNames[j]) {
        rig_of_slot[slot] = j;
        slot_of_rig[j] = static_cast<int>(slot);
      }
    }
  }
  for (int j = 0; j < kRigJointCount; ++j) {
    if (slot_of_rig[j] < 0) {
      throw Error("skin lacks joint '" + std::string(kJointNames[j]) + "'", where);
    }
  }

  HandAsset out;
  out.hand = hand;
  // The bind pose of joint j is the inverse of its inverse bind matrix (glTF 2.0 section 3.7.3).
  const std::vector<double> ibm = read_accessor(model, skin.inverseBindMatrices, 16, where);
  if (ibm.size() != skin.joints.size() * 16) throw Error("inverse bind matrix count", where);
  for (int j = 0; j < kRigJointCount; ++j) {
    Eigen::Matrix4d m = Eigen::Map<const Eigen::Matrix4d>(ibm.data() + 16 * slot_of_rig[j]);
    const Eigen::Matrix4d bind = m.inverse();
    if (!bind.allFinite()) throw Error("singular inverse bind matrix", where + " joint " + std::string(kJointNames[j]));
    out.bind_joints[j] = bind.block<3, 1>(0, 3) * kMillimetresPerMetre;
  }

  auto attribute = [&](const char* name) {
    auto it = primitive.attributes.find(name);
    if (it == primitive.attributes.end()) throw Error(std::string("mesh lacks ") + name, where);
    return it->second;
  };
  const std::vector<double> positions = read_accessor(model, attribute("POSITION"), 3, where);
  const std::vector<double> joints = read_accessor(model, attribute("JOINTS_0"), 4, where);
  const std::vector<double> weights = read_accessor(model, attribute("WEIGHTS_0"), 4, where);
  const std::vector<double> indices = read_accessor(model, primitive.indices, 1, where);
  const std::size_t raw_count = positions.size() / 3;
  if (joints.size() != raw_count * 4 || weights.size() != raw_count * 4) {
    throw Error("skin attributes and positions differ in count", where);
  }
  if (indices.size() % 3 != 0) throw Error("index count is not a multiple of 3", where);

  // Weld vertices that share a position (the file splits them along texture seams), so that the
  // surface is one connected mesh for subdivision and normals.
  std::map<std::array<double, 3>, std::uint32_t> welded;
  std::vector<std::uint32_t> new_index(raw_count);
  for (std::size_t v = 0; v < raw_count; ++v) {
    const std::array<double, 3> key = {positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]};
    auto [it, inserted] = welded.emplace(key, static_cast<std::uint32_t>(out.vertices.size()));
    new_index[v] = it->second;
    if (!inserted) continue;
    out.vertices.emplace_back(key[0] * kMillimetresPerMetre, key[1] * kMillimetresPerMetre,
                              key[2] * kMillimetresPerMetre);
    std::array<std::uint8_t, 4> js{};
    std::array<float, 4> ws{};
    double sum = 0;
    for (int k = 0; k < 4; ++k) {
      const double w = weights[4 * v + k];
      const double slot = joints[4 * v + k];
      if (w < 0 || w > 1.0001) throw Error("skin weight outside [0, 1] at vertex " + std::to_string(v), where);
      if (w > 0 && slot >= static_cast<double>(skin.joints.size())) {
        throw Error("skin joint index out of range at vertex " + std::to_string(v), where);
      }
      js[k] = w > 0 ? static_cast<std::uint8_t>(rig_of_slot[static_cast<std::size_t>(slot)]) : 0;
      ws[k] = static_cast<float>(w);
      sum += w;
    }
    if (sum < 0.5) throw Error("skin weights do not sum to 1 at vertex " + std::to_string(v), where);
    for (float& w : ws) w = static_cast<float>(w / sum);
    out.skin_joints.push_back(js);
    out.skin_weights.push_back(ws);
  }
  for (std::size_t f = 0; f + 2 < indices.size(); f += 3) {
    std::array<std::uint32_t, 3> face;
    for (int k = 0; k < 3; ++k) {
      const double i = indices[f + k];
      if (i >= static_cast<double>(raw_count)) throw Error("face index out of range", where);
      face[k] = new_index[static_cast<std::size_t>(i)];
    }
    if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2]) continue;  // seam sliver
    out.faces.push_back(face);
  }
  return out;
}

std::string_view hand_mesh_name(HandMesh mesh) {
  return mesh == HandMesh::kWebXR ? "webxr" : "makehuman";
}

std::optional<HandMesh> hand_mesh_from_name(std::string_view name) {
  if (name == "webxr") return HandMesh::kWebXR;
  if (name == "makehuman") return HandMesh::kMakeHuman;
  return std::nullopt;
}

HandAsset load_hand_asset(Handedness hand, HandMesh mesh) {
  const std::string prefix = mesh == HandMesh::kWebXR ? "" : "makehuman_";
  return load_hand_asset(asset_path(prefix + (hand == Handedness::kLeft ? "left.glb" : "right.glb")), hand);
}

}  // namespace hs

#include "src/motion/Gltf.h"

#include <cmath>
#include <algorithm>
#include <tuple>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <tiny_gltf.h>

namespace clamber {
namespace {

using glm::dquat;
using glm::dvec3;

constexpr double kMarkerSize = 0.04;   // grasp marker half-diagonal [m]
constexpr double kGoalSize = 0.10;     // goal marker half-diagonal [m]
constexpr double kMinLinkRadius = 0.01;
constexpr int kCapsuleSegments = 12, kCapsuleRings = 4;

struct MeshData {
  std::vector<float> positions, normals;   // xyz per vertex
  std::vector<std::uint32_t> indices;      // empty: not indexed
  std::vector<std::uint16_t> joints;       // 4 per vertex when skinned
  std::vector<float> weights;              // 4 per vertex when skinned
  void addVertex(const dvec3& p, const dvec3& n) {
    positions.insert(positions.end(), {float(p.x), float(p.y), float(p.z)});
    normals.insert(normals.end(), {float(n.x), float(n.y), float(n.z)});
  }
  std::size_t vertexCount() const { return positions.size() / 3; }
};

// Appends typed data to the single binary buffer and describes it with views and accessors.
class GlbBuilder {
 public:
  explicit GlbBuilder(tinygltf::Model& model) : model_(model) { model_.buffers.emplace_back(); }

  // target: TINYGLTF_TARGET_* for vertex and index data, 0 for animation and skin data.
  template <typename T>
  int accessor(const std::vector<T>& values, int componentType, int type, int componentsPerElement, int target,
               bool withBounds) {
    std::vector<unsigned char>& data = model_.buffers[0].data;
    while (data.size() % 4 != 0) data.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = values.size() * sizeof(T);
    view.target = target;
    const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
    data.insert(data.end(), bytes, bytes + view.byteLength);
    model_.bufferViews.push_back(view);

    tinygltf::Accessor accessor;
    accessor.bufferView = int(model_.bufferViews.size()) - 1;
    accessor.componentType = componentType;
    accessor.type = type;
    accessor.count = values.size() / std::size_t(componentsPerElement);
    if (withBounds) {
      accessor.minValues.assign(std::size_t(componentsPerElement), std::numeric_limits<double>::infinity());
      accessor.maxValues.assign(std::size_t(componentsPerElement), -std::numeric_limits<double>::infinity());
      for (std::size_t i = 0; i < values.size(); ++i) {
        const std::size_t c = i % std::size_t(componentsPerElement);
        accessor.minValues[c] = std::min(accessor.minValues[c], double(values[i]));
        accessor.maxValues[c] = std::max(accessor.maxValues[c], double(values[i]));
      }
    }
    model_.accessors.push_back(accessor);
    return int(model_.accessors.size()) - 1;
  }

  int floats(const std::vector<float>& values, int type, int components, int target = 0, bool bounds = false) {
    return accessor(values, TINYGLTF_COMPONENT_TYPE_FLOAT, type, components, target, bounds);
  }

  int material(const std::string& name, const glm::dvec3& rgb, double roughness = 0.8) {
    tinygltf::Material material;
    material.name = name;
    material.pbrMetallicRoughness.baseColorFactor = {rgb.r, rgb.g, rgb.b, 1.0};
    material.pbrMetallicRoughness.metallicFactor = 0.0;
    material.pbrMetallicRoughness.roughnessFactor = roughness;
    material.doubleSided = true;
    model_.materials.push_back(material);
    return int(model_.materials.size()) - 1;
  }

  int mesh(const std::string& name, const MeshData& data, int material, int mode = TINYGLTF_MODE_TRIANGLES) {
    tinygltf::Primitive primitive;
    primitive.mode = mode;
    primitive.material = material;
    primitive.attributes["POSITION"] = floats(data.positions, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
    if (!data.normals.empty())
      primitive.attributes["NORMAL"] = floats(data.normals, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER);
    if (!data.joints.empty()) {
      primitive.attributes["JOINTS_0"] = accessor(data.joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4,
                                                  4, TINYGLTF_TARGET_ARRAY_BUFFER, false);
      primitive.attributes["WEIGHTS_0"] = floats(data.weights, TINYGLTF_TYPE_VEC4, 4, TINYGLTF_TARGET_ARRAY_BUFFER);
    }
    if (!data.indices.empty())
      primitive.indices = accessor(data.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, 1,
                                   TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false);
    tinygltf::Mesh mesh;
    mesh.name = name;
    mesh.primitives.push_back(primitive);
    model_.meshes.push_back(mesh);
    return int(model_.meshes.size()) - 1;
  }

  int node(const std::string& name, int mesh = -1) {
    tinygltf::Node node;
    node.name = name;
    node.mesh = mesh;
    model_.nodes.push_back(node);
    return int(model_.nodes.size()) - 1;
  }

 private:
  tinygltf::Model& model_;
};

dvec3 unitOr(const dvec3& v, const dvec3& fallback) {
  const double length = glm::length(v);
  return length > 1e-12 ? v / length : fallback;
}

// The smallest rotation turning unit vector `from` into unit vector `to` (any half turn
// about a perpendicular axis when they are opposite).
dquat rotationBetween(const dvec3& from, const dvec3& to) {
  const double cosine = glm::dot(from, to);
  if (cosine < -1.0 + 1e-12) {
    const dvec3 axis = glm::normalize(glm::cross(from, std::abs(from.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0)));
    return glm::angleAxis(std::acos(-1.0), axis);
  }
  const dvec3 axis = glm::cross(from, to);
  return glm::normalize(dquat(1.0 + cosine, axis.x, axis.y, axis.z));
}

// Two unit vectors completing `axis` to a right-handed orthonormal basis.
void perpendiculars(const dvec3& axis, dvec3& e1, dvec3& e2) {
  e1 = glm::normalize(glm::cross(axis, std::abs(axis.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0)));
  e2 = glm::cross(axis, e1);
}

// A capsule of `radius` around segment a-b: two hemispheres and a cylinder, smooth normals.
MeshData capsule(const dvec3& a, const dvec3& b, double radius) {
  const dvec3 axis = unitOr(b - a, dvec3(0, 1, 0));
  dvec3 e1, e2;
  perpendiculars(axis, e1, e2);
  MeshData mesh;
  const double pi = std::acos(-1.0);
  mesh.addVertex(a - radius * axis, -axis);  // bottom pole
  // Rings from the bottom hemisphere's first latitude up to the top hemisphere's last.
  for (int ring = 0; ring < 2 * kCapsuleRings; ++ring) {
    const bool top = ring >= kCapsuleRings;
    const double latitude = top ? (ring - kCapsuleRings) * (pi / 2) / kCapsuleRings
                                : -pi / 2 + (ring + 1) * (pi / 2) / kCapsuleRings;
    for (int s = 0; s < kCapsuleSegments; ++s) {
      const double angle = 2 * pi * s / kCapsuleSegments;
      const dvec3 n = std::cos(latitude) * (std::cos(angle) * e1 + std::sin(angle) * e2) + std::sin(latitude) * axis;
      mesh.addVertex((top ? b : a) + radius * n, n);
    }
  }
  mesh.addVertex(b + radius * axis, axis);  // top pole
  const auto ringVertex = [](int ring, int s) { return std::uint32_t(1 + ring * kCapsuleSegments + s % kCapsuleSegments); };
  const std::uint32_t topPole = std::uint32_t(mesh.vertexCount() - 1);
  for (int s = 0; s < kCapsuleSegments; ++s) {
    mesh.indices.insert(mesh.indices.end(), {0u, ringVertex(0, s + 1), ringVertex(0, s)});
    for (int ring = 0; ring + 1 < 2 * kCapsuleRings; ++ring)
      mesh.indices.insert(mesh.indices.end(), {ringVertex(ring, s), ringVertex(ring, s + 1), ringVertex(ring + 1, s + 1),
                                               ringVertex(ring, s), ringVertex(ring + 1, s + 1), ringVertex(ring + 1, s)});
    mesh.indices.insert(mesh.indices.end(),
                        {ringVertex(2 * kCapsuleRings - 1, s), ringVertex(2 * kCapsuleRings - 1, s + 1), topPole});
  }
  return mesh;
}

// Appends an octahedron centred at `centre` (flat normals) to `mesh`.
void addOctahedron(MeshData& mesh, const dvec3& centre, double size) {
  const dvec3 axes[3] = {{size, 0, 0}, {0, size, 0}, {0, 0, size}};
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) {
        dvec3 corners[3] = {double(sx) * axes[0], double(sy) * axes[1], double(sz) * axes[2]};
        if (sx * sy * sz < 0) std::swap(corners[1], corners[2]);  // keep faces outward
        const dvec3 normal = glm::normalize(dvec3(sx, sy, sz));
        for (const dvec3& corner : corners) mesh.addVertex(centre + corner, normal);
      }
}

// The environment, one vertex per triangle corner so that every face shades flat.
MeshData flatMesh(const TriangleMesh& source) {
  MeshData mesh;
  mesh.positions.reserve(source.triangles.size() * 9);
  mesh.normals.reserve(source.triangles.size() * 9);
  for (const glm::uvec3& triangle : source.triangles) {
    const dvec3 a(source.vertices[triangle.x]), b(source.vertices[triangle.y]), c(source.vertices[triangle.z]);
    const dvec3 normal = unitOr(glm::cross(b - a, c - a), dvec3(0, 1, 0));  // degenerate faces: any unit normal
    for (const dvec3& p : {a, b, c}) mesh.addVertex(p, normal);
  }
  return mesh;
}

tinygltf::Value stringArray(const std::vector<std::string>& values) {
  tinygltf::Value::Array array;
  array.reserve(values.size());
  for (const std::string& value : values) array.emplace_back(value);
  return tinygltf::Value(std::move(array));
}

// Each joint's world rotation per frame: identity at frame 0 (the bind pose), then carried
// from frame to frame by the smallest rotation that turns the joint's incoming link into its
// new direction (no flips when a link points backwards). Roots keep the identity.
std::vector<std::vector<dquat>> jointWorldRotations(const Motion& motion) {
  const std::size_t jointCount = motion.skeleton.joints.size();
  std::vector<std::vector<dquat>> rotations(motion.frames.size(), std::vector<dquat>(jointCount, dquat(1, 0, 0, 0)));
  std::vector<dvec3> previous(jointCount, dvec3(0, 1, 0));
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    const std::vector<dvec3>& p = motion.frames[f].jointsWorld;
    for (std::size_t j = 0; j < jointCount; ++j) {
      const int parent = motion.skeleton.joints[j].parent;
      if (parent < 0) continue;
      const dvec3 direction = unitOr(p[j] - p[std::size_t(parent)], f == 0 ? dvec3(0, 1, 0) : previous[j]);
      if (f > 0) rotations[f][j] = glm::normalize(rotationBetween(previous[j], direction) * rotations[f - 1][j]);
      previous[j] = direction;
    }
  }
  return rotations;
}

void checkMotion(const Motion& motion) {
  if (motion.frames.empty()) throw std::invalid_argument("motion.glb: the motion has no frames");
  if (!(motion.fps > 0.0)) throw std::invalid_argument("motion.glb: fps must be positive");
  const std::size_t jointCount = motion.skeleton.joints.size();
  if (jointCount == 0) throw std::invalid_argument("motion.glb: the skeleton has no joints");
  for (std::size_t j = 0; j < jointCount; ++j) {
    const int parent = motion.skeleton.joints[j].parent;
    if (parent >= int(j)) throw std::invalid_argument("motion.glb: joint " + std::to_string(j) + " comes before its parent");
  }
  for (const MotionFrame& frame : motion.frames)
    if (frame.jointsWorld.size() != jointCount)
      throw std::invalid_argument("motion.glb: a frame does not hold every joint's position");
}

// Joint nodes in a hierarchy that mirrors the skeleton, the skin, and the animation.
void addSkeletonAndAnimation(GlbBuilder& builder, tinygltf::Model& model, const Motion& motion, Space space,
                             std::vector<int>& jointNodes) {
  const Skeleton& skeleton = motion.skeleton;
  const std::size_t jointCount = skeleton.joints.size();
  const std::vector<dvec3>& bind = motion.frames[0].jointsWorld;
  for (std::size_t j = 0; j < jointCount; ++j) {
    const int node = builder.node(skeleton.joints[j].name);
    const int parent = skeleton.joints[j].parent;
    const dvec3 offset = parent < 0 ? bind[j] : bind[j] - bind[std::size_t(parent)];
    model.nodes[std::size_t(node)].translation = {offset.x, offset.y, offset.z};
    if (parent >= 0) model.nodes[std::size_t(jointNodes[std::size_t(parent)])].children.push_back(node);
    jointNodes.push_back(node);
  }

  // The bind pose has identity rotations, so each inverse bind matrix is a translation.
  std::vector<float> inverseBind;
  for (std::size_t j = 0; j < jointCount; ++j)
    inverseBind.insert(inverseBind.end(), {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, float(-bind[j].x), float(-bind[j].y),
                                           float(-bind[j].z), 1});
  tinygltf::Skin skin;
  skin.name = "skeleton";
  skin.joints = jointNodes;
  skin.skeleton = jointNodes[0];
  skin.inverseBindMatrices = builder.floats(inverseBind, TINYGLTF_TYPE_MAT4, 16);
  model.skins.push_back(skin);

  const std::size_t frameCount = motion.frames.size();
  std::vector<float> times(frameCount);
  for (std::size_t f = 0; f < frameCount; ++f) times[f] = float(double(f) / motion.fps);
  const int input = builder.floats(times, TINYGLTF_TYPE_SCALAR, 1, 0, true);

  const std::vector<std::vector<dquat>> world = jointWorldRotations(motion);
  tinygltf::Animation animation;
  animation.name = "motion";
  for (std::size_t j = 0; j < jointCount; ++j) {
    const int parent = skeleton.joints[j].parent;
    std::vector<float> translations, rotations;
    translations.reserve(frameCount * 3);
    rotations.reserve(frameCount * 4);
    for (std::size_t f = 0; f < frameCount; ++f) {
      const std::vector<dvec3>& p = motion.frames[f].jointsWorld;
      dvec3 local = p[j];
      dquat rotation = world[f][j];
      if (parent >= 0) {
        const dquat parentInverse = glm::inverse(world[f][std::size_t(parent)]);
        local = parentInverse * (p[j] - p[std::size_t(parent)]);
        rotation = glm::normalize(parentInverse * rotation);
      }
      translations.insert(translations.end(), {float(local.x), float(local.y), float(local.z)});
      rotations.insert(rotations.end(), {float(rotation.x), float(rotation.y), float(rotation.z), float(rotation.w)});
    }
    for (const auto& [path, values, type, components] :
         {std::tuple<const char*, const std::vector<float>*, int, int>{"translation", &translations, TINYGLTF_TYPE_VEC3, 3},
          std::tuple<const char*, const std::vector<float>*, int, int>{"rotation", &rotations, TINYGLTF_TYPE_VEC4, 4}}) {
      tinygltf::AnimationSampler sampler;
      sampler.input = input;
      sampler.output = builder.floats(*values, type, components);
      sampler.interpolation = "LINEAR";
      animation.samplers.push_back(sampler);
      tinygltf::AnimationChannel channel;
      channel.sampler = int(animation.samplers.size()) - 1;
      channel.target_node = jointNodes[j];
      channel.target_path = path;
      animation.channels.push_back(channel);
    }
  }
  std::vector<std::string> modes;
  modes.reserve(frameCount);
  for (const MotionFrame& frame : motion.frames) modes.emplace_back(modeName(frame.mode));
  tinygltf::Value::Object extras;
  extras["fps"] = tinygltf::Value(motion.fps);
  extras["frame_count"] = tinygltf::Value(int(frameCount));
  extras["modes"] = stringArray(modes);
  extras["space"] = tinygltf::Value(std::string(space == Space::Spatial ? "3d" : "2d"));
  animation.extras = tinygltf::Value(std::move(extras));
  model.animations.push_back(animation);
}

// One capsule per link in the bind pose, rigidly skinned to the joint the link ends at (its
// rotation follows that link), or blended between both ends for a link outside the tree.
std::vector<int> addBody(GlbBuilder& builder, const Motion& motion) {
  const Skeleton& skeleton = motion.skeleton;
  const std::vector<dvec3>& bind = motion.frames[0].jointsWorld;
  const int material = builder.material("body", {1.0, 0.55, 0.0}, 0.6);
  std::vector<int> nodes;
  for (const SkeletonLink& link : skeleton.links) {
    const dvec3 a = bind[std::size_t(link.from)], b = bind[std::size_t(link.to)];
    MeshData mesh = capsule(a, b, std::max(link.radius, kMinLinkRadius));
    const bool inTree = skeleton.joints[std::size_t(link.to)].parent == link.from;
    const dvec3 axis = b - a;
    const double lengthSquared = std::max(glm::dot(axis, axis), 1e-12);
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
      if (inTree) {
        mesh.joints.insert(mesh.joints.end(), {std::uint16_t(link.to), 0, 0, 0});
        mesh.weights.insert(mesh.weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
        continue;
      }
      const dvec3 p(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]);
      const float t = float(std::clamp(glm::dot(p - a, axis) / lengthSquared, 0.0, 1.0));
      mesh.joints.insert(mesh.joints.end(), {std::uint16_t(link.from), std::uint16_t(link.to), 0, 0});
      mesh.weights.insert(mesh.weights.end(), {1.0f - t, t, 0.0f, 0.0f});
    }
    const int node = builder.node("body_" + link.name, builder.mesh("body_" + link.name, mesh, material));
    nodes.push_back(node);
  }
  return nodes;
}

// "grasps" with one child node per grasp type that occurs.
int addGrasps(GlbBuilder& builder, tinygltf::Model& model, const std::vector<GraspPoint>& grasps) {
  const int group = builder.node("grasps");
  const struct {
    GraspType type;
    dvec3 colour;
  } kinds[] = {{GraspType::Load, {0.1, 0.75, 0.2}}, {GraspType::Pendent, {0.15, 0.35, 0.95}},
               {GraspType::Hybrid, {0.65, 0.2, 0.8}}};
  for (const auto& kind : kinds) {
    MeshData mesh;
    for (const GraspPoint& grasp : grasps)
      if (grasp.type == kind.type) addOctahedron(mesh, grasp.p, kMarkerSize);
    if (mesh.positions.empty()) continue;
    const std::string name = std::string("grasps_") + graspTypeName(kind.type);
    const int node = builder.node(name, builder.mesh(name, mesh, builder.material(name, kind.colour)));
    model.nodes[std::size_t(group)].children.push_back(node);
  }
  return group;
}

}  // namespace

GltfOptions gltfOptions(const Scene& scene, const CharacterModel& character, const Motion& motion) {
  GltfOptions options;
  options.goal = scene.goalRoot;
  options.space = scene.space;
  for (const MotionFrame& frame : motion.frames) {
    Pose pose;
    pose.size = int(std::min(frame.jointsWorld.size(), pose.joints.size()));
    std::copy_n(frame.jointsWorld.begin(), pose.size, pose.joints.begin());
    options.centreOfMassPath.push_back(character.centreOfMass(pose));
  }
  return options;
}

std::string motionToGlb(const Motion& motion, const TriangleMesh& environment, const GltfOptions& options) {
  checkMotion(motion);
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "clamber";
  GlbBuilder builder(model);
  tinygltf::Scene scene;
  scene.name = "clamber motion";

  if (!environment.triangles.empty()) {
    const int material = builder.material("environment", {0.62, 0.62, 0.66});
    scene.nodes.push_back(builder.node("environment", builder.mesh("environment", flatMesh(environment), material)));
  }
  std::vector<int> jointNodes;
  addSkeletonAndAnimation(builder, model, motion, options.space, jointNodes);
  for (std::size_t j = 0; j < jointNodes.size(); ++j)
    if (motion.skeleton.joints[j].parent < 0) scene.nodes.push_back(jointNodes[j]);
  // Skinned mesh nodes sit at the scene root: glTF ignores their own transform.
  for (const int node : addBody(builder, motion)) {
    model.nodes[std::size_t(node)].skin = 0;
    scene.nodes.push_back(node);
  }
  scene.nodes.push_back(addGrasps(builder, model, motion.grasps));
  if (options.goal) {
    MeshData mesh;
    addOctahedron(mesh, *options.goal, kGoalSize);
    scene.nodes.push_back(builder.node("goal", builder.mesh("goal", mesh, builder.material("goal", {0.9, 0.1, 0.1}))));
  }
  if (options.centreOfMassPath.size() >= 2) {
    MeshData path;
    for (const dvec3& p : options.centreOfMassPath) path.positions.insert(path.positions.end(), {float(p.x), float(p.y), float(p.z)});
    const int material = builder.material("centre_of_mass", {0.1, 0.8, 0.9});
    scene.nodes.push_back(builder.node("centre_of_mass_path",
                                       builder.mesh("centre_of_mass_path", path, material, TINYGLTF_MODE_LINE_STRIP)));
  }
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  model.buffers[0].name = "data";

  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, false, true))
    throw std::runtime_error("motion.glb: tinygltf could not serialise the model");
  return out.str();
}

}  // namespace clamber

// motion.json and report.json (CONTRACT.md). Points are written in the scene's frame and
// read back into the internal one; reading is strict and names the element that is wrong.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "geometry/Error.h"
#include "geometry/InputFile.h"
#include "geometry/Limits.h"
#include "src/character/Character.h"
#include "src/motion/Motion.h"

namespace clamber {

namespace {

// ordered_json: keys stay in the order written (and the effectors in file order).
using Json = nlohmann::ordered_json;

// x rounded to 1/stepsPerUnit; dividing by the (exact) integer gives the double nearest
// k/stepsPerUnit, which prints short ("0.123456789", not "0.12345678900000001").
double roundedTo(double x, double stepsPerUnit) {
  if (!std::isfinite(x)) return x;
  const double r = std::round(x * stepsPerUnit) / stepsPerUnit;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

// Rounded to 1e-9 (a nanometre, or a nanoradian for q) so the text stays short while link
// lengths survive a round trip far inside verify's 1e-4 m.
double rounded(double x) { return roundedTo(x, 1e9); }

Json vectorJson(const glm::dvec3& v) { return Json::array({rounded(v.x), rounded(v.y), rounded(v.z)}); }

// Appends x as Json::dump writes a double: nlohmann's own shortest round-trip digits (its
// serializer calls the same detail::to_chars), "null" when not finite.
void appendNumber(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += "null";
    return;
  }
  std::array<char, 64> buffer;  // the serializer's own number buffer size
  const char* end = nlohmann::detail::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  out.append(buffer.data(), std::size_t(end - buffer.data()));
}

// Reads typed values of one JSON document, naming the element in every error.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& element, const std::string& reason) const {
    throw InputError(file_, element + ": " + reason);
  }
  const Json& member(const Json& object, const std::string& key, const std::string& element) const {
    if (!object.is_object()) fail(element.empty() ? "(top level)" : element, "expected an object");
    auto it = object.find(key);
    if (it == object.end()) fail(element.empty() ? key : element + "." + key, "missing");
    return *it;
  }
  const Json& array(const Json& value, const std::string& element) const {
    if (!value.is_array()) fail(element, "expected an array");
    return value;
  }
  double number(const Json& value, const std::string& element) const {
    if (!value.is_number()) fail(element, "expected a number");
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(element, "expected a finite number");
    return x;
  }
  // An integer in [lower, upper]; 3.0 is accepted as 3, 3.5 is not.
  int integer(const Json& value, const std::string& element, long lower, long upper) const {
    if (!value.is_number()) fail(element, "expected an integer");
    const double x = value.get<double>();
    if (!std::isfinite(x) || x != std::floor(x)) fail(element, "expected an integer");
    if (x < double(lower) || x > double(upper)) {
      // %.17g, not a cast: a value beyond long long's range is undefined behaviour to cast (fuzz finding).
      char got[32];
      std::snprintf(got, sizeof got, "%.17g", x);
      fail(element, "expected an integer in [" + std::to_string(lower) + ", " + std::to_string(upper) + "], got " + got);
    }
    return static_cast<int>(x);
  }
  std::string text(const Json& value, const std::string& element) const {
    if (!value.is_string()) fail(element, "expected a string");
    return value.get<std::string>();
  }
  glm::dvec3 vector3(const Json& value, const std::string& element) const {
    if (!value.is_array() || value.size() != 3) fail(element, "expected 3 finite numbers [x, y, z]");
    glm::dvec3 v;
    for (int i = 0; i < 3; ++i) v[i] = bounded(value[std::size_t(i)], element + "[" + std::to_string(i) + "]");
    return v;
  }
  // A finite number within limits::kCoordinateMetres (a coordinate, or any other value that
  // reaches geometry: 1e19 made Embree assert).
  double bounded(const Json& value, const std::string& element) const {
    const double x = number(value, element);
    if (std::abs(x) > limits::kCoordinateMetres)
      fail(element, "beyond the coordinate limit of 1e6 (kCoordinateMetres), got " + value.dump());
    return x;
  }
  // An array of at most `limit` entries (`limitName` from geometry/Limits.h).
  const Json& boundedArray(const Json& value, const std::string& element, std::uint64_t limit,
                           const char* limitName) const {
    array(value, element);
    if (value.size() > limit)
      fail(element, std::to_string(value.size()) + " entries, over the limit of " + std::to_string(limit) + " (" +
                        limitName + ")");
    return value;
  }
  glm::dvec3 unitVector(const Json& value, const std::string& element) const {
    const glm::dvec3 v = vector3(value, element);
    const double length = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    if (!(length > 1e-12)) fail(element, "expected a non-zero direction");
    return v / length;
  }

 private:
  std::string file_;
};

std::string indexed(const std::string& element, std::size_t i) {
  return element + "[" + std::to_string(i) + "]";
}

Skeleton readSkeleton(const Reader& r, const Json& node, const WorldFrame& sceneFrame) {
  Skeleton skeleton;
  const Json& joints = r.boundedArray(r.member(node, "joints", "skeleton"), "skeleton.joints",
                                      limits::kSkeletonJoints, "kSkeletonJoints");
  if (joints.empty()) r.fail("skeleton.joints", "expected at least one joint");
  const long jointCount = long(joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const std::string element = indexed("skeleton.joints", i);
    SkeletonJoint joint;
    joint.name = r.text(r.member(joints[i], "name", element), element + ".name");
    joint.parent = r.integer(r.member(joints[i], "parent", element), element + ".parent", -1, jointCount - 1);
    if (i == 0 && joint.parent != -1) r.fail(element + ".parent", "joint 0 is the root: expected -1");
    if (i > 0 && (joint.parent == -1 || joint.parent == int(i)))
      r.fail(element + ".parent", "expected another joint's index (only joint 0 is the root)");
    skeleton.joints.push_back(joint);
  }

  const Json& links = r.boundedArray(r.member(node, "links", "skeleton"), "skeleton.links",
                                     limits::kSkeletonJoints, "kSkeletonJoints");
  for (std::size_t i = 0; i < links.size(); ++i) {
    const std::string element = indexed("skeleton.links", i);
    SkeletonLink link;
    link.name = r.text(r.member(links[i], "name", element), element + ".name");
    link.from = r.integer(r.member(links[i], "from", element), element + ".from", 0, jointCount - 1);
    link.to = r.integer(r.member(links[i], "to", element), element + ".to", 0, jointCount - 1);
    if (link.from == link.to) r.fail(element, "from and to are the same joint");
    link.length = r.bounded(r.member(links[i], "length", element), element + ".length");
    if (!(link.length > 0.0)) r.fail(element + ".length", "must be positive");
    link.radius = r.bounded(r.member(links[i], "radius", element), element + ".radius");
    if (link.radius < 0.0) r.fail(element + ".radius", "must not be negative");
    if (links[i].contains("rest_direction"))
      link.restDirection = sceneFrame.directionToInternal(
          r.unitVector(links[i]["rest_direction"], element + ".rest_direction"));
    skeleton.links.push_back(link);
  }

  const Json& effectors = r.member(node, "effectors", "skeleton");
  if (!effectors.is_object()) r.fail("skeleton.effectors", "expected an object {name: joint index}");
  for (auto it = effectors.begin(); it != effectors.end(); ++it) {
    const std::string element = "skeleton.effectors." + it.key();
    SkeletonEffector effector;
    effector.name = it.key();
    effector.joint = r.integer(it.value(), element, 0, jointCount - 1);
    effector.link = -1;
    for (std::size_t l = 0; l < skeleton.links.size(); ++l)
      if (skeleton.links[l].to == effector.joint) effector.link = int(l);
    if (effector.link < 0) r.fail(element, "no link ends at joint " + std::to_string(effector.joint));
    skeleton.effectors.push_back(effector);
  }

  if (node.contains("limits")) {
    const Json& limitNodes = r.boundedArray(node["limits"], "skeleton.limits", limits::kSkeletonJoints, "kSkeletonJoints");
    const long linkCount = long(skeleton.links.size());
    for (std::size_t i = 0; i < limitNodes.size(); ++i) {
      const std::string element = indexed("skeleton.limits", i);
      HingeLimit limit;
      limit.name = r.text(r.member(limitNodes[i], "name", element), element + ".name");
      limit.parentLink = r.integer(r.member(limitNodes[i], "parent_link", element), element + ".parent_link", 0, linkCount - 1);
      limit.childLink = r.integer(r.member(limitNodes[i], "child_link", element), element + ".child_link", 0, linkCount - 1);
      limit.axis = sceneFrame.directionToInternal(r.unitVector(r.member(limitNodes[i], "axis", element), element + ".axis"));
      if (limitNodes[i].contains("offset")) limit.offset = r.number(limitNodes[i]["offset"], element + ".offset");
      limit.min = r.number(r.member(limitNodes[i], "min", element), element + ".min");
      limit.max = r.number(r.member(limitNodes[i], "max", element), element + ".max");
      if (limit.min > limit.max) r.fail(element, "min is greater than max");
      skeleton.limits.push_back(limit);
    }
  }
  return skeleton;
}

}  // namespace

std::string motionToJson(const Motion& motion, const WorldFrame& sceneFrame) {
  Json root;
  root["format"] = "clamber.motion/1";
  root["fps"] = motion.fps;

  const Skeleton& skeleton = motion.skeleton;
  Json joints = Json::array();
  for (const SkeletonJoint& joint : skeleton.joints) joints.push_back({{"name", joint.name}, {"parent", joint.parent}});
  Json links = Json::array();
  for (const SkeletonLink& link : skeleton.links)
    links.push_back({{"name", link.name}, {"from", link.from}, {"to", link.to},
                     {"length", rounded(link.length)}, {"radius", rounded(link.radius)},
                     {"rest_direction", vectorJson(sceneFrame.directionToFile(link.restDirection))}});
  Json effectors = Json::object();
  for (const SkeletonEffector& effector : skeleton.effectors) effectors[effector.name] = effector.joint;
  Json limits = Json::array();
  for (const HingeLimit& limit : skeleton.limits)
    limits.push_back({{"name", limit.name}, {"parent_link", limit.parentLink}, {"child_link", limit.childLink},
                      {"axis", vectorJson(sceneFrame.directionToFile(limit.axis))}, {"offset", rounded(limit.offset)},
                      {"min", rounded(limit.min)}, {"max", rounded(limit.max)}});
  root["skeleton"] = {{"joints", joints}, {"links", links}, {"effectors", effectors}, {"limits", limits}};

  Json grasps = Json::array();
  for (std::size_t i = 0; i < motion.grasps.size(); ++i) {
    const GraspPoint& g = motion.grasps[i];
    grasps.push_back({{"id", i}, {"p", vectorJson(sceneFrame.toFile(g.p))},
                      {"n", vectorJson(sceneFrame.directionToFile(g.n))}, {"type", graspTypeName(g.type)}});
  }
  root["grasps"] = grasps;

  // The frames (nearly all of the file) are written straight to text, the bytes root.dump()
  // would give them as the last member: building them as a document first was two thirds
  // of writing course2d's motion.json (docs/planner.md, "course2d speed, session perf2d").
  std::string text = root.dump();
  text.pop_back();  // the closing brace; "frames" follows
  text += ",\"frames\":[";
  std::vector<std::string> effectorNames;
  for (const SkeletonEffector& effector : skeleton.effectors) effectorNames.push_back(Json(effector.name).dump());
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    const MotionFrame& frame = motion.frames[f];
    if (f > 0) text += ',';
    text += "{\"q\":[";
    for (std::size_t j = 0; j < frame.q.size(); ++j) {
      if (j > 0) text += ',';
      appendNumber(text, rounded(frame.q[j]));
    }
    text += "],\"mode\":" + Json(modeName(frame.mode)).dump() + ",\"joints_world\":[";
    for (std::size_t i = 0; i < frame.jointsWorld.size(); ++i) {
      const glm::dvec3 p = sceneFrame.toFile(frame.jointsWorld[i]);
      text += i > 0 ? ",[" : "[";
      appendNumber(text, rounded(p.x));
      text += ',';
      appendNumber(text, rounded(p.y));
      text += ',';
      appendNumber(text, rounded(p.z));
      text += ']';
    }
    text += "],\"contacts\":[";
    for (std::size_t c = 0; c < frame.contacts.size(); ++c) {
      const Contact& contact = frame.contacts[c];
      const bool known = contact.effector >= 0 && contact.effector < int(skeleton.effectors.size());
      text += c > 0 ? ",{\"effector\":" : "{\"effector\":";
      text += known ? effectorNames[std::size_t(contact.effector)] : Json(std::to_string(contact.effector)).dump();
      text += ",\"grasp\":" + std::to_string(contact.grasp) + "}";
    }
    text += "]}";
  }
  text += "]}\n";
  return text;
}

Motion motionFromJson(const std::string& text, const std::string& path, const WorldFrame& sceneFrame) {
  if (text.size() > limits::kJsonFileBytes)
    throw InputError(path, "motion is " + std::to_string(text.size()) + " bytes, over the limit of " +
                               std::to_string(limits::kJsonFileBytes) + " (kJsonFileBytes)");
  const Json root = parseJsonDocument(text, path);
  const Reader r(path);
  if (!root.is_object()) r.fail("(top level)", "expected a JSON object");

  const std::string format = r.text(r.member(root, "format", ""), "format");
  if (format != "clamber.motion/1") r.fail("format", "expected \"clamber.motion/1\", got \"" + format + "\"");

  Motion motion;
  motion.fps = r.number(r.member(root, "fps", ""), "fps");
  if (!(motion.fps > 0.0) || motion.fps > 1e4) r.fail("fps", "must be positive (and at most 10000)");
  motion.skeleton = readSkeleton(r, r.member(root, "skeleton", ""), sceneFrame);
  const Skeleton& skeleton = motion.skeleton;

  const Json& grasps = r.boundedArray(r.member(root, "grasps", ""), "grasps", limits::kGraspPoints, "kGraspPoints");
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const std::string element = indexed("grasps", i);
    const int id = r.integer(r.member(grasps[i], "id", element), element + ".id", 0, long(grasps.size()) - 1);
    if (id != int(i)) r.fail(element + ".id", "expected " + std::to_string(i) + " (ids are list positions)");
    GraspPoint g;
    g.p = sceneFrame.toInternal(r.vector3(r.member(grasps[i], "p", element), element + ".p"));
    g.n = sceneFrame.directionToInternal(r.unitVector(r.member(grasps[i], "n", element), element + ".n"));
    const std::string type = r.text(r.member(grasps[i], "type", element), element + ".type");
    if (!parseGraspType(type, g.type))
      r.fail(element + ".type", "unknown grasp type \"" + type + "\" (load, pendent or hybrid)");
    motion.grasps.push_back(g);
  }

  const Json& frames = r.boundedArray(r.member(root, "frames", ""), "frames", limits::kMotionFrames, "kMotionFrames");
  if (frames.empty()) r.fail("frames", "expected at least one frame");
  const std::size_t jointCount = skeleton.joints.size();
  motion.frames.reserve(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const std::string element = indexed("frames", f);
    const Json& node = frames[f];
    MotionFrame frame;
    // q is the character's configuration; joints_world is what verify checks, so q must at
    // least be well-formed: one length in every frame (1..kMaxDof), each value bounded.
    const Json& q = r.array(r.member(node, "q", element), element + ".q");
    if (q.empty() || q.size() > std::size_t(kMaxDof))
      r.fail(element + ".q", "expected 1 to " + std::to_string(kMaxDof) + " values, got " + std::to_string(q.size()));
    if (f > 0 && q.size() != motion.frames[0].q.size())
      r.fail(element + ".q", "has " + std::to_string(q.size()) + " values, frame 0 has " +
                                 std::to_string(motion.frames[0].q.size()));
    for (std::size_t i = 0; i < q.size(); ++i) frame.q.push_back(r.bounded(q[i], indexed(element + ".q", i)));
    const std::string mode = r.text(r.member(node, "mode", element), element + ".mode");
    if (!parseMode(mode, frame.mode))
      r.fail(element + ".mode", "unknown mode \"" + mode + "\" (walk, crawl, climb, swing or free)");
    const Json& points = r.member(node, "joints_world", element);
    if (!points.is_array() || points.size() != jointCount)
      r.fail(element + ".joints_world", "expected " + std::to_string(jointCount) + " points");
    for (std::size_t j = 0; j < jointCount; ++j)
      frame.jointsWorld.push_back(sceneFrame.toInternal(r.vector3(points[j], indexed(element + ".joints_world", j))));
    const Json& contacts = r.array(r.member(node, "contacts", element), element + ".contacts");
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      const std::string contactElement = indexed(element + ".contacts", c);
      Contact contact;
      const std::string name = r.text(r.member(contacts[c], "effector", contactElement), contactElement + ".effector");
      contact.effector = skeleton.effectorIndex(name);
      if (contact.effector < 0) r.fail(contactElement + ".effector", "unknown effector \"" + name + "\"");
      for (const Contact& earlier : frame.contacts)
        if (earlier.effector == contact.effector)
          r.fail(contactElement + ".effector", "effector \"" + name + "\" listed twice");
      if (motion.grasps.empty()) r.fail(contactElement + ".grasp", "the motion has no grasps");
      contact.grasp = r.integer(r.member(contacts[c], "grasp", contactElement), contactElement + ".grasp", 0,
                                long(motion.grasps.size()) - 1);
      frame.contacts.push_back(contact);
    }
    motion.frames.push_back(std::move(frame));
  }
  return motion;
}

void summariseMotion(const Motion& motion, PlanReport& report) {
  report.frames = motion.frames.size();
  report.modesUsed.clear();
  report.modeChanges = report.graspChanges = 0;
  report.pathLengthMetres = 0.0;
  auto held = [](const MotionFrame& f, int effector) {
    for (const Contact& c : f.contacts)
      if (c.effector == effector) return c.grasp;
    return -1;
  };
  for (std::size_t i = 0; i < motion.frames.size(); ++i) {
    const MotionFrame& frame = motion.frames[i];
    if (std::find(report.modesUsed.begin(), report.modesUsed.end(), modeName(frame.mode)) == report.modesUsed.end())
      report.modesUsed.push_back(modeName(frame.mode));
    if (i == 0) continue;
    const MotionFrame& previous = motion.frames[i - 1];
    report.modeChanges += frame.mode != previous.mode;
    report.pathLengthMetres += glm::length(frame.jointsWorld[0] - previous.jointsWorld[0]);
    for (int e = 0; e < kEffectorCount; ++e)
      report.graspChanges += held(frame, e) >= 0 && held(frame, e) != held(previous, e);
  }
}

std::vector<MotionSegment> motionSegments(const Motion& motion) {
  std::vector<MotionSegment> segments;
  auto root = [&](std::size_t f) {
    const std::vector<glm::dvec3>& joints = motion.frames[f].jointsWorld;
    return joints.empty() ? glm::dvec3(0.0) : joints[0];
  };
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    if (segments.empty() || motion.frames[f].mode != segments.back().mode) {
      MotionSegment segment;
      segment.mode = motion.frames[f].mode;
      segment.firstFrame = f;
      segment.rootFirst = root(f);
      segments.push_back(segment);
    }
    segments.back().lastFrame = f;
    segments.back().rootLast = root(f);
  }
  return segments;
}

std::string reportToJson(const PlanReport& report, const WorldFrame& sceneFrame) {
  Json root;
  root["solved"] = report.solved;
  root["seed"] = report.seed;
  root["plan_seconds"] = roundedTo(report.planSeconds, 1e6);
  root["frames"] = report.frames;
  root["modes_used"] = report.modesUsed;
  root["mode_changes"] = report.modeChanges;
  root["grasp_changes"] = report.graspChanges;
  root["backtracks"] = report.backtracks;
  root["random_walks"] = report.randomWalks;
  root["restarts"] = report.restarts;
  root["path_length_m"] = rounded(report.pathLengthMetres);
  root["max_penetration_m"] = rounded(report.maxPenetrationMetres);
  root["max_contact_drift_m"] = rounded(report.maxContactDriftMetres);
  root["field"] = {{"voxels", report.fieldVoxels}, {"build_seconds", roundedTo(report.fieldBuildSeconds, 1e6)}};
  if (!report.solved) root["failure_reason"] = report.failureReason;
  Json segments = Json::array();
  for (const MotionSegment& segment : report.segments)
    segments.push_back({{"mode", modeName(segment.mode)}, {"first_frame", segment.firstFrame},
                        {"last_frame", segment.lastFrame},
                        {"root_first", vectorJson(sceneFrame.toFile(segment.rootFirst))},
                        {"root_last", vectorJson(sceneFrame.toFile(segment.rootLast))}});
  root["segments"] = segments;
  return root.dump(2) + "\n";
}

Motion loadMotion(const std::string& path, const WorldFrame& sceneFrame) {
  return motionFromJson(readInputFile(path, limits::kJsonFileBytes, "motion file"), path, sceneFrame);
}

}  // namespace clamber

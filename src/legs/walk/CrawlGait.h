#pragma once
// Crawling in 3D for a spatial character (docs/locomotion.md, "Crawling in 3D"), the part
// of the two-phase planner (GuidePlanner.h) that runs where the guide has no standing room.
//
// The crawl: hands and knees, torso near horizontal, the pelvis a thigh's length above the
// ground. The contract's effectors are the soles and the hands, so the hands are the
// contacts and the knees are carried just above the floor (hovering by `kneeClearance`),
// planted in place while they bear weight (their thigh turns about them as the pelvis
// passes) and swung forward with the diagonal hand: left hand with right knee, then right
// hand with left knee (a trot, as a person crawls). The feet trail, toes pointing back.
//
// Transitions, as rules over the guide's headroom (the guide marks where standing stops):
// - walk -> crawl (kneel): from a standing stance, bend forward into a squat with both
//   hands down ahead (feet and hands held), then the feet let go and the knees come down
//   under the hips (hands held): crawling.
// - crawl -> walk (stand up): the feet come forward under the hips into the squat with the
//   hands still down (hands and feet held), then the hands let go and the body rises to a
//   standing stance over the feet.
// Every posture is exact (held effectors on their holds to 1e-6 m), within limits, clear
// of the world, within 6 cm of joint travel of the previous one, and no joint tunnels.
//
// Units: metres, radians, +y up (internal frame).

#include <array>
#include <chrono>
#include <functional>
#include <optional>
#include <random>
#include <string>

#include "src/planner/Path.h"

namespace clamber {

// The crawling body's measures, from the character's own crawl posture (not a scene's).
struct CrawlShape {
  double kneeClearance = 0.015;  // knee capsule above the floor [m]
  double pelvisHeight = 0.0;     // pelvis above the ground, knees under the hips [m]
  double headroom = 0.0;         // highest capsule surface above the ground [m]
  double halfWidth = 0.0;        // widest capsule surface from the body's mid-plane [m]
};
CrawlShape crawlShape(const CharacterModel& character);

// The way the body travels along (the guide), by arc length s.
struct CrawlWay {
  std::function<glm::dvec3(double)> point;      // guide point at s, y on its ground [m]
  std::function<glm::dvec3(double)> direction;  // horizontal unit travel direction at s
  // Ground height below (x, top, z) within 1 m, nothing when there is none.
  std::function<std::optional<double>(double x, double z, double top)> groundBelow;
  double length = 0.0;
  double walkPelvisHeight = 0.88;  // the standing pelvis over the ground at the end [m]
};

// A foot on its hold (grasp id into the motion's grasps), where walking hands over.
struct HeldFoot {
  int grasp = -1;
  Hold hold;
};

class CrawlPlanner {
 public:
  // `grasps` receives the hand and foot holds the crawl adds; `order` numbers acquisitions.
  CrawlPlanner(const Environment& environment, const CharacterModel& character, const CrawlWay& way,
               std::vector<GraspPoint>& grasps, long& order, std::mt19937_64& random,
               std::chrono::steady_clock::time_point end);

  // From path.back(), standing on `feet` with the pelvis at sFrom: kneels, crawls until the
  // pelvis reaches sTo, stands up. Appends to `path`; `feet` and `endS` get the standing
  // stance at the end (feet beside the pelvis, the pelvis at endS). False with `failure`.
  bool crawl(Path& path, std::array<HeldFoot, 2>& feet, double sFrom, double sTo, double& endS, std::string& failure);

 private:
  struct Limbs;
  bool crawlPose(double s, const Limbs& limbs, const Contacts& contacts, const Config* previous, PathNode& out) const;
  bool squatPose(const glm::dvec3& pelvis, const glm::dvec3& forward, double pitch, double lumbar,
                 const std::array<std::optional<Hold>, 4>& holds, const Contacts& contacts, Mode mode,
                 const Config* previous, PathNode& out) const;
  Config squatConfig(const glm::dvec3& pelvis, const glm::dvec3& forward, double pitch, double lumbar) const;
  bool holdLimbs(Config& q, const std::array<std::optional<Hold>, 4>& holds, const Config* previous) const;
  bool finish(const Config& q, const Contacts& contacts, Mode mode, PathNode& out) const;
  bool append(Path& into, const PathNode& node, double limit = 0.06) const;
  bool move(Path& into, const Config& to, const std::array<std::optional<Hold>, 4>& holds, const Contacts& contacts,
            Mode mode) const;
  bool lift(Path& into, const std::vector<int>& released, const std::array<std::optional<Hold>, 4>& held,
            const Contacts& contacts, Mode mode) const;
  bool kneel(Path& path, const std::array<HeldFoot, 2>& feet, double s, Limbs& limbs, double& crawlS, std::string& failure);
  bool swingPair(Path& path, Limbs& limbs, int swingHand, double sA, double sB, double handS, double kneeS);
  bool gait(Path& path, Limbs& limbs, double& s, double sTo, std::string& failure);
  bool standUp(Path& path, const Limbs& limbs, double s, std::array<HeldFoot, 2>& feet, double& endS, std::string& failure);
  int addGrasp(const Hold& hold);
  std::optional<Hold> floorAt(const glm::dvec3& near) const;

  const Environment& env_;
  const CharacterModel& character_;
  const CrawlWay& way_;
  ContactKinematics kin_;
  std::vector<GraspPoint>& grasps_;
  long& order_;
  std::mt19937_64& random_;
  std::chrono::steady_clock::time_point end_;
  CrawlShape shape_;
  // Coordinates by name (the character's own layout) and link lengths.
  int pitch_, lumbar_, neck_;
  double thigh_, hipHalfWidth_, shoulderHalfWidth_;
  mutable long refused_ = 0;
};

}  // namespace clamber

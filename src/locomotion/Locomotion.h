#pragma once
// The locomotion finite-state machine (paper 3.4, Figure 8).
//
// Modes: walk, crawl, climb, swing. The mode of a posture follows from what its limbs
// hold (classify); a grasp change (a move) is an edge of the FSM from the current mode
// to the mode of the new contact set. Edges: the four self-loops (regrasps that keep
// advancing), walk <-> crawl, walk <-> climb, climb <-> swing. Each edge has geometric
// preconditions; each mode says which limbs may hold which grasps, and modes have
// preferences so that the natural one wins (walking on flat ground). docs/locomotion.md
// gives the design, since the paper defers its details to reference [12].

#include <vector>

#include <glm/vec2.hpp>

#include "src/planner/Contacts.h"

namespace clamber {

struct LocomotionParams {
  double headroom = 1.85;          // free height above the feet needed to walk [m]
  double standingReach = 2.2;      // highest hold above the feet a standing body holds [m]
  double steepCosine = 0.75;       // a hold is on a steep face when n.up < this
  double walkableCosine = 0.6;     // a foothold for walking when n.up > this
  // A load point steeper than this (n.up below cos 35 deg, the grasps' slopeLimitDeg) is a
  // friction hold: no foot stands on it alone, hands and feet press on it together (crawling
  // up or down a slope: scrambling). Down to frictionCosine (cos 60 deg, frictionConeDeg).
  double standCosine = 0.819;
  double frictionCosine = 0.5;
  double reachFraction = 0.97;     // targets farther than this times limb length are out of reach
  double reachSlack = 0.10;        // candidates up to this far beyond reach (the body may adjust) [m]
  double transitionReachSlack = 1.3;  // the same for a move that changes the mode [m]
  double minProgress = 0.02;       // a regrasp must advance its grasp by this much [m]
  double minStepWidth = 0.08, maxStepWidth = 0.45;  // a walking foot's distance across from the other (3D) [m]
  double stride[4] = {0.55, 0.30, 0.45, 0.60};  // preferred advance per regrasp: walk, crawl, climb, swing [m]
  double kneelReach = 0.9;         // hands put down this far ahead of the leading foot to kneel [m]
  double modePenalty[4] = {0.0, 0.30, 0.15, 0.15};  // preference: walk, crawl, climb, swing [m of progress]
  double transitionBonus = 0.5;    // score of a mode change whose precondition holds [m of progress]
  double stepLength = 0.8;         // a walking foot lands at most this far from the other foot [m]
  double stepRise = 0.5;           // highest rise a walker steps up without the hands [m]
  // A walking step rising or dropping more than this from a held foot is a high step: its
  // candidates may lie beyond the leg's reach (the body crouches first) and, when its swing
  // arc fails, posture synthesis makes it. Lower steps (a kerb, a hill) keep the arc [m]
  double highStep = 0.3;
  // A drop deeper than a leg's length (a walking step down), or than stepRise where the rim has
  // a lip below it (Move::lip: a bulge the leg would meet), and at most this deep below the rim
  // the walker stands on is offered as a step-off (a crouch on the rim, a short fall) [m]
  double lowerDepth = 2.2;
  // The free fall that ends a step-off is at most this long (issue 9: drop at most 1 m); one
  // longer than the frame rate keeps within 0.10 m a frame doubles the motion's fps [m]
  double longestDrop = 1.0;
  // A stride over a gap (no floor between the feet) may be this much longer than stepLength,
  // and like a high step the body moves over the stance foot before the leg reaches [m]
  double gapStride = 0.1;
  // A walking step onto a crest (no tread: crest()) rises at most this fraction of the leg's
  // length above the other foot (0.8 m for planar10's 0.94 m leg: about what a straight stance
  // leg and the hip flexed to its limit reach, docs/locomotion.md). Also the knee-up: a walker
  // takes no low hand hold beside a foothold up to this high (precondition) [1]
  double crestRise = 0.85;
  // A ceiling whose standable top lies at most this above the floor under it (about chest
  // height) is a slab to get onto, not a tunnel's roof, when the top is nearer the goal [m]
  double slabTopRise = 1.2;
};

// A foot alone may stand on g: a foothold or hybrid that faces up enough, and no friction
// hold (a load point steeper than standCosine); or a crest.
bool standable(const GraspPoint& g, const LocomotionParams& p);
// g is the crest of a knob or an apex: a pendent rim whose normal lies within the slope limit
// of up (n.up >= standCosine). Its run is too short for a foot's length on the lattice, but a
// foot pressing down on it pushes inside the friction cone of both flanks, so it stands there.
bool crest(const GraspPoint& g, const LocomotionParams& p);
// g is a friction hold: a load point on a slope too steep to stand on (scrambling holds).
bool frictionHold(const GraspPoint& g, const LocomotionParams& p);
// Whether `effector` may hold grasp g in mode m.
bool canUse(Mode mode, int effector, const GraspPoint& g, const LocomotionParams& p);
// The mode of a contact set (Free when nothing is held).
Mode classify(const Contacts& contacts, const std::vector<GraspPoint>& grasps);
// Edges of Figure 8.
bool edgeExists(Mode from, Mode to);

// A grasp change. A regrasp: `effector` lets go of what it holds (if anything) and takes
// grasp `target`. A release (target -1): every effector in `releaseMask` lets go — all hands
// when standing up, all feet when starting to hang.
struct Move {
  int effector = -1;
  int target = -1;
  unsigned releaseMask = 0;  // bit e: effector e
  Mode resultMode = Mode::Walk;
  double score = 0.0;  // higher first
  // The climb -> walk action of topping out (paper Figure 10): press up on the hands, step
  // onto `footholds` (the top's holds, nearest the edge first), stand up.
  bool mantle = false;
  std::vector<int> footholds;
  // The walk -> walk action of stepping off a drop (docs/locomotion.md): crouch on the rim
  // `target` (held by one foot), the other foot down the face above one of `footholds` (the
  // ground below, nearest the face first), a short free fall onto it.
  bool lowerOff = false;
  // The walk -> crawl action of scrambling down a slope too steep to walk (ScrambleDown.cpp):
  // from standing at its brink, the feet down onto `footholds` (the slope's friction holds,
  // nearest first), then the hands behind onto `handholds` (the brink's, nearest first, or the
  // slope's the feet left), one limb at a time, lying back feet first (a crab), and on down the
  // slope limb by limb to the ground at its foot (Planner.cpp, scrambleDown).
  bool scrambleDown = false;
  std::vector<int> handholds;
  // How far beyond the rim the drop's free fall line is (0.1 m at a sharp ledge; farther
  // beyond a lip that bulges out below a rounded rim): the feet go over the edge there [m].
  double fallLine = 0.1;
  // Beyond a rounded rim, the lip the feet go over: per vertical that meets it, how far beyond
  // the rim (x) and how deep below the rim (y) it meets it [m].
  std::vector<glm::dvec2> lip;
  bool isRelease() const { return target < 0 && !mantle && !scrambleDown; }
};

class Locomotion {
 public:
  Locomotion(const ContactKinematics& kinematics, const LocomotionParams& params = {});

  // Every move whose FSM edge exists and whose preconditions hold in this posture,
  // best first: moves to a preferred mode, then by progress towards the goal.
  std::vector<Move> candidates(const Pose& pose, const Contacts& contacts, Mode mode) const;

  // The contact set after a move.
  Contacts apply(const Contacts& contacts, const Move& move, long order) const;

  // Preconditions of the edge from `mode` to the mode of `after` (headroom, steepness).
  bool precondition(Mode mode, const Contacts& before, const Contacts& after, Mode to) const;

  // The hold a mantle starts from: the higher of the hands' holds (-1 with no hand held).
  int topEdge(const Contacts& contacts) const;
  // The top's footholds a climber with a hand on topEdge() can mantle onto: walkable, with
  // headroom, level with the edge, up to 1.6 m beyond it, nearest the edge first (empty
  // when that hand is not at a top edge); beyond a rim, then the row of holds between the
  // nearest and farthest of them (over a ridge), in order.
  std::vector<int> topFootholds(const Pose& pose, const Contacts& contacts) const;
  // A walker standing on both feet, one on the rim of a drop: the step-off move (rim in
  // `target`, landing holds in `footholds`), or a move with no footholds when there is none.
  Move lowerOffMove(const Pose& pose, const Contacts& contacts) const;
  // A walker standing on both feet at the brink of a slope too steep to stand on (friction
  // holds below and ahead, no walking step on): the scramble-down move, or one with no
  // footholds when there is none (ScrambleDown.cpp).
  // A crawler seated on such a slope as a crab (both hands behind and above both feet, a foot
  // on a friction hold) gets the move too, to go on down it a leg at a time.
  Move scrambleDownMove(const Contacts& contacts) const;

  // Wavefront distance near grasp g, just off its surface: how far it is from the goal.
  double graspPotential(int g) const { return graspPotential_[std::size_t(g)]; }
  const LocomotionParams& params() const { return params_; }
  // A walking step from a foot at `from` to a hold at `to` crosses a gap: the two are level
  // within highStep and there is no floor within 0.3 m below the point halfway between them.
  bool acrossGap(const glm::dvec3& from, const glm::dvec3& to) const;
  // A foothold on the foot's own side of the pelvis, across the body (always in 2D).
  bool footOnItsSide(const Pose& pose, int foot, const glm::dvec3& p) const;

 private:
  bool hasHeadroom(const glm::dvec3& p) const;
  // scrambleDownMove for a crawler on two hands and two feet: `down` with the held holds when
  // it sits as a crab on the slope, `down` unchanged (no footholds) otherwise.
  Move crabOnMove(const Contacts& contacts, Move down) const;
  // A standable foothold with headroom above the feet (`feet`, a kerb's 5 cm at least) and no
  // higher than `highest`, within a walking stride of p horizontally: a low hold there is on
  // a rise to step onto (a rounded boulder's flank), not on a wall rising from the floor.
  bool footholdNear(const glm::dvec3& p, double feet, double highest) const;
  // Height of the higher held foot (-inf with no foot held) [m].
  double higherFoot(const Contacts& contacts) const;
  bool withinStepWidth(const Pose& pose, const Contacts& contacts, int foot, const glm::dvec3& target) const;
  double outwardOf(const Pose& pose, int foot, const glm::dvec3& from, const glm::dvec3& p) const;
  // A ceiling lower than standing height above p or up to 1.2 m beyond it along `ahead`.
  bool ceilingAhead(const glm::dvec3& p, const glm::dvec3& ahead) const;
  // Over the floor point `base`, under a ceiling: a top one can stand on (standable, with
  // headroom) within 0.3 m, 0.55 m to slabTopRise up, nearer the goal (wavefront) than the
  // room under it at crawling height: a slab to get onto, not a tunnel's roof.
  bool topOver(const glm::dvec3& base) const;
  glm::dvec3 heading(const Contacts& from, const Contacts& to) const;

  const ContactKinematics& kinematics_;
  LocomotionParams params_;
  std::vector<double> graspPotential_;
  std::vector<bool> headroom_;  // standing room above each grasp
  // Per grasp: it is the edge of a step, with standing room on a foothold level with it
  // within a stride (walkers step onto such a top when it is low enough, not grab it).
  std::vector<bool> stepEdge_;
};

}  // namespace clamber

#include "src/character/SceneCharacter.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "src/character/Planar10.h"

namespace clamber {

std::unique_ptr<CharacterModel> makeSceneCharacter(const Scene& scene) {
  if (scene.space == Space::Planar && scene.plane && scene.character == "planar10") {
    const double along = glm::dot(scene.goalRoot - scene.startRoot, scene.plane->u);
    return makePlanar10(*scene.plane, along >= 0 ? 1.0 : -1.0);
  }
  return makeCharacter(scene.character, scene.space == Space::Planar && scene.plane ? &*scene.plane : nullptr);
}

bool sameJoints(const Skeleton& character, const Skeleton& skeleton) {
  if (character.joints.size() != skeleton.joints.size()) return false;
  for (std::size_t j = 0; j < character.joints.size(); ++j)
    if (character.joints[j].name != skeleton.joints[j].name || character.joints[j].parent != skeleton.joints[j].parent)
      return false;
  return true;
}

std::string linkDifference(const Skeleton& character, const Skeleton& skeleton) {
  constexpr double kMetres = 1e-6;
  if (character.links.size() != skeleton.links.size())
    return std::to_string(skeleton.links.size()) + " links, the character has " + std::to_string(character.links.size());
  for (std::size_t l = 0; l < character.links.size(); ++l) {
    const SkeletonLink &expected = character.links[l], &actual = skeleton.links[l];
    if (expected.name != actual.name || expected.from != actual.from || expected.to != actual.to)
      return "link " + std::to_string(l) + " (" + actual.name + ") is not the character's " + expected.name;
    if (std::fabs(expected.length - actual.length) > kMetres || std::fabs(expected.radius - actual.radius) > kMetres)
      return "link " + actual.name + " differs from the character's in length or radius";
  }
  return "";
}

}  // namespace clamber

#pragma once
// The character a scene plans with, built the way `clamber plan` builds it: planar10 in a
// 2D scene's plane facing the goal (+u of the plane when the goal lies ahead along u, else
// -u), the named spatial character in 3D. `verify` rebuilds it to check frames[].q.

#include <memory>
#include <string>

#include "src/character/Character.h"
#include "src/scene/Scene.h"

namespace clamber {

// Throws InputError when the scene names a character that does not exist or does not fit
// its space.
std::unique_ptr<CharacterModel> makeSceneCharacter(const Scene& scene);

// Whether `skeleton` names the same joints as the character's, in the same order with the
// same parents: a motion of that character (its q then describes joints_world).
bool sameJoints(const Skeleton& character, const Skeleton& skeleton);

// For a skeleton with the same joints: "" when its links match the character's (joints,
// lengths and radii within 1e-6 m), else a sentence naming the first link that differs.
std::string linkDifference(const Skeleton& character, const Skeleton& skeleton);

}  // namespace clamber

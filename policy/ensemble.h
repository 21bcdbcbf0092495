// An ensemble of trained policies of one method (for example one recipe trained from several
// seeds) that acts as one policy: every member predicts the keyframe action from the same
// observation, and the ensemble takes the member action whose position is the medoid of the
// members' positions (the one with the least summed distance to the others; the first such member
// on a tie). A member that chose another object than the rest is outvoted, where the mean of the
// positions would land between the two; of two members the first would always be the one taken,
// so an ensemble is three or more. With EnsembleChoice::kScore the members vote with their action
// discrimination instead: every member rates every member's action (Policy::rate, TUDP's score
// branch) and the action with the highest summed rating is taken. Torch-free: it composes
// policy/policy.h's interface.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "policy/policy.h"
#include "sim/names.h"

namespace tudp::policy {

// How an ensemble picks among its members' actions: the medoid of their positions, or the action
// the members' score branches rate highest together
enum class EnsembleChoice { kMedoid, kScore };
inline constexpr NameTable<EnsembleChoice, 2> kEnsembleChoiceNames = {
    {{EnsembleChoice::kMedoid, "medoid"}, {EnsembleChoice::kScore, "score"}}};
inline const char* to_string(EnsembleChoice c) {
  return name_in(kEnsembleChoiceNames, c);
}

// Throws InputError when there are fewer than three members, when the members differ in method,
// cameras or image size (naming the first member that differs), or, for kScore, when a member
// cannot rate actions.
std::unique_ptr<Policy> make_ensemble(std::vector<std::unique_ptr<Policy>> members,
                                      EnsembleChoice choice = EnsembleChoice::kMedoid);

// the ensemble of checkpoints, each loaded by load_policy with the same options
std::unique_ptr<Policy> load_ensemble(const std::vector<std::filesystem::path>& checkpoints,
                                      const LoadOptions& options = {},
                                      EnsembleChoice choice = EnsembleChoice::kMedoid);

// The candidate with the highest summed rating: ratings[i][k] is member i's rating of candidate k
// (every row as long as the first, at least one); the lowest index among equals.
int best_rated(const std::vector<std::vector<double>>& ratings);

// The index of the medoid of `positions` (at least one): the least summed Euclidean distance to the
// others, the lowest index among equals.
int medoid(const std::vector<sim::Vec3>& positions);

// A --checkpoint value split at its commas ("a.ckpt,b.ckpt,c.ckpt" is an ensemble of three; a value
// without a comma is one checkpoint). Throws InputError naming the value for an empty part.
std::vector<std::filesystem::path> split_checkpoints(const std::string& value);

}  // namespace tudp::policy

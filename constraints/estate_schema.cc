#include "constraints/estate_schema.h"

namespace ccert::constraints {

int EStateSchema::FindPair(const std::string& link, const std::string& obstacle) const {
  for (int i = 0; i < num_pairs(); ++i) {
    if (link_names[pairs[i].link] == link && obstacle_names[pairs[i].obstacle] == obstacle) {
      return i;
    }
  }
  return -1;
}

int EStateSchema::FindJoint(const std::string& name) const {
  for (int i = 0; i < num_joints(); ++i)
    if (joint_names[i] == name) return i;
  return -1;
}

}  // namespace ccert::constraints

#pragma once
/// What the benchmarks share: the ViperX chain from the shipped URDF (ours and KDL's, built
/// independently from the same file) and one set of 1,024 seeded configurations within its limits.

#include <kdl/chain.hpp>
#include <vector>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "tests/support/kdl_chain_from_urdf.h"
#include "tests/support/vx300s_reference.h"

namespace teleop::bench {

inline constexpr int kNumConfigs = 1024;

inline const SerialChain& ShippedChain() {
  static const SerialChain chain = app::LoadUrdfChain(app::DefaultUrdfPath());
  return chain;
}

inline const KDL::Chain& ShippedKdlChain() {
  static const KDL::Chain chain = testing::KdlChainFromUrdf(app::DefaultUrdfPath());
  return chain;
}

/// kNumConfigs configurations, seed 1: the same in every benchmark program.
inline const std::vector<JointVector>& SeededConfigurations() {
  static const std::vector<JointVector> configs = [] {
    testing::RandomConfigurations random(ShippedChain(), 1);
    std::vector<JointVector> q(kNumConfigs);
    for (auto& v : q) v = random.Next();
    return q;
  }();
  return configs;
}

}  // namespace teleop::bench

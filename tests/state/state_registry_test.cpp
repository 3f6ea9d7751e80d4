// The kernel's state registry: creation, lookup, status, ownership, removal, stable storage,
// the errors it raises, and registration on a ceres::Problem.
#include "state/state_registry.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/problem.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "state/ceres_manifold.h"
#include "state/problem_options.h"
#include "vilog/state_names.h"

namespace vilog::kernel {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const double kIdentityPose[7] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0};

// The message of the std::invalid_argument `f` throws ("" and a test failure if none).
template <typename F>
std::string invalidArgumentMessage(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument thrown";
  return "";
}

TEST(StateRegistry, CreateCopiesTheInitialValueAndFindReturnsTheStorage) {
  StateRegistryImpl registry;
  const double initial[7] = {1.0, 2.0, 3.0, 0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5)};
  double* pose = registry.create(state_names::navPose(4), ManifoldKind::kPose, 0, initial, "imu0",
                                 4);
  ASSERT_NE(pose, nullptr);
  EXPECT_NE(pose, initial);
  for (int i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(pose[i], initial[i]);
  EXPECT_EQ(registry.find("nav/4/pose"), pose);
  const StateRegistryImpl& const_registry = registry;
  EXPECT_EQ(const_registry.find("nav/4/pose"), pose);
  EXPECT_EQ(registry.find("nav/5/pose"), nullptr);
  EXPECT_TRUE(registry.contains("nav/4/pose"));
  EXPECT_EQ(registry.size(), 1u);
}

TEST(StateRegistry, InfoDescribesTheBlock) {
  StateRegistryImpl registry;
  const double dt = 0.002;
  registry.create(state_names::timeOffset("cam0"), ManifoldKind::kEuclidean, 1, &dt, "cam0");
  registry.create("nav/0/pose", ManifoldKind::kPose, 0, kIdentityPose, "kernel", 0);
  const double q[4] = {0.0, 0.0, 0.0, 1.0};
  registry.create("calib/x/rot", ManifoldKind::kSO3, 17, q, "x");  // size ignored for SO3

  const BlockInfo* info = registry.info("calib/cam0/dt");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->name, "calib/cam0/dt");
  EXPECT_EQ(info->kind, ManifoldKind::kEuclidean);
  EXPECT_EQ(info->ambient_size, 1);
  EXPECT_EQ(info->tangent_size, 1);
  EXPECT_EQ(info->owner, "cam0");
  EXPECT_EQ(info->anchor, kNoKeyframe);
  EXPECT_EQ(info->status, BlockStatus::kActive);

  const BlockInfo* pose = registry.info("nav/0/pose");
  ASSERT_NE(pose, nullptr);
  EXPECT_EQ(pose->kind, ManifoldKind::kPose);
  EXPECT_EQ(pose->ambient_size, 7);
  EXPECT_EQ(pose->tangent_size, 6);
  EXPECT_EQ(pose->anchor, 0);

  const BlockInfo* rot = registry.info("calib/x/rot");
  ASSERT_NE(rot, nullptr);
  EXPECT_EQ(rot->ambient_size, 4);
  EXPECT_EQ(rot->tangent_size, 3);
  EXPECT_EQ(registry.info("nope"), nullptr);
}

TEST(StateRegistry, ConstantAndMarginalizedStatus) {
  StateRegistryImpl registry;
  registry.create("calib/cam0/extrinsic", ManifoldKind::kPose, 0, kIdentityPose, "cam0");
  registry.setConstant("calib/cam0/extrinsic", true);
  EXPECT_EQ(registry.info("calib/cam0/extrinsic")->status, BlockStatus::kConstant);
  registry.setConstant("calib/cam0/extrinsic", false);
  EXPECT_EQ(registry.info("calib/cam0/extrinsic")->status, BlockStatus::kActive);

  registry.markMarginalized("calib/cam0/extrinsic");
  EXPECT_EQ(registry.info("calib/cam0/extrinsic")->status, BlockStatus::kMarginalized);
  EXPECT_NE(registry.find("calib/cam0/extrinsic"), nullptr);  // still readable
  EXPECT_THAT(invalidArgumentMessage([&] { registry.setConstant("calib/cam0/extrinsic", true); }),
              HasSubstr("calib/cam0/extrinsic"));
}

TEST(StateRegistry, AnchorCanMove) {
  StateRegistryImpl registry;
  const double rho = 0.25;
  registry.create(state_names::feature("cam0", 17), ManifoldKind::kEuclidean, 1, &rho, "cam0", 3);
  EXPECT_EQ(registry.info("feat/cam0/17")->anchor, 3);
  registry.setAnchor("feat/cam0/17", 5);
  EXPECT_EQ(registry.info("feat/cam0/17")->anchor, 5);
}

TEST(StateRegistry, OwnedByAndNamesKeepCreationOrder) {
  StateRegistryImpl registry;
  const double v9[9] = {};
  const double one = 1.0;
  registry.create("nav/0/pose", ManifoldKind::kPose, 0, kIdentityPose, "kernel", 0);
  registry.create("feat/cam0/9", ManifoldKind::kEuclidean, 1, &one, "cam0", 0);
  registry.create("nav/0/speed_bias", ManifoldKind::kEuclidean, 9, v9, "kernel", 0);
  registry.create("feat/cam0/2", ManifoldKind::kEuclidean, 1, &one, "cam0", 0);
  registry.create("calib/cam0/dt", ManifoldKind::kEuclidean, 1, &one, "cam0");

  EXPECT_THAT(registry.ownedBy("cam0"), ElementsAre("feat/cam0/9", "feat/cam0/2", "calib/cam0/dt"));
  EXPECT_THAT(registry.ownedBy("kernel"), ElementsAre("nav/0/pose", "nav/0/speed_bias"));
  EXPECT_TRUE(registry.ownedBy("lidar0").empty());
  EXPECT_THAT(registry.names(), ElementsAre("nav/0/pose", "feat/cam0/9", "nav/0/speed_bias",
                                            "feat/cam0/2", "calib/cam0/dt"));

  registry.remove("feat/cam0/9");
  EXPECT_THAT(registry.ownedBy("cam0"), ElementsAre("feat/cam0/2", "calib/cam0/dt"));
  // A new block goes last, even with a name that sorts first.
  registry.create("a", ManifoldKind::kEuclidean, 1, &one, "cam0");
  EXPECT_THAT(registry.ownedBy("cam0"), ElementsAre("feat/cam0/2", "calib/cam0/dt", "a"));
  const std::vector<const BlockInfo*> blocks = registry.blocks();
  ASSERT_EQ(blocks.size(), 5u);
  EXPECT_EQ(blocks.front()->name, "nav/0/pose");
  EXPECT_EQ(blocks.back()->name, "a");
}

TEST(StateRegistry, RemoveFreesTheNameAndUnknownNamesThrow) {
  StateRegistryImpl registry;
  const double one = 1.0;
  double* first = registry.create("calib/gnss0/dt", ManifoldKind::kEuclidean, 1, &one, "gnss0");
  EXPECT_EQ(*registry.nameOf(first), "calib/gnss0/dt");
  registry.remove(*registry.nameOf(first));  // a reference into the block itself
  EXPECT_EQ(registry.find("calib/gnss0/dt"), nullptr);
  EXPECT_EQ(registry.info("calib/gnss0/dt"), nullptr);
  EXPECT_EQ(registry.size(), 0u);
  EXPECT_EQ(registry.nameOf(first), nullptr);
  // The name can be used again.
  const double two = 2.0;
  double* again = registry.create("calib/gnss0/dt", ManifoldKind::kEuclidean, 1, &two, "gnss0");
  EXPECT_EQ(*again, 2.0);

  EXPECT_THAT(invalidArgumentMessage([&] { registry.remove("calib/gnss1/dt"); }),
              HasSubstr("calib/gnss1/dt"));
  EXPECT_THAT(invalidArgumentMessage([&] { registry.setConstant("x/y", true); }), HasSubstr("x/y"));
  EXPECT_THAT(invalidArgumentMessage([&] { registry.markMarginalized("x/z"); }), HasSubstr("x/z"));
  EXPECT_THAT(invalidArgumentMessage([&] { registry.setAnchor("x/w", 2); }), HasSubstr("x/w"));
  EXPECT_THAT(invalidArgumentMessage([&] { registry.manifold("x/v"); }), HasSubstr("x/v"));
}

TEST(StateRegistry, AddressesStayStableAfterManyInsertsAndRemovals) {
  StateRegistryImpl registry;
  double* pose = registry.create("nav/0/pose", ManifoldKind::kPose, 0, kIdentityPose, "kernel", 0);
  pose[0] = 42.0;
  std::vector<double*> features;
  for (int i = 0; i < 5000; ++i) {
    const double rho = 0.001 * i;
    features.push_back(
        registry.create(state_names::feature("cam0", i), ManifoldKind::kEuclidean, 1, &rho, "cam0"));
  }
  for (int i = 0; i < 5000; i += 2) registry.remove(state_names::feature("cam0", i));
  for (int i = 5000; i < 7000; ++i) {
    const double rho = 0.001 * i;
    registry.create(state_names::feature("cam0", i), ManifoldKind::kEuclidean, 1, &rho, "cam0");
  }
  EXPECT_EQ(registry.find("nav/0/pose"), pose);
  EXPECT_EQ(pose[0], 42.0);
  for (int i = 1; i < 5000; i += 2) {
    ASSERT_EQ(registry.find(state_names::feature("cam0", i)), features[i]) << i;
    ASSERT_EQ(*features[i], 0.001 * i);
    ASSERT_EQ(*registry.nameOf(features[i]), state_names::feature("cam0", i));
  }
  EXPECT_EQ(registry.size(), 1u + 2500u + 2000u);
}

TEST(StateRegistry, DuplicateNamesAreRejectedNamingTheBlock) {
  StateRegistryImpl registry;
  registry.create("nav/3/pose", ManifoldKind::kPose, 0, kIdentityPose, "kernel", 3);
  const std::string message = invalidArgumentMessage(
      [&] { registry.create("nav/3/pose", ManifoldKind::kPose, 0, kIdentityPose, "cam0", 3); });
  EXPECT_THAT(message, HasSubstr("nav/3/pose"));
  EXPECT_THAT(message, HasSubstr("already exists"));
  // A marginalised block still holds its name until it is removed.
  registry.markMarginalized("nav/3/pose");
  EXPECT_THROW(registry.create("nav/3/pose", ManifoldKind::kPose, 0, kIdentityPose, "kernel", 3),
               std::invalid_argument);
  EXPECT_EQ(registry.size(), 1u);
}

TEST(StateRegistry, BadInitialValuesAreRejectedNamingTheBlock) {
  StateRegistryImpl registry;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double nan_pose[7] = {0.0, nan, 0.0, 0.0, 0.0, 0.0, 1.0};
  const double inf_bias[9] = {0, 0, 0, 0, inf, 0, 0, 0, 0};
  const double zero_quat[4] = {0.0, 0.0, 0.0, 0.0};
  const double long_quat_pose[7] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.1};

  EXPECT_THAT(invalidArgumentMessage(
                  [&] { registry.create("nav/0/pose", ManifoldKind::kPose, 0, nan_pose, "k"); }),
              HasSubstr("nav/0/pose"));
  EXPECT_THAT(invalidArgumentMessage([&] {
                registry.create("nav/0/speed_bias", ManifoldKind::kEuclidean, 9, inf_bias, "k");
              }),
              HasSubstr("nav/0/speed_bias"));
  EXPECT_THAT(invalidArgumentMessage(
                  [&] { registry.create("calib/r", ManifoldKind::kSO3, 0, zero_quat, "k"); }),
              HasSubstr("calib/r"));
  EXPECT_THAT(invalidArgumentMessage([&] {
                registry.create("nav/1/pose", ManifoldKind::kPose, 0, long_quat_pose, "k");
              }),
              HasSubstr("norm"));
  EXPECT_THAT(invalidArgumentMessage(
                  [&] { registry.create("feat/c/1", ManifoldKind::kEuclidean, 0, &nan, "k"); }),
              HasSubstr("feat/c/1"));
  EXPECT_THAT(invalidArgumentMessage(
                  [&] { registry.create("feat/c/2", ManifoldKind::kEuclidean, 1, nullptr, "k"); }),
              HasSubstr("feat/c/2"));
  EXPECT_THROW(registry.create("", ManifoldKind::kEuclidean, 1, &inf_bias[0], "k"),
               std::invalid_argument);
  // Nothing half-created.
  EXPECT_EQ(registry.size(), 0u);
  EXPECT_EQ(registry.find("nav/0/pose"), nullptr);
}

TEST(StateRegistry, NearlyUnitQuaternionsAreNormalised) {
  StateRegistryImpl registry;
  const double s = 1.0 + 5e-7;
  const double initial[7] = {1.0, 2.0, 3.0, 0.0, 0.6 * s, 0.0, 0.8 * s};
  const double* pose = registry.create("nav/0/pose", ManifoldKind::kPose, 0, initial, "k");
  EXPECT_NEAR(pose[4] * pose[4] + pose[6] * pose[6], 1.0, 1e-15);
  EXPECT_NEAR(pose[4], 0.6, 1e-15);
  EXPECT_EQ(pose[0], 1.0);
}

TEST(StateRegistry, ManifoldsAreTheSharedInstances) {
  auto set = std::make_shared<ManifoldSet>();
  StateRegistryImpl registry(set);
  StateRegistryImpl other(set);
  const double one[3] = {1.0, 2.0, 3.0};
  const double q[4] = {0.0, 0.0, 0.0, 1.0};
  registry.create("a", ManifoldKind::kPose, 0, kIdentityPose, "k");
  registry.create("b", ManifoldKind::kPose, 0, kIdentityPose, "k");
  registry.create("c", ManifoldKind::kEuclidean, 3, one, "k");
  registry.create("d", ManifoldKind::kSO3, 0, q, "k");
  other.create("e", ManifoldKind::kEuclidean, 3, one, "k");
  EXPECT_EQ(registry.manifold("a"), set->pose());
  EXPECT_EQ(registry.manifold("b"), set->pose());
  EXPECT_EQ(registry.manifold("c"), set->euclidean(3));
  EXPECT_EQ(other.manifold("e"), set->euclidean(3));
  EXPECT_EQ(registry.manifold("d"), set->so3());
  EXPECT_EQ(&registry.sdkManifold("a"), &set->pose()->sdk());
  EXPECT_EQ(registry.sdkManifold("c").ambientSize(), 3);
  // Without a set, a registry makes its own.
  StateRegistryImpl alone;
  ASSERT_NE(alone.manifolds(), nullptr);
  EXPECT_NE(alone.manifolds(), set);
}

TEST(StateRegistry, RegistersBlocksOnAProblemWithTheSharedManifoldsAndStatus) {
  StateRegistryImpl registry;
  const double zero9[9] = {};
  const double one = 1.0;
  double* pose = registry.create("nav/0/pose", ManifoldKind::kPose, 0, kIdentityPose, "k", 0);
  double* sb = registry.create("nav/0/speed_bias", ManifoldKind::kEuclidean, 9, zero9, "k", 0);
  double* ext = registry.create("calib/c/extrinsic", ManifoldKind::kPose, 0, kIdentityPose, "c");
  double* gone = registry.create("feat/c/1", ManifoldKind::kEuclidean, 1, &one, "c", 0);
  registry.setConstant("calib/c/extrinsic", true);
  registry.markMarginalized("feat/c/1");

  ceres::Problem problem(windowProblemOptions());
  registry.registerAllOn(problem);
  EXPECT_EQ(problem.NumParameterBlocks(), 3);
  EXPECT_TRUE(problem.HasParameterBlock(pose));
  EXPECT_TRUE(problem.HasParameterBlock(sb));
  EXPECT_TRUE(problem.HasParameterBlock(ext));
  EXPECT_FALSE(problem.HasParameterBlock(gone));
  EXPECT_EQ(problem.GetManifold(pose), registry.manifold("nav/0/pose"));
  EXPECT_EQ(problem.GetManifold(ext), registry.manifold("nav/0/pose"));  // one shared instance
  EXPECT_EQ(problem.ParameterBlockTangentSize(pose), 6);
  EXPECT_EQ(problem.ParameterBlockTangentSize(sb), 9);
  EXPECT_TRUE(problem.IsParameterBlockConstant(ext));
  EXPECT_FALSE(problem.IsParameterBlockConstant(pose));

  // Re-registering applies status changes and adds nothing twice.
  registry.setConstant("calib/c/extrinsic", false);
  registry.setConstant("nav/0/pose", true);
  registry.registerAllOn(problem);
  EXPECT_EQ(problem.NumParameterBlocks(), 3);
  EXPECT_FALSE(problem.IsParameterBlockConstant(ext));
  EXPECT_TRUE(problem.IsParameterBlockConstant(pose));

  EXPECT_THAT(invalidArgumentMessage([&] { registry.registerOn("feat/c/1", problem); }),
              HasSubstr("feat/c/1"));
  EXPECT_THROW(registry.registerOn("feat/c/2", problem), std::invalid_argument);
}

TEST(StateRegistry, ManifoldsOutliveProblemsThatUsedThem) {
  // With DO_NOT_TAKE_OWNERSHIP the Problem never deletes the shared manifolds: after two
  // problems come and go, the instances are still the same, usable objects.
  StateRegistryImpl registry;
  double* pose = registry.create("nav/0/pose", ManifoldKind::kPose, 0, kIdentityPose, "k", 0);
  for (int round = 0; round < 2; ++round) {
    ceres::Problem problem(windowProblemOptions());
    registry.registerAllOn(problem);
    EXPECT_EQ(problem.GetManifold(pose), registry.manifold("nav/0/pose"));
  }
  double out[7];
  const double delta[6] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  ASSERT_TRUE(registry.manifold("nav/0/pose")->Plus(pose, delta, out));
  EXPECT_EQ(out[0], 1.0);
}

}  // namespace
}  // namespace vilog::kernel

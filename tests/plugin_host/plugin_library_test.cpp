#include "plugin_host/plugin_library.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "plugin_host/plugin_error.h"
#include "test_plugins.h"
#include "vilog/elastic_policy.h"
#include "vilog/measurements/imu_sample.h"
#include "vilog/version.h"

namespace vilog::kernel {
namespace {
using test::isLoaded;
using test::testPlugin;
using ::testing::HasSubstr;
using ::testing::Not;

// The reason PluginLibrary::open gives for `file`, checking that it names the file.
std::string refusal(const std::filesystem::path& file) {
  try {
    PluginLibrary::open(file);
  } catch (const PluginError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_THAT(e.what(), HasSubstr(file.string()));
    return e.reason();
  }
  ADD_FAILURE() << file << " was accepted";
  return "";
}

TEST(PluginLibrary, OpensAGoodPluginAndReadsItsRecord) {
  const PluginLibrary library = PluginLibrary::open(testPlugin("good"));
  EXPECT_EQ(library.info().name, "test_good");
  EXPECT_EQ(library.info().kind, PluginKind::kPolicy);
  EXPECT_EQ(library.info().version, "1.0.0");
  EXPECT_EQ(library.info().summary, "test plugin: a policy that culls nothing");
  EXPECT_EQ(library.info().sdk_version, kSdkVersion);
  EXPECT_EQ(library.info().file, testPlugin("good"));
}

TEST(PluginLibrary, CreatesAnInstanceThatRuns) {
  const PluginLibrary library = PluginLibrary::open(testPlugin("good"));
  std::shared_ptr<Plugin> plugin = library.createInstance();
  ASSERT_NE(plugin, nullptr);
  auto* policy = dynamic_cast<ElasticPolicy*>(plugin.get());
  ASSERT_NE(policy, nullptr);
  FactorResidual big;
  big.modality = 'V';
  big.keyframe = 7;
  big.d2 = 1000.0;
  FactorResidual small = big;
  small.d2 = 1.0;
  const PolicyDecision decision = policy->decide({small, big}, PolicyWindow{});
  EXPECT_TRUE(decision.remove.empty());
  ASSERT_EQ(decision.degraded.size(), 1u);
  EXPECT_EQ(decision.degraded[0].keyframe, 7);
  EXPECT_EQ(plugin->exampleParameters(), "{ answer: 42 }");
}

TEST(PluginLibrary, RefusesAnotherAbiMajor) {
  EXPECT_THAT(refusal(testPlugin("abi_major")), HasSubstr("'abi_major'"));
}

// A real library whose record is what SDK 0.1 (ABI 1.0) wrote: refused on the record alone (its
// factory aborts the process if called), with a message that names the file (refusal() checks)
// and says it was built against ABI 1 while this vilog is ABI 2, and must be rebuilt.
TEST(PluginLibrary, RefusesAPluginBuiltAgainstSdkAbi1) {
  const std::string reason = refusal(testPlugin("abi1"));
  EXPECT_THAT(reason, HasSubstr("'abi_major'"));
  EXPECT_THAT(reason, HasSubstr("built against vilog SDK ABI 1.x"));
  EXPECT_THAT(reason, HasSubstr("this vilog is ABI " + std::to_string(kAbiMajor) + ".x"));
  EXPECT_THAT(reason, HasSubstr("rebuild the plugin against this SDK"));
  EXPECT_FALSE(isLoaded(testPlugin("abi1")));
}

TEST(PluginLibrary, RefusesANewerAbiMinor) {
  const std::string reason = refusal(testPlugin("abi_minor"));
  EXPECT_THAT(reason, HasSubstr("'abi_minor'"));
  EXPECT_THAT(reason, HasSubstr("newer"));
}

TEST(PluginLibrary, RefusesAMismatchedFingerprintField) {
  const std::string reason = refusal(testPlugin("fingerprint"));
  EXPECT_THAT(reason, HasSubstr("'sizeof_imu_sample'"));
  EXPECT_THAT(reason, HasSubstr(std::to_string(sizeof(ImuSample) + 8)));
}

TEST(PluginLibrary, RefusesABadMagic) {
  EXPECT_THAT(refusal(testPlugin("bad_magic")), HasSubstr("'magic'"));
}

TEST(PluginLibrary, RefusesAnEmptyName) {
  EXPECT_THAT(refusal(testPlugin("empty_name")), HasSubstr("'name'"));
}

TEST(PluginLibrary, RefusesAnUnknownKind) {
  const std::string reason = refusal(testPlugin("unknown_kind"));
  EXPECT_THAT(reason, HasSubstr("'kind'"));
  EXPECT_THAT(reason, HasSubstr("is 7"));
}

TEST(PluginLibrary, RefusesALibraryWithoutDescriptor) {
  EXPECT_THAT(refusal(testPlugin("no_descriptor")), HasSubstr("'vilog_plugin_descriptor'"));
}

TEST(PluginLibrary, RefusesASharedLibraryThatIsNoPlugin) {
  const std::string reason = refusal(testPlugin("not_a_plugin"));
  EXPECT_THAT(reason, HasSubstr("'vilog_plugin_descriptor'"));
  EXPECT_THAT(reason, HasSubstr("not a vilog plugin"));
}

TEST(PluginLibrary, RefusesAFileThatIsNoLibrary) {
  const std::string reason = refusal(testPlugin("garbage"));
  EXPECT_THAT(reason, HasSubstr("cannot be loaded"));
  EXPECT_THAT(reason, HasSubstr("invalid ELF header"));  // the dynamic linker's words
  EXPECT_THAT(reason, Not(HasSubstr("boost::dll")));
}

TEST(PluginLibrary, RefusesAMissingFile) {
  EXPECT_THAT(refusal(test::testPluginDir() / "libvilog_test_does_not_exist.so"),
              HasSubstr("cannot be loaded"));
}

TEST(PluginLibrary, AFactoryThatThrowsGivesAnErrorNamingFileAndMessage) {
  const PluginLibrary library = PluginLibrary::open(testPlugin("factory_throws"));
  try {
    library.createInstance();
    FAIL() << "the factory did not throw";
  } catch (const PluginError& e) {
    EXPECT_EQ(e.file(), testPlugin("factory_throws").string());
    EXPECT_THAT(e.reason(), HasSubstr("test_factory_throws"));
    EXPECT_THAT(e.reason(), HasSubstr("cannot construct (VILOG_TEST_FACTORY_THROWS)"));
  }
}

TEST(PluginLibrary, ARefusedLibraryIsUnloadedAgain) {
  refusal(testPlugin("abi_major"));
  EXPECT_FALSE(isLoaded(testPlugin("abi_major")));
  refusal(testPlugin("not_a_plugin"));
  EXPECT_FALSE(isLoaded(testPlugin("not_a_plugin")));
}

}  // namespace
}  // namespace vilog::kernel
